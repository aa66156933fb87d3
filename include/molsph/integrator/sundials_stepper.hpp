// The one adapter between molsph and SUNDIALS' time steppers: ERKStep, ARKStep in explicit
// mode, and CVODE's Adams-Moulton method. It is the only code that knows which of the three
// runs (every ERKStep* / ARKStep* / CVode* call is in sundials_stepper.cpp), so the integrator
// classes (sundials_runge_kutta, cvode_adams) read as methods and a SUNDIALS 7 port - where the
// three APIs merge into ARKodeSet* / ARKodeEvolve - touches this file pair alone.
//
// It owns the SUNDIALS memory, the Butcher table and CVODE's nonlinear solver, evaluates the
// system through a single RHS trampoline that keeps C++ exceptions out of SUNDIALS' C frames,
// and turns a failed step into an UnstableError naming the stepper, SUNDIALS' flag and why.
#pragma once

#include <exception>
#include <span>
#include <string>
#include <type_traits>

#include "molsph/core/ode_system.hpp"
#include "molsph/core/sundials_handles.hpp"
#include "molsph/integrator/erk_tables.hpp"
#include "molsph/integrator/integrator.hpp"

struct _generic_SUNNonlinearSolver;

namespace molsph {

class SundialsStepper {
 public:
  enum class Method { erkstep, arkstep, cvode_adams };

  /// A stepper of `method` for `system` from y0 at t0, advancing y0 in place. ERKStep and
  /// ARKStep run `table` (required for them, ignored by CVODE). No evaluation is made here.
  SundialsStepper(Method method, OdeSystem& system, double t0, SerialVector& y0, const ErkTableInfo* table);
  ~SundialsStepper();
  SundialsStepper(const SundialsStepper&) = delete;  // SUNDIALS holds `this` as its user data
  SundialsStepper& operator=(const SundialsStepper&) = delete;

  [[nodiscard]] Method method() const { return method_; }
  /// "ERKStep", "ARKStep" or "CVODE", as the messages name the stepper.
  [[nodiscard]] const char* label() const;

  /// Adaptive control: rtol with the system's per-block atol, max_dt, initial_dt and the step
  /// controller (ERKStep/ARKStep only). At a fixed or CFL step only placeholder tolerances,
  /// which SUNDIALS requires even though it never uses them then.
  void configure(const StepControl& control);
  void set_initial_step(double dt);
  /// Steps never pass t_stop (SUNDIALS' stop time): output times are hit exactly.
  void set_stop_time(double t_stop);
  /// The size of the next steps at a fixed or CFL step (ERKStep/ARKStep only).
  void set_fixed_step(double dt);
  /// After each successful evaluation, F(t, y) is copied to `out` (length of the state): the
  /// CFL rule reads the derivative of the last evaluation. An empty span copies nothing.
  void copy_derivatives_to(std::span<double> out) { derivative_copy_ = out; }

  /// One internal step (ARK_ONE_STEP / CV_ONE_STEP) from t_now towards t_out; returns the time
  /// reached. Rethrows what the system threw; throws UnstableError when SUNDIALS gives up.
  double step(double t_now, double t_out);

  /// SUNDIALS' counts since construction: steps, evaluations, rejected steps (error-test
  /// failures, and for CVODE nonlinear-solver convergence failures too), the last step size.
  [[nodiscard]] IntegratorStats counters() const;

 private:
  /// The SUNDIALS RHS contract (ARKRhsFn / CVRhsFn): 0 on success, > 0 for a recoverable
  /// failure (the step is retried smaller), < 0 to abort.
  static int rhs_trampoline(double t, N_Vector y, N_Vector ydot, void* user_data);
  static void error_handler(int code, const char* module, const char* function, char* msg, void* data);

  /// Frees what SUNDIALS allocated (also when the constructor fails half-way).
  void release() noexcept;
  /// Throws unless flag >= 0, naming the call `what` (e.g. "SetMaxStep") as the stepper does.
  void check(int flag, const char* what) const;
  /// The same setter in the three APIs; `cvode` may be nullptr when CVODE has no such call.
  template <class... A>
  int dispatch(int (*erk)(void*, A...), int (*ark)(void*, A...),
               std::type_identity_t<int (*)(void*, A...)> cvode, std::type_identity_t<A>... args) const;

  Method method_;
  OdeSystem* system_;
  N_Vector y_;  // the state SUNDIALS advances in place
  void* mem_ = nullptr;
  ARKodeButcherTable butcher_ = nullptr;
  _generic_SUNNonlinearSolver* nls_ = nullptr;
  SerialVector atol_;
  std::span<double> derivative_copy_;
  std::string last_rhs_error_, last_solver_message_;
  std::exception_ptr pending_;
};

/// True when SUNDIALS 6.4's ERKStep would run this table wrongly (c_s = 1, last row of A != b);
/// such tables run through ARKStep (see sundials_runge_kutta.hpp).
bool erkstep_misreads_as_fsal(const ErkTableInfo& table);

}  // namespace molsph
