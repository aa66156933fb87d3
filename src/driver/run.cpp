#include "molsph/driver/run.hpp"

#include <sundials/sundials_config.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <new>
#include <nanoflann.hpp>
#include <system_error>
#include <utility>

#include <fmt/format.h>
#include <fmt/ranges.h>

#ifdef MOLSPH_HAVE_OPENMP
#include <omp.h>
#endif

#include "molsph/core/build_info.hpp"
#include "molsph/core/error.hpp"
#include "molsph/core/mpi_world.hpp"
#include "molsph/system/distributed_rhs.hpp"
#include "molsph/system/make_system.hpp"
#include "molsph/core/sundials_handles.hpp"
#include "molsph/diagnostics/pressure_probe.hpp"
#include "molsph/driver/interrupt.hpp"
#include "molsph/driver/progress.hpp"
#include "molsph/driver/run_option_table.hpp"
#include "molsph/driver/run_options.hpp"
#include "molsph/driver/run_parameters.hpp"
#include "molsph/driver/runaway_guard.hpp"
#include "molsph/integrator/registry.hpp"
#include "molsph/io/atomic_file.hpp"
#include "molsph/driver/checkpoint.hpp"
#include "molsph/io/json_writer.hpp"
#include "molsph/io/output_lock.hpp"
#include "molsph/io/particle_table.hpp"
#include "molsph/io/run_folder.hpp"
#include "molsph/io/vtk_writer.hpp"
#include "molsph/scene/particle_order.hpp"
#include "molsph/scene/scene.hpp"

namespace molsph {
namespace {

/// What a run on several ranks cannot do yet (issue 15's first stage; refused with exit 2 on
/// every rank, before anything is written).
void require_distributable(const ParameterSet& params) {
  if (const long k = params.integer("resort_every"); k > 0)
    throw InputError(fmt::format("resort_every = {} does not run on {} ranks: each rank owns a fixed block of the "
                                 "particle numbering; use resort_every = 0 or one rank",
                                 k, mpi::size()));
}

/// The run of a D-dimensional scene (run_from dispatches on the scene's dimension).
template <int D>
RunResult run_scene(const RunOptions& o, const Checkpoint* from, const SceneOf<D>& scene,
                    std::chrono::steady_clock::time_point wall_start) {
  // Validate everything before any particle is made.
  ParameterSet params = run_parameters(scene, o.formulation, o.assignments);
  auto integrator = make_integrator(o.integrator);
  const SystemChoices choices{o.formulation, o.kernel, o.neighbour_search, o.neighbour_skin};
  require_known_choices(choices);
  const double t_end = o.t_end.value_or(scene.default_t_end());
  const double output_every = o.output_every.value_or(t_end / 100.0);
  validate_options(o, t_end, output_every);
  if (from) validate_checkpoint_fields(*from, t_end, output_every, o.vtk, (o.output / "checkpoint").string());
  // More threads than the hardware runs only slow the run down (and libgomp aborts when it
  // cannot create them); results do not depend on the count (core/parallel.hpp).
  const int threads = std::min(o.threads, hardware_threads());
  if (threads < o.threads && !o.quiet && mpi::rank() == 0)
    std::fputs(fmt::format("molsph: note: --threads {} capped at the {} hardware threads of this machine\n",
                           o.threads, threads).c_str(),
               stderr);  // fputs: a closed stderr must not end the run
#ifdef MOLSPH_HAVE_OPENMP
  omp_set_num_threads(threads);
#endif

  const auto summary_path = o.output / "summary.json";
  const auto series_path = o.output / "series.csv";
  const auto final_path = o.output / "final.csv";
  const auto checkpoint_path = o.output / "checkpoint";

  SceneSetup<D> setup = scene.build(params);  // refuses invalid geometry before any output exists
  std::vector<long> ids = order_particles(setup, params);  // ids[k]: scene's number of particle k
  const long n = setup.model->particles();
  const long resort_every = params.integer("resort_every");
  const ParticleOrder resort_order = parse_particle_order(params.choice("resort_order"));
  // E(0) and the energy scale from the scene's initial state in the set-up numbering, also when
  // resuming (the same sum in the same order as the uninterrupted run's).
  const RunawayGuard<D> guard_at_start = [&] {
    const StateLayout<D> layout{n};
    std::vector<double> y0(static_cast<std::size_t>(layout.size()));
    load_initial_state(setup, layout, y0.data());
    return RunawayGuard<D>(runaway_limits(params), *setup.diagnostics, ConstStateView<D>(layout, y0.data()));
  }();
  if (from) {
    // The numbering the checkpoint's state is in (it changes during a run with resort_every).
    try {
      const std::vector<long> perm = permutation_between(ids, from->ids);
      permute_particles(setup, perm);
      ids = from->ids;
    } catch (const InputError& e) {
      throw InputError(fmt::format("checkpoint '{}' is corrupt: {}", checkpoint_path.string(), e.what()));
    }
  }
  const PressureProbes<D> probes(o.probes, o.kernel, setup.model);  // a wrong coordinate count is refused here
  // The system is composed afresh when resort_every re-numbers the particles (below).
  std::unique_ptr<SphSystem<D>> composed = make_system(setup, choices, params);
  SphSystem<D>* system = composed.get();
  // Under `mpirun -n N`, N > 1: rank 0 integrates through a DistributedSphSystem, the other ranks
  // evaluate their particles' right-hand sides until it is done (system/distributed_rhs.hpp).
  const int ranks = mpi::size();
  std::unique_ptr<DistributedSphSystem<D>> distributed;
  if (ranks > 1) {
    require_distributable(params);
    auto slice = std::make_unique<RankSlice<D>>(setup, *system, choices, params, mpi::rank(), ranks);
    if (mpi::rank() != 0) {
      serve_right_hand_sides(*slice, system->size());
      RunResult worker;
      worker.status = "ok";
      return worker;
    }
    distributed = std::make_unique<DistributedSphSystem<D>>(*system, std::move(slice));
  }
  OdeSystem& integrated = distributed ? static_cast<OdeSystem&>(*distributed) : *system;
  // On several ranks: rank 0's local lists' builds (continued across a resume, as one process's).
  const long builds_before = distributed && from ? from->neighbour_builds : 0;
  const auto neighbour_builds = [&] {
    return distributed ? builds_before + distributed->slice().neighbour_builds() : system->neighbour_lists().builds();
  };
  // dE/dt at each output, for scenes that report it: a second formulation of its own, so the
  // integration, its counters and its neighbour lists are those of a run without it.
  std::unique_ptr<EnergyRateProbe<D>> energy_probe =
      setup.diagnostics->measures_energy_rate() ? make_energy_rate_probe(*system, choices, params) : nullptr;

  SundialsContext ctx;
  SerialVector y(system->size(), ctx);
  load_initial_state(setup, system->layout(), y.data());
  RunawayGuard<D> guard = guard_at_start;
  if (from) {
    if (from->particles != n || static_cast<long>(from->state.size()) != system->size())
      throw InputError(fmt::format("checkpoint '{}' holds {} particles; its configuration builds {}",
                                   checkpoint_path.string(), from->particles, n));
    std::copy(from->state.begin(), from->state.end(), y.data());
  }
  SerialVector last_good = y.clone();
  double t_good = from ? from->t : 0.0;

  StepControl step = o.step;
  if (!o.min_dt_given) step.min_dt = 1e-9 * t_end;
  if (step.mode == StepControl::Mode::adaptive) {
    const double a = o.atol.value_or(step.rtol);
    step.atol_velocity = o.atol_velocity.value_or(a * setup.velocity_scale);
    step.atol_position = o.atol_position.value_or(a * setup.length_scale);
    step.atol_density = o.atol_density.value_or(a * setup.model->eos.rho0);
  }
  const RunOptions resolved = resolved_options(o, step, t_end, output_every);
  const std::string config_text = resolved_config(resolved, params);
  // The checkpoint's options must be the run its config.toml records (no field edited alone).
  if (from && config_text != from->config)
    throw InputError(fmt::format("checkpoint '{}' is corrupt: its options are not the run its configuration records",
                                 checkpoint_path.string()));

  SceneDiagnostics<D>& diag = *setup.diagnostics;
  if (from) {
    diag.restore_running_state(from->diagnostics);
    guard.restore_running_state(from->runaway_guard, checkpoint_path.string());
  }
  std::vector<std::string> columns = {"t"};
  for (const auto& c : diag.columns()) columns.push_back(c);
  for (const auto& c : probes.columns()) columns.push_back(c);
  for (const auto& c : system->formulation().counter_names()) columns.push_back(c);
  for (const char* c : {"steps", "rhs_evaluations", "dt"}) columns.push_back(c);
  std::string series = fmt::format("{}\n", fmt::join(columns, ","));
  if (from) {
    if (!from->series.starts_with(series))
      throw InputError(fmt::format("checkpoint '{}' holds series.csv rows of other columns than this run's",
                                   checkpoint_path.string()));
    series = from->series;
    // The checked state and the integrator's carried state, before anything is written.
    try {
      system->check_state(from->t, y.data());
    } catch (const UnstableError& e) {
      throw InputError(fmt::format("checkpoint '{}' is corrupt: its state fails the check: {}",
                                   checkpoint_path.string(), e.what()));
    }
    integrator->resume(integrated, from->t, y, step, from->integrator_state);
    system->restore_rhs_evaluations(from->rhs_evaluations);
    system->restore_neighbour_lists(from->neighbour_builds, from->neighbour_reference);
  }

  // Outputs: the folder, its lock, then the first file (which proves the folder writable).
  std::error_code ec;
  std::filesystem::create_directories(o.output, ec);
  if (ec) throw InputError(fmt::format("cannot create output folder '{}': {}", o.output.string(), ec.message()));
  const OutputLock lock(o.output);
  // A process killed while writing leaves NAME.tmpPID beside the whole NAME: never part of a run.
  remove_stale_temporaries(o.output);
  remove_stale_temporaries(o.output / "vtk");
  if (!from) remove_earlier_run(o.output);

  RunResult result;
  result.status = "ok";
  long resort_builds = from ? from->resort_builds : 0;  // neighbour builds at the last re-numbering
  long resorts = from ? from->resorts : 0;              // re-numberings so far
  long failed_particle = -1;
  double t_failed = std::nan("");
  double integration_seconds = 0.0;
  const double integration_seconds_before = from ? from->integration_seconds : 0.0;

  auto summary_text = [&](const std::string& status) {
    const IntegratorStats st = integrator->stats();
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
    JsonObject j;
    j.add("scene", scene.name())
        .add("formulation", o.formulation)
        .add("integrator", integrator->name())
        .add("kernel", o.kernel)
        .add("particles", n)
        .add("t_end", t_end)
        .add("t_reached", t_good)
        .add("steps", st.steps)
        .add("rhs_evaluations", system->rhs_evaluations())
        .add("rejected_steps", st.rejected_steps)
        .add("wall_seconds", wall)
        .add("integration_seconds", integration_seconds)
        .add("status", status)
        .add("message", result.message);
    if (!result.checkpoint.empty()) j.add("checkpoint", result.checkpoint.string());
    if (from) j.add("resumed_at", from->t);
    if (failed_particle >= 0) j.add("failed_particle", failed_particle);  // the scene's id
    if (std::isfinite(t_failed)) j.add("t_failed", t_failed);
    if (distributed)  // rank 0's share: its block with the halo, and how often the halo was re-selected
      j.add("rank0_local_particles", distributed->slice().local_particles())
          .add("rank0_halo_selections", distributed->slice().halo_selections())
          .add("rank_rebalances", distributed->rebalances())
          .add("rank0_particles", distributed->slice().end() - distributed->slice().begin());
    if (distributed) {  // where rank 0's time went (DistributedSphSystem::distributed_seconds)
      JsonArray seconds;
      for (const double s : distributed->evaluation_seconds()) seconds.push_shortest(s);
      j.add("rank0_distributed_seconds", distributed->distributed_seconds()).add_array("rank_evaluation_seconds", seconds);
    }
    if (guard.limits().enabled)
      j.add("largest_energy_rise", guard.largest_energy_rise())
          .add("energy_scale", guard.scale().value)
          .add("smallest_step_ratio", guard.smallest_step_ratio());
    for (const auto& [k, v] : diag.summary()) j.add(k, v);
    j.add("step_control", step_control_text(step))
        .add("last_dt", st.last_dt)
        .add("h", setup.model->h)
        .add("c0", setup.model->eos.c0())
        .add("layout", setup.layout_note)
        .add("neighbour_search", system->neighbour_lists().search().name())
        .add("neighbour_skin", o.neighbour_skin)
        .add("neighbour_builds", neighbour_builds())
        .add("particle_resorts", resorts)
        .add("threads", static_cast<long>(threads))
        .add("ranks", static_cast<long>(ranks))
        .add("command_line", o.command_line)
        .add("git_commit", molsph::git_commit())
        .add("molsph_version", MOLSPH_VERSION)
        .add("sundials_version", SUNDIALS_VERSION)
        .add("eigen_version", fmt::format("{}.{}.{}", EIGEN_WORLD_VERSION, EIGEN_MAJOR_VERSION, EIGEN_MINOR_VERSION))
        .add("nanoflann_version", fmt::format("{:x}", NANOFLANN_VERSION))
        .add("fmt_version", fmt::format("{}", FMT_VERSION));
    JsonObject pj, rj;
    for (const auto& p : params.all()) pj.add(p.key, p.value);
    for (const auto& [key, value] : recorded_options(resolved))
      if (!value.empty()) rj.add(key, value);
    j.add_object("parameters", pj).add_object("run_options", rj);
    return j.str() + "\n";
  };
  auto write_summary = [&](const std::string& status) { write_file_atomically(summary_path, summary_text(status)); };

  try {
    write_summary("running");
    write_file_atomically(o.output / "config.toml", config_text);
  } catch (const OutputError& e) {
    throw InputError(e.what());  // nothing of the run is written yet: an unwritable folder
  }
  // ParaView files, fluid and setup.boundary particles; a resumed run keeps those written before.
  VtkWriter vtk(o.output, o.vtk, from ? from->vtk_files : std::vector<std::pair<double, std::string>>{});

  std::vector<double> interaction;  // the energy probe's input on several ranks
  auto record = [&](double t) {
    const ConstStateView<D> s(system->layout(), y.data());
    std::vector<double> row = {t};
    double energy_rate = std::nan("");
    if (energy_probe && distributed) {
      interaction.resize(static_cast<std::size_t>(system->size()));
      distributed->interaction_derivative(t, y.data(), interaction.data());
      energy_rate = energy_probe->rate(*system, t, y.data(), interaction.data());
    } else if (energy_probe) {
      energy_rate = energy_probe->measure(*system, t, y.data());
    }
    for (double v : diag.measure(t, s, energy_rate)) row.push_back(v);
    for (double v : probes.measure(s)) row.push_back(v);
    vtk.write(t, s, *setup.model, setup.boundary, &ids);
    for (double v : distributed ? distributed->counters() : system->formulation().counters()) row.push_back(v);
    const IntegratorStats st = integrator->stats();
    row.push_back(static_cast<double>(st.steps));
    row.push_back(static_cast<double>(system->rhs_evaluations()));
    row.push_back(st.last_dt);
    series += fmt::format("{:.17g}\n", fmt::join(row, ","));
    write_file_atomically(series_path, series);
    last_good.copy_from(y);
    t_good = t;
  };

  const auto integration_start = std::chrono::steady_clock::now();

  // DIR/checkpoint of the state between two steps; series.csv holds the outputs before
  // `next_output`, the diagnostics have measured exactly those.
  auto write_checkpoint_now = [&](long next_output) {
    Checkpoint c;
    c.molsph_version = MOLSPH_VERSION;
    c.git_commit = molsph::git_commit();
    c.scene = scene.name();
    c.formulation = o.formulation;
    c.integrator = integrator->name();
    c.particles = n;
    c.t = integrator->time();
    c.t_end = t_end;
    c.next_output = next_output;
    c.rhs_evaluations = system->rhs_evaluations();
    c.neighbour_builds = neighbour_builds();
    const auto& reference = system->neighbour_lists().reference_positions();
    c.neighbour_reference.assign(reference.data(), reference.data() + reference.size());
    c.ids = ids;
    c.resort_builds = resort_builds;
    c.resorts = resorts;
    c.integrator_state = integrator->save_state();
    c.state.assign(y.data(), y.data() + system->size());
    c.diagnostics = diag.running_state();
    c.runaway_guard = guard.running_state();
    c.vtk_files = vtk.written();
    c.series = series;
    c.config = config_text;
    c.options = encode_options(resolved, params);
    c.integration_seconds =
        integration_seconds_before +
        std::chrono::duration<double>(std::chrono::steady_clock::now() - integration_start).count();
    write_checkpoint(checkpoint_path, c);
    result.checkpoint = checkpoint_path;
  };
  if (from) result.checkpoint = checkpoint_path;  // the one resumed from stays until replaced

  ProgressLine progress(t_end, o.quiet);
  const auto output_time = [&](long k) { return std::min(t_end, static_cast<double>(k) * output_every); };
  const double every = o.checkpoint_every.value_or(std::numeric_limits<double>::infinity());
  const double t_start = from ? from->t : 0.0;
  double next_checkpoint = o.checkpoint_every ? every * (std::floor(t_start / every) + 1.0) : every;
  long k_current = from ? from->next_output - 1 : 0;  // the output the integrator is advancing to
  bool between_outputs = false;  // the state is past output k_current - 1 and not at a recorded one
  bool checkpoint_due = false;   // a checkpoint time was passed on the step that reached the output
  const double max_wall = o.max_wall_seconds.value_or(std::numeric_limits<double>::infinity());
  const Integrator::StepObserver observer = [&](const AcceptedStep& accepted) {
    const double t = accepted.t;
    progress.update(t, accepted.stats);
    guard.check(accepted, ConstStateView<D>(system->layout(), accepted.y));
    if (const int sig = InterruptGuard::received()) throw Interrupted{sig};
    if (std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count() > max_wall)
      throw Interrupted{0};
    if (t >= next_checkpoint) {
      next_checkpoint = every * (std::floor(t / every) + 1.0);
      // On an output time, after its row is recorded (the diagnostics must have measured it).
      if (t < output_time(k_current)) write_checkpoint_now(k_current);
      else checkpoint_due = true;
    }
  };
  integrator->set_step_observer(observer);

  // resort_every (scene/particle_order.hpp): at an output, once the Verlet list has been built
  // resort_every times since the last re-numbering, the particles are re-numbered along
  // resort_order as an in-memory checkpoint and resume: the state, the last recorded state, the
  // integrator's carried vectors and the masses permuted together, the system (and the energy
  // probe) composed afresh for the new order, a new integrator resumed from the saved state. A
  // resumed run does the same at the same outputs: the Verlet list's builds are checkpointed.
  const auto resort_due = [&] {
    return resort_every > 0 && system->neighbour_lists().builds() - resort_builds >= resort_every;
  };
  const auto resort = [&] {
    IntegratorState saved = integrator->save_state();
    const double t = integrator->time();
    const long rhs = system->rhs_evaluations();
    const long builds = system->neighbour_lists().builds();
    const StateLayout<D> layout = system->layout();
    // Every carried vector is state-shaped or holds one or Dim values a particle; checked before
    // anything is permuted, so that a failure leaves the state, the masses and the ids consistent.
    for (const auto& v : saved.vectors)
      if (const auto size = static_cast<long>(v.size()); size != layout.size() && size != D * n && size != n)
        throw std::logic_error(fmt::format("integrator '{}' carries a vector of {} values for {} particles",
                                           integrator->name(), v.size(), n));
    const std::vector<long> perm =
        locality_permutation<D>(ConstStateView<D>(layout, y.data()).x, setup.model->h, resort_order);
    permute_state(layout, perm, y.data());
    permute_state(layout, perm, last_good.data());
    for (auto& v : saved.vectors) {
      const auto size = static_cast<long>(v.size());
      if (size == layout.size()) permute_state(layout, perm, v.data());
      else permute_values(perm, static_cast<int>(size / n), v.data());
    }
    permute_masses(*setup.model, perm);
    ids = permuted_ids(ids, perm);
    setup.forces = system->release_body_forces();
    energy_probe.reset();  // it refers to the system's wall particles
    composed = make_system(setup, choices, params);
    system = composed.get();
    system->restore_rhs_evaluations(rhs);
    system->restore_neighbour_builds(builds);
    if (setup.diagnostics->measures_energy_rate()) energy_probe = make_energy_rate_probe(*system, choices, params);
    std::unique_ptr<Integrator> resumed = make_integrator(o.integrator);
    resumed->set_step_observer(observer);
    resumed->resume(*system, t, y, step, saved);
    integrator = std::move(resumed);
    resort_builds = builds + 1;  // the fresh list's first build is the re-numbering's, not the flow's
    ++resorts;
  };
  // Something left unwritten (disk full) is named in the message; the run's status is error
  // unless it already ended otherwise (interrupted keeps 128 + N: the signal is the outcome).
  const auto unwritten = [&](const std::exception& e) {
    result.message += (result.message.empty() ? "" : "; ") + std::string(e.what());
    if (result.status == "ok") result.status = "error";
  };
  try {
    const long first = from ? from->next_output : 1;
    if (!from) {
      system->check_state(0.0, y.data());
      integrator->initialize(integrated, 0.0, y, step);
      record(0.0);
    }
    for (long k = first; output_time(k - 1) < t_end; ++k) {
      // A signal that came before the first step or while the outputs were written.
      if (const int sig = InterruptGuard::received()) throw Interrupted{sig};
      if (integrator->stats().steps >= step.max_steps)
        throw UnstableError(fmt::format("the step limit {} was reached at t = {:.6g} s, before t_end", step.max_steps,
                                        integrator->time()));
      k_current = k;
      const double t_out = output_time(k);
      between_outputs = true;
      integrator->advance_to(t_out);
      record(t_out);
      between_outputs = false;
      if (t_out >= t_end) break;
      if (resort_due()) resort();
      if (std::exchange(checkpoint_due, false)) write_checkpoint_now(k + 1);
      write_summary("running");
    }
  } catch (const Interrupted& i) {
    // The step that was under way has finished and been checked: keep its state as the end, and
    // checkpoint it. Between two outputs the checkpoint is taken before the extra row of the
    // interrupted state is measured, so a resumed run sees only the regular outputs.
    result.status = "interrupted";
    result.signal = i.signal;
    const double t = integrator->time();
    result.message =
        i.signal ? fmt::format("interrupted by signal {} at t = {:.6g} s; continue with: molsph resume {}", i.signal,
                               t, o.output.string())
                 : fmt::format("stopped at the --max-wall-seconds limit of {:g} s at t = {:.6g} s; continue with: "
                               "molsph resume {}",
                               max_wall, t, o.output.string());
    try {
      if (!between_outputs) {
        write_checkpoint_now(k_current + 1);  // at output k_current, already recorded
      } else if (t < output_time(k_current)) {
        write_checkpoint_now(k_current);
        record(t);
      } else {
        record(t);
        write_checkpoint_now(k_current + 1);
      }
    } catch (const std::exception& e) {
      unwritten(e);
    }
  } catch (const UnstableError& e) {
    result.status = "unstable";
    result.message = e.what();
    // Messages name the internal index; report the particle by its id, the number final.csv uses.
    failed_particle = e.particle() >= 0 ? ids[static_cast<std::size_t>(e.particle())] : e.particle();
    if (failed_particle != e.particle())
      result.message += fmt::format(" (internal index {}; particle id {})", e.particle(), failed_particle);
    t_failed = integrator->time();
  } catch (const InputError&) {
    throw;
  } catch (const std::bad_alloc&) {
    result.status = "error";
    result.message = fmt::format("out of memory (std::bad_alloc) at t = {:.6g} s", integrator->time());
  } catch (const std::exception& e) {
    result.status = "error";
    result.message = e.what();
  }
  progress.finish();
  integration_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - integration_start).count();
  result.t_reached = t_good;
  try {
    write_file_atomically(final_path, particle_table_csv(ConstStateView<D>(system->layout(), last_good.data()), *setup.model, ids));
  } catch (const std::bad_alloc&) {
    unwritten(std::runtime_error(fmt::format("out of memory writing '{}'", final_path.string())));
  } catch (const std::exception& e) {
    unwritten(e);
  }
  // The last summary must land, or the folder would claim a run still `running`: on a full disk
  // a temporary beside the old summary may not fit, the old summary's own blocks do.
  try {
    write_summary(result.status);
  } catch (const std::exception& e) {
    unwritten(e);
    overwrite_file(summary_path, summary_text(result.status));
  }
  return result;
}

}  // namespace

RunResult run_from(const RunOptions& o, const Checkpoint* from) {
  const auto wall_start = std::chrono::steady_clock::now();
  // First of all, so that a signal at any moment from here on ends the run cleanly (before its
  // first step: at that step, or with nothing written if the run is refused).
  const InterruptGuard interrupts;
  const Scene& scene = find_scene(o.scene);
  if (scene.dimension() == 3) return run_scene(o, from, as_scene_of<3>(scene), wall_start);
  return run_scene(o, from, as_scene_of<2>(scene), wall_start);
}

RunResult run_simulation(const RunOptions& o) { return run_from(o, nullptr); }

}  // namespace molsph
