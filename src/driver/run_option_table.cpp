// The declaration of every run option (driver/run_option_table.hpp): the one place an option
// is added. Defaults are those of RunOptions' and StepControl's initialisers, read through
// `get`, so that code building RunOptions directly (tests, the benchmark) meets the same ones;
// `default_note` says it where the default depends on the scene or on other options.
#include "molsph/driver/run_option_table.hpp"

#include <algorithm>
#include <deque>
#include <limits>
#include <string>
#include <vector>

#include <fmt/ranges.h>

#include <fmt/format.h>

#include "molsph/core/parameter_set.hpp"
#include "molsph/diagnostics/pressure_probe.hpp"
#include "molsph/driver/run_options.hpp"
#include "molsph/kernel/registry.hpp"
#include "molsph/neighbour/registry.hpp"

namespace molsph {
namespace {

using Kind = RunOption::Kind;
using Step = RunOption::Step;
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr unsigned kRun = kOnCommandLine | kInConfigFile | kRecorded;

std::string num(double v) { return fmt::format("{}", v); }  // shortest round-trip text
std::optional<std::string> text_or_none(const std::string& s) {
  return s.empty() ? std::nullopt : std::optional<std::string>(s);
}
std::optional<std::string> opt_num(const std::optional<double>& v) {
  return v ? std::optional<std::string>(num(*v)) : std::nullopt;
}
// `normal` has passed normalised_value: parsing it again cannot fail and gives the same bits.
double real(const std::string& normal) { return parse_real(normal, "option"); }

// Choices that come from a registry, so that a new kernel or search needs no edit here.
const char* registry_choices(const char* what, const std::vector<std::string>& names) {
  static std::deque<std::string> texts;  // stable addresses; the table is built once and keeps them
  texts.push_back(fmt::format("{}: {}", what, fmt::join(names, ", ")));
  return texts.back().c_str();
}

std::vector<std::string> controller_names() { return {std::begin(kControllerNames), std::end(kControllerNames)}; }

}  // namespace

const std::vector<RunOption>& run_option_table() {
  static const std::vector<RunOption> table = {
      {.name = "scene", .kind = Kind::text, .use = kPositional | kInConfigFile | kRecorded, .placeholder = "SCENE",
       .description = "the scene to run (see 'molsph list')",
       .set = [](RunOptions& o, const std::string& v) { o.scene = v; },
       .get = [](const RunOptions& o) { return text_or_none(o.scene); }},
      {.name = "formulation", .kind = Kind::text, .use = kRun, .placeholder = "NAME",
       .description = "spatial discretisation",
       .set = [](RunOptions& o, const std::string& v) { o.formulation = v; },
       .get = [](const RunOptions& o) { return text_or_none(o.formulation); }},
      {.name = "integrator", .kind = Kind::text, .use = kRun, .placeholder = "NAME", .description = "time integrator",
       .set = [](RunOptions& o, const std::string& v) { o.integrator = v; },
       .get = [](const RunOptions& o) { return text_or_none(o.integrator); }},
      {.name = "kernel", .kind = Kind::text, .use = kRun, .placeholder = "NAME",
       .description = registry_choices("smoothing kernel", kernel_names()),
       .set = [](RunOptions& o, const std::string& v) { o.kernel = v; },
       .get = [](const RunOptions& o) { return text_or_none(o.kernel); }},
      {.name = "neighbours", .kind = Kind::text, .use = kRun, .placeholder = "NAME",
       .description = registry_choices("neighbour search", neighbour_search_names()),
       .set = [](RunOptions& o, const std::string& v) { o.neighbour_search = v; },
       .get = [](const RunOptions& o) { return text_or_none(o.neighbour_search); }},
      {.name = "skin", .kind = Kind::real, .use = kRun, .placeholder = "S",
       .description = "Verlet-list skin as a fraction of the support 2h\n(0: search every evaluation)",
       .min = 0.0, .max = 2.0,
       .set = [](RunOptions& o, const std::string& v) { o.neighbour_skin = real(v); },
       .get = [](const RunOptions& o) { return std::optional<std::string>(num(o.neighbour_skin)); }},
      {.name = "dt", .kind = Kind::real, .use = kRun, .placeholder = "DT", .description = "fixed time step, s",
       .max = kInf, .open_min = true, .step = Step::fixed,
       .set = [](RunOptions& o, const std::string& v) { o.step.dt = real(v); },
       .get = [](const RunOptions& o) { return o.step.dt != 0.0 ? std::optional(num(o.step.dt)) : std::nullopt; }},
      {.name = "cfl", .kind = Kind::real, .use = kRun, .placeholder = "C",
       .description = "fixed-step methods: dt = C * min(h/(c+|v|), sqrt(h/|a|))", .max = kInf, .open_min = true,
       .step = Step::cfl, .set = [](RunOptions& o, const std::string& v) { o.step.cfl = real(v); },
       .get = [](const RunOptions& o) { return std::optional(num(o.step.cfl)); }},
      {.name = "rtol", .kind = Kind::real, .use = kRun, .placeholder = "R",
       .description = "adaptive error control (tables with an embedding, cvode-adams)", .max = kInf,
       .open_min = true, .step = Step::adaptive,
       .set = [](RunOptions& o, const std::string& v) { o.step.rtol = real(v); },
       .get = [](const RunOptions& o) { return std::optional(num(o.step.rtol)); }},
      {.name = "atol", .kind = Kind::real, .use = kRun, .placeholder = "A",
       .description = "absolute tolerance relative to the scene's scales", .default_note = "= rtol", .max = kInf,
       .open_min = true, .step = Step::adaptive_setting,
       .set = [](RunOptions& o, const std::string& v) { o.atol = real(v); },
       .get = [](const RunOptions& o) { return opt_num(o.atol); }},
      {.name = "atol-v", .kind = Kind::real, .use = kRun, .placeholder = "V",
       .description = "absolute tolerance of the velocity block, m/s", .max = kInf, .open_min = true,
       .step = Step::adaptive_setting, .set = [](RunOptions& o, const std::string& v) { o.atol_velocity = real(v); },
       .get = [](const RunOptions& o) { return opt_num(o.atol_velocity); }},
      {.name = "atol-x", .kind = Kind::real, .use = kRun, .placeholder = "X",
       .description = "absolute tolerance of the position block, m", .max = kInf, .open_min = true,
       .step = Step::adaptive_setting, .set = [](RunOptions& o, const std::string& v) { o.atol_position = real(v); },
       .get = [](const RunOptions& o) { return opt_num(o.atol_position); }},
      {.name = "atol-rho", .kind = Kind::real, .use = kRun, .placeholder = "RHO",
       .description = "absolute tolerance of the density block, kg/m^3", .max = kInf, .open_min = true,
       .step = Step::adaptive_setting, .set = [](RunOptions& o, const std::string& v) { o.atol_density = real(v); },
       .get = [](const RunOptions& o) { return opt_num(o.atol_density); }},
      {.name = "max-dt", .kind = Kind::real, .use = kRun, .placeholder = "DT",
       .description = "adaptive step bound (with --rtol or cvode-adams)", .default_note = "none", .max = kInf,
       .open_min = true, .step = Step::adaptive_setting,
       .set = [](RunOptions& o, const std::string& v) { o.step.max_dt = real(v); },
       .get = [](const RunOptions& o) {
         return o.step.max_dt != 0.0 ? std::optional(num(o.step.max_dt)) : std::nullopt;
       }},
      {.name = "initial-dt", .kind = Kind::real, .use = kRun, .placeholder = "DT",
       .description = "first adaptive step (with --rtol or cvode-adams)", .default_note = "SUNDIALS' estimate",
       .max = kInf, .open_min = true, .step = Step::adaptive_setting,
       .set = [](RunOptions& o, const std::string& v) { o.step.initial_dt = real(v); },
       .get = [](const RunOptions& o) {
         return o.step.initial_dt != 0.0 ? std::optional(num(o.step.initial_dt)) : std::nullopt;
       }},
      {.name = "controller", .kind = Kind::choice, .use = kRun, .placeholder = "NAME",
       .description = "ERKStep/ARKStep step controller (not cvode-adams):\npid, pi, i, explicit-gustafsson, "
                      "implicit-gustafsson, imex-gustafsson",
       .default_note = "PID", .choices = controller_names(), .step = Step::adaptive_setting,
       .set = [](RunOptions& o, const std::string& v) {
         for (int k = 0; k < 6; ++k)
           if (v == kControllerNames[k]) o.step.controller = k;
       },
       .get = [](const RunOptions& o) -> std::optional<std::string> {
         if (o.step.controller < 0) return std::nullopt;
         // An index out of the names (a program's RunOptions) shows as itself: the check refuses it.
         return o.step.controller < 6 ? kControllerNames[o.step.controller] : fmt::format("{}", o.step.controller);
       }},
      {.name = "min-dt", .kind = Kind::real, .use = kRun, .placeholder = "DT",
       .description = "step floor, below t_end and below --dt: a step under it ends the run as\nunstable",
       .default_note = "1e-9 t_end; adaptive steps once one has reached it", .max = kInf, .open_min = true,
       .set = [](RunOptions& o, const std::string& v) {
         o.step.min_dt = real(v);
         o.min_dt_given = true;
       },
       .get = [](const RunOptions& o) { return o.min_dt_given ? std::optional(num(o.step.min_dt)) : std::nullopt; }},
      {.name = "max-steps", .kind = Kind::integer, .use = kRun, .placeholder = "N", .description = "step limit",
       .min = 1.0, .max = kInf,
       .set = [](RunOptions& o, const std::string& v) { o.step.max_steps = parse_integer(v, "option"); },
       .get = [](const RunOptions& o) { return std::optional(fmt::format("{}", o.step.max_steps)); }},
      {.name = "t-end", .kind = Kind::real, .use = kRun, .placeholder = "T", .description = "end time, s",
       .default_note = "the scene's", .max = kInf, .open_min = true,
       .set = [](RunOptions& o, const std::string& v) { o.t_end = real(v); },
       .get = [](const RunOptions& o) { return opt_num(o.t_end); }},
      {.name = "output", .kind = Kind::text, .use = kOnCommandLine, .placeholder = "DIR",
       .description = "output folder",
       .set = [](RunOptions& o, const std::string& v) { o.output = v; },
       .get = [](const RunOptions& o) { return text_or_none(o.output.string()); }},
      {.name = "output-every", .kind = Kind::real, .use = kRun, .placeholder = "DT",
       .description = "output interval, s (at most 100000 outputs a run)", .default_note = "t_end/100",
       .max = kInf, .open_min = true,
       .set = [](RunOptions& o, const std::string& v) { o.output_every = real(v); },
       .get = [](const RunOptions& o) { return opt_num(o.output_every); }},
      {.name = "set", .kind = Kind::assignment, .use = kOnCommandLine, .placeholder = "KEY=VALUE",
       .description = "scene or formulation parameter (repeatable)",
       .set = [](RunOptions& o, const std::string& v) { o.assignments.push_back(v); }},
      {.name = "probe", .kind = Kind::probes, .use = kRun, .placeholder = "NAME=X,Y[,Z]",
       .description = "pressure probe (repeatable, at most 1000): series.csv column p_NAME, Pa, the\n"
                      "Shepard-interpolated pressure at the point; 0 where dry (no fluid within 2h, or\n"
                      "only at the rim: sum V_j W < 0.05); as many coordinates as the scene has\n"
                      "dimensions; TOML: [probes] NAME = [X, Y]",
       .set = [](RunOptions& o, const std::string& v) {
         for (const ProbeSpec& p : parse_probe_list(v, "--probe")) o.probes.push_back(probe_text(p));
         // By name, as a TOML table is read (toml++ keeps keys sorted): the flags' order and a
         // [probes] table's give the same columns, and config.toml reruns the same series.csv.
         const auto name = [](const std::string& s) { return s.substr(0, s.find('=')); };
         std::stable_sort(o.probes.begin(), o.probes.end(),
                          [&](const std::string& a, const std::string& b) { return name(a) < name(b); });
       },
       .get = [](const RunOptions& o) {
         return o.probes.empty() ? std::nullopt : std::optional(fmt::format("{}", fmt::join(o.probes, ";")));
       }},
      {.name = "config", .kind = Kind::config, .use = kOnCommandLine, .placeholder = "FILE",
       .description = "TOML file (regular, at most 1 MiB): top-level KEY = VALUE as --set, a [run] table with\n"
                      "the options here (scene, formulation, integrator, dt, t_end, ...); flags override it.\n"
                      "Every run writes DIR/config.toml, which reruns it exactly."},
      {.name = "threads", .kind = Kind::integer, .use = kRun, .placeholder = "N",
       .description = "OpenMP threads for the right-hand side, 1-1024; more than the machine's\nhardware "
                      "threads are capped to those, with a note",
       .min = 1.0, .max = kMaxThreads,
       .set = [](RunOptions& o, const std::string& v) { o.threads = static_cast<int>(parse_integer(v, "option")); },
       .get = [](const RunOptions& o) { return std::optional(fmt::format("{}", o.threads)); }},
      {.name = "vtk", .kind = Kind::on_off, .use = kRun, .placeholder = "on|off",
       .description = "ParaView output: DIR/particles.pvd + DIR/vtk/*.vtp",
       .set = [](RunOptions& o, const std::string& v) { o.vtk = v == "on"; },
       .get = [](const RunOptions& o) { return std::optional<std::string>(o.vtk ? "on" : "off"); }},
      {.name = "checkpoint-every", .kind = Kind::real, .use = kRun, .placeholder = "DT",
       .description = "write DIR/checkpoint every DT of simulated time, s",
       .default_note = "only when SIGINT,\nSIGTERM or SIGHUP end the run, which always write one", .max = kInf,
       .open_min = true, .set = [](RunOptions& o, const std::string& v) { o.checkpoint_every = real(v); },
       .get = [](const RunOptions& o) { return opt_num(o.checkpoint_every); }},
      {.name = "quiet", .kind = Kind::flag, .use = kOnCommandLine | kOnResume, .placeholder = "",
       .description = "no progress output", .set = [](RunOptions& o, const std::string& v) { o.quiet = v == "on"; }},
      // A limit of the invocation, not of the run: not recorded, and a resume may set its own.
      {.name = "max-wall-seconds", .kind = Kind::real, .use = kOnCommandLine | kInConfigFile | kOnResume,
       .placeholder = "S",
       .description = "stop after S s of wall time with status interrupted, a checkpoint and\nexit 3 (resume "
                      "continues; 'resume DIR --max-wall-seconds S' sets a new one)",
       .max = kInf, .open_min = true,
       .set = [](RunOptions& o, const std::string& v) { o.max_wall_seconds = real(v); },
       .get = [](const RunOptions& o) { return opt_num(o.max_wall_seconds); }},
  };
  return table;
}

}  // namespace molsph
