// The pair-term parts on their own (physics/monaghan_artificial_viscosity.hpp,
// physics/xsph_monaghan1989.hpp): Pi_ij of eq. (24)-(26) against the printed formula, zero for
// separating pairs and symmetric in i, j (what makes the pair force antisymmetric); XSPH's v* of
// eq. (28) leaves a uniform velocity alone and moves a particle's velocity towards its
// neighbours'; the parameters declare the keys with the paper's defaults and a scene's own
// defaults change only declared keys.
#include <boost/test/unit_test.hpp>

#include <cmath>

#include "molsph/core/parameter_set.hpp"
#include "molsph/kernel/cubic_spline.hpp"
#include "molsph/neighbour/brute_force.hpp"
#include "molsph/physics/monaghan_artificial_viscosity.hpp"
#include "molsph/physics/xsph_monaghan1989.hpp"

using namespace molsph;

BOOST_AUTO_TEST_SUITE(pair_terms)

BOOST_AUTO_TEST_CASE(monaghan_viscosity_is_the_printed_formula_for_approaching_pairs_only) {
  MonaghanViscosityParameters p;
  p.alpha = 0.3;
  p.beta = 0.7;
  const double h = 0.13;
  MonaghanArtificialViscosity visc(p, h, 2, TaitEos{});
  TaitEos eos;
  const double rho_i = 1001.0, rho_j = 1003.0;
  visc.particle(0, rho_i, eos);
  visc.particle(1, rho_j, eos);
  const double r2 = 0.01, vr = -0.4;  // approaching: v_ij . x_ij < 0
  const double c = 0.5 * (eos.sound_speed(rho_i) + eos.sound_speed(rho_j));
  const double mu = h * vr / (r2 + 0.01 * h * h);
  const double expected = (-p.alpha * c * mu + p.beta * mu * mu) / (0.5 * (rho_i + rho_j));
  BOOST_TEST(visc.pair(0, 1, vr, r2, rho_i, rho_j) == expected, boost::test_tools::tolerance(1e-14));
  BOOST_TEST(visc.pair(0, 1, vr, r2, rho_i, rho_j) > 0.0);  // dissipative: adds to the repulsion
  BOOST_TEST(visc.pair(1, 0, vr, r2, rho_j, rho_i) == visc.pair(0, 1, vr, r2, rho_i, rho_j));
  BOOST_TEST(visc.pair(0, 1, -vr, r2, rho_i, rho_j) == 0.0);  // separating
  BOOST_TEST(std::isfinite(visc.pair(0, 1, vr, 0.0, rho_i, rho_j)));  // eta^2 keeps r = 0 finite
}

BOOST_AUTO_TEST_CASE(viscosity_parameters_declare_defaults_and_take_a_scenes_own) {
  ParameterSet p;
  MonaghanViscosityParameters{}.declare(p);
  BOOST_TEST(MonaghanViscosityParameters::read(p).alpha == 0.01);
  BOOST_TEST(MonaghanViscosityParameters::read(p).beta == 0.0);
  BOOST_TEST(MonaghanViscosityParameters::read(p).enabled());
  MonaghanViscosityParameters scene;
  scene.alpha = 0.1;
  scene.set_defaults(p);
  BOOST_TEST(MonaghanViscosityParameters::read(p).alpha == 0.1);
  p.set("alpha", "0");
  scene.set_defaults(p);  // a user's value stays
  BOOST_TEST(!MonaghanViscosityParameters::read(p).enabled());
  ParameterSet none;  // a formulation without the term: nothing is declared by a scene's defaults
  scene.set_defaults(none);
  BOOST_TEST(!none.has("alpha"));
}

BOOST_AUTO_TEST_CASE(xsph_smooths_towards_the_neighbours_and_keeps_a_uniform_velocity) {
  const long n = 3;
  std::vector<double> data(static_cast<std::size_t>(5 * n), 0.0);
  StateView<2> y(StateLayout<2>{n}, data.data());
  y.x << 0.0, 0.1, 0.2, 0.0, 0.0, 0.0;
  for (long i = 0; i < n; ++i) y.rho[i] = 1000.0;  // (setConstant: a false -Warray-bounds of GCC 12)
  const Eigen::VectorXd m = Eigen::VectorXd::Constant(n, 10.0);
  const CubicSpline<2> kernel(0.1);
  NeighbourList nl;
  BruteForceSearch<2>().build(y.x, 0.2, nl);
  TiledNeighbourList<kPairLanes> tiles;
  tiles.update(nl, n);
  XsphParameters p;
  XsphMonaghan1989<2> xsph(p, n, n);
  y.v.setConstant(2.0);
  xsph.prepare(kernel, m, ConstStateView<2>(y), tiles);
  BOOST_TEST((xsph.velocity(y) - y.v).cwiseAbs().maxCoeff() == 0.0);
  y.v.setZero();
  y.v(0, 1) = 1.0;  // the middle particle moves; its neighbours do not
  xsph.prepare(kernel, m, ConstStateView<2>(y), tiles);
  const auto u = xsph.velocity(y);
  BOOST_TEST(u(0, 1) < 1.0);
  BOOST_TEST(u(0, 0) > 0.0);
  BOOST_TEST(u(0, 2) > 0.0);
  BOOST_TEST(u(0, 0) == u(0, 2));
  BOOST_TEST((NoXsph<2>(p, n, n).velocity(y) - y.v).cwiseAbs().maxCoeff() == 0.0);
}

BOOST_AUTO_TEST_SUITE_END()
