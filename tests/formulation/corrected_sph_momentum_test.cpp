// What corrected and standard-corrected SPH conserve, measured on the drop (stated in the test
// names), which readings feel the free surface, and degenerate neighbourhoods. A suite of its
// own beside corrected_sph_test.cpp so that CTest runs them in parallel.
#include <boost/test/data/monomorphic.hpp>
#include <boost/test/data/test_case.hpp>
#include <boost/test/unit_test.hpp>

#include "corrected_variants.hpp"

namespace bdata = boost::unit_test::data;
using namespace molsph;
using namespace molsph_test::corrected;

BOOST_AUTO_TEST_SUITE(corrected_sph_momentum)

// Measured on the free drop (1308 particles, random velocity and density noise so that the
// layout's symmetry hides nothing): the rates of total linear and angular momentum, relative to
// sum_i m_i |a_i| and sum_i m_i |x_i x a_i|. Round-off for exact conservation is ~ pairs * eps
// ~ 1e-12; 1e-11 bounds it (as for standard SPH). A formulation that does not conserve shows
// an imbalance many orders above that.
//
// Bonet and Lok's variational form: exact for both (no particle of the drop falls back).
BOOST_AUTO_TEST_CASE(corrected_variational_conserves_linear_and_angular_momentum) {
  System s = make_drop(kVariational, 1308, 0.1, 5.0, 1e-4);
  const MomentumBalance b = momentum_balance(s);
  BOOST_TEST_MESSAGE("variational: linear " << b.linear_ratio() << ", angular " << b.angular_ratio());
  BOOST_TEST(s.system->formulation().counters()[0] == 0.0);  // nothing blended
  BOOST_TEST(b.linear_ratio() < 1e-11);
  BOOST_TEST(b.angular_ratio() < 1e-11);
}

// Where the correction falls back, A L != I and the angular-momentum identity no longer holds,
// while the linear-momentum one (sum_i V_i G_ji = 0 for any A) still does. Stray particles
// around the drop make the fallback: a triangle and a bent row of four, whose L is not
// symmetric (a lone pair or a straight row has a symmetric L and, with a nearly isotropic
// stress, hardly any torque). Measured: linear 3e-17, angular 3.8e-6 of the drop's torque scale
// (6 strays blended, 4 of them fully): the linear balance stays at round-off, the angular one
// is five orders above it.
BOOST_AUTO_TEST_CASE(corrected_variational_keeps_linear_momentum_but_not_angular_where_it_falls_back) {
  System drop = make_drop(kVariational, 1308, 0.1, 5.0, 1e-4);
  const ConstStateView<2> d(drop.system->layout(), drop.y.data());
  const long n = d.particles(), extra = 7;
  auto model = std::make_shared<SphModel<2>>(*drop.model);
  model->mass.conservativeResize(n + extra);
  model->mass.tail(extra).setConstant(model->mass[0]);
  System s = make_system(kVariational, model, 0.1);
  StateView<2> y = s.state();
  y.x.leftCols(n) = d.x;
  y.v.leftCols(n) = d.v;
  y.rho.head(n) = d.rho;
  const double h = model->h;
  // triangle | bent row of four
  y.x.rightCols(extra) << 2.0, 2.0 + 0.9 * h, 2.0 + 0.3 * h, 3.0, 3.0 + 0.7 * h, 3.0 + 1.4 * h, 3.0 + 1.9 * h,
                          0.0, 0.1 * h, 0.8 * h, 0.0, 0.0, 0.1 * h, 0.6 * h;
  y.v.rightCols(extra).setZero();
  y.rho.tail(extra) << 1003.0, 1001.0, 1002.0, 1000.5, 1001.5, 1002.5, 1001.0;
  const MomentumBalance b = momentum_balance(s);
  const std::vector<double> c = s.system->formulation().counters();
  BOOST_TEST_MESSAGE("variational with fallbacks: linear " << b.linear_ratio() << ", angular " << b.angular_ratio()
                                                           << ", blended " << c[0] << ", fallbacks " << c[1]);
  BOOST_TEST(c[0] >= 1.0);
  BOOST_TEST(c[0] <= static_cast<double>(extra));  // only the strays
  BOOST_TEST(b.linear_ratio() < 1e-11);
  BOOST_TEST(b.angular_ratio() > 1e-8);
}

// The paper's eq. (30) as the divergence of T at x_i: first-order consistent but not pairwise
// antisymmetric. Measured: linear 2.8e-3, angular 4.9e-4 of the scales: far above round-off,
// so neither is conserved; the imbalance is a consistency error (O(h) relative), bounded here
// by 5e-2 so that a sign error (imbalance O(1)) would still fail.
BOOST_AUTO_TEST_CASE(corrected_collocation_conserves_neither_linear_nor_angular_momentum_exactly) {
  System s = make_drop(kCollocation, 1308, 0.1, 5.0, 1e-4);
  const MomentumBalance b = momentum_balance(s);
  BOOST_TEST_MESSAGE("collocation: linear " << b.linear_ratio() << ", angular " << b.angular_ratio());
  BOOST_TEST(b.linear_ratio() > 1e-8);
  BOOST_TEST(b.angular_ratio() > 1e-8);
  BOOST_TEST(b.linear_ratio() < 5e-2);
  BOOST_TEST(b.angular_ratio() < 5e-2);
}

// Eq. (34) with (G_ij - G_ji)/2: equal and opposite pair forces, so linear momentum is exact
// (round-off, 1e-11); the pair forces are not along x_i - x_j, so the torques of a pair do not
// cancel. Measured: linear 4e-17, angular 1.3e-5 of the scales.
BOOST_AUTO_TEST_CASE(standard_corrected_conserves_linear_but_not_angular_momentum) {
  System s = make_drop(kAntisymmetric, 1308, 0.1, 5.0, 1e-4);
  const MomentumBalance b = momentum_balance(s);
  BOOST_TEST_MESSAGE("standard-corrected (antisymmetric): linear " << b.linear_ratio() << ", angular "
                                                                    << b.angular_ratio());
  BOOST_TEST(b.linear_ratio() < 1e-11);
  BOOST_TEST(b.angular_ratio() > 1e-8);
  BOOST_TEST(b.angular_ratio() < 5e-2);
}

// Eq. (34) read with G_ij or with -G_ji alone: neither is antisymmetric once corrected.
// Measured: linear 2.6e-3, angular 6.1e-4 (collocation), 2.4e-3, 6.1e-4 (transpose)
// of the scales; bounds as for the collocation form of corrected SPH.
BOOST_DATA_TEST_CASE(standard_corrected_single_gradient_readings_conserve_neither_momentum_exactly,
                     bdata::make(std::vector<Variant>{kStandardCollocation, kTranspose}), variant) {
  System s = make_drop(variant, 1308, 0.1, 5.0, 1e-4);
  const MomentumBalance b = momentum_balance(s);
  BOOST_TEST_MESSAGE(variant << ": linear " << b.linear_ratio() << ", angular " << b.angular_ratio());
  BOOST_TEST(b.linear_ratio() > 1e-8);
  BOOST_TEST(b.angular_ratio() > 1e-8);
  BOOST_TEST(b.linear_ratio() < 5e-2);
  BOOST_TEST(b.angular_ratio() < 5e-2);
}

// Why the collocation readings lose the drop: sum_j V_j G_ij = 0 for every particle, so a
// uniform pressure exerts no force anywhere, also on the free surface, and nothing resists a
// uniform compression. A disc at rest, uniformly compressed (rho = 1.001 rho0, p = 2 MPa):
// the collocation forms give zero acceleration to round-off (terms ~ p V |G| / rho ~ 1e4,
// cancelling: 1e-6 m/s^2 bounds eps * 25 * 1e4); the variational and antisymmetric forms push
// the outer ring outwards, as the surface condition p = 0 outside requires.
BOOST_DATA_TEST_CASE(only_the_default_forms_feel_the_free_surface, bdata::make(kVariants), variant) {
  EllipticalDrop scene;
  ParameterSet p;
  declare_formulation_parameters(variant.formulation, p);
  scene.declare_parameters(p);
  p.set("particles", "1308");
  p.set("v0", "0");
  p.set("initial_density", "uniform");
  for (const auto& a : variant.settings) p.set_assignment(a);
  SceneSetup<2> setup = scene.build(p);
  System s = make_system(variant, setup.model, 0.1);
  s.state().x = setup.x;
  s.state().rho.setConstant(1001.0);
  const std::vector<double> f = s.rhs();
  const ConstStateView<2> y(s.system->layout(), s.y.data()), dy(s.system->layout(), f.data());
  double largest = 0.0, outward_at_rim = 0.0;
  for (long i = 0; i < y.particles(); ++i) {
    largest = std::max(largest, dy.v.col(i).norm());
    if (y.x.col(i).norm() > 0.97) outward_at_rim += dy.v.col(i).dot(y.x.col(i).normalized());
  }
  BOOST_TEST_MESSAGE(variant << ": largest |a| " << largest << ", outward sum at the rim " << outward_at_rim);
  const std::string label = variant.label;
  if (label == kCollocation.label || label == kStandardCollocation.label) {
    BOOST_TEST(largest < 1e-6);
  } else {
    BOOST_TEST(outward_at_rim > 0.0);
  }
}

// A splash: the drop plus stray particles far from it - a lone particle, a pair, a collinear
// row of four, a triangle. Every derivative is finite, every stray particle but the triangle's
// falls back fully (the counters say how many), and the drop's particles are unaffected.
BOOST_DATA_TEST_CASE(degenerate_neighbourhoods_give_finite_rates_and_are_counted, bdata::make(kVariants), variant) {
  System drop = make_drop(variant, 400, 0.1, 5.0, 1e-4);
  const ConstStateView<2> d(drop.system->layout(), drop.y.data());
  const long n = d.particles(), extra = 10;
  auto model = std::make_shared<SphModel<2>>(*drop.model);
  model->mass.conservativeResize(n + extra);
  model->mass.tail(extra).setConstant(model->mass[0]);
  System s = make_system(variant, model, 0.1);
  StateView<2> y = s.state();
  y.x.leftCols(n) = d.x;
  y.v.leftCols(n) = d.v;
  y.rho.head(n) = d.rho;
  const double h = model->h;
  // lone | pair | row of four | triangle
  y.x.rightCols(extra) << 2.0, 3.0, 3.0 + 0.9 * h, 4.0, 4.0 + 0.6 * h, 4.0 + 1.2 * h, 4.0 + 1.8 * h, 5.0, 5.0 + h, 5.0 + 0.5 * h,
                          0.0, 0.0, 0.2 * h, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.9 * h;
  y.v.rightCols(extra).setConstant(3.0);
  y.rho.tail(extra).setConstant(1002.0);
  const std::vector<double> f = s.rhs();
  for (double v : f) BOOST_REQUIRE(std::isfinite(v));
  const std::vector<double> c = s.system->formulation().counters();
  BOOST_TEST(c[1] >= 7.0);       // lone, pair, row: rank(L) <= 1
  BOOST_TEST(c[0] <= 10.0);      // nothing in the drop is blended
  BOOST_TEST(c[2] < 1e-12);      // min sigma_min(L) = 0
  const ConstStateView<2> dy(s.system->layout(), f.data());
  std::vector<double> f_drop = drop.rhs();
  const ConstStateView<2> dd(drop.system->layout(), f_drop.data());
  BOOST_TEST((dy.v.leftCols(n) - dd.v).cwiseAbs().maxCoeff() == 0.0);  // strays are out of reach
}

BOOST_AUTO_TEST_SUITE_END()
