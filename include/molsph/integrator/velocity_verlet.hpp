// Kick-drift-kick velocity Verlet (Swope et al. 1982), the scheme most SPH codes use, adapted
// to the SPH state (v, x, rho) whose forces also depend on v and rho (viscosity, continuity,
// XSPH). One evaluation a step; the end-of-step derivative is the next step's first kick:
//
//   x'      = x_n + dt (v_n + dt/2 a_n + du_n)             (du = u - v: the XSPH increment)
//   y*      = (v_n + dt a_n, x', rho_n + dt D_n)           (v and rho predicted to n+1)
//   F(y*)   = (a*, u*, D*),   du* = u* - (v_n + dt a_n)
//   x_{n+1} = x' + dt/2 (du* - du_n)                       (trapezoidal on du)
//   v_{n+1} = v_n + dt/2 (a_n + a*),   rho_{n+1} = rho_n + dt/2 (D_n + D*)
//
// Without the du* correction the position is first order with XSPH (the drift misses
// dt^2/2 d(du)/dt); with it second order (tests/integrator, the drop in paper/convergence.md).
//
// For forces depending on x alone this is exactly velocity Verlet (symplectic, time
// reversible, second order). Evaluating the v- and rho-dependent terms at the predicted end
// state keeps those terms second order too; evaluating them at the half-kicked velocity, as a
// plain kick-drift-kick does, lowers them to first order (measured: order 1.0 on a damped
// pendulum, and the drop at CFL 0.3 blows up).
#pragma once

#include <vector>

#include "molsph/integrator/fixed_step_integrator.hpp"

namespace molsph {

class VelocityVerlet final : public FixedStepIntegrator {
 public:
  [[nodiscard]] std::string name() const override { return "verlet"; }

 protected:
  void setup() override;
  const double* derivative_for_step_rule() override { return f_.data(); }
  void step(double dt) override;
  [[nodiscard]] std::vector<std::vector<double>> carried() const override { return {f_, v_eval_}; }
  void restore(const std::vector<std::vector<double>>& vectors) override;

 private:
  std::vector<double> f_;       // F as last evaluated: a_n, u_n, D_n
  std::vector<double> y_pred_;  // y*
  std::vector<double> v_eval_;  // the velocity block F was evaluated at
  std::vector<double> du_old_;  // the XSPH increment du_n of the drift, within a step only
};

}  // namespace molsph
