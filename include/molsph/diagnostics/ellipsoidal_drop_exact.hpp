// Exact solution of the ellipsoidal drop, the 3-D generalisation of Monaghan's (1994) elliptical
// drop (elliptical_drop_exact.hpp), for the verification scene `ellipsoidal-drop` (issue 14).
//
// An inviscid, incompressible drop with a free surface (p = 0 there, no gravity, no surface
// tension) that starts as the unit sphere with the affine velocity v_i = A_i(0) x_i stays an
// ellipsoid x_i = a_i(t) X_i (|X| <= 1) with semi-axes a_1, a_2, a_3 along x, y, z. Derivation:
//   * the flow stays affine, v_i = (a_i' / a_i) x_i, and incompressibility (div v = 0) is
//     sum_i a_i' / a_i = 0, i.e. a_1 a_2 a_3 = 1 for all t;
//   * with the pressure p = p_c (1 - sum_i x_i^2 / a_i^2) (zero on the surface), Euler's equation
//     Dv_i/Dt = (a_i'' / a_i) x_i = -(1/rho) dp/dx_i = (2 p_c / (rho a_i^2)) x_i gives
//         a_i'' a_i = 2 p_c / rho            (the same for every axis);
//   * differentiating sum_i a_i'/a_i = 0 once more, sum_i (a_i''/a_i - (a_i'/a_i)^2) = 0, fixes
//         p_c = (rho / 2) sum_i (a_i'/a_i)^2 / sum_i a_i^-2.
// So the semi-axes obey the closed system a_i'' = (1/a_i) sum_j (a_j'/a_j)^2 / sum_j a_j^-2,
// a_i(0) = 1, a_i'(0) = A_i(0), with sum_i A_i(0) = 0 required. Two invariants check it: the
// volume a_1 a_2 a_3 = 1, and the kinetic energy (rho V / 10) sum_i a_i'^2 (the pressure does no
// work on a free-surface incompressible drop: d/dt sum a_i'^2 = (4 p_c / rho) sum a_i'/a_i = 0).
// In 2-D the same steps (a b = 1, a = 1/b) give Monaghan's dA/dt = A^2 (a^4 - 1)/(a^4 + 1) with
// p_c = rho A^2 a^2 / (a^4 + 1), which is how the 2-D exact solution is written.
//
// The ODE is integrated by classic RK4 in steps of at most 1e-8 s (the 2-D solution's rule): its
// error, about 1e-14 relative over 0.008 s at A = 100 1/s, is far below any SPH error measured
// against it (tests/diagnostics/ellipsoidal_drop_exact_test.cpp checks it against an independent
// integration and the invariants).
#pragma once

#include <array>

namespace molsph {

class EllipsoidalDropExact {
 public:
  /// The initial strain rates A_i(0) = a_i'(0) along x, y, z; their sum must be 0 (throws
  /// InputError otherwise: the start would not be incompressible).
  explicit EllipsoidalDropExact(std::array<double, 3> strain_rate0);

  struct Value {
    std::array<double, 3> a;      // semi-axes (initially 1)
    std::array<double, 3> a_dot;  // their rates, m/s
  };

  /// The solution at time t >= 0 (calls with increasing t reuse the previous integration).
  Value at(double t);

  /// Where the integration stands, and its restart from such a point (checkpoint and resume).
  [[nodiscard]] double time() const { return t_; }
  [[nodiscard]] Value value() const { return s_; }
  void restore(double t, const Value& s) {
    t_ = t;
    s_ = s;
  }

  /// p_c of the exact pressure field p = p_c (1 - sum x_i^2 / a_i^2) at a state, density rho0.
  static double central_pressure(const Value& s, double rho0);

 private:
  Value s0_;
  double t_ = 0.0;
  Value s_;
};

}  // namespace molsph
