#include "molsph/integrator/cvode_adams.hpp"

#include "molsph/core/error.hpp"

namespace molsph {

void CvodeAdams::initialize(OdeSystem& system, double t0, SerialVector& y0, const StepControl& control) {
  if (control.mode != StepControl::Mode::adaptive)
    throw InputError("integrator 'cvode-adams' is adaptive only: give --rtol (and optionally --atol), not --dt or --cfl");
  system_ = &system;
  y_ = y0.data();
  t_ = t0;
  control_ = control;
  sundials_ = std::make_unique<SundialsStepper>(SundialsStepper::Method::cvode_adams, system, t0, y0, nullptr);
  sundials_->configure(control);
}

void CvodeAdams::resume(OdeSystem& system, double t0, SerialVector& y0, const StepControl& control,
                        const IntegratorState& saved) {
  initialize(system, t0, y0, control);
  before_ = saved.stats;
  if (saved.stats.last_dt > 0.0) sundials_->set_initial_step(saved.stats.last_dt);
}

void CvodeAdams::advance_to(double t_out) {
  sundials_->set_stop_time(t_out);
  while (t_ < t_out) {
    t_ = sundials_->step(t_, t_out);
    accept_step(*system_, t_, y_, control_, t_out);
  }
  t_ = t_out;
}

IntegratorStats CvodeAdams::stats() const {
  if (!sundials_) return {};
  IntegratorStats s = sundials_->counters();
  if (s.steps == 0) s.last_dt = before_.last_dt;
  s.steps += before_.steps;
  s.rhs_evaluations += before_.rhs_evaluations;
  s.rejected_steps += before_.rejected_steps;
  return s;
}

}  // namespace molsph
