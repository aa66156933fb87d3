// The Tait EOS's internal energy (physics/tait_eos.hpp), which the runaway guard and the
// dam-break series add to the kinetic energy: zero at rho0, de/drho = p / rho^2 (its definition),
// and never negative without a background pressure (the EOS is a convex potential about rho0).
#include <boost/test/data/monomorphic.hpp>
#include <boost/test/data/test_case.hpp>
#include <boost/test/unit_test.hpp>

#include <cmath>

#include "molsph/physics/tait_eos.hpp"

using namespace molsph;
namespace bdata = boost::unit_test::data;

BOOST_AUTO_TEST_SUITE(tait_eos)

// gamma = 1 takes the logarithmic branch; the others the power law (the stability map runs 1-7).
BOOST_DATA_TEST_CASE(internal_energy_is_the_integral_of_p_over_rho_squared,
                     bdata::make({1.0, 2.0, 4.0, 7.0}) * bdata::make({0.0, 1.0e5}), gamma, background) {
  TaitEos eos;
  eos.gamma = gamma;
  eos.p_background = background;
  BOOST_TEST(eos.internal_energy(eos.rho0) == 0.0);
  for (double ratio : {0.97, 0.99, 1.0, 1.01, 1.05}) {
    const double rho = ratio * eos.rho0, d = 1e-4 * eos.rho0;
    // Central difference: truncation error d^2 e3 / 6, with e3 ~ gamma^2 B / rho0^4 the third
    // derivative of e: about 0.1^2 * 0.014 / 6 ~ 2e-5 here, and round-off ~1e-16 * 1e4 / 0.2 ~
    // 1e-11, against a tolerance of 1e-6 B / rho0^2 ~ 3e-4 (the scale of p / rho^2).
    const double derivative = (eos.internal_energy(rho + d) - eos.internal_energy(rho - d)) / (2.0 * d);
    const double expected = eos.pressure(rho) / (rho * rho);
    BOOST_TEST(std::abs(derivative - expected) <= 1e-6 * (std::abs(expected) + eos.B / (eos.rho0 * eos.rho0)),
               "gamma " << gamma << " rho/rho0 " << ratio);
    if (background == 0.0) BOOST_TEST(eos.internal_energy(rho) >= 0.0);
  }
}

// tait_power against std::pow: whole exponents 1..16 by repeated squaring, whose relative error
// obeys err(x^(a+b)) <= err(x^a) + err(x^b) + u (u = 2^-53, one rounding a product), so
// err(x^e) <= (e - 1) u, and pow's own is below u: e u in all (1.8e-15 at e = 16, where
// squaring doubles the error four times); fractional exponents by pow itself (exact).
// Densities from 0.5 to 1.5 rho0, wider than any run sees (a few percent).
BOOST_DATA_TEST_CASE(tait_power_is_pow, bdata::make({1.0, 2.0, 6.0, 7.0, 16.0, 1.5, 7.5, 0.5, 17.0}), e) {
  for (double x = 0.5; x <= 1.5; x += 0.0137) {
    const double expected = std::pow(x, e), got = tait_power(x, e);
    if (e == std::floor(e) && e <= 16.0)
      BOOST_TEST(std::abs(got - expected) <= e * 0x1p-53 * expected, "x = " << x << ", e = " << e);
    else
      BOOST_TEST(got == expected, "x = " << x << ", e = " << e);
  }
  BOOST_TEST(std::isnan(tait_power(std::nan(""), e)));  // a NaN density stays NaN for the state check
}

BOOST_AUTO_TEST_SUITE_END()
