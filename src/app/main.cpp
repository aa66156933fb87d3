// molsph: the command-line front end. Parses flags into RunOptions and hands them to the
// driver; every listing is generated from the registries of scenes, formulations, integrators
// and kernels. Exit status: 0 ok, 1 unstable or failed run (out of memory, disk full: status
// error; a blown-up run stopped by the runaway guard, driver/runaway_guard.hpp: unstable), 2 bad
// input refused before anything is written (a refused checkpoint, a folder in use by another run
// too), 3 when stopped by --max-wall-seconds and 128 + N when interrupted by signal N (SIGINT,
// SIGTERM, SIGHUP), both after writing every output it could and a checkpoint.
#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <exception>
#include <new>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "molsph/core/error.hpp"
#include "molsph/driver/run.hpp"
#include "molsph/driver/run_options.hpp"
#include "molsph/integrator/registry.hpp"
#include "molsph/io/config_file.hpp"
#include "molsph/core/parameter_set.hpp"
#include "molsph/kernel/registry.hpp"
#include "molsph/neighbour/registry.hpp"
#include "molsph/scene/scene.hpp"
#include "listing.hpp"

namespace {

using namespace molsph;

constexpr const char* kUsage = R"(molsph - SPH for free-surface flows by the method of lines (Mosqueira et al. 2002)

usage:
  molsph list [--json]             scenes (with their --set keys in the JSON), formulations,
                                   integrators, kernels and neighbour searches; --json: as one
                                   JSON object, for scripts
  molsph run SCENE [options]       run a scene
  molsph run SCENE --help          the scene's --set keys with defaults and meaning
  molsph resume DIR [--quiet] [--max-wall-seconds S]
                                   continue the run in DIR from DIR/checkpoint to its t_end
  molsph --version

run options:
  --formulation NAME     spatial discretisation (default standard)
  --integrator NAME      time integrator (default modified-euler)
  --kernel NAME          {kernels}
  --dt DT                fixed time step, s
  --cfl C                fixed-step methods: dt = C * min(h/(c+|v|), sqrt(h/|a|)) (default 0.3)
  --rtol R               adaptive error control (tables with an embedding, cvode-adams; default 1e-6)
  --atol A               absolute tolerance relative to the scene's scales (default = rtol)
  --atol-v/--atol-x/--atol-rho V   absolute tolerance of one block, in its own units
  --max-dt DT, --initial-dt DT     adaptive step bounds (with --rtol or cvode-adams)
  --controller NAME      ERKStep/ARKStep step controller (not cvode-adams): pid, pi, i,
                         explicit-gustafsson, implicit-gustafsson, imex-gustafsson (default: PID)
  --min-dt DT            step floor, below t_end and below --dt: a step under it ends the run as
                         unstable (default 1e-9 t_end; adaptive steps once one has reached it)
  --max-steps N          step limit (default 5e7)
  --t-end T              end time, s (default: the scene's)
  --output DIR           output folder (default molsph-output)
  --output-every DT      output interval, s (default t_end/100; at most 100000 outputs a run)
  --set KEY=VALUE        scene or formulation parameter (repeatable)
  --config FILE          TOML file (regular, at most 1 MiB): top-level KEY = VALUE as --set, a [run] table with the options
                         above (scene, formulation, integrator, dt, t_end, ...); flags override it.
                         Every run writes DIR/config.toml, which reruns it exactly.
  --neighbours NAME      {searches}
  --skin S               Verlet-list skin as a fraction of the support 2h (default 0.1; 0: search every evaluation)
  --threads N            OpenMP threads for the right-hand side, 1-1024 (default 1); more than
                         the machine's hardware threads are capped to those, with a note
  --vtk on|off           ParaView output: DIR/particles.pvd + DIR/vtk/*.vtp (default on)
  --checkpoint-every DT  write DIR/checkpoint every DT of simulated time, s (default: only when
                         SIGINT, SIGTERM or SIGHUP end the run, which always write one)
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
  missing, truncated or corrupt checkpoint (a field out of the CLI's ranges or unlike
  DIR/config.toml included), a non-regular one or one over 8 GiB, or one of another format,
  molsph version or commit, scene or run, is refused (exit 2) before anything is written.

output folder:
  One run at a time: DIR/molsph.lock holds the PID of the run using DIR; another run or resume
  there is refused (exit 2); a lock left by a dead process is taken over. A new run removes the
  files of an earlier run in DIR that it would not rewrite (checkpoint, VTK files).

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

/// "a (default), b or c": the registry's names, the default marked.
std::string choices_text(const std::vector<std::string>& names, const std::string& default_name) {
  std::string out;
  for (std::size_t k = 0; k < names.size(); ++k) {
    if (k > 0) out += k + 1 < names.size() ? ", " : " or ";
    out += names[k] + (names[k] == default_name ? " (default)" : "");
  }
  return out;
}

/// The usage text, with the kernels and neighbour searches of their registries.
std::string usage() {
  const RunOptions defaults;
  return fmt::format(kUsage, fmt::arg("kernels", choices_text(kernel_names(), defaults.kernel)),
                     fmt::arg("searches", choices_text(neighbour_search_names(), defaults.neighbour_search)));
}

/// `list [--json]`.
int list_command(const std::vector<std::string>& args) {
  bool json = false;
  for (std::size_t k = 1; k < args.size(); ++k) {
    if (args[k] == "--json") json = true;
    else if (args[k] == "--help" || args[k] == "-h") {
      fmt::print("{}", usage());
      return 0;
    } else
      throw InputError(fmt::format("unknown option '{}' for list (usage: molsph list [--json])", args[k]));
  }
  fmt::print("{}", json ? list_json() : list_text());
  return 0;
}

/// The run's last lines. The run's outcome is in its files and exit status: a reader that has
/// gone (a closed pipe, SIGPIPE ignored for run and resume) must not change it.
void report(const std::string& line, const std::string& message) {
  try {
    fmt::print("{}\n", line);
    std::fflush(stdout);
  } catch (const std::exception&) {
  }
  try {
    if (!message.empty()) fmt::print(stderr, "molsph: {}\n", escaped_line(message));
  } catch (const std::exception&) {
  }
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
      fmt::print("{}", usage());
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
  // --atol, --max-dt, --initial-dt and --controller need adaptive stepping (--rtol or an
  // adaptive-only integrator): the driver checks that, for config files and checkpoints too.
  o.step.mode = dt_given ? StepControl::Mode::fixed
                         : rtol_given ? StepControl::Mode::adaptive : StepControl::Mode::cfl;
  // An adaptive-only method (cvode-adams) with no step flag runs at the default rtol.
  if (const IntegratorInfo* info = find_integrator(o.integrator); info && !info->fixed_step && !dt_given && !cfl_given)
    o.step.mode = StepControl::Mode::adaptive;

  const RunResult r = run_simulation(o);
  report(fmt::format("{}: {} at t = {:.6g} s; outputs in {}", r.status, o.scene, r.t_reached,
                     escaped_line(o.output.string())),
         r.message);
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
      fmt::print("{}", usage());
      return 0;
    } else if (!args[k].starts_with("-") && dir.empty()) dir = args[k];
    else
      throw InputError(fmt::format(
          "unknown option '{}' for resume (usage: molsph resume DIR [--quiet] [--max-wall-seconds S])", args[k]));
  }
  if (dir.empty()) throw InputError("resume needs the run's output folder: molsph resume DIR");
  const RunResult r = resume_simulation(dir, quiet, max_wall);
  report(fmt::format("{}: resumed run at t = {:.6g} s; outputs in {}", r.status, r.t_reached, escaped_line(dir)),
         r.message);
  return exit_status(r);
}

}  // namespace

int main(int argc, char** argv) {
  // A closed stdin, stdout or stderr would hand its number to the next file opened (an output
  // file would then receive the status line): keep them open, on /dev/null.
  for (int fd = 0; fd <= 2; ++fd)
    if (::fcntl(fd, F_GETFD) < 0 && errno == EBADF) {
      const int null = ::open("/dev/null", O_RDWR);
      if (null >= 0 && null != fd) {
        ::dup2(null, fd);
        ::close(null);
      }
    }
  const std::vector<std::string> args(argv + 1, argv + argc);
  // A run's outcome must not depend on whether its reader is still there (`molsph run ... | head`).
  if (!args.empty() && (args[0] == "run" || args[0] == "resume")) std::signal(SIGPIPE, SIG_IGN);
  std::string command_line = "molsph";
  for (const auto& a : args) command_line += " " + a;
  try {
    if (args.empty() || args[0] == "--help" || args[0] == "-h" || args[0] == "help") {
      fmt::print("{}", usage());
      return args.empty() ? 2 : 0;
    }
    if (args[0] == "--version") {
      fmt::print("molsph {} ({})\n", MOLSPH_VERSION, MOLSPH_GIT_COMMIT);
      return 0;
    }
    if (args[0] == "list") return list_command(args);
    if (args[0] == "run") return run_command(args, command_line);
    if (args[0] == "resume") return resume_command(args);
    throw InputError(fmt::format("unknown command '{}' (use list, run or resume)", args[0]));
  } catch (const InputError& e) {
    // fputs, not fmt::print: with SIGPIPE ignored a closed stderr must not throw from here.
    std::fputs(fmt::format("molsph: error: {}\n", escaped_line(e.what())).c_str(), stderr);
    return 2;
  } catch (const std::bad_alloc&) {
    // Before the output folder exists (a run that ran out of memory later says so in its summary).
    std::fputs("molsph: error: out of memory (std::bad_alloc) setting up the run\n", stderr);
    return 1;
  } catch (const std::exception& e) {
    std::fputs(fmt::format("molsph: internal error: {}\n", escaped_line(e.what())).c_str(), stderr);
    return 1;
  }
}
