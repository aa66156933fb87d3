// molsph: the command-line front end. The driver turns the arguments into RunOptions
// (driver/run_command_line.hpp, generated from the run option table); every listing is generated from the registries of scenes, formulations, integrators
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

#include "molsph/core/build_info.hpp"
#include "molsph/core/error.hpp"
#include "molsph/core/mpi_world.hpp"
#include "molsph/driver/run.hpp"
#include "molsph/driver/run_command_line.hpp"
#include "molsph/driver/run_option_table.hpp"
#include "molsph/driver/run_options.hpp"
#include "molsph/formulation/registry.hpp"
#include "molsph/integrator/registry.hpp"
#include "molsph/core/parameter_set.hpp"
#include "molsph/kernel/registry.hpp"
#include "molsph/scene/scene.hpp"
#include "listing.hpp"

namespace {

using namespace molsph;

// The usage text around the generated parts: the run options (driver/run_option_table.hpp)
// and the flags of resume.
constexpr const char* kUsageHead = R"(molsph - SPH for free-surface flows by the method of lines (Mosqueira et al. 2002)

usage:
  molsph list [--json]             scenes (with their --set keys in the JSON), formulations,
                                   integrators, kernels and neighbour searches; --json: as one
                                   JSON object, for scripts
  molsph run SCENE [options]       run a scene
  molsph run SCENE --help          the scene's --set keys with defaults and meaning
  mpirun -n N molsph run SCENE ... the same run on N MPI ranks, the same outputs byte for byte
                                   (a build with MPI; README, "Several ranks")
  molsph resume DIR {}
                                   continue the run in DIR from DIR/checkpoint to its t_end
  molsph --version

run options:
{}
)";

constexpr const char* kUsageTail = R"(checkpoints and resume:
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

/// `list [--json]`: the registries as a table, or as one JSON object for scripts (listing.hpp).
int list_command(const std::vector<std::string>& args, const std::string& usage_text) {
  bool json = false;
  for (std::size_t k = 1; k < args.size(); ++k) {
    if (args[k] == "--json") json = true;
    else if (args[k] == "--help" || args[k] == "-h") {
      fmt::print("{}", usage_text);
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
  if (mpi::rank() != 0) return;  // on several ranks, rank 0 speaks for the run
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

std::string usage() { return fmt::format(kUsageHead, resume_synopsis(), run_options_help()) + kUsageTail; }

int run_command(const std::vector<std::string>& args, const std::string& command_line) {
  RunCommand c = parse_run_command(args);
  if (c.help) {
    fmt::print("{}", c.options.scene.empty() ? usage() : scene_help(c.options.scene, c.options.formulation));
    return 0;
  }
  RunOptions& o = c.options;
  o.command_line = command_line;
  const RunResult r = run_simulation(o);
  report(fmt::format("{}: {} at t = {:.6g} s; outputs in {}", r.status, o.scene, r.t_reached,
                     escaped_line(o.output.string())),
         r.message);
  return exit_status(r);
}

/// `resume DIR [--quiet] ...`: continues the run in DIR from DIR/checkpoint.
int resume_command(const std::vector<std::string>& args) {
  const RunCommand c = parse_resume_command(args);
  if (c.help) {
    fmt::print("{}", usage());
    return 0;
  }
  const RunOptions& o = c.options;
  const RunResult r = resume_simulation(o.output, o.quiet, o.max_wall_seconds);
  report(fmt::format("{}: resumed run at t = {:.6g} s; outputs in {}", r.status, r.t_reached,
                     escaped_line(o.output.string())),
         r.message);
  return exit_status(r);
}

/// The command's exit status; errors reported on stderr.
int dispatch(const std::vector<std::string>& args, const std::string& command_line);

/// An error line, from rank 0 only for bad input (every rank refuses it alike); from another
/// rank with its number.
void report_error(const std::string& text, bool same_on_every_rank) {
  if (mpi::rank() != 0 && same_on_every_rank) return;
  const std::string who = mpi::rank() == 0 ? "molsph" : fmt::format("molsph (rank {})", mpi::rank());
  std::fputs(fmt::format("{}: {}\n", who, escaped_line(text)).c_str(), stderr);
}

}  // namespace

int main(int argc, char** argv) {
  const mpi::Session session(argc, argv);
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
  const int status = dispatch(args, command_line);
  // On several ranks, input refused on one rank may have left the others waiting for it (a
  // checkpoint one rank could not read): end them all with the same status.
  if (status == 2 && mpi::size() > 1) mpi::abort(status);
  return status;
}

namespace {

int dispatch(const std::vector<std::string>& args, const std::string& command_line) {
  if (mpi::launcher_size() > 1 && !mpi::built_with_mpi()) {
    report_error(fmt::format("error: started on {} ranks, but this molsph was built without MPI (CMake option "
                             "MOLSPH_MPI=OFF, or no MPI found at configure time)",
                             mpi::launcher_size()),
                 true);
    return 2;
  }
  try {
    if (args.empty() || args[0] == "--help" || args[0] == "-h" || args[0] == "help") {
      fmt::print("{}", usage());
      return args.empty() ? 2 : 0;
    }
    if (args[0] == "--version") {
      fmt::print("molsph {} ({})\n", MOLSPH_VERSION, molsph::git_commit());
      return 0;
    }
    if (args[0] == "list") return list_command(args, usage());
    if (args[0] == "run") return run_command(args, command_line);
    if (args[0] == "resume") return resume_command(args);
    throw InputError(fmt::format("unknown command '{}' (use list, run or resume)", args[0]));
  } catch (const InputError& e) {
    // fputs, not fmt::print: with SIGPIPE ignored a closed stderr must not throw from here.
    report_error(fmt::format("error: {}", e.what()), true);
    return 2;
  } catch (const std::bad_alloc&) {
    // Before the output folder exists (a run that ran out of memory later says so in its summary).
    report_error("error: out of memory (std::bad_alloc) setting up the run", false);
    return mpi::size() > 1 ? (mpi::abort(1), 1) : 1;
  } catch (const std::exception& e) {
    report_error(fmt::format("internal error: {}", e.what()), false);
    return mpi::size() > 1 ? (mpi::abort(1), 1) : 1;
  }
}

}  // namespace
