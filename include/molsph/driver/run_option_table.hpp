// The run options, each declared once (src/driver/run_option_table.cpp): name, value type,
// default, range or choices, meaning, and where it is used. The command line of `molsph run`
// and `molsph resume`, the "run options" of --help, the [run] keys of --config files,
// DIR/config.toml's [run] section, the checkpoint's options record and summary.json's
// run_options are all generated from this table, so an option is added in one place.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "molsph/driver/run.hpp"

namespace molsph {

/// Where an option is used (a bit mask).
enum RunOptionUse : unsigned {
  kOnCommandLine = 1,  // `molsph run ... --NAME`
  kInConfigFile = 2,   // `[run] NAME = ...` of a --config file
  kRecorded = 4,       // DIR/config.toml, the checkpoint and summary.json: a property of the run
  kOnResume = 8,       // `molsph resume DIR --NAME`: a property of the invocation
  kPositional = 16,    // given without its flag: `molsph run SCENE`
};

struct RunOption {
  enum class Kind {
    real,        // a finite double within [min, max] (open at min if `open_min`)
    integer,     // a whole number within [min, max]
    text,        // a name the registries check when the run is built (their messages name the choices)
    choice,      // one of `choices`
    on_off,      // on | off (true | false in TOML)
    flag,        // no value on the command line; on | off in TOML
    assignment,  // --set KEY=VALUE: a scene or formulation parameter, repeatable
    config,      // --config FILE: read before the flags, which override it
    probes,      // --probe NAME=X,Y[,Z], repeatable: each adds probes (diagnostics/pressure_probe.hpp);
                 // the recorded text joins them with ';', a [probes] table in TOML
  };
  /// The step control an option belongs to: one of the three modes, the adaptive settings, none.
  enum class Step { none, fixed, cfl, adaptive, adaptive_setting };

  const char* name;         // the flag without "--"; the TOML key is it with '_' for '-'
  Kind kind;
  unsigned use;             // RunOptionUse bits
  const char* placeholder;  // the value's name in --help ("DT")
  const char* description;  // --help text; '\n' continues on the next line
  const char* default_note = nullptr;  // the default when no field holds it ("the scene's")
  double min = 0.0, max = 0.0;
  bool open_min = false;
  std::vector<std::string> choices = {};
  Step step = Step::none;
  void (*set)(RunOptions&, const std::string& normal) = nullptr;  // stores the normalised text
  std::optional<std::string> (*get)(const RunOptions&) = nullptr;  // the normal text; none = unset
};

/// The table, in the order of --help, config.toml and the checkpoint.
const std::vector<RunOption>& run_option_table();

/// The option of this flag name or TOML key (either spelling); nullptr if there is none.
const RunOption* find_run_option(const std::string& name);
/// The first option of a kind (--set, --config): the parser's hooks, found without a name.
const RunOption& run_option_of_kind(RunOption::Kind kind);
/// The TOML key of an option: its name with '_' for '-'.
std::string toml_key(const RunOption& option);

/// One option as given (on the command line, in a file, in a checkpoint): not yet checked.
struct GivenOption {
  const RunOption* option;
  std::string text;
};

/// The text of a value in normal form (a number as its shortest round-trip text), after the
/// checks of the option's type and range; throws InputError naming the flag and the value.
std::string normalised_value(const RunOption& option, const std::string& text);

/// Applies the options in order (a later one overrides an earlier one) to `o`, each checked as
/// on the command line, then sets the step mode: --dt fixed, --rtol adaptive, else the CFL
/// rule (adaptive for an adaptive-only integrator). More than one of the three is refused.
RunOptions apply_options(const std::vector<GivenOption>& given, RunOptions o = {});

/// The recorded options of a resolved run (t_end, output_every, min_dt and the tolerance blocks
/// filled in), TOML key -> normal text, every one in table order; "" for an unset one and for
/// step settings of another mode.
std::vector<std::pair<std::string, std::string>> recorded_options(const RunOptions& resolved);
/// A recorded value as TOML writes it: text quoted, on/off as true/false, numbers bare.
std::string toml_value(const RunOption& option, const std::string& normal);

/// The "run options" lines of --help, and the flags `resume` takes ("[--quiet] ...").
std::string run_options_help();
std::string resume_synopsis();

}  // namespace molsph
