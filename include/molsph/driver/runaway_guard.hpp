// The runaway guard: ends a run that has blown up instead of letting it compute noise for hours.
// After every accepted step it checks two criteria (keys declared below, `--set KEY=VALUE`):
//
//   energy  E(t) - E(0) > energy_growth_limit * S, with E the scene's total energy
//           (SceneDiagnostics: kinetic + internal for the drop, + potential + wall for the dam
//           breaks; the stored part, internal and wall, is re-read every kStoredEnergyEvery
//           steps, at outputs, and before the criterion fails, the kinetic and potential part
//           after every step) and S the scene's scale (the drop's initial total energy, the dam
//           breaks' initial potential energy). A barotropic SPH discretisation with artificial
//           viscosity conserves or dissipates E up to the time-integration error, so a growth of
//           half the scale is an instability, never physics;
//   crawl   an accepted step below step_crawl_fraction times the running median of the run's
//           accepted steps (after kWarmupSteps of them; a step shortened to end on an output time
//           counts for neither). A step that keeps shrinking without reaching the step floor is
//           the other face of a blow-up: the CFL rule and the error controllers follow the
//           growing speeds and accelerations.
//
// Either ends the run with `status: unstable` (exit 1) and a message naming the criterion, the
// time, the value and the fastest particle; the outputs up to the last output time are kept, as
// for every unstable run. The guard's running state (the step histogram, the largest rise) goes
// into checkpoints, so a resumed run decides exactly as an uninterrupted one.
#pragma once

#include <string>
#include <vector>

#include "molsph/core/state_layout.hpp"
#include "molsph/diagnostics/log_binned_median.hpp"
#include "molsph/integrator/integrator.hpp"
#include "molsph/core/parameter_set.hpp"
#include "molsph/scene/scene.hpp"

namespace molsph {

struct RunawayLimits {
  bool enabled = true;
  double energy_growth_limit = 0.5;  // fraction of the scene's EnergyScale
  double step_crawl_fraction = 1e-3; // of the running median step; 0 = off
};

/// Declares runaway_guard, energy_growth_limit and step_crawl_fraction.
void declare_runaway_parameters(ParameterSet& p);
RunawayLimits runaway_limits(const ParameterSet& p);

/// Instantiated for 2-D and 3-D (src/driver/runaway_guard.cpp).
template <int Dim>
class RunawayGuard {
 public:
  static constexpr long kWarmupSteps = 20;
  // Reading the stored energy every step cost 5-9 % of a dam-break step (a pow() a particle,
  // the wall grid walked as for the wall force; perf, 5000 particles); every 8th step it is
  // about 1 %, and a blow-up shows in the kinetic energy first.
  static constexpr long kStoredEnergyEvery = 8;

  /// `diagnostics` measures the energy; `y0` is the initial state (t = 0, also for a resumed run:
  /// E(0) and the scale come from the scene's initial state, so a resume needs no record of them).
  RunawayGuard(RunawayLimits limits, const SceneDiagnostics<Dim>& diagnostics, const ConstStateView<Dim>& y0);

  /// After an accepted step; throws UnstableError (particle: the fastest one) when a criterion
  /// is met. Costs one O(N) energy sum and a scan of the step histogram.
  void check(const AcceptedStep& step, const ConstStateView<Dim>& y);

  [[nodiscard]] const RunawayLimits& limits() const { return limits_; }
  [[nodiscard]] double initial_energy() const { return e0_; }
  [[nodiscard]] const EnergyScale& scale() const { return scale_; }
  /// Largest (E(t) - E(0)) / S over the accepted steps so far (NaN when the guard is off).
  [[nodiscard]] double largest_energy_rise() const { return max_rise_; }
  /// Smallest step / running median over the steps the crawl criterion judged (NaN before any).
  [[nodiscard]] double smallest_step_ratio() const { return min_ratio_; }

  /// [largest rise, smallest ratio, last stored energy, step histogram...] for a checkpoint.
  [[nodiscard]] std::vector<double> running_state() const;
  /// Takes what running_state() gave; throws InputError naming `source` if it cannot be one.
  void restore_running_state(const std::vector<double>& state, const std::string& source);

 private:
  [[noreturn]] void fail(const std::string& what, const ConstStateView<Dim>& y) const;

  RunawayLimits limits_;
  const SceneDiagnostics<Dim>* diagnostics_;
  double e0_ = 0.0;
  EnergyScale scale_;
  double max_rise_, min_ratio_;
  double stored_energy_ = 0.0;  // as last read
  LogBinnedMedian steps_;
};

}  // namespace molsph
