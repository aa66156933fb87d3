#include "molsph/integrator/sundials_runge_kutta.hpp"

#include <arkode/arkode_arkstep.h>
#include <arkode/arkode_erkstep.h>

#include <cmath>
#include <cstring>
#include <utility>

#include <fmt/format.h>

#include "molsph/core/error.hpp"

// All ERKStep / ARKStep calls of molsph are in this file (a SUNDIALS 7 port touches only it).

namespace molsph {
namespace {

void check(int flag, const char* what) {
  if (flag < 0) throw std::runtime_error(fmt::format("SUNDIALS {} failed (flag {})", what, flag));
}

}  // namespace

bool erkstep_misreads_as_fsal(const ErkTableInfo& table) {
  ARKodeButcherTable b = load_erk_table(table);
  const int s = b->stages;
  bool last_row_is_b = true;
  for (int j = 0; j < s; ++j) last_row_is_b = last_row_is_b && b->A[s - 1][j] == b->b[j];
  const bool c_last_is_one = std::abs(b->c[s - 1] - 1.0) < 1e-12;
  ARKodeButcherTable_Free(b);
  return c_last_is_one && !last_row_is_b;
}

SundialsRungeKutta::SundialsRungeKutta(std::string name, ErkTableInfo table, Stepper stepper)
    : name_(std::move(name)), table_(std::move(table)), stepper_(stepper) {}

SundialsRungeKutta::~SundialsRungeKutta() {
  if (mem_) {
    if (stepper_ == Stepper::erkstep) ERKStepFree(&mem_);
    else ARKStepFree(&mem_);
  }
  if (butcher_) ARKodeButcherTable_Free(butcher_);
}

// The RHS contract of SUNDIALS: 0 on success, > 0 for a recoverable failure (the step is
// retried smaller), < 0 to abort. No exception may cross SUNDIALS' C frames.
int SundialsRungeKutta::rhs_trampoline(double t, N_Vector y, N_Vector ydot, void* user_data) {
  auto* self = static_cast<SundialsRungeKutta*>(user_data);
  try {
    self->system_->rhs(t, N_VGetArrayPointer_Serial(y), N_VGetArrayPointer_Serial(ydot));
    if (!self->last_ydot_.empty())
      std::memcpy(self->last_ydot_.data(), N_VGetArrayPointer_Serial(ydot), self->last_ydot_.size() * sizeof(double));
    return 0;
  } catch (const UnstableError& e) {
    self->last_rhs_error_ = e.what();
    return 1;
  } catch (...) {
    self->pending_ = std::current_exception();
    return -1;
  }
}

void SundialsRungeKutta::error_handler(int code, const char*, const char* function, char* msg, void* data) {
  static_cast<SundialsRungeKutta*>(data)->last_solver_message_ = fmt::format("{} ({}): {}", function, code, msg);
}

void SundialsRungeKutta::initialize(OdeSystem& system, double t0, N_Vector y0, const StepControl& control) {
  create(system, t0, y0, control);
  if (control.mode == StepControl::Mode::cfl) {
    last_ydot_.assign(static_cast<std::size_t>(system.size()), 0.0);
    system.rhs(t0, N_VGetArrayPointer_Serial(y0), last_ydot_.data());
    extra_evaluations_ = 1;
  }
}

void SundialsRungeKutta::resume(OdeSystem& system, double t0, N_Vector y0, const StepControl& control,
                                const IntegratorState& saved) {
  create(system, t0, y0, control);
  before_ = saved.stats;
  if (control.mode == StepControl::Mode::cfl) {
    if (saved.vectors.size() != 1 || static_cast<long>(saved.vectors[0].size()) != system.size())
      throw InputError(fmt::format("checkpoint of '{}' at a CFL step must carry the last derivative", name_));
    last_ydot_ = saved.vectors[0];
  }
  if (control.mode == StepControl::Mode::adaptive && saved.stats.last_dt > 0.0) {
    const bool erk = stepper_ == Stepper::erkstep;
    check(erk ? ERKStepSetInitStep(mem_, saved.stats.last_dt) : ARKStepSetInitStep(mem_, saved.stats.last_dt),
          "SetInitStep");
  }
}

IntegratorState SundialsRungeKutta::save_state() const {
  IntegratorState s{stats(), {}};
  if (control_.mode == StepControl::Mode::cfl) s.vectors.push_back(last_ydot_);
  return s;
}

void SundialsRungeKutta::create(OdeSystem& system, double t0, N_Vector y0, const StepControl& control) {
  system_ = &system;
  y_ = y0;
  t_ = t0;
  control_ = control;
  const bool adaptive = control.mode == StepControl::Mode::adaptive;
  if (adaptive && table_.embedded_order == 0)
    throw InputError(fmt::format("integrator '{}' has no embedded error estimate: give --dt or --cfl", name_));
  butcher_ = load_erk_table(table_);
  if (!butcher_) throw std::runtime_error("could not load Butcher table " + table_.name);
  const bool erk = stepper_ == Stepper::erkstep;
  SUNContext ctx = y0->sunctx;
  mem_ = erk ? ERKStepCreate(&rhs_trampoline, t0, y0, ctx) : ARKStepCreate(&rhs_trampoline, nullptr, t0, y0, ctx);
  if (!mem_) throw std::runtime_error("ERKStepCreate/ARKStepCreate failed");
  check(erk ? ERKStepSetUserData(mem_, this) : ARKStepSetUserData(mem_, this), "SetUserData");
  check(erk ? ERKStepSetErrHandlerFn(mem_, &error_handler, this) : ARKStepSetErrHandlerFn(mem_, &error_handler, this),
        "SetErrHandlerFn");
  check(erk ? ERKStepSetTable(mem_, butcher_)
            : ARKStepSetTables(mem_, table_.order, table_.embedded_order, nullptr, butcher_),
        "SetTable");
  check(erk ? ERKStepSetMaxNumSteps(mem_, -1) : ARKStepSetMaxNumSteps(mem_, -1), "SetMaxNumSteps");

  if (adaptive) {
    atol_ = SerialVector(system.size(), ctx);
    system.absolute_tolerances(control.atol_velocity, control.atol_position, control.atol_density, atol_.data());
    check(erk ? ERKStepSVtolerances(mem_, control.rtol, atol_) : ARKStepSVtolerances(mem_, control.rtol, atol_),
          "SVtolerances");
    if (control.max_dt > 0.0)
      check(erk ? ERKStepSetMaxStep(mem_, control.max_dt) : ARKStepSetMaxStep(mem_, control.max_dt), "SetMaxStep");
    if (control.initial_dt > 0.0)
      check(erk ? ERKStepSetInitStep(mem_, control.initial_dt) : ARKStepSetInitStep(mem_, control.initial_dt),
            "SetInitStep");
    if (control.controller >= 0)
      check(erk ? ERKStepSetAdaptivityMethod(mem_, control.controller, 1, 0, nullptr)
                : ARKStepSetAdaptivityMethod(mem_, control.controller, 1, 0, nullptr),
            "SetAdaptivityMethod");
  } else {
    // Unused at a fixed step, but SUNDIALS requires tolerances to be set.
    check(erk ? ERKStepSStolerances(mem_, 1e-6, 1e-6) : ARKStepSStolerances(mem_, 1e-6, 1e-6), "SStolerances");
  }
}

void SundialsRungeKutta::advance_to(double t_out) {
  const bool erk = stepper_ == Stepper::erkstep;
  check(erk ? ERKStepSetStopTime(mem_, t_out) : ARKStepSetStopTime(mem_, t_out), "SetStopTime");
  while (t_ < t_out) {
    if (control_.mode != StepControl::Mode::adaptive) {
      double dt = control_.mode == StepControl::Mode::fixed
                      ? control_.dt
                      : system_->stable_dt(N_VGetArrayPointer_Serial(y_), last_ydot_.data(), control_.cfl);
      if (!(dt > control_.min_dt) || !std::isfinite(dt))
        throw UnstableError(fmt::format("time step {:.3e} s at t = {:.6g} s collapsed below the floor {:.3e} s",
                                        dt, t_, control_.min_dt));
      if (t_ + dt * 1.01 >= t_out) dt = t_out - t_;
      check(erk ? ERKStepSetFixedStep(mem_, dt) : ARKStepSetFixedStep(mem_, dt), "SetFixedStep");
    }
    double t_reached = t_;
    const int flag = erk ? ERKStepEvolve(mem_, t_out, y_, &t_reached, ARK_ONE_STEP)
                         : ARKStepEvolve(mem_, t_out, y_, &t_reached, ARK_ONE_STEP);
    if (pending_) std::rethrow_exception(std::exchange(pending_, nullptr));
    if (flag < 0) {
      const std::string why = !last_rhs_error_.empty() ? last_rhs_error_ : last_solver_message_;
      throw UnstableError(fmt::format("{} failed at t = {:.6g} s ({}): {}", erk ? "ERKStep" : "ARKStep", t_,
                                      erk ? ERKStepGetReturnFlagName(flag) : ARKStepGetReturnFlagName(flag), why));
    }
    t_ = t_reached;
    accept_step(*system_, t_, N_VGetArrayPointer_Serial(y_), control_, t_out);
  }
  t_ = t_out;
}

IntegratorStats SundialsRungeKutta::stats() const {
  IntegratorStats s;
  if (!mem_) return s;
  long steps = 0, evals = 0, implicit_evals = 0, fails = 0;
  if (stepper_ == Stepper::erkstep) {
    ERKStepGetNumSteps(mem_, &steps);
    ERKStepGetNumRhsEvals(mem_, &evals);
    ERKStepGetNumErrTestFails(mem_, &fails);
    ERKStepGetLastStep(mem_, &s.last_dt);
  } else {
    ARKStepGetNumSteps(mem_, &steps);
    ARKStepGetNumRhsEvals(mem_, &evals, &implicit_evals);
    ARKStepGetNumErrTestFails(mem_, &fails);
    ARKStepGetLastStep(mem_, &s.last_dt);
  }
  s.steps = before_.steps + steps;
  s.rhs_evaluations = before_.rhs_evaluations + evals + extra_evaluations_;
  s.rejected_steps = before_.rejected_steps + fails;
  if (steps == 0) s.last_dt = before_.last_dt;
  return s;
}

}  // namespace molsph
