// The rules every run option's value meets, whichever way it came (command line, --config
// file, checkpoint): its type and range as the table declares them, its normal text, the step
// mode it implies, and the form it is recorded and shown in.
#include <algorithm>
#include <cmath>
#include <set>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "molsph/core/error.hpp"
#include "molsph/core/parameter_set.hpp"
#include "molsph/diagnostics/pressure_probe.hpp"
#include "molsph/driver/run_option_table.hpp"
#include "molsph/integrator/registry.hpp"
#include "molsph/io/json_writer.hpp"

namespace molsph {
namespace {

using Kind = RunOption::Kind;
using Step = RunOption::Step;

std::string flag(const RunOption& o) { return fmt::format("--{}", o.name); }

/// The range as a user reads it: "positive", "at least 1", "in [0, 2]".
void check_range(const RunOption& o, double v, const std::string& text) {
  const bool below = o.open_min ? v <= o.min : v < o.min;
  if (!below && v <= o.max) return;
  if (o.open_min && o.min == 0.0 && std::isinf(o.max))
    throw InputError(fmt::format("{} must be positive, got {}", flag(o), text));
  if (std::isinf(o.max)) throw InputError(fmt::format("{} must be at least {}, got {}", flag(o), o.min, text));
  throw InputError(fmt::format("{} must be in {}{}, {}], got {}", flag(o), o.open_min ? "(" : "[", o.min, o.max, text));
}

}  // namespace

const RunOption* find_run_option(const std::string& name) {
  for (const auto& o : run_option_table())
    if (name == o.name || name == toml_key(o)) return &o;
  return nullptr;
}

const RunOption& run_option_of_kind(RunOption::Kind kind) {
  for (const auto& o : run_option_table())
    if (o.kind == kind) return o;
  throw std::logic_error("run option table: no option of a kind the parser needs");
}

std::string toml_key(const RunOption& option) {
  std::string key = option.name;
  std::replace(key.begin(), key.end(), '-', '_');
  return key;
}

std::string normalised_value(const RunOption& o, const std::string& text) {
  switch (o.kind) {
    case Kind::real: {
      const double v = parse_real(text, flag(o));
      check_range(o, v, text);
      return fmt::format("{}", v);  // shortest round-trip: 1e-5 and 0.00001 both become 1e-05
    }
    case Kind::integer: {
      const long v = parse_integer(text, flag(o));
      check_range(o, static_cast<double>(v), text);
      return fmt::format("{}", v);
    }
    case Kind::choice:
      if (std::find(o.choices.begin(), o.choices.end(), text) == o.choices.end())
        throw InputError(fmt::format("unknown {} '{}' (choose one of: {})", flag(o), text, fmt::join(o.choices, ", ")));
      return text;
    case Kind::on_off:
    case Kind::flag:
      if (text != "on" && text != "off") throw InputError(fmt::format("{} must be on or off, got '{}'", flag(o), text));
      return text;
    case Kind::probes: {  // the whole list, so that a duplicate across --probe flags is refused too
      std::vector<std::string> specs;
      for (const ProbeSpec& p : parse_probe_list(text, flag(o))) specs.push_back(probe_text(p));
      return fmt::format("{}", fmt::join(specs, ";"));
    }
    case Kind::text:
    case Kind::assignment:
    case Kind::config: return text;
  }
  return text;
}

RunOptions apply_options(const std::vector<GivenOption>& given, RunOptions o) {
  std::set<Step> modes;
  for (const auto& [option, text] : given) {
    if (option->set) option->set(o, normalised_value(*option, text));
    if (option->step == Step::fixed || option->step == Step::cfl || option->step == Step::adaptive)
      modes.insert(option->step);
  }
  if (modes.size() > 1) {
    std::vector<std::string> flags;
    for (const auto& option : run_option_table())
      if (option.step == Step::fixed || option.step == Step::cfl || option.step == Step::adaptive)
        flags.push_back(flag(option));
    throw InputError(fmt::format("give at most one of {} and {}",
                                 fmt::join(flags.begin(), flags.end() - 1, ", "), flags.back()));
  }
  const bool fixed = modes.count(Step::fixed) != 0, adaptive = modes.count(Step::adaptive) != 0;
  o.step.mode = fixed ? StepControl::Mode::fixed : adaptive ? StepControl::Mode::adaptive : StepControl::Mode::cfl;
  // An adaptive-only method (cvode-adams) with no step option runs at the default rtol.
  if (const IntegratorInfo* info = find_integrator(o.integrator); info && !info->fixed_step && modes.empty())
    o.step.mode = StepControl::Mode::adaptive;
  return o;
}

std::vector<std::pair<std::string, std::string>> recorded_options(const RunOptions& r) {
  const auto mode_of = [](Step s) {
    return s == Step::fixed ? StepControl::Mode::fixed
                            : s == Step::cfl ? StepControl::Mode::cfl : StepControl::Mode::adaptive;
  };
  std::vector<std::pair<std::string, std::string>> out;
  for (const auto& o : run_option_table()) {
    if (!(o.use & kRecorded)) continue;
    const bool applies = o.step == Step::none || mode_of(o.step) == r.step.mode;  // adaptive_setting: adaptive
    out.emplace_back(toml_key(o), applies && o.get ? o.get(r).value_or("") : "");
  }
  return out;
}

std::string toml_value(const RunOption& o, const std::string& normal) {
  switch (o.kind) {
    case Kind::real:
    case Kind::integer: return normal;
    case Kind::on_off:
    case Kind::flag: return normal == "on" ? "true" : "false";
    default: return JsonObject::quote(normal);  // JSON escapes are TOML's
  }
}

std::string run_options_help() {
  std::string out;
  const RunOptions defaults;
  for (const auto& o : run_option_table()) {
    if (!(o.use & kOnCommandLine)) continue;
    const std::string left = *o.placeholder ? fmt::format("--{} {}", o.name, o.placeholder) : flag(o);
    std::string text = o.description;
    if (o.default_note) text += fmt::format(" (default: {})", o.default_note);
    else if (const auto value = o.get && o.kind != Kind::flag ? o.get(defaults) : std::nullopt)
      text += fmt::format(" (default {})", *value);
    std::size_t start = 0;
    for (bool first = true; start <= text.size(); first = false) {
      const std::size_t end = std::min(text.find('\n', start), text.size());
      out += fmt::format("  {:<22} {}\n", first ? left : "", text.substr(start, end - start));
      start = end + 1;
    }
  }
  return out;
}

std::string resume_synopsis() {
  std::string out;
  for (const auto& o : run_option_table())
    if (o.use & kOnResume)
      out += *o.placeholder ? fmt::format(" [--{} {}]", o.name, o.placeholder) : fmt::format(" [--{}]", o.name);
  return out.empty() ? out : out.substr(1);
}

}  // namespace molsph
