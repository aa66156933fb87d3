#include "molsph/integrator/integrator.hpp"

#include <fmt/format.h>

#include "molsph/core/error.hpp"

namespace molsph {

void Integrator::accept_step(const OdeSystem& system, double t, const double* y, const StepControl& control,
                             double t_out) const {
  system.check_state(t, y);
  const IntegratorStats s = stats();
  if (control.mode == StepControl::Mode::adaptive && t < t_out && s.last_dt < control.min_dt)
    throw UnstableError(fmt::format("adaptive step {:.3e} s at t = {:.6g} s collapsed below the floor {:.3e} s",
                                    s.last_dt, t, control.min_dt));
  if (s.steps > control.max_steps)
    throw UnstableError(fmt::format("more than {} steps before t = {:.6g} s", control.max_steps, t_out));
  if (observer_) observer_(AcceptedStep{t, y, s, t >= t_out});
}

}  // namespace molsph
