#include "molsph/core/parameter_set.hpp"

#include <charconv>
#include <cmath>
#include <cstdlib>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "molsph/core/error.hpp"

namespace molsph {

double parse_real(const std::string& text, const std::string& what) {
  double value = 0.0;
  const char* first = text.data();
  const char* last = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(first, last, value);
  if (!text.empty() && ec == std::errc::result_out_of_range && ptr == last) {
    // Out of double's range: say which way (strtod returns 0 or a denormal, or HUGE_VAL).
    const double approx = std::strtod(text.c_str(), nullptr);
    throw InputError(std::abs(approx) < 1.0
                         ? fmt::format("{}: '{}' underflows: its magnitude is below the smallest double (~2.2e-308)",
                                       what, text)
                         : fmt::format("{}: '{}' overflows: its magnitude is above the largest double (~1.8e308)",
                                       what, text));
  }
  if (text.empty() || ec != std::errc() || ptr != last || !std::isfinite(value))
    throw InputError(fmt::format("{}: '{}' is not a finite number", what, text));
  return value;
}

long parse_integer(const std::string& text, const std::string& what) {
  long value = 0;
  const char* last = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), last, value);
  if (!text.empty() && ec == std::errc::result_out_of_range && ptr == last)
    throw InputError(fmt::format("{}: '{}' is out of the integer range", what, text));
  if (text.empty() || ec != std::errc() || ptr != last)
    throw InputError(fmt::format("{}: '{}' is not an integer", what, text));
  return value;
}

void ParameterSet::declare_real(const std::string& key, double default_value, double min, double max,
                                const std::string& description, Bounds bounds) {
  Parameter p{key, Kind::real, fmt::format("{}", default_value), fmt::format("{}", default_value),
              description, min, max, {}, false, bounds};
  index_[key] = params_.size();
  params_.push_back(std::move(p));
}

void ParameterSet::declare_integer(const std::string& key, long default_value, long min, long max,
                                   const std::string& description) {
  Parameter p{key, Kind::integer, fmt::format("{}", default_value), fmt::format("{}", default_value),
              description, static_cast<double>(min), static_cast<double>(max), {}, false, Bounds::closed};
  index_[key] = params_.size();
  params_.push_back(std::move(p));
}

void ParameterSet::declare_choice(const std::string& key, const std::string& default_value,
                                  const std::vector<std::string>& choices, const std::string& description) {
  Parameter p{key, Kind::choice, default_value, default_value, description, 0.0, 0.0, choices, false, Bounds::closed};
  index_[key] = params_.size();
  params_.push_back(std::move(p));
}

const ParameterSet::Parameter& ParameterSet::find(const std::string& key) const {
  const auto it = index_.find(key);
  if (it == index_.end()) {
    std::string keys;
    for (const auto& p : params_) keys += (keys.empty() ? "" : ", ") + p.key;
    throw InputError(fmt::format("unknown key '{}' (valid keys: {})", key, keys));
  }
  return params_[it->second];
}

ParameterSet::Parameter& ParameterSet::find(const std::string& key) {
  return const_cast<Parameter&>(static_cast<const ParameterSet&>(*this).find(key));
}

std::string ParameterSet::range_text(const Parameter& p) {
  if (p.kind == Kind::choice) return fmt::format("{{{}}}", fmt::join(p.choices, ", "));
  const bool open_min = p.bounds != Bounds::closed, open_max = p.bounds == Bounds::open;
  return fmt::format("{}{}, {}{}", open_min ? "(" : "[", p.min, p.max, open_max ? ")" : "]");
}

std::string ParameterSet::normalised(const Parameter& p, const std::string& value) const {
  const std::string what = fmt::format("--set {}", p.key);
  switch (p.kind) {
    case Kind::real: {
      const double v = parse_real(value, what);
      const bool below = p.bounds == Bounds::closed ? v < p.min : v <= p.min;
      const bool above = p.bounds == Bounds::open ? v >= p.max : v > p.max;
      if (below || above) throw InputError(fmt::format("{}={} is out of range {}", p.key, value, range_text(p)));
      return fmt::format("{}", v);  // shortest round-trip: "5." and ".05" become 5 and 0.05
    }
    case Kind::integer: {
      const long v = parse_integer(value, what);
      if (static_cast<double>(v) < p.min || static_cast<double>(v) > p.max)
        throw InputError(fmt::format("{}={} is out of range {}", p.key, value, range_text(p)));
      return fmt::format("{}", v);  // "007" becomes 7
    }
    case Kind::choice: {
      for (const auto& c : p.choices)
        if (c == value) return value;
      throw InputError(fmt::format("{}={} is not one of: {}", p.key, value, fmt::join(p.choices, ", ")));
    }
  }
  return value;
}

void ParameterSet::set_default(const std::string& key, const std::string& value) {
  Parameter& p = find(key);
  p.default_value = normalised(p, value);
  if (!p.set_by_user) p.value = p.default_value;
}

void ParameterSet::set(const std::string& key, const std::string& value) {
  Parameter& p = find(key);
  p.value = normalised(p, value);
  p.set_by_user = true;
}

void ParameterSet::set_assignment(const std::string& assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    throw InputError(fmt::format("--set expects KEY=VALUE, got '{}'", assignment));
  set(assignment.substr(0, eq), assignment.substr(eq + 1));
}

double ParameterSet::real(const std::string& key) const {
  const Parameter& p = find(key);
  return parse_real(p.value, key);
}

long ParameterSet::integer(const std::string& key) const {
  const Parameter& p = find(key);
  return parse_integer(p.value, key);
}

const std::string& ParameterSet::choice(const std::string& key) const { return find(key).value; }

std::string ParameterSet::help() const {
  std::string out;
  for (const auto& p : params_) {
    const std::string range = range_text(p);
    out += fmt::format("  {:<18} = {:<12} {:<24} {}\n", p.key, p.default_value, range, p.description);
  }
  return out;
}

}  // namespace molsph
