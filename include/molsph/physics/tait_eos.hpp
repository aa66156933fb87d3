// Tait equation of state, the paper's eq. (3) read as in note 1 of shared/paper-notes.md:
//   p = B ((rho / rho0)^gamma - 1) + p_background,
// a gauge pressure that vanishes at the free surface, with B = 2.857e8 Pa for the drop (the
// printed "k = 285.714 MN/m^2" is a pressure, so it is B, not the dimensionless k of eq. 3).
// Sound speed c = sqrt(dp/drho) = sqrt(gamma B / rho0 (rho/rho0)^(gamma-1)); at rho0 it is the
// paper's c = sqrt(gamma k / rho).
#pragma once

#include <cmath>

namespace molsph {

/// x^e, by repeated squaring when e is a whole number from 1 to 16 (the Tait exponent 7 and the
/// sound speed's 6), otherwise std::pow. The EOS runs for every particle in every evaluation, and
/// pow was 10 % of a standard-SPH drop run once the pair loops were vectorised (perf, 1e5
/// particles); the product is within a few ulp of pow (tests/physics/tait_eos_test.cpp).
[[nodiscard]] inline double tait_power(double x, double e) {
  if (e >= 1.0 && e <= 16.0 && e == std::floor(e)) {
    auto n = static_cast<unsigned>(e);
    double result = 1.0, base = x;
    for (;;) {
      if (n & 1U) result *= base;
      n >>= 1U;
      if (n == 0U) return result;
      base *= base;
    }
  }
  return std::pow(x, e);
}

struct TaitEos {
  double B = 2.857e8;       // Pa
  double gamma = 7.0;
  double rho0 = 1000.0;     // kg/m^3
  double p_background = 0.0;

  [[nodiscard]] double pressure(double rho) const {
    return B * (tait_power(rho / rho0, gamma) - 1.0) + p_background;
  }
  [[nodiscard]] double sound_speed(double rho) const {
    return std::sqrt(gamma * B / rho0 * tait_power(rho / rho0, gamma - 1.0));
  }
  /// Reference sound speed c0 = sqrt(gamma B / rho0).
  [[nodiscard]] double c0() const { return std::sqrt(gamma * B / rho0); }
  /// The density at which the EOS gives pressure p (the inverse of pressure()).
  [[nodiscard]] double density(double p) const {
    return rho0 * std::pow((p - p_background) / B + 1.0, 1.0 / gamma);
  }
  /// Internal (compression) energy per unit mass, e(rho) = int_rho0^rho p(s) / s^2 ds, J/kg:
  /// the work stored by compressing from rho0 (Monaghan 1992, the energy a barotropic SPH fluid
  /// exchanges with its kinetic energy). gamma = 1 has its own closed form (the log).
  // Out of line (src/physics/tait_eos.cpp): compiled once, so every caller gets the same
  // rounding (series.csv's internal_energy column is compared bit for bit across versions).
  [[nodiscard]] double internal_energy(double rho) const;
  /// B for a prescribed reference sound speed: B = rho0 c0^2 / gamma.
  static double stiffness_for(double c0, double rho0, double gamma) { return rho0 * c0 * c0 / gamma; }
};

}  // namespace molsph
