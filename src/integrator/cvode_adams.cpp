#include "molsph/integrator/cvode_adams.hpp"

#include <cvode/cvode.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include <utility>

#include <fmt/format.h>

#include "molsph/core/error.hpp"

// All CVODE calls of molsph are in this file.

namespace molsph {
namespace {
void check(int flag, const char* what) {
  if (flag < 0) throw std::runtime_error(fmt::format("CVODE {} failed (flag {})", what, flag));
}
}  // namespace

CvodeAdams::~CvodeAdams() {
  if (mem_) CVodeFree(&mem_);
  if (nls_) SUNNonlinSolFree(nls_);
}

int CvodeAdams::rhs_trampoline(double t, N_Vector y, N_Vector ydot, void* user_data) {
  auto* self = static_cast<CvodeAdams*>(user_data);
  try {
    self->system_->rhs(t, N_VGetArrayPointer_Serial(y), N_VGetArrayPointer_Serial(ydot));
    return 0;
  } catch (const UnstableError& e) {
    self->last_rhs_error_ = e.what();
    return 1;  // recoverable: CVODE retries with a smaller step
  } catch (...) {
    self->pending_ = std::current_exception();
    return -1;
  }
}

void CvodeAdams::error_handler(int code, const char*, const char* function, char* msg, void* data) {
  static_cast<CvodeAdams*>(data)->last_solver_message_ = fmt::format("{} ({}): {}", function, code, msg);
}

void CvodeAdams::initialize(OdeSystem& system, double t0, N_Vector y0, const StepControl& control) {
  if (control.mode != StepControl::Mode::adaptive)
    throw InputError("integrator 'cvode-adams' is adaptive only: give --rtol (and optionally --atol), not --dt or --cfl");
  system_ = &system;
  y_ = y0;
  t_ = t0;
  control_ = control;
  SUNContext ctx = y0->sunctx;
  mem_ = CVodeCreate(CV_ADAMS, ctx);
  if (!mem_) throw std::runtime_error("CVodeCreate failed");
  check(CVodeInit(mem_, &rhs_trampoline, t0, y0), "CVodeInit");
  check(CVodeSetUserData(mem_, this), "CVodeSetUserData");
  check(CVodeSetErrHandlerFn(mem_, &error_handler, this), "CVodeSetErrHandlerFn");
  atol_ = SerialVector(system.size(), ctx);
  system.absolute_tolerances(control.atol_velocity, control.atol_position, control.atol_density, atol_.data());
  check(CVodeSVtolerances(mem_, control.rtol, atol_), "CVodeSVtolerances");
  nls_ = SUNNonlinSol_FixedPoint(y0, 0, ctx);
  if (!nls_) throw std::runtime_error("SUNNonlinSol_FixedPoint failed");
  check(CVodeSetNonlinearSolver(mem_, nls_), "CVodeSetNonlinearSolver");
  check(CVodeSetMaxNumSteps(mem_, -1), "CVodeSetMaxNumSteps");
  if (control.max_dt > 0.0) check(CVodeSetMaxStep(mem_, control.max_dt), "CVodeSetMaxStep");
  if (control.initial_dt > 0.0) check(CVodeSetInitStep(mem_, control.initial_dt), "CVodeSetInitStep");
}

void CvodeAdams::resume(OdeSystem& system, double t0, N_Vector y0, const StepControl& control,
                        const IntegratorState& saved) {
  initialize(system, t0, y0, control);
  before_ = saved.stats;
  if (saved.stats.last_dt > 0.0) check(CVodeSetInitStep(mem_, saved.stats.last_dt), "CVodeSetInitStep");
}

void CvodeAdams::advance_to(double t_out) {
  check(CVodeSetStopTime(mem_, t_out), "CVodeSetStopTime");
  while (t_ < t_out) {
    double t_reached = t_;
    const int flag = CVode(mem_, t_out, y_, &t_reached, CV_ONE_STEP);
    if (pending_) std::rethrow_exception(std::exchange(pending_, nullptr));
    if (flag < 0) {
      const std::string why = !last_rhs_error_.empty() ? last_rhs_error_ : last_solver_message_;
      throw UnstableError(fmt::format("CVODE failed at t = {:.6g} s ({}): {}", t_, CVodeGetReturnFlagName(flag), why));
    }
    t_ = t_reached;
    accept_step(*system_, t_, N_VGetArrayPointer_Serial(y_), control_, t_out);
  }
  t_ = t_out;
}

IntegratorStats CvodeAdams::stats() const {
  IntegratorStats s;
  if (!mem_) return s;
  long steps = 0, evals = 0, err_fails = 0, conv_fails = 0;
  CVodeGetNumSteps(mem_, &steps);
  CVodeGetNumRhsEvals(mem_, &evals);
  CVodeGetNumErrTestFails(mem_, &err_fails);
  CVodeGetNumNonlinSolvConvFails(mem_, &conv_fails);
  CVodeGetLastStep(mem_, &s.last_dt);
  s.steps = before_.steps + steps;
  s.rhs_evaluations = before_.rhs_evaluations + evals;
  s.rejected_steps = before_.rejected_steps + err_fails + conv_fails;
  if (steps == 0) s.last_dt = before_.last_dt;
  return s;
}

}  // namespace molsph
