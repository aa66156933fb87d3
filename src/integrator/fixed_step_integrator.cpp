#include "molsph/integrator/fixed_step_integrator.hpp"

#include <cmath>

#include <fmt/format.h>

#include "molsph/core/error.hpp"
#include "molsph/core/sundials_handles.hpp"

namespace molsph {

void FixedStepIntegrator::bind(OdeSystem& system, double t0, SerialVector& y0, const StepControl& control) {
  if (control.mode == StepControl::Mode::adaptive)
    throw InputError(fmt::format("integrator '{}' has no error estimate: give --dt or --cfl, not --rtol", name()));
  system_ = &system;
  y_ = y0.data();
  n_ = system.size();
  kinematics_ = system.kinematics();
  t_ = t0;
  control_ = control;
}

void FixedStepIntegrator::initialize(OdeSystem& system, double t0, SerialVector& y0,
                                     const StepControl& control) {
  bind(system, t0, y0, control);
  stats_ = {};
  setup();
}

void FixedStepIntegrator::resume(OdeSystem& system, double t0, SerialVector& y0, const StepControl& control,
                                 const IntegratorState& saved) {
  bind(system, t0, y0, control);
  stats_ = saved.stats;
  restore(saved.vectors);
}

void FixedStepIntegrator::advance_to(double t_out) {
  while (t_ < t_out) {
    double dt = control_.mode == StepControl::Mode::fixed
                    ? control_.dt
                    : system_->stable_dt(y_, derivative_for_step_rule(), control_.cfl);
    if (!(dt > control_.min_dt) || !std::isfinite(dt))
      throw UnstableError(fmt::format("time step {:.3e} s at t = {:.6g} s collapsed below the floor {:.3e} s",
                                      dt, t_, control_.min_dt));
    // Land exactly on t_out; also absorb a last sliver shorter than a hundredth of a step.
    const bool last = t_ + dt * 1.01 >= t_out;
    if (last) dt = t_out - t_;
    step(dt);
    t_ = last ? t_out : t_ + dt;
    ++stats_.steps;
    stats_.last_dt = dt;
    accept_step(*system_, t_, y_, control_, t_out);
  }
}

}  // namespace molsph
