// Wendland C4 kernel (Wendland 1995) with support radius 2h, the convention of the cubic spline
// and Wendland C2 here, so that it is a drop-in alternative at the same h. With q = r/h and
// H = 2h, Dehnen and Aly (2012, MNRAS 425, 1068, table 1) give W = C/H^d (1 - q/2)^6
// (1 + 6 (q/2) + 35/3 (q/2)^2) with C = 9/pi in 2-D and 495/(32 pi) in 3-D. Smoother than C2;
// like it, a positive Fourier transform: no pairing instability (Dehnen and Aly 2012).
#pragma once

#include <numbers>

namespace molsph {

template <int Dim>
class WendlandC4 {
 public:
  static constexpr const char* name = "wendland-c4";
  static constexpr double support_factor = 2.0;
  static constexpr int dim = Dim;

  explicit WendlandC4(double h) : h_(h), inv_h_(1.0 / h), sigma_(normalisation(h)) {}

  [[nodiscard]] double h() const { return h_; }
  [[nodiscard]] double support_radius() const { return support_factor * h_; }

  /// sigma (1 - q/2)^6 (1 + 3q + 35/12 q^2): the table's polynomial in q/2 written in q.
  [[nodiscard]] double value(double r) const {
    const double q = r * inv_h_;
    const double s = q < 2.0 ? 1.0 - 0.5 * q : 0.0;
    const double s2 = s * s;
    return sigma_ * s2 * s2 * s2 * (1.0 + q * (3.0 + q * (35.0 / 12.0)));
  }

  /// (1/r) dW/dr = -(14/3) sigma (1 - q/2)^5 (1 + 5q/2) / h^2, finite at r = 0: with u = q/2,
  /// d/du [(1-u)^6 (1 + 6u + 35/3 u^2)] = -(56/3) u (1-u)^5 (1 + 5u).
  [[nodiscard]] double gradient_factor(double r) const {
    const double q = r * inv_h_;
    const double s = q < 2.0 ? 1.0 - 0.5 * q : 0.0;
    const double s2 = s * s;
    return -(14.0 / 3.0) * sigma_ * s2 * s2 * s * (1.0 + 2.5 * q) * inv_h_ * inv_h_;
  }

 private:
  // C / H^d with H = 2h: 9/(4 pi h^2) in 2-D, 495/(256 pi h^3) in 3-D.
  static double normalisation(double h) {
    if constexpr (Dim == 2) return 9.0 / (4.0 * std::numbers::pi * h * h);
    else return 495.0 / (256.0 * std::numbers::pi * h * h * h);
  }
  double h_, inv_h_, sigma_;
};

}  // namespace molsph
