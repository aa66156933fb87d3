// One simulation run, from resolved options to the files in the output folder:
//   summary.json  status, statistics, the scene's error measures, the resolved parameters
//   series.csv    t, the scene's measures, the pressure probes (p_NAME, --probe) and the
//                 formulation's counters at each output time
//   final.csv     id,x,y,vx,vy,rho,p,m for every fluid particle at t_reached
//   particles.pvd, vtk/particles_NNNNNN.vtp  ParaView files at every output (unless --vtk off)
//   checkpoint    the state and all a run needs to continue (driver/checkpoint.hpp), every
//                 --checkpoint-every DT of simulated time and when SIGINT / SIGTERM / SIGHUP end
//                 the run
//   molsph.lock   while the run uses the folder (io/output_lock.hpp): one run at a time
// Every file is written atomically; series.csv and summary.json are rewritten at every output
// so that a run that ends early (unstable, error) keeps everything up to its last good state.
// A write that fails once the run has begun (disk full) ends it with status error naming the
// file; so does running out of memory. A new run removes an earlier run's files it would not
// rewrite.
//
// Resuming (resume_simulation) rebuilds the run from the checkpoint's resolved options and
// continues it to t_end in the same folder, rewriting the same files. With the one-step methods
// and the SUNDIALS tables at a fixed or CFL step the resumed run ends bit for bit as the
// uninterrupted one (only the SUNDIALS tables' rhs_evaluations count one evaluation more per
// resume: the first stage at the restart). Adaptive SUNDIALS steppers restart from the state
// with the last step as the first one; their result agrees within the tolerance, not bit for bit.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "molsph/integrator/integrator.hpp"

namespace molsph {

struct RunOptions {
  std::string scene;
  std::string formulation = "standard";
  std::string integrator = "modified-euler";
  std::string kernel = "cubic-spline";
  std::string neighbour_search = "cell-list";
  double neighbour_skin = 0.1;   // Verlet skin in units of the kernel support radius 2h
  StepControl step;
  bool min_dt_given = false;
  // Adaptive tolerances: --atol A scales the scene's reference magnitudes (velocity, length,
  // density); --atol-v/-x/-rho set a block's absolute tolerance directly. Unset: A = rtol.
  std::optional<double> atol, atol_velocity, atol_position, atol_density;
  std::optional<double> t_end;
  std::optional<double> output_every;
  std::filesystem::path output = "molsph-output";
  std::vector<std::string> assignments;  // --set KEY=VALUE, in order
  // --probe NAME=X,Y[,Z]: pressure probes, each in normal text (diagnostics/pressure_probe.hpp),
  // in order; series.csv gets a column p_NAME per probe. None: no probe is evaluated.
  std::vector<std::string> probes;
  int threads = 1;
  bool quiet = false;
  bool vtk = true;  // --vtk on|off: DIR/particles.pvd + DIR/vtk/*.vtp at every output
  std::optional<double> checkpoint_every;  // --checkpoint-every DT, simulated seconds
  // --max-wall-seconds S: past S s of this invocation's wall time the run stops `interrupted`
  // with a checkpoint (exit 3), resumable like a signalled run. A limit of the invocation, not
  // of the run: config.toml and the checkpoint do not record it (a resume sets its own).
  std::optional<double> max_wall_seconds;
  std::string command_line;
};

struct RunResult {
  std::string status;  // "ok", "unstable", "error", "interrupted"
  std::string message;
  double t_reached = 0.0;
  int signal = 0;      // the signal that interrupted the run; 0 when --max-wall-seconds did
  std::filesystem::path checkpoint;  // the checkpoint this run left, if any
};

/// Runs the simulation. Throws InputError for invalid options (driver/run_options.hpp), an
/// unwritable folder or one in use by another run, before anything is written.
RunResult run_simulation(const RunOptions& options);

/// Continues the run in `folder` from folder/checkpoint to its t_end, writing the same outputs
/// there. Throws InputError, before anything is written, for a missing or refused checkpoint:
/// not a regular file, truncated, corrupt, another format, molsph version or commit, another
/// run's (scene or configuration other than folder/config.toml's), or a field out of the CLI's
/// ranges or unlike the configuration it carries. `max_wall_seconds`, when given, limits this
/// invocation's wall time (a run's limit is not recorded: it belongs to the invocation).
RunResult resume_simulation(const std::filesystem::path& folder, bool quiet = false,
                            std::optional<double> max_wall_seconds = std::nullopt);

struct Checkpoint;
/// The run loop of both: from t = 0 (from == nullptr) or from a checkpoint whose origin
/// resume_simulation has checked (run.cpp checks its fields against the rebuilt system).
RunResult run_from(const RunOptions& options, const Checkpoint* from);

/// The parameter set a run would resolve (scene keys + formulation keys), for --help.
std::string scene_help(const std::string& scene, const std::string& formulation);

}  // namespace molsph
