// The artificial viscosity on fluid-wall pairs (wall/wall_artificial_viscosity.hpp, `wall_alpha`):
// one pair against eq. (24) written out, nothing for a separating or sliding pair, dissipation
// for any velocities, a column at rest untouched bit for bit, and the key refused where there are
// no dummy walls. Cheap (no time stepping), so the sanitizer preset runs it; the dam-break runs
// it makes possible are in scene/dam_break_runs_test.cpp (dam_break_wall_viscosity).
#include <boost/test/unit_test.hpp>

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "molsph/core/error.hpp"
#include "molsph/core/state_layout.hpp"
#include "molsph/kernel/cubic_spline.hpp"
#include "molsph/neighbour/brute_force.hpp"
#include "molsph/neighbour/neighbour_list.hpp"
#include "molsph/physics/tait_eos.hpp"
#include "molsph/scene/scene.hpp"
#include "molsph/system/make_system.hpp"
#include "molsph/wall/wall_artificial_viscosity.hpp"
#include "../support/composed_system.hpp"

using namespace molsph;

namespace {

constexpr double kH = 0.026;  // h = 1.3 dx at dx = 0.02, the dam break's
const TaitEos kEos{5.61e5, 7.0, 1000.0, 0.0};

/// Every pair closer than 2h, rows ascending (as the Verlet lists and the wall filter give them).
NeighbourList all_pairs(const Eigen::Matrix2Xd& x) {
  NeighbourList nl;
  BruteForceSearch<2>().build(x, 2.0 * kH, nl);
  return nl;
}

struct Cloud {
  StateLayout<2> layout;
  std::vector<double> y, dydt;
  Eigen::VectorXd mass;
  explicit Cloud(long n) : layout{n}, y(static_cast<std::size_t>(layout.size()), 0.0), dydt(y.size(), 0.0), mass(n) {}
  StateView<2> state() { return StateView<2>(layout, y.data()); }
  StateView<2> rate() { return StateView<2>(layout, dydt.data()); }
};

}  // namespace

BOOST_AUTO_TEST_SUITE(wall_artificial_viscosity)

// A fluid particle 0 above and beside a floor particle 1 (normal n = +y): moving towards the floor
// it gets dv_0/dt = - m_w Pi (grad W . n) n with Pi of eq. (24) (beta = 0) for the normal parts,
// evaluated here from the kernel's own formula; the wall particle's row is not touched. Moving
// away from the floor, or sliding along it (v . n = 0, exactly zero here), it gets nothing: the
// term holds the fluid off the wall without a tangential drag. Tolerance: the same operations in
// another order, a few ulp.
BOOST_AUTO_TEST_CASE(one_pair_is_eq_24_on_approach_and_nothing_otherwise) {
  const Eigen::Vector2d n(0.0, 1.0);
  const WallArtificialViscosity<2, CubicSpline<2>> term(0.5, kH, kEos, Eigen::Matrix2Xd(n));
  const CubicSpline<2> kernel(kH);
  for (const Eigen::Vector2d& v0 : {Eigen::Vector2d(0.3, -1.2), Eigen::Vector2d(0.0, 0.7), Eigen::Vector2d(0.9, 0.0)}) {
    Cloud c(2);
    StateView<2> s = c.state();
    s.x.col(0) << 1.0, 0.03;
    s.x.col(1) << 1.01, 0.01;  // the wall particle, below and beside
    s.v.col(0) = v0;
    s.rho << 1001.0, 1003.0;
    c.mass << 0.4, 0.4012;
    const NeighbourList nl = all_pairs(s.x);
    StateView<2> d = c.rate();
    term.add(ConstStateView<2>(s), nl, 1, c.mass, d);
    const Eigen::Vector2d dx = s.x.col(0) - s.x.col(1);
    const double vr = v0.dot(n) * dx.dot(n);
    Eigen::Vector2d expected = Eigen::Vector2d::Zero();
    if (vr < 0.0) {
      const double mu = kH * vr / (dx.squaredNorm() + 0.01 * kH * kH);
      const double c_iw = 0.5 * (kEos.sound_speed(1001.0) + kEos.sound_speed(1003.0));
      const double pi = -0.5 * c_iw * mu / 1002.0;
      expected = -0.4012 * pi * kernel.gradient_factor(dx.norm()) * dx.dot(n) * n;
    }
    BOOST_TEST_CONTEXT("v_0 = " << v0.transpose()) {
      BOOST_TEST((d.v.col(0) - expected).norm() <= 1e-14 * std::max(1.0, expected.norm()));
      BOOST_TEST(d.v.col(1).norm() == 0.0);
      if (vr < 0.0) BOOST_TEST(d.v.col(0).y() > 0.0, "a particle moving towards the floor is pushed back");
      else BOOST_TEST(d.v.col(0).norm() == 0.0);
    }
  }
}

// sum_i m_i v_i . dv_i/dt <= 0 for random velocities of 60 fluid particles above a three-layer floor
// (the walls fixed, v_w = 0): the term never does positive work. Strictly negative here, since
// some pairs approach. Exact: a sum of terms each <= 0 has no round-off that can make it positive.
BOOST_AUTO_TEST_CASE(dissipates_for_any_velocities) {
  const long fluid = 60, walls = 3 * 12;
  const WallArtificialViscosity<2, CubicSpline<2>> term(0.5, kH, kEos,
                                                        Eigen::Matrix2Xd(Eigen::Vector2d(0.0, 1.0).replicate(1, walls)));
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Cloud c(fluid + walls);
  StateView<2> s = c.state();
  for (long i = 0; i < fluid; ++i) {
    const auto column = static_cast<double>(i % 12), row = static_cast<double>(i / 12);
    s.x.col(i) << 0.02 * column + 0.004 * u(rng), 0.01 + 0.02 * row + 0.004 * u(rng);
    s.v.col(i) << u(rng), u(rng);
    s.rho[i] = 1000.0 + 5.0 * u(rng);
    c.mass[i] = 0.4;
  }
  for (long k = 0; k < walls; ++k) {
    const long w = fluid + k;
    s.x.col(w) << 0.02 * static_cast<double>(k % 12), -0.01 - 0.02 * static_cast<double>(k / 12);
    s.rho[w] = 1000.0 + 2.0 * (1.0 + u(rng));
    c.mass[w] = s.rho[w] * 0.02 * 0.02;
  }
  const NeighbourList nl = all_pairs(s.x);
  StateView<2> d = c.rate();
  term.add(ConstStateView<2>(s), nl, fluid, c.mass, d);
  double power = 0.0;
  for (long i = 0; i < fluid; ++i) power += c.mass[i] * s.v.col(i).dot(d.v.col(i));
  BOOST_TEST_MESSAGE("power of the term: " << power << " W/m");
  BOOST_TEST(power < 0.0);
  for (long w = fluid; w < fluid + walls; ++w) BOOST_TEST(d.v.col(w).norm() == 0.0);
}

// The hydrostatic column at rest with dummy walls: every velocity is zero, so the term adds
// nothing and the first right-hand side is bit-identical with and without it.
BOOST_AUTO_TEST_CASE(column_at_rest_is_untouched) {
  for (const std::string formulation : {"corrected", "standard-corrected"}) {
    const auto on = molsph_test::compose_at_start("hydrostatic-column", formulation, {"walls=dummy", "dx=0.1"});
    const auto off =
        molsph_test::compose_at_start("hydrostatic-column", formulation, {"walls=dummy", "dx=0.1", "wall_alpha=0"});
    BOOST_TEST(on->ydot == off->ydot, formulation);
  }
}

// Where no wall particle is in the sums (the drop; the Lennard-Jones walls) wall_alpha means
// nothing: a value other than the formulation's default is refused naming the key, the default
// (which every config.toml lists) passes.
BOOST_AUTO_TEST_CASE(refused_without_dummy_walls) {
  const auto refused = [](const std::string& scene, const std::string& formulation,
                          const std::vector<std::string>& assignments) {
    BOOST_CHECK_EXCEPTION((void)molsph_test::compose_at_start(scene, formulation, assignments), InputError,
                          [](const InputError& e) {
                            return std::string(e.what()).find("wall_alpha = ") != std::string::npos &&
                                   std::string(e.what()).find("dummy walls") != std::string::npos;
                          });
  };
  refused("elliptical-drop", "standard", {"particles=100", "wall_alpha=0.3"});
  refused("dam-break", "corrected", {"dx=0.2", "wall_alpha=0.7"});
  BOOST_CHECK_NO_THROW((void)molsph_test::compose_at_start("dam-break", "corrected", {"dx=0.2", "wall_alpha=1"}));
  BOOST_CHECK_NO_THROW(
      (void)molsph_test::compose_at_start("elliptical-drop", "standard", {"particles=100", "wall_alpha=0"}));
}

BOOST_AUTO_TEST_SUITE_END()
