#include "molsph/driver/run_options.hpp"

#include <sched.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <thread>

#include <fmt/format.h>

#include "molsph/core/error.hpp"
#include "molsph/integrator/registry.hpp"
#include "molsph/io/json_writer.hpp"

namespace molsph {
namespace {

bool positive_finite(double v) { return std::isfinite(v) && v > 0.0; }

void require(bool ok, const std::string& message) {
  if (!ok) throw InputError(message);
}

}  // namespace

int hardware_threads() {
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof set, &set) == 0 && CPU_COUNT(&set) > 0) return CPU_COUNT(&set);
  return std::max(1U, std::thread::hardware_concurrency());
}

std::string escaped_line(const std::string& s) {
  std::string out;
  for (std::size_t k = 0; k < s.size();) {
    const std::size_t n = utf8_sequence_length(s, k);
    const auto c = static_cast<unsigned char>(s[k]);
    if (n == 0 || c < 0x20 || c == 0x7f) {
      out += fmt::format("\\x{:02x}", c);
      ++k;
    } else if (c == '\\') {
      out += "\\\\";
      ++k;
    } else {
      out.append(s, k, n);
      k += n;
    }
  }
  return out;
}

void validate_options(const RunOptions& o, double t_end, double output_every) {
  const StepControl& s = o.step;
  require(o.neighbour_skin >= 0.0 && o.neighbour_skin <= 2.0,
          fmt::format("--skin must be in [0, 2], got {}", o.neighbour_skin));
  require(positive_finite(t_end), fmt::format("--t-end must be positive, got {}", t_end));
  require(positive_finite(output_every), fmt::format("--output-every must be positive, got {}", output_every));
  require(t_end / output_every <= kMaxOutputs,
          fmt::format("--output-every {} asks for {:.3g} outputs up to --t-end {}; at most {:.0f} are written (give "
                      "--output-every of at least t_end / {:.0f})",
                      output_every, t_end / output_every, t_end, kMaxOutputs, kMaxOutputs));
  require(o.threads >= 1 && o.threads <= kMaxThreads,
          fmt::format("--threads must be in [1, {}], got {}", kMaxThreads, o.threads));
  require(!o.checkpoint_every || positive_finite(*o.checkpoint_every),
          fmt::format("--checkpoint-every must be a positive number of simulated seconds, got {}",
                      o.checkpoint_every.value_or(0.0)));
  require(!o.max_wall_seconds || positive_finite(*o.max_wall_seconds),
          fmt::format("--max-wall-seconds must be a positive number of seconds, got {}",
                      o.max_wall_seconds.value_or(0.0)));
  require(s.max_steps >= 1, fmt::format("--max-steps must be at least 1, got {}", s.max_steps));
  if (o.min_dt_given) {
    require(positive_finite(s.min_dt), fmt::format("--min-dt must be positive, got {}", s.min_dt));
    require(s.min_dt < t_end, fmt::format("--min-dt {} must be below --t-end {}: no step could be taken", s.min_dt,
                                          t_end));
  }
  const bool adaptive = s.mode == StepControl::Mode::adaptive;
  switch (s.mode) {
    case StepControl::Mode::fixed:
      require(positive_finite(s.dt), fmt::format("--dt must be positive, got {}", s.dt));
      require(!o.min_dt_given || s.dt > s.min_dt,
              fmt::format("--dt {} is not above --min-dt {}: every step would be refused", s.dt, s.min_dt));
      break;
    case StepControl::Mode::cfl: require(positive_finite(s.cfl), fmt::format("--cfl must be positive, got {}", s.cfl)); break;
    case StepControl::Mode::adaptive:
      require(positive_finite(s.rtol), fmt::format("--rtol must be positive, got {}", s.rtol));
      break;
  }
  for (const auto& [flag, v] : {std::pair{"--atol", o.atol}, {"--atol-v", o.atol_velocity},
                                {"--atol-x", o.atol_position}, {"--atol-rho", o.atol_density}})
    require(!v || positive_finite(*v), fmt::format("{} must be positive, got {}", flag, v.value_or(0.0)));
  require(std::isfinite(s.max_dt) && s.max_dt >= 0.0, fmt::format("--max-dt must be positive, got {}", s.max_dt));
  require(std::isfinite(s.initial_dt) && s.initial_dt >= 0.0,
          fmt::format("--initial-dt must be positive, got {}", s.initial_dt));
  require(s.controller >= -1 && s.controller < 6, fmt::format("unknown controller index {}", s.controller));
  require(adaptive || (s.max_dt == 0.0 && s.initial_dt == 0.0 && s.controller < 0),
          "--max-dt, --initial-dt and --controller apply to adaptive stepping only (--rtol, or an adaptive-only "
          "integrator such as cvode-adams)");
  require(adaptive || !(o.atol || o.atol_velocity || o.atol_position || o.atol_density),
          "--atol, --atol-v, --atol-x and --atol-rho apply to adaptive stepping only (--rtol, or an adaptive-only "
          "integrator such as cvode-adams)");
  if (const IntegratorInfo* info = find_integrator(o.integrator)) {
    require(!adaptive || info->adaptive,
            fmt::format("integrator '{}' has no embedded error estimate: give --dt or --cfl", o.integrator));
    require(adaptive || info->fixed_step,
            fmt::format("integrator '{}' is adaptive only: give --rtol, not --dt or --cfl", o.integrator));
    require(s.controller < 0 || info->family != "CVODE",
            fmt::format("--controller chooses the ERKStep/ARKStep step controller; integrator '{}' has its own "
                        "(CVODE's): leave --controller out",
                        o.integrator));
  }
}

std::string resolved_config(const RunOptions& o, const std::string& scene, const ParameterSet& params,
                            const StepControl& step, double t_end, double output_every) {
  const auto q = [](const std::string& s) { return JsonObject::quote(s); };  // JSON escapes are TOML's
  std::string out = fmt::format(
      "# molsph {} ({}): the resolved configuration of this run. Repeat it with\n"
      "#   molsph run --config config.toml --output NEW_DIR\n# command line: {}\n\n",
      MOLSPH_VERSION, MOLSPH_GIT_COMMIT, escaped_line(o.command_line));
  for (const auto& p : params.all())
    out += p.kind == ParameterSet::Kind::choice ? fmt::format("{} = {}\n", p.key, q(p.value))
                                                : fmt::format("{} = {}\n", p.key, p.value);
  out += fmt::format("\n[run]\nscene = {}\nformulation = {}\nintegrator = {}\nkernel = {}\n"
                     "neighbours = {}\nskin = {}\nt_end = {}\noutput_every = {}\nthreads = {}\nmin_dt = {}\n"
                     "max_steps = {}\nvtk = {}\n",
                     q(scene), q(o.formulation), q(o.integrator), q(o.kernel), q(o.neighbour_search),
                     o.neighbour_skin, t_end, output_every, o.threads, step.min_dt, step.max_steps,
                     o.vtk ? "true" : "false");
  if (o.checkpoint_every) out += fmt::format("checkpoint_every = {}\n", *o.checkpoint_every);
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

// Numbers are written in their shortest round-trip form, so they read back bit for bit; "set"
// repeats, one per key.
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
      {"checkpoint_every", o.checkpoint_every ? num(*o.checkpoint_every) : ""}, {"command_line", o.command_line}};
  for (const auto& p : params.all()) out.emplace_back("set", p.key + "=" + p.value);
  return out;
}

RunOptions decode_options(const Checkpoint& c, const std::string& source) {
  RunOptions o;
  o.min_dt_given = true;
  const auto num = [&](const std::string& key, const std::string& v) {
    char* end = nullptr;
    const double x = std::strtod(v.c_str(), &end);
    if (v.empty() || *end != '\0' || !std::isfinite(x))
      throw InputError(fmt::format("checkpoint '{}' has a malformed {} '{}'", source, key, v));
    return x;
  };
  // An integer field: a whole number within long's range (a cast of 1e300 would be undefined).
  const auto integer = [&](const std::string& key, const std::string& v) {
    const double x = num(key, v);
    if (x != std::floor(x) || std::abs(x) > 9e15)
      throw InputError(fmt::format("checkpoint '{}' has a malformed {} '{}'", source, key, v));
    return static_cast<long>(x);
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
    else if (k == "controller") o.step.controller = static_cast<int>(integer(k, v));
    else if (k == "min_dt") o.step.min_dt = num(k, v);
    else if (k == "max_steps") o.step.max_steps = integer(k, v);
    else if (k == "t_end") o.t_end = num(k, v);
    else if (k == "output_every") o.output_every = num(k, v);
    else if (k == "threads") o.threads = static_cast<int>(std::clamp(integer(k, v), -1L, 1L << 20));
    else if (k == "vtk") o.vtk = v == "on";
    else if (k == "checkpoint_every") { if (!v.empty()) o.checkpoint_every = num(k, v); }
    else if (k == "command_line") o.command_line = v;
    else if (k == "set") o.assignments.push_back(v);
    else throw InputError(fmt::format("checkpoint '{}' has an unknown option '{}'", source, k));
  }
  if (mode == "fixed") o.step.mode = StepControl::Mode::fixed;
  else if (mode == "cfl") o.step.mode = StepControl::Mode::cfl;
  else if (mode == "adaptive") o.step.mode = StepControl::Mode::adaptive;
  else throw InputError(fmt::format("checkpoint '{}' has an unknown step mode '{}'", source, mode));
  // The resolved tolerances are stored in every mode; only adaptive runs read them.
  if (o.step.mode != StepControl::Mode::adaptive) o.atol_velocity = o.atol_position = o.atol_density = std::nullopt;
  return o;
}

void validate_checkpoint_fields(const Checkpoint& c, double t_end, double output_every, bool vtk,
                                const std::string& source) {
  const auto bad = [&](const std::string& what) {
    return InputError(fmt::format("checkpoint '{}' is corrupt: {}", source, what));
  };
  if (c.t_end != t_end) throw bad(fmt::format("t_end {} in its header, {} in its options", c.t_end, t_end));
  if (!(c.t >= 0.0 && c.t <= t_end)) throw bad(fmt::format("t = {} is not within [0, t_end = {}]", c.t, t_end));
  const auto output_time = [&](long k) { return std::min(t_end, static_cast<double>(k) * output_every); };
  long last = 0;  // the last output's index, as the driver's loop counts them (at most kMaxOutputs)
  while (output_time(last) < t_end) ++last;
  if (c.next_output < 1 || c.next_output > last + 1 || !(output_time(c.next_output - 1) <= c.t) ||
      !(c.t <= output_time(c.next_output)))
    throw bad(fmt::format("next output {} does not follow t = {}", c.next_output, c.t));
  const long rows = static_cast<long>(std::count(c.series.begin(), c.series.end(), '\n')) - 1;
  if (rows != c.next_output || !c.series.ends_with('\n'))
    throw bad(fmt::format("{} series rows for the {} outputs before next output {}", rows, c.next_output,
                          c.next_output));
  const IntegratorStats& st = c.integrator_state.stats;
  if (c.rhs_evaluations < 0 || c.neighbour_builds < 0 || st.steps < 0 || st.rhs_evaluations < 0 ||
      st.rejected_steps < 0)
    throw bad("a negative counter");
  if (!(std::isfinite(st.last_dt) && st.last_dt >= 0.0)) throw bad(fmt::format("last step {}", st.last_dt));
  if (!(std::isfinite(c.integration_seconds) && c.integration_seconds >= 0.0))
    throw bad(fmt::format("integration_seconds {}", c.integration_seconds));
  for (const double v : c.state)
    if (!std::isfinite(v)) throw bad("a non-finite value in the state");
  for (const auto& vec : c.integrator_state.vectors)
    for (const double v : vec)
      if (!std::isfinite(v)) throw bad("a non-finite value in the integrator's carried state");
  if (!vtk && !c.vtk_files.empty()) throw bad("VTK files listed for a run with --vtk off");
  if (static_cast<long>(c.vtk_files.size()) > c.next_output) throw bad("more VTK files than outputs");
  for (std::size_t k = 0; k < c.vtk_files.size(); ++k)
    if (c.vtk_files[k].second != fmt::format("vtk/particles_{:06d}.vtp", k) || !std::isfinite(c.vtk_files[k].first))
      throw bad(fmt::format("VTK file {} is '{}'", k, escaped_line(c.vtk_files[k].second)));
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


}  // namespace molsph
