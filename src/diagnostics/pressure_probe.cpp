#include "molsph/diagnostics/pressure_probe.hpp"

#include <set>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "molsph/core/error.hpp"
#include "molsph/core/parameter_set.hpp"
#include "molsph/kernel/registry.hpp"

namespace molsph {
namespace {

std::vector<std::string> split(const std::string& text, char sep) {
  std::vector<std::string> out;
  std::size_t start = 0;
  for (std::size_t end; (end = text.find(sep, start)) != std::string::npos; start = end + 1)
    out.push_back(text.substr(start, end - start));
  out.push_back(text.substr(start));
  return out;
}

ProbeSpec parse_probe(const std::string& spec, const std::string& what) {
  const std::size_t eq = spec.find('=');
  if (eq == std::string::npos)
    throw InputError(fmt::format("{} '{}' has no '=': give NAME=X,Y (2-D) or NAME=X,Y,Z (3-D)", what, spec));
  ProbeSpec p{spec.substr(0, eq), {}};
  check_probe_name(p.name, what);
  const std::vector<std::string> coords = split(spec.substr(eq + 1), ',');
  if (coords.size() != 2 && coords.size() != 3)
    throw InputError(fmt::format("{} '{}' has {} coordinates: give 2 (X,Y) or 3 (X,Y,Z)", what, p.name,
                                 coords.size()));
  for (const auto& c : coords) p.at.push_back(parse_real(c, fmt::format("{} '{}' coordinate", what, p.name)));
  return p;
}

}  // namespace

void check_probe_name(const std::string& name, const std::string& what) {
  if (name.empty()) throw InputError(fmt::format("{}: empty probe name: give NAME=X,Y", what));
  for (const char c : name)
    if (!((c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_'))
      throw InputError(fmt::format("{}: probe name '{}' must be letters, digits and '_' only ([A-Za-z0-9_]+): it "
                                   "names the series.csv column p_NAME",
                                   what, name));
}

std::vector<ProbeSpec> parse_probe_list(const std::string& text, const std::string& what) {
  std::vector<ProbeSpec> out;
  std::set<std::string> names;
  // Control bytes first, so that no message below echoes a newline or an escape sequence.
  for (const char c : text)
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f)
      throw InputError(fmt::format("{}: a probe spec holds the control byte \\x{:02x}", what,
                                   static_cast<unsigned char>(c)));
  const std::vector<std::string> specs = split(text, ';');
  if (specs.size() > kMaxProbes)
    throw InputError(fmt::format("{}: {} probes, more than the limit of {}", what, specs.size(), kMaxProbes));
  for (const auto& spec : specs) {
    out.push_back(parse_probe(spec, what));
    if (!names.insert(out.back().name).second)
      throw InputError(fmt::format("{}: duplicate probe name '{}'", what, out.back().name));
  }
  return out;
}

std::string probe_text(const ProbeSpec& p) { return fmt::format("{}={}", p.name, fmt::join(p.at, ",")); }

template <int Dim>
PressureProbes<Dim>::PressureProbes(const std::vector<std::string>& probes, const std::string& kernel,
                                    std::shared_ptr<const SphModel<Dim>> model)
    : support_(0.0), model_(std::move(model)) {
  if (probes.empty()) return;  // no probe: nothing is built, measure() returns nothing
  // The run's kernel at the run's h: the interpolant uses the W of the pair loops.
  with_kernel<Dim>(kernel, [&]<class K>(K*) {
    const K w(model_->h);
    w_ = [w](double r) { return w.value(r); };
    support_ = w.support_radius();
  });
  for (const auto& p : parse_probe_list(fmt::format("{}", fmt::join(probes, ";")), "--probe")) {
    if (static_cast<int>(p.at.size()) != Dim)
      throw InputError(fmt::format("--probe '{}' has {} coordinates; the scene is {}-dimensional: give {}", p.name,
                                   p.at.size(), Dim, Dim == 2 ? "NAME=X,Y" : "NAME=X,Y,Z"));
    probes_.emplace_back(p.name, Eigen::Map<const Eigen::Matrix<double, Dim, 1>>(p.at.data()));
  }
}

template class PressureProbes<2>;
template class PressureProbes<3>;

}  // namespace molsph
