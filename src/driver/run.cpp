#include "molsph/driver/run.hpp"

#include <sundials/sundials_config.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <limits>
#include <nanoflann.hpp>
#include <system_error>
#include <utility>

#include <fmt/format.h>
#include <fmt/ranges.h>

#ifdef MOLSPH_HAVE_OPENMP
#include <omp.h>
#endif

#include "molsph/core/error.hpp"
#include "molsph/core/sph_system.hpp"
#include "molsph/core/sundials_handles.hpp"
#include "molsph/driver/interrupt.hpp"
#include "molsph/driver/progress.hpp"
#include "molsph/driver/runaway_guard.hpp"
#include "molsph/formulation/registry.hpp"
#include "molsph/integrator/registry.hpp"
#include "molsph/io/atomic_file.hpp"
#include "molsph/io/checkpoint.hpp"
#include "molsph/io/config_file.hpp"
#include "molsph/io/json_writer.hpp"
#include "molsph/io/vtk_writer.hpp"
#include "molsph/neighbour/registry.hpp"
#include "molsph/scene/particle_order.hpp"
#include "molsph/scene/scene.hpp"

namespace molsph {
namespace {

constexpr int D = kSceneDim;

ParameterSet resolve_parameters(const Scene& scene, const std::string& formulation,
                                const std::vector<std::string>& assignments) {
  ParameterSet params;
  declare_formulation_parameters(formulation, params);
  scene.declare_parameters(params);
  declare_particle_order(params);
  declare_runaway_parameters(params);
  for (const auto& a : assignments) params.set_assignment(a);
  return params;
}

std::string step_control_text(const StepControl& s) {
  switch (s.mode) {
    case StepControl::Mode::fixed: return fmt::format("fixed dt = {:.6g} s", s.dt);
    case StepControl::Mode::cfl: return fmt::format("CFL rule, cfl = {:.6g}", s.cfl);
    case StepControl::Mode::adaptive:
      return fmt::format("adaptive, rtol = {:.3g}, atol = (v {:.3g}, x {:.3g}, rho {:.3g})", s.rtol,
                         s.atol_velocity, s.atol_position, s.atol_density);
  }
  return "";
}

/// One row per particle in the order of the scene's numbering: row `id` is the particle the
/// scene made as number id, whatever the internal order (ids[k] = id of internal particle k).
std::string final_csv(const ConstStateView<D>& y, const SphModel<D>& model, const std::vector<long>& ids) {
  std::string out = "id,x,y,vx,vy,rho,p,m\n";
  out.reserve(static_cast<std::size_t>(y.particles()) * 150);
  std::vector<long> internal(ids.size());
  for (std::size_t k = 0; k < ids.size(); ++k) internal[static_cast<std::size_t>(ids[k])] = static_cast<long>(k);
  for (long id = 0; id < y.particles(); ++id) {
    const long i = internal[static_cast<std::size_t>(id)];
    out += fmt::format("{},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g}\n", id, y.x(0, i), y.x(1, i),
                       y.v(0, i), y.v(1, i), y.rho[i], model.eos.pressure(y.rho[i]), model.mass[i]);
  }
  return out;
}

/// DIR/config.toml: everything this run resolved, in the form --config reads.
std::string resolved_config(const RunOptions& o, const std::string& scene, const ParameterSet& params,
                            const StepControl& step, double t_end, double output_every) {
  std::string out = fmt::format(
      "# molsph {} ({}): the resolved configuration of this run. Repeat it with\n"
      "#   molsph run --config config.toml --output NEW_DIR\n# command line: {}\n\n",
      MOLSPH_VERSION, MOLSPH_GIT_COMMIT, o.command_line);
  for (const auto& p : params.all())
    out += p.kind == ParameterSet::Kind::choice ? fmt::format("{} = {}\n", p.key, JsonObject::quote(p.value))
                                                : fmt::format("{} = {}\n", p.key, p.value);
  out += fmt::format("\n[run]\nscene = \"{}\"\nformulation = \"{}\"\nintegrator = \"{}\"\nkernel = \"{}\"\n"
                     "neighbours = \"{}\"\nskin = {}\nt_end = {}\noutput_every = {}\nthreads = {}\nmin_dt = {}\n"
                     "max_steps = {}\nvtk = {}\n",
                     scene, o.formulation, o.integrator, o.kernel, o.neighbour_search, o.neighbour_skin, t_end,
                     output_every, o.threads, step.min_dt, step.max_steps, o.vtk ? "true" : "false");
  if (o.checkpoint_every) out += fmt::format("checkpoint_every = {}\n", *o.checkpoint_every);
  if (o.max_wall_seconds) out += fmt::format("max_wall_seconds = {}\n", *o.max_wall_seconds);
  switch (step.mode) {
    case StepControl::Mode::fixed: out += fmt::format("dt = {}\n", step.dt); break;
    case StepControl::Mode::cfl: out += fmt::format("cfl = {}\n", step.cfl); break;
    case StepControl::Mode::adaptive:
      out += fmt::format("rtol = {}\natol_v = {}\natol_x = {}\natol_rho = {}\n", step.rtol, step.atol_velocity,
                         step.atol_position, step.atol_density);
      if (step.max_dt > 0.0) out += fmt::format("max_dt = {}\n", step.max_dt);
      if (step.initial_dt > 0.0) out += fmt::format("initial_dt = {}\n", step.initial_dt);
      if (step.controller >= 0) out += fmt::format("controller = \"{}\"\n", kControllerNames[step.controller]);
      break;
  }
  return out;
}

/// The resolved run options as a checkpoint keeps them, key -> text. Numbers are written in
/// their shortest round-trip form, so they read back bit for bit; "set" repeats, one per key.
std::vector<std::pair<std::string, std::string>> encode_options(const RunOptions& o, const std::string& scene,
                                                                const ParameterSet& params, const StepControl& s,
                                                                double t_end, double output_every) {
  const auto num = [](double v) { return fmt::format("{}", v); };
  std::vector<std::pair<std::string, std::string>> out = {
      {"scene", scene}, {"formulation", o.formulation}, {"integrator", o.integrator}, {"kernel", o.kernel},
      {"neighbours", o.neighbour_search}, {"skin", num(o.neighbour_skin)},
      {"mode", s.mode == StepControl::Mode::fixed ? "fixed" : s.mode == StepControl::Mode::cfl ? "cfl" : "adaptive"},
      {"dt", num(s.dt)}, {"cfl", num(s.cfl)}, {"rtol", num(s.rtol)}, {"atol_v", num(s.atol_velocity)},
      {"atol_x", num(s.atol_position)}, {"atol_rho", num(s.atol_density)}, {"max_dt", num(s.max_dt)},
      {"initial_dt", num(s.initial_dt)}, {"controller", fmt::format("{}", s.controller)}, {"min_dt", num(s.min_dt)},
      {"max_steps", fmt::format("{}", s.max_steps)}, {"t_end", num(t_end)}, {"output_every", num(output_every)},
      {"threads", fmt::format("{}", o.threads)}, {"vtk", o.vtk ? "on" : "off"},
      {"checkpoint_every", o.checkpoint_every ? num(*o.checkpoint_every) : ""},
      {"max_wall_seconds", o.max_wall_seconds ? num(*o.max_wall_seconds) : ""}, {"command_line", o.command_line}};
  for (const auto& p : params.all()) out.emplace_back("set", p.key + "=" + p.value);
  return out;
}

/// The RunOptions a checkpoint's options describe (the inverse of encode_options).
RunOptions decode_options(const Checkpoint& c, const std::string& source) {
  RunOptions o;
  o.min_dt_given = true;
  const auto num = [&](const std::string& key, const std::string& v) {
    char* end = nullptr;
    const double x = std::strtod(v.c_str(), &end);
    if (v.empty() || *end != '\0') throw InputError(fmt::format("checkpoint '{}' has a malformed {} '{}'", source, key, v));
    return x;
  };
  std::string mode;
  for (const auto& [k, v] : c.options) {
    if (k == "scene") o.scene = v;
    else if (k == "formulation") o.formulation = v;
    else if (k == "integrator") o.integrator = v;
    else if (k == "kernel") o.kernel = v;
    else if (k == "neighbours") o.neighbour_search = v;
    else if (k == "skin") o.neighbour_skin = num(k, v);
    else if (k == "mode") mode = v;
    else if (k == "dt") o.step.dt = num(k, v);
    else if (k == "cfl") o.step.cfl = num(k, v);
    else if (k == "rtol") o.step.rtol = num(k, v);
    else if (k == "atol_v") o.atol_velocity = num(k, v);
    else if (k == "atol_x") o.atol_position = num(k, v);
    else if (k == "atol_rho") o.atol_density = num(k, v);
    else if (k == "max_dt") o.step.max_dt = num(k, v);
    else if (k == "initial_dt") o.step.initial_dt = num(k, v);
    else if (k == "controller") o.step.controller = static_cast<int>(num(k, v));
    else if (k == "min_dt") o.step.min_dt = num(k, v);
    else if (k == "max_steps") o.step.max_steps = static_cast<long>(num(k, v));
    else if (k == "t_end") o.t_end = num(k, v);
    else if (k == "output_every") o.output_every = num(k, v);
    else if (k == "threads") o.threads = static_cast<int>(num(k, v));
    else if (k == "vtk") o.vtk = v == "on";
    else if (k == "checkpoint_every") { if (!v.empty()) o.checkpoint_every = num(k, v); }
    else if (k == "max_wall_seconds") { if (!v.empty()) o.max_wall_seconds = num(k, v); }
    else if (k == "command_line") o.command_line = v;
    else if (k == "set") o.assignments.push_back(v);
    else throw InputError(fmt::format("checkpoint '{}' has an unknown option '{}'", source, k));
  }
  if (mode == "fixed") o.step.mode = StepControl::Mode::fixed;
  else if (mode == "cfl") o.step.mode = StepControl::Mode::cfl;
  else if (mode == "adaptive") o.step.mode = StepControl::Mode::adaptive;
  else throw InputError(fmt::format("checkpoint '{}' has an unknown step mode '{}'", source, mode));
  return o;
}

}  // namespace

std::string scene_help(const std::string& scene_name, const std::string& formulation) {
  const Scene& scene = find_scene(scene_name);
  const ParameterSet params = resolve_parameters(scene, formulation, {});
  return fmt::format("{}: {}\ndefault --t-end {} s\n\nkeys for --set KEY=VALUE (formulation '{}'):\n{}",
                     scene.name(), scene.description(), scene.default_t_end(), formulation, params.help());
}

namespace {

/// A run from t = 0 (from == nullptr) or continued from a checkpoint.
RunResult run_or_resume(const RunOptions& o, const Checkpoint* from) {
  const auto wall_start = std::chrono::steady_clock::now();

  // Validate everything before any particle is made.
  const Scene& scene = find_scene(o.scene);
  ParameterSet params = resolve_parameters(scene, o.formulation, o.assignments);
  auto integrator = make_integrator(o.integrator);
  auto search = make_neighbour_search<D>(o.neighbour_search);
  with_kernel<D>(o.kernel, [](auto*) { return 0; });
  const double t_end = o.t_end.value_or(scene.default_t_end());
  if (!(t_end > 0.0)) throw InputError(fmt::format("--t-end must be positive, got {}", t_end));
  const double output_every = o.output_every.value_or(t_end / 100.0);
  if (!(output_every > 0.0)) throw InputError(fmt::format("--output-every must be positive, got {}", output_every));
  if (o.threads < 1) throw InputError(fmt::format("--threads must be at least 1, got {}", o.threads));
  if (o.checkpoint_every && !(std::isfinite(*o.checkpoint_every) && *o.checkpoint_every > 0.0))
    throw InputError(fmt::format("--checkpoint-every must be a positive number of simulated seconds, got {}",
                                 *o.checkpoint_every));
  if (o.max_wall_seconds && !(std::isfinite(*o.max_wall_seconds) && *o.max_wall_seconds > 0.0))
    throw InputError(fmt::format("--max-wall-seconds must be a positive number of seconds, got {}", *o.max_wall_seconds));
#ifdef MOLSPH_HAVE_OPENMP
  omp_set_num_threads(o.threads);
#endif

  if (const IntegratorInfo* info = find_integrator(o.integrator)) {
    const bool adaptive = o.step.mode == StepControl::Mode::adaptive;
    if (adaptive && !info->adaptive)
      throw InputError(fmt::format("integrator '{}' has no embedded error estimate: give --dt or --cfl", o.integrator));
    if (!adaptive && !info->fixed_step)
      throw InputError(fmt::format("integrator '{}' is adaptive only: give --rtol, not --dt or --cfl", o.integrator));
  }
  const auto summary_path = o.output / "summary.json";
  const auto series_path = o.output / "series.csv";
  const auto final_path = o.output / "final.csv";
  const auto checkpoint_path = o.output / "checkpoint";

  SceneSetup setup = scene.build(params);  // refuses invalid geometry before any output exists
  std::error_code ec;
  std::filesystem::create_directories(o.output, ec);
  if (ec) throw InputError(fmt::format("cannot create output folder '{}': {}", o.output.string(), ec.message()));
  // A process killed while writing leaves NAME.tmpPID beside the whole NAME: never part of a run.
  remove_stale_temporaries(o.output);
  remove_stale_temporaries(o.output / "vtk");
  apply_formulation_parameters(params, *setup.model);
  const std::vector<long> ids = order_particles(setup, params);  // ids[k]: scene's number of particle k
  const long n = setup.model->particles();
  const double support = 2.0 * setup.model->h;
  SphSystem<D> system(setup.model, make_formulation<D>(o.formulation, o.kernel, *setup.model), std::move(search),
                      support, o.neighbour_skin * support);
  for (auto& f : setup.forces) system.add_body_force(std::move(f));

  SundialsContext ctx;
  SerialVector y(system.size(), ctx);
  {
    StateView<D> s(system.layout(), y.data());
    s.v = setup.v;
    s.x = setup.x;
    s.rho = setup.rho;
  }
  // E(0) and the energy scale from the scene's initial state, also when resuming.
  RunawayGuard guard(runaway_limits(params), *setup.diagnostics, ConstStateView<D>(system.layout(), y.data()));
  if (from) {
    if (from->particles != n || static_cast<long>(from->state.size()) != system.size())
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

  // Outputs.
  SceneDiagnostics& diag = *setup.diagnostics;
  // ParaView files, fluid and setup.boundary particles; a resumed run keeps those written before.
  VtkWriter vtk(o.output, o.vtk, from ? from->vtk_files : std::vector<std::pair<double, std::string>>{});
  if (from) {
    diag.restore_running_state(from->diagnostics);
    guard.restore_running_state(from->runaway_guard, checkpoint_path.string());
  }
  std::vector<std::string> columns = {"t"};
  for (const auto& c : diag.columns()) columns.push_back(c);
  for (const auto& c : system.formulation().counter_names()) columns.push_back(c);
  for (const char* c : {"steps", "rhs_evaluations", "dt"}) columns.push_back(c);
  std::string series = fmt::format("{}\n", fmt::join(columns, ","));
  if (from) {
    if (!from->series.starts_with(series))
      throw InputError(fmt::format("checkpoint '{}' holds series.csv rows of other columns than this run's",
                                   checkpoint_path.string()));
    series = from->series;
  }

  RunResult result;
  result.status = "ok";
  long failed_particle = -1;
  double t_failed = std::nan("");
  double integration_seconds = 0.0;
  const double integration_seconds_before = from ? from->integration_seconds : 0.0;

  auto write_summary = [&](const std::string& status) {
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
        .add("rhs_evaluations", system.rhs_evaluations())
        .add("rejected_steps", st.rejected_steps)
        .add("wall_seconds", wall)
        .add("integration_seconds", integration_seconds)
        .add("status", status)
        .add("message", result.message);
    if (!result.checkpoint.empty()) j.add("checkpoint", result.checkpoint.string());
    if (from) j.add("resumed_at", from->t);
    if (failed_particle >= 0) j.add("failed_particle", failed_particle);  // the scene's id
    if (std::isfinite(t_failed)) j.add("t_failed", t_failed);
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
        .add("neighbour_search", system.neighbour_lists().search().name())
        .add("neighbour_skin", o.neighbour_skin)
        .add("neighbour_builds", system.neighbour_lists().builds())
        .add("threads", o.threads)
        .add("command_line", o.command_line)
        .add("git_commit", MOLSPH_GIT_COMMIT)
        .add("molsph_version", MOLSPH_VERSION)
        .add("sundials_version", SUNDIALS_VERSION)
        .add("eigen_version", fmt::format("{}.{}.{}", EIGEN_WORLD_VERSION, EIGEN_MAJOR_VERSION, EIGEN_MINOR_VERSION))
        .add("nanoflann_version", fmt::format("{:x}", NANOFLANN_VERSION))
        .add("fmt_version", fmt::format("{}", FMT_VERSION));
    JsonObject pj;
    for (const auto& p : params.all()) pj.add(p.key, p.value);
    j.add_object("parameters", pj);
    write_file_atomically(summary_path, j.str() + "\n");
  };

  auto record = [&](double t) {
    const ConstStateView<D> s(system.layout(), y.data());
    std::vector<double> row = {t};
    for (double v : diag.measure(t, s)) row.push_back(v);
    vtk.write(t, s, *setup.model, setup.boundary, &ids);
    for (double v : system.formulation().counters()) row.push_back(v);
    const IntegratorStats st = integrator->stats();
    row.push_back(static_cast<double>(st.steps));
    row.push_back(static_cast<double>(system.rhs_evaluations()));
    row.push_back(st.last_dt);
    series += fmt::format("{:.17g}\n", fmt::join(row, ","));
    write_file_atomically(series_path, series);
    N_VScale(1.0, y, last_good);
    t_good = t;
  };

  const std::string config_text =
      from ? from->config : resolved_config(o, scene.name(), params, step, t_end, output_every);
  const auto integration_start = std::chrono::steady_clock::now();

  // DIR/checkpoint of the state between two steps; series.csv holds the outputs before
  // `next_output`, the diagnostics have measured exactly those.
  auto write_checkpoint_now = [&](long next_output) {
    Checkpoint c;
    c.molsph_version = MOLSPH_VERSION;
    c.git_commit = MOLSPH_GIT_COMMIT;
    c.scene = scene.name();
    c.formulation = o.formulation;
    c.integrator = integrator->name();
    c.particles = n;
    c.t = integrator->time();
    c.t_end = t_end;
    c.next_output = next_output;
    c.rhs_evaluations = system.rhs_evaluations();
    c.integrator_state = integrator->save_state();
    c.state.assign(y.data(), y.data() + system.size());
    c.diagnostics = diag.running_state();
    c.runaway_guard = guard.running_state();
    c.vtk_files = vtk.written();
    c.series = series;
    c.config = config_text;
    c.options = encode_options(o, scene.name(), params, step, t_end, output_every);
    c.integration_seconds =
        integration_seconds_before +
        std::chrono::duration<double>(std::chrono::steady_clock::now() - integration_start).count();
    write_checkpoint(checkpoint_path, c);
    result.checkpoint = checkpoint_path;
  };
  if (from) result.checkpoint = checkpoint_path;  // the one resumed from stays until replaced

  write_summary("running");  // also proves the folder is writable before the long part
  write_file_atomically(o.output / "config.toml", config_text);
  const InterruptGuard interrupts;
  ProgressLine progress(t_end, o.quiet);
  const auto output_time = [&](long k) { return std::min(t_end, static_cast<double>(k) * output_every); };
  const double every = o.checkpoint_every.value_or(std::numeric_limits<double>::infinity());
  const double t_start = from ? from->t : 0.0;
  double next_checkpoint = o.checkpoint_every ? every * (std::floor(t_start / every) + 1.0) : every;
  long k_current = 0;          // the output the integrator is advancing to
  bool checkpoint_due = false;  // a checkpoint time was passed on the step that reached the output
  const double max_wall = o.max_wall_seconds.value_or(std::numeric_limits<double>::infinity());
  integrator->set_step_observer([&](const AcceptedStep& accepted) {
    const double t = accepted.t;
    progress.update(t, accepted.stats);
    guard.check(accepted, ConstStateView<D>(system.layout(), accepted.y));
    if (const int sig = InterruptGuard::received()) throw Interrupted{sig};
    if (std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count() > max_wall)
      throw Interrupted{0};
    if (t >= next_checkpoint) {
      next_checkpoint = every * (std::floor(t / every) + 1.0);
      // On an output time, after its row is recorded (the diagnostics must have measured it).
      if (t < output_time(k_current)) write_checkpoint_now(k_current);
      else checkpoint_due = true;
    }
  });
  try {
    long first = 1;
    if (from) {
      system.check_state(from->t, y.data());
      integrator->resume(system, from->t, y, step, from->integrator_state);
      system.restore_rhs_evaluations(from->rhs_evaluations);
      first = from->next_output;
    } else {
      system.check_state(0.0, y.data());
      integrator->initialize(system, 0.0, y, step);
      record(0.0);
    }
    for (long k = first; output_time(k - 1) < t_end; ++k) {
      k_current = k;
      const double t_out = output_time(k);
      integrator->advance_to(t_out);
      record(t_out);
      if (t_out >= t_end) break;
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
    if (t < output_time(k_current)) {
      write_checkpoint_now(k_current);
      record(t);
    } else {
      record(t);
      write_checkpoint_now(k_current + 1);
    }
    result.message =
        i.signal ? fmt::format("interrupted by signal {} at t = {:.6g} s; continue with: molsph resume {}", i.signal,
                               t, o.output.string())
                 : fmt::format("stopped at the --max-wall-seconds limit of {:g} s at t = {:.6g} s; continue with: "
                               "molsph resume {}",
                               max_wall, t, o.output.string());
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
  } catch (const std::exception& e) {
    result.status = "error";
    result.message = e.what();
  }
  progress.finish();
  integration_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - integration_start).count();
  result.t_reached = t_good;
  write_file_atomically(final_path, final_csv(ConstStateView<D>(system.layout(), last_good.data()), *setup.model, ids));
  write_summary(result.status);
  return result;
}

}  // namespace

RunResult run_simulation(const RunOptions& o) { return run_or_resume(o, nullptr); }

RunResult resume_simulation(const std::filesystem::path& folder, bool quiet, std::optional<double> max_wall_seconds) {
  const auto path = folder / "checkpoint";
  const Checkpoint c = read_checkpoint(path);
  if (c.molsph_version != MOLSPH_VERSION || c.git_commit != MOLSPH_GIT_COMMIT)
    throw InputError(fmt::format("checkpoint '{}' was written by molsph {} ({}); this is molsph {} ({}): resume it "
                                 "with the version that wrote it",
                                 path.string(), c.molsph_version, c.git_commit, MOLSPH_VERSION, MOLSPH_GIT_COMMIT));
  // The folder's own record of its run: a checkpoint copied in from another run is refused.
  if (std::ifstream f(folder / "config.toml"); f) {
    const std::string text((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
    if (text != c.config) {
      const ConfigFile run = parse_config(text, (folder / "config.toml").string());
      if (run.scene && *run.scene != c.scene)
        throw InputError(fmt::format("checkpoint '{}' is of scene '{}', but the run in '{}' is of scene '{}'",
                                     path.string(), c.scene, folder.string(), *run.scene));
      throw InputError(fmt::format("checkpoint '{}' is of another run: its configuration differs from '{}'",
                                   path.string(), (folder / "config.toml").string()));
    }
  }
  RunOptions o = decode_options(c, path.string());
  if (o.scene != c.scene)
    throw InputError(fmt::format("checkpoint '{}' is corrupt: scene '{}' in its header, '{}' in its options",
                                 path.string(), c.scene, o.scene));
  o.output = folder;
  o.quiet = quiet;
  if (max_wall_seconds) o.max_wall_seconds = max_wall_seconds;
  return run_or_resume(o, &c);
}

}  // namespace molsph
