// Exact solution of the elliptical drop (Monaghan 1994, JCP 110, 399; paper-notes note 6): for
// the affine flow v = (-A x, A y) of an incompressible drop with semi-axes a (along x) and
// b = 1/a (along y),
//   dA/dt = A^2 (a^4 - 1) / (a^4 + 1),   da/dt = -A a,   A(0) = A0, a(0) = 1,
// and the pressure is p = p_c (1 - x^2/a^2 - y^2/b^2) with p_c = rho0 a^2 (A^2 - dA/dt) / 2
// (note 8). The ODE is integrated by classic RK4 with 1e-8 s steps: its error, about 1e-14
// relative over the drop's 0.008 s, is far below any SPH error measured against it.
#pragma once

namespace molsph {

class EllipticalDropExact {
 public:
  explicit EllipticalDropExact(double A0) : A0_(A0) {}

  struct Value {
    double A;   // strain rate, 1/s
    double a;   // semi-axis along x (initial radius 1)
    [[nodiscard]] double b() const { return 1.0 / a; }
  };

  /// The solution at time t >= 0 (calls with increasing t reuse the previous integration).
  Value at(double t);

  /// Where the integration stands (the last t reached and the value there), and its restart
  /// from such a point: a run resumed from a checkpoint continues the same RK4 steps.
  [[nodiscard]] double time() const { return t_; }
  [[nodiscard]] Value value() const { return s_; }
  void restore(double t, Value s) {
    t_ = t;
    s_ = s;
  }

  /// Central pressure p_c of the exact pressure field at the state (A, a), for density rho0.
  static double central_pressure(const Value& s, double rho0);

 private:
  double A0_;
  double t_ = 0.0;
  Value s_{A0_, 1.0};
};

}  // namespace molsph
