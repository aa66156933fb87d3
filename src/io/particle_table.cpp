#include "molsph/io/particle_table.hpp"

#include <iterator>

#include <fmt/format.h>

namespace molsph {

template <int Dim>
std::string particle_table_csv(const ConstStateView<Dim>& y, const SphModel<Dim>& model, const std::vector<long>& ids) {
  static constexpr const char* kAxes[] = {"x", "y", "z"};
  std::string out = "id";
  for (int d = 0; d < Dim; ++d) out += fmt::format(",{}", kAxes[d]);
  for (int d = 0; d < Dim; ++d) out += fmt::format(",v{}", kAxes[d]);
  out += ",rho,p,m\n";
  out.reserve(static_cast<std::size_t>(y.particles()) * (40 + 38 * Dim));
  std::vector<long> internal(ids.size());
  for (std::size_t k = 0; k < ids.size(); ++k) internal[static_cast<std::size_t>(ids[k])] = static_cast<long>(k);
  auto to = std::back_inserter(out);
  for (long id = 0; id < y.particles(); ++id) {
    const long i = internal[static_cast<std::size_t>(id)];
    fmt::format_to(to, "{}", id);
    for (int d = 0; d < Dim; ++d) fmt::format_to(to, ",{:.17g}", y.x(d, i));
    for (int d = 0; d < Dim; ++d) fmt::format_to(to, ",{:.17g}", y.v(d, i));
    fmt::format_to(to, ",{:.17g},{:.17g},{:.17g}\n", y.rho[i], model.eos.pressure(y.rho[i]), model.mass[i]);
  }
  return out;
}

template std::string particle_table_csv<2>(const ConstStateView<2>&, const SphModel<2>&, const std::vector<long>&);
template std::string particle_table_csv<3>(const ConstStateView<3>&, const SphModel<3>&, const std::vector<long>&);

}  // namespace molsph
