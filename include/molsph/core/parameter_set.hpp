// Declared parameters: every tunable of a scene or formulation is declared once with its
// default, allowed range (or choices) and meaning, in the style of deal.II's ParameterHandler.
// `--set KEY=VALUE` and `molsph run SCENE --help` go through this; the resolved set is written
// into every run's summary so the run can be repeated exactly.
#pragma once

#include <map>
#include <string>
#include <vector>

namespace molsph {

/// Parses a whole string as a finite double; throws InputError naming `what` otherwise.
double parse_real(const std::string& text, const std::string& what);
/// Parses a whole string as an integer; throws InputError naming `what` otherwise.
long parse_integer(const std::string& text, const std::string& what);

class ParameterSet {
 public:
  enum class Kind { real, integer, choice };
  /// Which ends of a real range are allowed: [min, max], (min, max] or (min, max).
  enum class Bounds { closed, open_min, open };
  struct Parameter {
    std::string key;
    Kind kind = Kind::real;
    std::string value;          // current value, as text
    std::string default_value;  // as text
    std::string description;
    double min = 0.0, max = 0.0;      // range for real / integer, inclusive unless `bounds` says
    std::vector<std::string> choices; // for choice
    bool set_by_user = false;
    Bounds bounds = Bounds::closed;
  };

  void declare_real(const std::string& key, double default_value, double min, double max,
                    const std::string& description, Bounds bounds = Bounds::closed);
  void declare_integer(const std::string& key, long default_value, long min, long max,
                       const std::string& description);
  void declare_choice(const std::string& key, const std::string& default_value,
                      const std::vector<std::string>& choices, const std::string& description);
  /// Changes the default of an already declared key (a scene tuning a formulation's default).
  void set_default(const std::string& key, const std::string& value);

  /// Sets a value from text, validating type and range, and keeps it in its normal form (a
  /// number as its shortest round-trip text); throws InputError naming key and value.
  void set(const std::string& key, const std::string& value);
  /// Parses "KEY=VALUE" and sets it.
  void set_assignment(const std::string& assignment);

  [[nodiscard]] bool has(const std::string& key) const { return index_.count(key) != 0; }
  [[nodiscard]] double real(const std::string& key) const;
  [[nodiscard]] long integer(const std::string& key) const;
  [[nodiscard]] const std::string& choice(const std::string& key) const;
  [[nodiscard]] bool set_by_user(const std::string& key) const { return find(key).set_by_user; }

  [[nodiscard]] const std::vector<Parameter>& all() const { return params_; }
  /// One line per key: "key = default  [range]  description".
  [[nodiscard]] std::string help() const;

 private:
  [[nodiscard]] const Parameter& find(const std::string& key) const;
  Parameter& find(const std::string& key);
  /// The value's normal text after validating it.
  [[nodiscard]] std::string normalised(const Parameter& p, const std::string& value) const;
  /// "[min, max]", "(min, max]", "(min, max)" or "{a, b}": the range as it is enforced.
  [[nodiscard]] static std::string range_text(const Parameter& p);
  std::vector<Parameter> params_;
  std::map<std::string, std::size_t> index_;
};

}  // namespace molsph
