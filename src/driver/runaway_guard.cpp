#include "molsph/driver/runaway_guard.hpp"

#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "molsph/core/error.hpp"

namespace molsph {

void declare_runaway_parameters(ParameterSet& p) {
  p.declare_choice("runaway_guard", "on", {"on", "off"},
                   "end a blown-up run as unstable (energy growth or a crawling step, see energy_growth_limit and "
                   "step_crawl_fraction), checked after every accepted step");
  p.declare_real("energy_growth_limit", 0.5, 1e-6, 1e6,
                 "largest rise of the total energy above its initial value, as a fraction of the scene's energy "
                 "scale (drop: initial total energy; dam breaks: initial potential energy)");
  p.declare_real("step_crawl_fraction", 1e-3, 0.0, 0.5,
                 "an accepted step below this fraction of the running median step ends the run (after 20 steps; "
                 "steps shortened to an output time not counted); 0 = off");
}

RunawayLimits runaway_limits(const ParameterSet& p) {
  return {p.choice("runaway_guard") == "on", p.real("energy_growth_limit"), p.real("step_crawl_fraction")};
}

template <int Dim>
RunawayGuard<Dim>::RunawayGuard(RunawayLimits limits, const SceneDiagnostics<Dim>& diagnostics,
                                const ConstStateView<Dim>& y0)
    : limits_(limits),
      diagnostics_(&diagnostics),
      max_rise_(std::nan("")),
      min_ratio_(std::nan("")) {
  if (!limits_.enabled) return;
  stored_energy_ = diagnostics.stored_energy(y0);
  e0_ = diagnostics.mechanical_energy(y0) + stored_energy_;
  scale_ = diagnostics.energy_scale(y0);
  if (!(std::isfinite(e0_) && scale_.value > 0.0 && std::isfinite(scale_.value)))
    throw InputError(fmt::format("the runaway guard needs a finite initial energy and a positive energy scale "
                                 "(got E(0) = {:.6g} J and {} = {:.6g} J); set runaway_guard=off for this case",
                                 e0_, scale_.name, scale_.value));
}

template <int Dim>
void RunawayGuard<Dim>::fail(const std::string& what, const ConstStateView<Dim>& y) const {
  long fastest = -1;
  double v2 = -1.0;
  for (long i = 0; i < y.particles(); ++i)
    if (const double s = y.v.col(i).squaredNorm(); s > v2) {
      v2 = s;
      fastest = i;
    }
  throw UnstableError(fmt::format("{}; fastest particle {} at {:.4g} m/s", what, fastest, std::sqrt(v2)), fastest);
}

template <int Dim>
void RunawayGuard<Dim>::check(const AcceptedStep& step, const ConstStateView<Dim>& y) {
  if (!limits_.enabled) return;
  if (step.stats.steps % kStoredEnergyEvery == 0 || step.ends_on_output)
    stored_energy_ = diagnostics_->stored_energy(y);
  const double mechanical = diagnostics_->mechanical_energy(y);
  double e = mechanical + stored_energy_;
  double rise = (e - e0_) / scale_.value;
  if (!(rise <= limits_.energy_growth_limit)) {  // judged on the current stored energy only
    stored_energy_ = diagnostics_->stored_energy(y);
    e = mechanical + stored_energy_;
    rise = (e - e0_) / scale_.value;
  }
  if (!(rise <= max_rise_)) max_rise_ = rise;  // also takes the first value over NaN
  if (!(rise <= limits_.energy_growth_limit))
    fail(fmt::format("runaway energy: at t = {:.6g} s the total energy is {:.6g} J against {:.6g} J at t = 0, a "
                     "rise of {:.3g} x {} ({:.6g} J), above energy_growth_limit = {:g}",
                     step.t, e, e0_, rise, scale_.name, scale_.value, limits_.energy_growth_limit),
         y);

  if (step.ends_on_output || !(limits_.step_crawl_fraction > 0.0)) return;
  const double dt = step.stats.last_dt;
  if (steps_.count() >= kWarmupSteps) {
    const double median = steps_.median();
    const double ratio = dt / median;
    if (!(ratio >= min_ratio_)) min_ratio_ = ratio;
    if (ratio < limits_.step_crawl_fraction)
      fail(fmt::format("crawling step: the step accepted at t = {:.6g} s is {:.3e} s, {:.3g} of the median {:.3e} s "
                       "of the run's {} steps before it, below step_crawl_fraction = {:g}",
                       step.t, dt, ratio, median, steps_.count(), limits_.step_crawl_fraction),
           y);
  }
  steps_.add(dt);
}

template <int Dim>
std::vector<double> RunawayGuard<Dim>::running_state() const {
  std::vector<double> s = {max_rise_, min_ratio_, stored_energy_};
  const auto h = steps_.state();
  s.insert(s.end(), h.begin(), h.end());
  return s;
}

template <int Dim>
void RunawayGuard<Dim>::restore_running_state(const std::vector<double>& s, const std::string& source) {
  if (s.size() < 3 || !steps_.restore(std::vector<double>(s.begin() + 3, s.end())))
    throw InputError(fmt::format("checkpoint '{}' carries a malformed runaway-guard state ({} values)", source,
                                 s.size()));
  max_rise_ = s[0];
  min_ratio_ = s[1];
  stored_energy_ = s[2];
}

template class RunawayGuard<2>;
template class RunawayGuard<3>;

}  // namespace molsph
