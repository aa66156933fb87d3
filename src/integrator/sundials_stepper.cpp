#include "molsph/integrator/sundials_stepper.hpp"

#include <arkode/arkode_arkstep.h>
#include <arkode/arkode_erkstep.h>
#include <cvode/cvode.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <utility>

#include <fmt/format.h>

#include "molsph/core/error.hpp"

// Every ERKStep / ARKStep / CVODE call of molsph is in this file. SUNDIALS 6.4 user guides:
// ARKODE "Using the ERKStep time-stepping module" and "Using the ARKStep time-stepping module"
// (ARKStep with fi = nullptr is explicit), CVODE "Using CVODE for C applications".

namespace molsph {

template <class... A>
int SundialsStepper::dispatch(int (*erk)(void*, A...), int (*ark)(void*, A...),
                              std::type_identity_t<int (*)(void*, A...)> cvode,
                              std::type_identity_t<A>... args) const {
  switch (method_) {
    case Method::erkstep: return erk(mem_, args...);
    case Method::arkstep: return ark(mem_, args...);
    case Method::cvode_adams:
      if (!cvode) throw std::logic_error("SundialsStepper: CVODE has no such setting");
      return cvode(mem_, args...);
  }
  return -1;
}

SundialsStepper::SundialsStepper(Method method, OdeSystem& system, double t0, SerialVector& y0,
                                 const ErkTableInfo* table)
    : method_(method), system_(&system), y_(y0) {
  try {
    SUNContext ctx = y_->sunctx;
    if (method_ == Method::cvode_adams) {
      mem_ = CVodeCreate(CV_ADAMS, ctx);
      if (!mem_) throw std::runtime_error("CVodeCreate failed");
      check(CVodeInit(mem_, &rhs_trampoline, t0, y0), "Init");
    } else {
      if (!table) throw std::logic_error("SundialsStepper: ERKStep and ARKStep need a Butcher table");
      butcher_ = load_erk_table(*table);
      if (!butcher_) throw std::runtime_error("could not load Butcher table " + table->name);
      mem_ = method_ == Method::erkstep ? ERKStepCreate(&rhs_trampoline, t0, y0, ctx)
                                        : ARKStepCreate(&rhs_trampoline, nullptr, t0, y0, ctx);
      if (!mem_) throw std::runtime_error("ERKStepCreate/ARKStepCreate failed");
    }
    check(dispatch(ERKStepSetUserData, ARKStepSetUserData, CVodeSetUserData, this), "SetUserData");
    check(dispatch(ERKStepSetErrHandlerFn, ARKStepSetErrHandlerFn, CVodeSetErrHandlerFn, &error_handler, this),
          "SetErrHandlerFn");
    if (method_ == Method::erkstep) check(ERKStepSetTable(mem_, butcher_), "SetTable");
    if (method_ == Method::arkstep)
      check(ARKStepSetTables(mem_, table->order, table->embedded_order, nullptr, butcher_), "SetTable");
    if (method_ == Method::cvode_adams) {
      // Adams-Moulton is non-stiff: fixed-point (functional) iteration, no linear solver
      // (CVODE guide, "Nonlinear solver interface"; SUNNonlinSol_FixedPoint with no acceleration).
      nls_ = SUNNonlinSol_FixedPoint(y0, 0, ctx);
      if (!nls_) throw std::runtime_error("SUNNonlinSol_FixedPoint failed");
      check(CVodeSetNonlinearSolver(mem_, nls_), "SetNonlinearSolver");
    }
    // mxsteps < 0 disables SUNDIALS' per-call step limit: molsph counts steps itself.
    check(dispatch(ERKStepSetMaxNumSteps, ARKStepSetMaxNumSteps, CVodeSetMaxNumSteps, -1L), "SetMaxNumSteps");
  } catch (...) {  // the destructor does not run for a half-built stepper
    release();
    throw;
  }
}

SundialsStepper::~SundialsStepper() { release(); }

void SundialsStepper::release() noexcept {
  if (mem_) {
    switch (method_) {
      case Method::erkstep: ERKStepFree(&mem_); break;
      case Method::arkstep: ARKStepFree(&mem_); break;
      case Method::cvode_adams: CVodeFree(&mem_); break;
    }
  }
  if (nls_) SUNNonlinSolFree(nls_);
  if (butcher_) ARKodeButcherTable_Free(butcher_);
  mem_ = nullptr;
  nls_ = nullptr;
  butcher_ = nullptr;
}

const char* SundialsStepper::label() const {
  switch (method_) {
    case Method::erkstep: return "ERKStep";
    case Method::arkstep: return "ARKStep";
    case Method::cvode_adams: return "CVODE";
  }
  return "SUNDIALS";
}

void SundialsStepper::check(int flag, const char* what) const {
  if (flag >= 0) return;
  if (method_ == Method::cvode_adams)
    throw std::runtime_error(fmt::format("CVODE CVode{} failed (flag {})", what, flag));
  throw std::runtime_error(fmt::format("SUNDIALS {} failed (flag {})", what, flag));
}

int SundialsStepper::rhs_trampoline(double t, N_Vector y, N_Vector ydot, void* user_data) {
  auto* self = static_cast<SundialsStepper*>(user_data);
  // No exception may cross SUNDIALS' C frames: an UnstableError (an invalid trial state) is
  // recoverable, the stepper retries smaller; anything else aborts and is rethrown by step().
  try {
    self->system_->rhs(t, N_VGetArrayPointer_Serial(y), N_VGetArrayPointer_Serial(ydot));
    if (!self->derivative_copy_.empty())
      std::memcpy(self->derivative_copy_.data(), N_VGetArrayPointer_Serial(ydot),
                  self->derivative_copy_.size() * sizeof(double));
    return 0;
  } catch (const UnstableError& e) {
    self->last_rhs_error_ = e.what();
    return 1;
  } catch (...) {
    self->pending_ = std::current_exception();
    return -1;
  }
}

void SundialsStepper::error_handler(int code, const char*, const char* function, char* msg, void* data) {
  static_cast<SundialsStepper*>(data)->last_solver_message_ = fmt::format("{} ({}): {}", function, code, msg);
}

void SundialsStepper::configure(const StepControl& control) {
  if (control.mode != StepControl::Mode::adaptive) {
    check(dispatch(ERKStepSStolerances, ARKStepSStolerances, CVodeSStolerances, 1e-6, 1e-6), "SStolerances");
    return;
  }
  atol_ = SerialVector(system_->size(), y_->sunctx);
  system_->absolute_tolerances(control.atol_velocity, control.atol_position, control.atol_density, atol_.data());
  check(dispatch(ERKStepSVtolerances, ARKStepSVtolerances, CVodeSVtolerances, control.rtol, atol_.get()),
        "SVtolerances");
  if (control.max_dt > 0.0)
    check(dispatch(ERKStepSetMaxStep, ARKStepSetMaxStep, CVodeSetMaxStep, control.max_dt), "SetMaxStep");
  if (control.initial_dt > 0.0) set_initial_step(control.initial_dt);
  // ARKODE's adaptivity methods 0-5 (guide, "Time step adaptivity"); CVODE has its own.
  if (control.controller >= 0 && method_ != Method::cvode_adams)
    check(dispatch(ERKStepSetAdaptivityMethod, ARKStepSetAdaptivityMethod, nullptr, control.controller, 1, 0,
                   nullptr),
          "SetAdaptivityMethod");
}

void SundialsStepper::set_initial_step(double dt) {
  check(dispatch(ERKStepSetInitStep, ARKStepSetInitStep, CVodeSetInitStep, dt), "SetInitStep");
}

void SundialsStepper::set_stop_time(double t_stop) {
  check(dispatch(ERKStepSetStopTime, ARKStepSetStopTime, CVodeSetStopTime, t_stop), "SetStopTime");
}

void SundialsStepper::set_fixed_step(double dt) {
  check(dispatch(ERKStepSetFixedStep, ARKStepSetFixedStep, nullptr, dt), "SetFixedStep");
}

double SundialsStepper::step(double t_now, double t_out) {
  double t_reached = t_now;
  int flag = 0;
  switch (method_) {
    case Method::erkstep: flag = ERKStepEvolve(mem_, t_out, y_, &t_reached, ARK_ONE_STEP); break;
    case Method::arkstep: flag = ARKStepEvolve(mem_, t_out, y_, &t_reached, ARK_ONE_STEP); break;
    case Method::cvode_adams: flag = CVode(mem_, t_out, y_, &t_reached, CV_ONE_STEP); break;
  }
  if (pending_) std::rethrow_exception(std::exchange(pending_, nullptr));
  if (flag < 0) {
    char* raw = method_ == Method::erkstep   ? ERKStepGetReturnFlagName(flag)
                : method_ == Method::arkstep ? ARKStepGetReturnFlagName(flag)
                                             : CVodeGetReturnFlagName(flag);
    const std::string flag_name = raw ? raw : "?";
    std::free(raw);  // SUNDIALS allocates the name with malloc
    const std::string why = !last_rhs_error_.empty() ? last_rhs_error_ : last_solver_message_;
    throw UnstableError(fmt::format("{} failed at t = {:.6g} s ({}): {}", label(), t_now, flag_name, why));
  }
  return t_reached;
}

IntegratorStats SundialsStepper::counters() const {
  IntegratorStats s;
  long steps = 0, evals = 0, implicit_evals = 0, err_fails = 0, conv_fails = 0;
  switch (method_) {
    case Method::erkstep: ERKStepGetNumRhsEvals(mem_, &evals); break;
    case Method::arkstep: ARKStepGetNumRhsEvals(mem_, &evals, &implicit_evals); break;
    case Method::cvode_adams:
      CVodeGetNumRhsEvals(mem_, &evals);
      CVodeGetNumNonlinSolvConvFails(mem_, &conv_fails);
      break;
  }
  dispatch(ERKStepGetNumSteps, ARKStepGetNumSteps, CVodeGetNumSteps, &steps);
  dispatch(ERKStepGetNumErrTestFails, ARKStepGetNumErrTestFails, CVodeGetNumErrTestFails, &err_fails);
  dispatch(ERKStepGetLastStep, ARKStepGetLastStep, CVodeGetLastStep, &s.last_dt);
  s.steps = steps;
  s.rhs_evaluations = evals;
  s.rejected_steps = err_fails + conv_fails;
  return s;
}

bool erkstep_misreads_as_fsal(const ErkTableInfo& table) {
  ARKodeButcherTable b = load_erk_table(table);
  const int s = b->stages;
  bool last_row_is_b = true;
  for (int j = 0; j < s; ++j) last_row_is_b = last_row_is_b && b->A[s - 1][j] == b->b[j];
  const bool c_last_is_one = std::abs(b->c[s - 1] - 1.0) < 1e-12;
  ARKodeButcherTable_Free(b);
  return c_last_is_one && !last_row_is_b;
}

}  // namespace molsph
