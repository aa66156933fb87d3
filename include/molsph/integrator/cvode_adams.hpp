// CVODE's variable-order (1-12) Adams-Moulton method with its fixed-point (functional)
// nonlinear solver: the non-stiff multistep choice of SUNDIALS (Hindmarsh et al. 2005). It is
// adaptive only (--rtol, per-block atol); each step costs about one to three evaluations.
// The SUNDIALS calls themselves are in the adapter, sundials_stepper.hpp.
#pragma once

#include <memory>
#include <string>

#include "molsph/integrator/integrator.hpp"
#include "molsph/integrator/sundials_stepper.hpp"

namespace molsph {

class CvodeAdams final : public Integrator {
 public:
  [[nodiscard]] std::string name() const override { return "cvode-adams"; }
  void initialize(OdeSystem& system, double t0, SerialVector& y0, const StepControl& control) override;
  void advance_to(double t_out) override;
  [[nodiscard]] double time() const override { return t_; }
  [[nodiscard]] IntegratorStats stats() const override;
  [[nodiscard]] IntegratorState save_state() const override { return {stats(), {}}; }
  /// A new CVODE from y0 at t0, at order 1 with the saved last step as its first try: the
  /// Nordsieck history is lost, so the result agrees with an uninterrupted run within rtol only.
  void resume(OdeSystem& system, double t0, SerialVector& y0, const StepControl& control,
              const IntegratorState& saved) override;

 private:
  std::unique_ptr<SundialsStepper> sundials_;
  OdeSystem* system_ = nullptr;
  double* y_ = nullptr;  // the state CVODE advances
  StepControl control_;
  double t_ = 0.0;
  IntegratorStats before_;  // resumed: the statistics of the run up to t0
};

}  // namespace molsph
