#include "molsph/integrator/sundials_runge_kutta.hpp"

#include <cmath>
#include <utility>

#include <fmt/format.h>

#include "molsph/core/error.hpp"

namespace molsph {

SundialsRungeKutta::SundialsRungeKutta(std::string name, ErkTableInfo table, Stepper stepper)
    : name_(std::move(name)), table_(std::move(table)), stepper_(stepper) {}

void SundialsRungeKutta::initialize(OdeSystem& system, double t0, SerialVector& y0, const StepControl& control) {
  create(system, t0, y0, control);
  if (control.mode == StepControl::Mode::cfl) {
    last_ydot_.assign(static_cast<std::size_t>(system.size()), 0.0);
    system.rhs(t0, y_, last_ydot_.data());
    extra_evaluations_ = 1;
    sundials_->copy_derivatives_to(last_ydot_);
  }
}

void SundialsRungeKutta::resume(OdeSystem& system, double t0, SerialVector& y0, const StepControl& control,
                                const IntegratorState& saved) {
  create(system, t0, y0, control);
  before_ = saved.stats;
  if (control.mode == StepControl::Mode::cfl) {
    if (saved.vectors.size() != 1 || static_cast<long>(saved.vectors[0].size()) != system.size())
      throw InputError(fmt::format("checkpoint of '{}' at a CFL step must carry the last derivative", name_));
    last_ydot_ = saved.vectors[0];
    sundials_->copy_derivatives_to(last_ydot_);
  }
  if (control.mode == StepControl::Mode::adaptive && saved.stats.last_dt > 0.0)
    sundials_->set_initial_step(saved.stats.last_dt);
}

IntegratorState SundialsRungeKutta::save_state() const {
  IntegratorState s{stats(), {}};
  if (control_.mode == StepControl::Mode::cfl) s.vectors.push_back(last_ydot_);
  return s;
}

void SundialsRungeKutta::create(OdeSystem& system, double t0, SerialVector& y0, const StepControl& control) {
  system_ = &system;
  y_ = y0.data();
  t_ = t0;
  control_ = control;
  if (control.mode == StepControl::Mode::adaptive && table_.embedded_order == 0)
    throw InputError(fmt::format("integrator '{}' has no embedded error estimate: give --dt or --cfl", name_));
  sundials_ = std::make_unique<SundialsStepper>(stepper_, system, t0, y0, &table_);
  sundials_->configure(control);
}

void SundialsRungeKutta::advance_to(double t_out) {
  sundials_->set_stop_time(t_out);
  while (t_ < t_out) {
    if (control_.mode != StepControl::Mode::adaptive) {
      double dt = control_.mode == StepControl::Mode::fixed ? control_.dt
                                                            : system_->stable_dt(y_, last_ydot_.data(), control_.cfl);
      if (!(dt > control_.min_dt) || !std::isfinite(dt))
        throw UnstableError(fmt::format("time step {:.3e} s at t = {:.6g} s collapsed below the floor {:.3e} s",
                                        dt, t_, control_.min_dt));
      if (t_ + dt * 1.01 >= t_out) dt = t_out - t_;
      sundials_->set_fixed_step(dt);
    }
    t_ = sundials_->step(t_, t_out);
    accept_step(*system_, t_, y_, control_, t_out);
  }
  t_ = t_out;
}

IntegratorStats SundialsRungeKutta::stats() const {
  if (!sundials_) return {};
  IntegratorStats s = sundials_->counters();
  if (s.steps == 0) s.last_dt = before_.last_dt;
  s.steps += before_.steps;
  s.rhs_evaluations += before_.rhs_evaluations + extra_evaluations_;
  s.rejected_steps += before_.rejected_steps;
  return s;
}

}  // namespace molsph
