// The textbook explicit midpoint rule (a second-order Runge-Kutta method, two evaluations a
// step): y_{n+1} = y_n + dt F(t_n + dt/2, y_n + dt/2 F(t_n, y_n)). The comparison point for
// the paper's one-evaluation predictor-corrector.
#pragma once

#include <vector>

#include "molsph/integrator/fixed_step_integrator.hpp"

namespace molsph {

class ExplicitMidpoint final : public FixedStepIntegrator {
 public:
  [[nodiscard]] std::string name() const override { return "midpoint"; }

 protected:
  void setup() override;
  const double* derivative_for_step_rule() override;
  void step(double dt) override;
  /// Nothing is carried: every step starts from F(t_n, y_n).
  void restore(const std::vector<std::vector<double>>& vectors) override;

 private:
  std::vector<double> k1_, k2_, y_mid_;
  bool k1_current_ = false;  // k1_ holds F(t_, y_)
};

}  // namespace molsph
