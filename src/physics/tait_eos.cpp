#include "molsph/physics/tait_eos.hpp"

namespace molsph {

double TaitEos::internal_energy(double rho) const {
  // d e / d rho = p / rho^2 with p = B ((rho/rho0)^gamma - 1) + p_b, integrated from rho0.
  const double g = gamma, r0 = rho0;
  if (std::abs(g - 1.0) < 1e-12) return B / r0 * std::log(rho / r0) + (B - p_background) * (1.0 / rho - 1.0 / r0);
  return B * (std::pow(rho / r0, g - 1.0) / ((g - 1.0) * r0) + 1.0 / rho - g / ((g - 1.0) * r0)) +
         p_background * (1.0 / r0 - 1.0 / rho);
}

}  // namespace molsph
