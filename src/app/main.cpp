// molsph: the command-line front end. Parses flags into RunOptions and hands them to the
// driver; every listing is generated from the registries of scenes, formulations, integrators
// and kernels. Exit status: 0 ok, 1 unstable or failed run, 2 bad input (a refused checkpoint
// too), 3 when stopped by --max-wall-seconds and 128 + N when interrupted by signal N (SIGINT,
// SIGTERM), both after writing every output and a checkpoint. A blown-up run (driver/runaway_guard.hpp)
// is unstable: exit 1.
#include <algorithm>
#include <cstdio>
#include <exception>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "molsph/core/error.hpp"
#include "molsph/driver/run.hpp"
#include "molsph/formulation/registry.hpp"
#include "molsph/integrator/registry.hpp"
#include "molsph/io/config_file.hpp"
#include "molsph/io/parameters.hpp"
#include "molsph/kernel/registry.hpp"
#include "molsph/scene/scene.hpp"

namespace {

using namespace molsph;

constexpr const char* kUsage = R"(molsph - SPH for free-surface flows by the method of lines (Mosqueira et al. 2002)

usage:
  molsph list                      scenes, formulations, integrators, kernels
  molsph run SCENE [options]       run a scene
  molsph run SCENE --help          the scene's --set keys with defaults and meaning
  molsph resume DIR [--quiet] [--max-wall-seconds S]
                                   continue the run in DIR from DIR/checkpoint to its t_end
  molsph --version

run options:
  --formulation NAME     spatial discretisation (default standard)
  --integrator NAME      time integrator (default modified-euler)
  --kernel NAME          cubic-spline (default) or wendland-c2
  --dt DT                fixed time step, s
  --cfl C                fixed-step methods: dt = C * min(h/(c+|v|), sqrt(h/|a|)) (default 0.3)
  --rtol R               adaptive error control (tables with an embedding, cvode-adams; default 1e-6)
  --atol A               absolute tolerance relative to the scene's scales (default = rtol)
  --atol-v/--atol-x/--atol-rho V   absolute tolerance of one block, in its own units
  --max-dt DT, --initial-dt DT     adaptive step bounds
  --controller NAME      ERKStep step controller: pid, pi, i, explicit-gustafsson,
                         implicit-gustafsson, imex-gustafsson (default: SUNDIALS' PID)
  --min-dt DT            step floor: a step below it ends the run as unstable (default 1e-9 t_end)
  --max-steps N          step limit (default 5e7)
  --t-end T              end time, s (default: the scene's)
  --output DIR           output folder (default molsph-output)
  --output-every DT      output interval, s (default t_end/100)
  --set KEY=VALUE        scene or formulation parameter (repeatable)
  --config FILE          TOML file: top-level KEY = VALUE as --set, a [run] table with the options
                         above (scene, formulation, integrator, dt, t_end, ...); flags override it.
                         Every run writes DIR/config.toml, which reruns it exactly.
  --neighbours NAME      cell-list (default), nanoflann or brute-force
  --skin S               Verlet-list skin as a fraction of the support 2h (default 0.1; 0: search every evaluation)
  --threads N            OpenMP threads for the right-hand side (default 1)
  --vtk on|off           ParaView output: DIR/particles.pvd + DIR/vtk/*.vtp (default on)
  --checkpoint-every DT  write DIR/checkpoint every DT of simulated time, s (default: only when
                         SIGINT or SIGTERM end the run, which always write one)
  --max-wall-seconds S   stop after S s of wall time with status interrupted, a checkpoint and
                         exit 3 (resume continues; 'resume DIR --max-wall-seconds S' sets a new one)
  --quiet                no progress output

checkpoints and resume:
  DIR/checkpoint holds the state, the integrator's carried state, the diagnostics' maxima, the
  series so far and the resolved configuration, with a checksum; it is replaced atomically.
  'molsph resume DIR' continues to the original t_end and rewrites DIR's outputs. Fixed-step
  runs (modified-euler, midpoint, verlet, and every table at --dt or --cfl) end bit for bit as
  an uninterrupted run would; the SUNDIALS tables count one more rhs evaluation per resume.
  Adaptive runs (--rtol, cvode-adams) restart the stepper with the last step as the first one:
  the result agrees with an uninterrupted run within the tolerance, not bit for bit. A
  missing, truncated or corrupt checkpoint, or one of another format, molsph version or commit,
  scene or run, is refused (exit 2).

runaway guard (blown-up runs end unstable, exit 1, instead of computing noise):
  after every accepted step: the scene's total energy above its initial value by more than
  energy_growth_limit (default 0.5) of the scene's energy scale (drop: initial total energy;
  dam breaks: initial potential energy), or a step below step_crawl_fraction (default 1e-3) of
  the run's median step. The keys are --set keys of every scene; --set runaway_guard=off.
)";

std::string next_value(const std::vector<std::string>& args, std::size_t& k) {
  if (k + 1 >= args.size()) throw InputError(fmt::format("{} needs a value", args[k]));
  return args[++k];
}

double positive(const std::string& flag, const std::string& text) {
  const double v = parse_real(text, flag);
  if (!(v > 0.0)) throw InputError(fmt::format("{} must be positive, got {}", flag, text));
  return v;
}

int controller_index(const std::string& name) {
  for (int k = 0; k < 6; ++k)
    if (name == kControllerNames[k]) return k;
  throw InputError(fmt::format("unknown --controller '{}' (choose one of: {})", name, fmt::join(kControllerNames, ", ")));
}

/// `run [SCENE] --config FILE ...`: the file's options and keys go first, so that the command
/// line overrides them; a step mode chosen on the command line replaces the file's.
std::vector<std::string> expand_config(const std::vector<std::string>& args) {
  const auto at = std::find(args.begin(), args.end(), "--config");
  if (at == args.end()) return args;
  if (at + 1 == args.end()) throw InputError("--config needs a value");
  const ConfigFile config = read_config_file(*(at + 1));
  std::vector<std::string> cli(args.begin() + 1, args.end());  // without "run"
  cli.erase(cli.begin() + (at - args.begin() - 1), cli.begin() + (at - args.begin() + 1));
  std::string scene;
  if (!cli.empty() && !cli.front().starts_with("-")) {
    scene = cli.front();
    cli.erase(cli.begin());
  } else if (config.scene) {
    scene = *config.scene;
  } else {
    throw InputError("run needs a scene name (on the command line or as [run] scene in the config file)");
  }
  const auto has = [&](const char* flag) { return std::find(cli.begin(), cli.end(), flag) != cli.end(); };
  const bool cli_sets_mode = has("--dt") || has("--cfl") || has("--rtol");
  std::vector<std::string> out = {"run", scene};
  for (const auto& [key, value] : config.run_options) {
    const bool step_key = key == "dt" || key == "cfl" || key == "rtol" || key.starts_with("atol") ||
                          key == "max-dt" || key == "initial-dt" || key == "controller";
    if (cli_sets_mode && step_key) continue;
    out.push_back("--" + key);
    out.push_back(value);
  }
  for (const auto& a : config.assignments) {
    out.push_back("--set");
    out.push_back(a);
  }
  out.insert(out.end(), cli.begin(), cli.end());
  return out;
}

void print_list() {
  fmt::print("scenes:\n");
  for (const auto& s : scenes()) fmt::print("  {:<20} {}\n", s->name(), s->description());
  fmt::print("\nformulations:\n");
  for (const auto& f : formulations()) fmt::print("  {:<20} {:<10} {}\n", f.name, f.equations, f.description);
  fmt::print("\nintegrators:                order  embedded  steps           evaluations/step  description\n");
  for (const auto& i : integrators())
    fmt::print("  {:<24} {:>5}  {:>8}  {:<14}  {:<16}  {}\n", i.name, i.order,
               i.embedded_order ? fmt::format("{}", i.embedded_order) : std::string("-"),
               i.fixed_step && i.adaptive ? "fixed/adaptive" : i.adaptive ? "adaptive" : "fixed", i.evaluations,
               i.description);
  fmt::print("\nkernels:\n");
  for (const auto& k : kernel_names()) fmt::print("  {}\n", k);
  fmt::print("\nneighbour searches:\n  cell-list\n  nanoflann\n  brute-force\n");
}

/// The exit-status contract of the file header.
int exit_status(const RunResult& r) {
  if (r.status == "interrupted") return r.signal ? 128 + r.signal : 3;
  return r.status == "ok" ? 0 : 1;
}

int run_command(const std::vector<std::string>& raw_args, const std::string& command_line) {
  const std::vector<std::string> args = expand_config(raw_args);
  if (args.size() < 2 || args[1].starts_with("-")) {
    if (args.size() >= 2 && (args[1] == "--help" || args[1] == "-h")) {
      fmt::print("{}", kUsage);
      return 0;
    }
    throw InputError("run needs a scene name (see 'molsph list')");
  }
  RunOptions o;
  o.scene = args[1];
  o.command_line = command_line;
  bool help = false, dt_given = false, cfl_given = false, rtol_given = false;
  for (std::size_t k = 2; k < args.size(); ++k) {
    const std::string& a = args[k];
    if (a == "--help" || a == "-h") help = true;
    else if (a == "--formulation") o.formulation = next_value(args, k);
    else if (a == "--integrator") o.integrator = next_value(args, k);
    else if (a == "--kernel") o.kernel = next_value(args, k);
    else if (a == "--neighbours") o.neighbour_search = next_value(args, k);
    else if (a == "--skin") {
      o.neighbour_skin = parse_real(next_value(args, k), "--skin");
      if (o.neighbour_skin < 0.0 || o.neighbour_skin > 2.0) throw InputError("--skin must be in [0, 2]");
    } else if (a == "--dt") { o.step.dt = positive(a, next_value(args, k)); dt_given = true; }
    else if (a == "--cfl") { o.step.cfl = positive(a, next_value(args, k)); cfl_given = true; }
    else if (a == "--rtol") { o.step.rtol = positive(a, next_value(args, k)); rtol_given = true; }
    else if (a == "--atol") o.atol = positive(a, next_value(args, k));
    else if (a == "--atol-v") o.atol_velocity = positive(a, next_value(args, k));
    else if (a == "--atol-x") o.atol_position = positive(a, next_value(args, k));
    else if (a == "--atol-rho") o.atol_density = positive(a, next_value(args, k));
    else if (a == "--max-dt") o.step.max_dt = positive(a, next_value(args, k));
    else if (a == "--initial-dt") o.step.initial_dt = positive(a, next_value(args, k));
    else if (a == "--controller") o.step.controller = controller_index(next_value(args, k));
    else if (a == "--min-dt") { o.step.min_dt = positive(a, next_value(args, k)); o.min_dt_given = true; }
    else if (a == "--max-steps") {
      o.step.max_steps = parse_integer(next_value(args, k), a);
      if (o.step.max_steps < 1) throw InputError("--max-steps must be at least 1");
    } else if (a == "--t-end") o.t_end = positive(a, next_value(args, k));
    else if (a == "--output") o.output = next_value(args, k);
    else if (a == "--output-every") o.output_every = positive(a, next_value(args, k));
    else if (a == "--set") o.assignments.push_back(next_value(args, k));
    else if (a == "--threads") {
      const long t = parse_integer(next_value(args, k), a);
      if (t < 1 || t > 1024) throw InputError(fmt::format("--threads must be in [1, 1024], got {}", t));
      o.threads = static_cast<int>(t);
    } else if (a == "--vtk") {
      const std::string v = next_value(args, k);
      if (v != "on" && v != "off") throw InputError(fmt::format("--vtk must be on or off, got '{}'", v));
      o.vtk = v == "on";
    } else if (a == "--checkpoint-every") o.checkpoint_every = positive(a, next_value(args, k));
    else if (a == "--max-wall-seconds") o.max_wall_seconds = positive(a, next_value(args, k));
    else if (a == "--quiet") o.quiet = true;
    else throw InputError(fmt::format("unknown option '{}' (see 'molsph run --help')", a));
  }
  if (help) {
    fmt::print("{}", scene_help(o.scene, o.formulation));
    return 0;
  }
  if (static_cast<int>(dt_given) + static_cast<int>(cfl_given) + static_cast<int>(rtol_given) > 1)
    throw InputError("give at most one of --dt, --cfl and --rtol");
  if ((o.atol || o.atol_velocity || o.atol_position || o.atol_density || o.step.max_dt > 0 ||
       o.step.initial_dt > 0 || o.step.controller >= 0) && !rtol_given)
    throw InputError("--atol, --max-dt, --initial-dt and --controller need --rtol (adaptive stepping)");
  o.step.mode = dt_given ? StepControl::Mode::fixed
                         : rtol_given ? StepControl::Mode::adaptive : StepControl::Mode::cfl;
  // An adaptive-only method (cvode-adams) with no step flag runs at the default rtol.
  if (const IntegratorInfo* info = find_integrator(o.integrator); info && !info->fixed_step && !dt_given && !cfl_given)
    o.step.mode = StepControl::Mode::adaptive;

  const RunResult r = run_simulation(o);
  fmt::print("{}: {} at t = {:.6g} s; outputs in {}\n", r.status, o.scene, r.t_reached, o.output.string());
  if (!r.message.empty()) fmt::print(stderr, "molsph: {}\n", r.message);
  return exit_status(r);
}

/// `resume DIR [--quiet]`: continues the run in DIR from DIR/checkpoint.
int resume_command(const std::vector<std::string>& args) {
  std::string dir;
  bool quiet = false;
  std::optional<double> max_wall;
  for (std::size_t k = 1; k < args.size(); ++k) {
    if (args[k] == "--quiet") quiet = true;
    else if (args[k] == "--max-wall-seconds") max_wall = positive(args[k], next_value(args, k));
    else if (args[k] == "--help" || args[k] == "-h") {
      fmt::print("{}", kUsage);
      return 0;
    } else if (!args[k].starts_with("-") && dir.empty()) dir = args[k];
    else
      throw InputError(fmt::format(
          "unknown option '{}' for resume (usage: molsph resume DIR [--quiet] [--max-wall-seconds S])", args[k]));
  }
  if (dir.empty()) throw InputError("resume needs the run's output folder: molsph resume DIR");
  const RunResult r = resume_simulation(dir, quiet, max_wall);
  fmt::print("{}: resumed run at t = {:.6g} s; outputs in {}\n", r.status, r.t_reached, dir);
  if (!r.message.empty()) fmt::print(stderr, "molsph: {}\n", r.message);
  return exit_status(r);
}

}  // namespace

int main(int argc, char** argv) {
  const std::vector<std::string> args(argv + 1, argv + argc);
  std::string command_line = "molsph";
  for (const auto& a : args) command_line += " " + a;
  try {
    if (args.empty() || args[0] == "--help" || args[0] == "-h" || args[0] == "help") {
      fmt::print("{}", kUsage);
      return args.empty() ? 2 : 0;
    }
    if (args[0] == "--version") {
      fmt::print("molsph {} ({})\n", MOLSPH_VERSION, MOLSPH_GIT_COMMIT);
      return 0;
    }
    if (args[0] == "list") {
      print_list();
      return 0;
    }
    if (args[0] == "run") return run_command(args, command_line);
    if (args[0] == "resume") return resume_command(args);
    throw InputError(fmt::format("unknown command '{}' (use list, run or resume)", args[0]));
  } catch (const InputError& e) {
    fmt::print(stderr, "molsph: error: {}\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    fmt::print(stderr, "molsph: internal error: {}\n", e.what());
    return 1;
  }
}
