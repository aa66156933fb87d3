// The paper's time scheme (sec. 6, eq. 37-39, with eq. 39 read as in note 5): Monaghan's
// predictor-corrector ("modified Euler"), one right-hand-side evaluation a step.
//
//   predictor (37):  v^ = v_n + dt/2 a_{n-1/2},  x^ = x_n + dt/2 v_n,  rho^ = rho_n + dt/2 D_{n-1/2}
//   corrector (38):  evaluate F(y^) = (a^, u^, D^), then
//                    v_{n+1/2} = v_n + dt/2 a^,  rho_{n+1/2} = rho_n + dt/2 D^,
//                    x_{n+1/2} = x_n + dt/2 (v_{n+1/2} + (u^ - v^))
//   final (39):      y_{n+1} = 2 y_{n+1/2} - y_n
//
// a_{n-1/2}, D_{n-1/2} are the derivatives of the previous corrector (the first step uses
// F(y_0), one extra evaluation). u^ - v^ is the XSPH increment of eq. (28) at the predicted
// state; without XSPH it is zero and x_{n+1/2} = x_n + dt/2 v_{n+1/2} as printed in eq. (38).
// For an ODE without kinematic structure the scheme is y^ = y_n + dt/2 F_{n-1/2},
// y_{n+1} = y_n + dt F(y^). Both are second order; tests measure it.
#pragma once

#include <vector>

#include "molsph/integrator/fixed_step_integrator.hpp"

namespace molsph {

class ModifiedEuler final : public FixedStepIntegrator {
 public:
  [[nodiscard]] std::string name() const override { return "modified-euler"; }

 protected:
  void setup() override;
  const double* derivative_for_step_rule() override { return f_prev_.data(); }
  void step(double dt) override;
  [[nodiscard]] std::vector<std::vector<double>> carried() const override { return {f_prev_}; }
  void restore(const std::vector<std::vector<double>>& vectors) override;

 private:
  std::vector<double> f_prev_, y_pred_;
};

}  // namespace molsph
