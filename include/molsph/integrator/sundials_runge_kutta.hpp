// SUNDIALS' explicit Runge-Kutta steppers behind the Integrator interface: ERKStep, or ARKStep
// in explicit mode, running any table of erk_tables.hpp, adaptive (rtol + per-block atol) or
// at a fixed / CFL step. Steps are taken one at a time (ARK_ONE_STEP) so the state is checked
// after every step, the step floor is enforced and fixed steps land on each output time.
//
// SUNDIALS 6.4's ERKStep wrongly treats every table with c_s = 1 as first-same-as-last and
// reuses its last stage as f(y_{n+1}) (llnl/sundials issue #311, fixed in 6.6): Heun-Euler,
// every ARK* table, Verner, Fehlberg 7(8) and RK4 then run as different, lower-order methods.
// Such tables are run through ARKStep, which is not affected; the tests measure the orders.
// The SUNDIALS calls themselves are in the adapter, sundials_stepper.hpp.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "molsph/integrator/erk_tables.hpp"
#include "molsph/integrator/integrator.hpp"
#include "molsph/integrator/sundials_stepper.hpp"

namespace molsph {

class SundialsRungeKutta final : public Integrator {
 public:
  /// erkstep or arkstep (not cvode_adams).
  using Stepper = SundialsStepper::Method;

  SundialsRungeKutta(std::string name, ErkTableInfo table, Stepper stepper);

  [[nodiscard]] std::string name() const override { return name_; }
  [[nodiscard]] Stepper stepper() const { return stepper_; }
  void initialize(OdeSystem& system, double t0, SerialVector& y0, const StepControl& control) override;
  void advance_to(double t_out) override;
  [[nodiscard]] double time() const override { return t_; }
  [[nodiscard]] IntegratorStats stats() const override;
  [[nodiscard]] IntegratorState save_state() const override;
  /// A new stepper from y0 at t0 (SUNDIALS' stage and controller history cannot be restored).
  /// At a fixed or CFL step this is bit for bit: the first stage f(t0, y0) is evaluated afresh
  /// (one evaluation more than an uninterrupted run counts), and the CFL rule reads the saved
  /// derivative. Adaptive, the saved last step is the first step tried.
  void resume(OdeSystem& system, double t0, SerialVector& y0, const StepControl& control,
              const IntegratorState& saved) override;

 private:
  void create(OdeSystem& system, double t0, SerialVector& y0, const StepControl& control);

  std::string name_;
  ErkTableInfo table_;
  Stepper stepper_;
  std::unique_ptr<SundialsStepper> sundials_;
  OdeSystem* system_ = nullptr;
  double* y_ = nullptr;  // the state SUNDIALS advances
  StepControl control_;
  double t_ = 0.0;
  std::vector<double> last_ydot_;  // CFL mode: derivative of the last evaluation, for the step rule
  long extra_evaluations_ = 0;     // CFL mode: the evaluation at t0
  IntegratorStats before_;         // resumed: the statistics of the run up to t0
};

}  // namespace molsph
