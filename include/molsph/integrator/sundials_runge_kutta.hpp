// SUNDIALS' explicit Runge-Kutta steppers behind the Integrator interface: ERKStep, or ARKStep
// in explicit mode, running any table of erk_tables.hpp, adaptive (rtol + per-block atol) or
// at a fixed / CFL step. Steps are taken one at a time (ARK_ONE_STEP) so the state is checked
// after every step, the step floor is enforced and fixed steps land on each output time.
//
// SUNDIALS 6.4's ERKStep wrongly treats every table with c_s = 1 as first-same-as-last and
// reuses its last stage as f(y_{n+1}) (llnl/sundials issue #311, fixed in 6.6): Heun-Euler,
// every ARK* table, Verner, Fehlberg 7(8) and RK4 then run as different, lower-order methods.
// Such tables are run through ARKStep, which is not affected; the tests measure the orders.
#pragma once

#include <exception>
#include <string>
#include <vector>

#include "molsph/core/sundials_handles.hpp"
#include "molsph/integrator/erk_tables.hpp"
#include "molsph/integrator/integrator.hpp"

namespace molsph {

class SundialsRungeKutta final : public Integrator {
 public:
  enum class Stepper { erkstep, arkstep };

  SundialsRungeKutta(std::string name, ErkTableInfo table, Stepper stepper);
  ~SundialsRungeKutta() override;
  SundialsRungeKutta(const SundialsRungeKutta&) = delete;
  SundialsRungeKutta& operator=(const SundialsRungeKutta&) = delete;

  [[nodiscard]] std::string name() const override { return name_; }
  [[nodiscard]] Stepper stepper() const { return stepper_; }
  void initialize(OdeSystem& system, double t0, N_Vector y0, const StepControl& control) override;
  void advance_to(double t_out) override;
  [[nodiscard]] double time() const override { return t_; }
  [[nodiscard]] IntegratorStats stats() const override;
  [[nodiscard]] IntegratorState save_state() const override;
  /// A new stepper from y0 at t0 (SUNDIALS' stage and controller history cannot be restored).
  /// At a fixed or CFL step this is bit for bit: the first stage f(t0, y0) is evaluated afresh
  /// (one evaluation more than an uninterrupted run counts), and the CFL rule reads the saved
  /// derivative. Adaptive, the saved last step is the first step tried.
  void resume(OdeSystem& system, double t0, N_Vector y0, const StepControl& control,
              const IntegratorState& saved) override;

 private:
  void create(OdeSystem& system, double t0, N_Vector y0, const StepControl& control);

  static int rhs_trampoline(double t, N_Vector y, N_Vector ydot, void* user_data);
  static void error_handler(int code, const char* module, const char* function, char* msg, void* data);

  std::string name_;
  ErkTableInfo table_;
  Stepper stepper_;
  ARKodeButcherTable butcher_ = nullptr;
  void* mem_ = nullptr;
  OdeSystem* system_ = nullptr;
  N_Vector y_ = nullptr;
  SerialVector atol_;
  StepControl control_;
  double t_ = 0.0;
  std::vector<double> last_ydot_;  // CFL mode: derivative of the last evaluation, for the step rule
  long extra_evaluations_ = 0;     // CFL mode: the evaluation at t0
  IntegratorStats before_;         // resumed: the statistics of the run up to t0
  std::string last_rhs_error_, last_solver_message_;
  std::exception_ptr pending_;
};

/// True when SUNDIALS 6.4's ERKStep would run this table wrongly (c_s = 1, last row of A != b).
bool erkstep_misreads_as_fsal(const ErkTableInfo& table);

}  // namespace molsph
