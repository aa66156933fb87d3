// The driver's view of RunOptions beyond running them: the checks every run passes (from the
// command line, a config file or a checkpoint alike, so a forged checkpoint meets the CLI's
// ranges), their encoding into a checkpoint and back, and DIR/config.toml.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "molsph/driver/run.hpp"
#include "molsph/driver/checkpoint.hpp"
#include "molsph/core/parameter_set.hpp"

namespace molsph {

/// At most this many outputs a run (t_end / output_every): each writes a series row and a VTK
/// file, so a mistyped --output-every must not ask for billions of files.
inline constexpr double kMaxOutputs = 1e5;
/// --threads accepts 1 .. kMaxThreads; above the machine's hardware threads it is capped.
inline constexpr int kMaxThreads = 1024;

/// The hardware threads this process may run on (its CPU affinity), at least 1.
int hardware_threads();

/// Throws InputError for options no run accepts: a value out of the range the run option table
/// declares (driver/run_option_table.hpp), or an inconsistent set (--min-dt not below t_end, a
/// fixed --dt below --min-dt, an adaptive setting without adaptive stepping, --controller with
/// cvode-adams, more than kMaxOutputs outputs). `t_end` and `output_every` are the resolved ones.
void validate_options(const RunOptions& o, double t_end, double output_every);

/// The run as it is recorded: `o` with the resolved step control (min_dt, the tolerance blocks
/// from --atol and the scene's scales), t_end and output_every filled in.
RunOptions resolved_options(const RunOptions& o, const StepControl& step, double t_end, double output_every);

/// DIR/config.toml of resolved options: the parameters, then the [run] table of the recorded
/// options (driver/run_option_table.hpp), in the form --config reads (strings escaped, the
/// command line quoted in a comment with control bytes and invalid UTF-8 escaped).
std::string resolved_config(const RunOptions& resolved, const ParameterSet& params);

/// The checkpoint's options record: every recorded option (TOML key -> normal text, "" if
/// unset), the command line and one "set" (--set's key) per parameter; and back, through the
/// command line's checks.
inline constexpr const char* kCommandLineRecord = "command_line";
std::vector<std::pair<std::string, std::string>> encode_options(const RunOptions& resolved,
                                                                const ParameterSet& params);
RunOptions decode_options(const Checkpoint& c, const std::string& source);

/// The fields of a decoded checkpoint that do not depend on the rebuilt system: t within
/// [0, t_end] and between the outputs next_output names, t_end as its options', the series
/// rows next_output says, counters and times finite and non-negative, a finite state, VTK
/// files of this writer's names. Throws InputError naming `source` and the field.
void validate_checkpoint_fields(const Checkpoint& c, double t_end, double output_every, bool vtk,
                                const std::string& source);

/// The step control as summary.json states it ("CFL rule, cfl = 0.3", ...).
std::string step_control_text(const StepControl& s);

/// Text made safe for one line of TOML comment or a terminal: control bytes and bytes that
/// are not UTF-8 become \xNN, a backslash \\.
std::string escaped_line(const std::string& s);

}  // namespace molsph
