#include "molsph/integrator/integrator.hpp"

#include <fmt/format.h>

#include "molsph/core/error.hpp"

namespace molsph {

void Integrator::accept_step(const OdeSystem& system, double t, const double* y, const StepControl& control,
                             double t_out) const {
  system.check_state(t, y);
  const IntegratorStats s = stats();
  // The floor guards against a step that collapses once the stepper has found its scale. It is
  // armed by the first step at or above it, or after kFloorGrace steps: SUNDIALS' first-step
  // estimate at a tight tolerance (rtol 1e-8 .. 1e-12) starts below the floor and takes some
  // steps to grow past it, which is no collapse.
  if (s.last_dt >= control.min_dt || s.steps > kFloorGrace) floor_armed_ = true;
  if (control.mode == StepControl::Mode::adaptive && t < t_out && s.last_dt < control.min_dt && floor_armed_)
    throw UnstableError(fmt::format("adaptive step {:.3e} s at t = {:.6g} s collapsed below the floor {:.3e} s",
                                    s.last_dt, t, control.min_dt));
  // At the limit with t_out still ahead: stop here, so that `steps` says exactly the limit.
  if (s.steps >= control.max_steps && t < t_out)
    throw UnstableError(fmt::format("the step limit {} was reached at t = {:.6g} s, before t = {:.6g} s",
                                    control.max_steps, t, t_out));
  if (observer_) observer_(AcceptedStep{t, y, s, t >= t_out});
}

}  // namespace molsph
