// The wall force of eq. (40): its sign, reach and potential; the fluid-wall pair search against
// a scan of every boundary particle; the argument that no fluid particle slips between two
// boundary particles, computed from the scene's own layout; and the extreme of the wall model,
// a single fluid particle thrown at the walls at the largest speed the dam break can produce.
#include <boost/test/unit_test.hpp>

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "molsph/system/sph_system.hpp"
#include "molsph/core/sundials_handles.hpp"
#include "molsph/formulation/registry.hpp"
#include "molsph/integrator/registry.hpp"
#include "molsph/neighbour/registry.hpp"
#include "molsph/physics/gravity.hpp"
#include "molsph/scene/dam_break.hpp"
#include "molsph/wall/lennard_jones_wall.hpp"

using namespace molsph;

namespace {

constexpr double kG = 9.81, kH = 2.0;  // the scene's defaults
const LennardJonesLaw kLaw{5.0 * kG * kH, 0.02};

/// The force per unit mass of the whole wall at x, by a scan of every boundary particle.
Eigen::Vector2d brute_force(const Vectors2& boundary, const LennardJonesLaw& law, const Eigen::Vector2d& x) {
  Eigen::Vector2d f = Eigen::Vector2d::Zero();
  for (long k = 0; k < boundary.cols(); ++k) {
    const Eigen::Vector2d d = x - boundary.col(k);
    f += law.factor(d.squaredNorm()) * d;
  }
  return f;
}

double wall_potential(const Vectors2& boundary, const LennardJonesLaw& law, const Eigen::Vector2d& x) {
  double u = 0.0;
  for (long k = 0; k < boundary.cols(); ++k) u += law.potential((x - boundary.col(k)).squaredNorm());
  return u;
}

/// The same two sums over the boundary particles within r0 only, through the cell grid (which
/// grid_search_matches_a_full_scan_and_scans_little proves finds exactly those): for the
/// many evaluations of the gap scan.
Eigen::Vector2d grid_force(const StaticPointGrid<2>& grid, const LennardJonesLaw& law, const Eigen::Vector2d& x) {
  Eigen::Vector2d f = Eigen::Vector2d::Zero();
  grid.for_each_within(x, [&](long, const Eigen::Vector2d& d, double r2) { f += law.factor(r2) * d; });
  return f;
}
double grid_potential(const StaticPointGrid<2>& grid, const LennardJonesLaw& law, const Eigen::Vector2d& x) {
  double u = 0.0;
  grid.for_each_within(x, [&](long, const Eigen::Vector2d&, double r2) { u += law.potential(r2); });
  return u;
}

}  // namespace

BOOST_AUTO_TEST_SUITE(lennard_jones_wall)

// Eq. (40) as printed: f = D[(r0/r)^4 - (r0/r)^2] r/r^2, repulsive inside r0, exactly zero at and
// beyond r0. The values are compared with the formula evaluated independently through pow; the
// bracket is a difference, so the error is measured against its larger term D (r0/r)^4 / r^2
// (a few roundings: 1e-14 of it).
BOOST_AUTO_TEST_CASE(sign_range_and_cutoff) {
  const double D = kLaw.D, r0 = kLaw.r0;
  for (double q : {0.1, 0.3, 0.5, 0.73, 0.9, 0.99, 0.999999}) {
    const double r = q * r0;
    const double expected = D * (std::pow(r0 / r, 4) - std::pow(r0 / r, 2)) / (r * r);
    BOOST_TEST(kLaw.factor(r * r) > 0.0);  // f = factor * (x_fluid - x_boundary): pushes the fluid away
    BOOST_TEST(std::abs(kLaw.factor(r * r) - expected) <= 1e-14 * D * std::pow(r0 / r, 4) / (r * r));
  }
  for (double q : {1.0, 1.0 + 1e-12, 1.5, 10.0, 1e6}) {
    BOOST_TEST(kLaw.factor(q * q * r0 * r0) == 0.0);
    BOOST_TEST(kLaw.potential(q * q * r0 * r0) == 0.0);
  }
  // Continuous at r0: the force just inside is O(D eps / r0), not a jump.
  const double eps = 1e-6, r = (1.0 - eps) * r0;
  BOOST_TEST(kLaw.factor(r * r) * r < 3.0 * D * eps / r0);
}

// The potential U = D/4 ((r0/r)^2 - 1)^2 is the one the force derives from: |f| = -dU/dr,
// checked by a central difference of step 1e-7 r0 (truncation ~1e-14 relative, round-off
// ~1e-9 relative: 1e-7).
BOOST_AUTO_TEST_CASE(force_derives_from_the_potential) {
  const double r0 = kLaw.r0;
  for (double q : {0.2, 0.5, 0.727, 0.9}) {
    const double r = q * r0, e = 1e-7 * r0;
    const double dU = (kLaw.potential((r + e) * (r + e)) - kLaw.potential((r - e) * (r - e))) / (2.0 * e);
    BOOST_TEST(kLaw.factor(r * r) * r == -dU, boost::test_tools::tolerance(1e-7));
  }
  // The head-on turning point r0 / sqrt(1 + 2 sqrt(e / D)) quoted in lennard_jones_wall.hpp.
  const double e = kG * kH, rt = r0 / std::sqrt(1.0 + 2.0 * std::sqrt(e / kLaw.D));
  BOOST_TEST(kLaw.potential(rt * rt) == e, boost::test_tools::tolerance(1e-12));
  BOOST_TEST(rt / r0 == 0.727, boost::test_tools::tolerance(1e-3));
}

// The cell-grid search finds exactly the pairs a scan of all boundary particles finds (forces
// equal to round-off: the same terms summed in another order, 1e-12 relative to the largest), and
// examines only the boundary particles of the 3x3 cells around a fluid particle: none in the
// bulk of the tank, a handful near a wall, out of more than two thousand.
BOOST_AUTO_TEST_CASE(grid_search_matches_a_full_scan_and_scans_little) {
  const DamBreakGeometry g;  // defaults: r0 = dx = 0.02
  const Vectors2 b = boundary_particles(g);
  LennardJonesWall<2> wall(b, kLaw);
  BOOST_TEST(b.cols() > 2000);

  std::mt19937 rng(3);
  std::uniform_real_distribution<double> ux(-0.02, g.tank_length + 0.02), uy(-0.02, 0.04), unit(0.0, 1.0);
  const long n = 4000;
  Eigen::Matrix2Xd x(2, n);
  for (long i = 0; i < n; ++i) {
    // Half near the floor (half of them within r0 of its boundary line at y = -0.01), a quarter
    // near the back wall, a quarter anywhere in the tank.
    if (i % 4 < 2) x.col(i) << ux(rng), uy(rng);
    else if (i % 4 == 2) x.col(i) << uy(rng) - 0.02, 8.0 * unit(rng);
    else x.col(i) << g.tank_length * unit(rng), g.tank_height * unit(rng);
  }
  std::vector<double> state(5 * n, 0.0);
  const StateLayout<2> layout{n};
  StateView<2> s(layout, state.data());
  s.x = x;
  s.rho.setConstant(1000.0);
  Eigen::Matrix2Xd acc = Eigen::Matrix2Xd::Zero(2, n);
  wall.add(0.0, ConstStateView<2>(s), acc);
  long interacting = 0;
  for (long i = 0; i < n; ++i) {
    const Eigen::Vector2d ref = brute_force(b, kLaw, x.col(i));
    if (ref.norm() > 0.0) ++interacting;
    BOOST_TEST((acc.col(i) - ref).norm() <= 1e-12 * std::max(1.0, ref.norm()));
  }
  BOOST_TEST(interacting > n / 4);  // the comparison is not between zeros

  long most = 0;
  for (long i = 0; i < n; ++i) most = std::max(most, wall.grid().candidates(x.col(i)));
  BOOST_TEST_MESSAGE("most boundary particles examined by one query: " << most << " of " << b.cols());
  // 3 cells of side r0 along a wall hold ~6 boundary particles per line, a corner ~12.
  BOOST_TEST(most <= 16);
  const Eigen::Vector2d bulk(2.0, 1.0);
  BOOST_TEST(wall.grid().candidates(bulk) == 0);
}

// The boundary particles are spaced at most r0/2 apart along every wall, and the weakest spot of
// the wall - the midpoint of a gap - holds against (a) the kinetic energy of a particle at twice
// the free-fall speed sqrt(2 g H) and (b) the load of the largest pressure the flow can make, a
// water-hammer pressure rho0 c0 v, on a fluid particle (p / (rho dx) per unit mass). Both are
// computed from the scene's layout; the margins are printed and quoted in dam_break.hpp.
BOOST_AUTO_TEST_CASE(no_fluid_particle_fits_between_two_boundary_particles) {
  for (bool slope : {false, true}) {
    DamBreakGeometry g;
    g.slope = slope;
    const Vectors2 b = boundary_particles(g);
    const LennardJonesLaw law{5.0 * kG * g.column_height, g.r0};
    const StaticPointGrid<2> grid(b, law.r0);
    const double v_max = 2.0 * std::sqrt(2.0 * kG * g.column_height);
    const double c0 = 10.0 * std::sqrt(2.0 * kG * g.column_height);
    const double energy = 0.5 * v_max * v_max;           // per unit mass, = 4 g H
    const double load = c0 * 0.5 * v_max / g.dx;         // rho0 c0 sqrt(2 g H) / (rho0 dx)
    double weakest_barrier = 1e300, weakest_force = 1e300, widest = 0.0;
    for (long k = 0; k + 1 < b.cols(); ++k) {
      const Eigen::Vector2d a = b.col(k), c = b.col(k + 1);
      widest = std::max(widest, (c - a).norm());
      const Eigen::Vector2d mid = 0.5 * (a + c);
      weakest_barrier = std::min(weakest_barrier, grid_potential(grid, law, mid));
      // The largest restoring force along the gap's normal, over the approach to the gap.
      const Eigen::Vector2d t = (c - a).normalized(), nrm(-t.y(), t.x());
      double strongest = 0.0;
      for (int q = 1; q < 400; ++q) {  // z in steps of r0 / 400: the peak (near 0.1 r0) is resolved
        const double z = law.r0 * q / 400.0;
        for (double side : {-1.0, 1.0})
          strongest = std::max(strongest, std::abs(grid_force(grid, law, mid + side * z * nrm).dot(nrm)));
      }
      weakest_force = std::min(weakest_force, strongest);
    }
    BOOST_TEST_MESSAGE((slope ? "slope" : "flat") << ": widest gap " << widest / g.r0 << " r0; weakest barrier "
                                                  << weakest_barrier / (kG * g.column_height) << " g H; weakest force "
                                                  << weakest_force * g.r0 / (kG * g.column_height) << " g H / r0");
    BOOST_TEST(widest <= 0.5 * g.r0 * (1.0 + 1e-12));
    BOOST_TEST(weakest_barrier > 100.0 * energy);
    BOOST_TEST(weakest_force > 100.0 * load);
  }
}

// The extreme of the wall model. One fluid particle in the default tank (gravity, the scene's
// boundary particles, eq. 40 with D = 5 g H, r0 = dx), integrated by the paper's modified Euler
// at the default CFL rule, is thrown at the walls at v = 2 sqrt(2 g H) = 12.5 m/s: the speed of a
// fall from the top of the walls (tank_height = 4 H), above Ritter's front speed 2 sqrt(g H) =
// 8.9 m/s and above anything measured in the runs (paper/dam_break.md). It must come back: never
// behind a boundary line, its normal velocity reversed, and - the wall force being conservative -
// its total energy kept, to the time-stepping error.
struct Throw {
  const char* what;
  Eigen::Vector2d x0, direction;
  Eigen::Vector2d normal;  // inward normal of the wall hit (the diagonal in the corner)
};

BOOST_AUTO_TEST_CASE(a_particle_thrown_at_the_wall_is_turned_back) {
  const DamBreakScene scene(false);
  ParameterSet p;
  declare_formulation_parameters("standard", p);
  scene.declare_parameters(p);
  SceneSetup<2> s = scene.build(p);
  const DamBreakGeometry g = scene.geometry(p);
  const double v = 2.0 * std::sqrt(2.0 * kG * g.column_height), r0 = g.r0;
  const LennardJonesLaw law{5.0 * kG * g.column_height, r0};

  const double s2 = 1.0 / std::sqrt(2.0);
  // Start 2 r0 from the surface, so each throw begins outside the wall's reach.
  const Eigen::Vector2d up(0.0, 1.0), right(1.0, 0.0), diagonal(s2, s2);
  const std::vector<Throw> throws = {
      {"down onto a floor boundary particle", {1.0, 2.0 * r0}, -up, up},
      {"down onto the middle of a floor gap", {1.0 + 0.25 * r0, 2.0 * r0}, -up, up},
      {"left into the back wall", {2.0 * r0, 1.0 + 0.25 * r0}, -right, right},
      {"right into the far wall", {g.tank_length - 2.0 * r0, 0.5}, right, -right},
      {"at 45 degrees onto the floor", {2.0, 2.0 * r0}, {s2, -s2}, up},
      {"grazing the floor at 10 degrees", {2.0, 2.0 * r0}, {std::cos(0.1745), -std::sin(0.1745)}, up},
      {"into the back corner", {2.0 * r0, 2.0 * r0}, -diagonal, diagonal},
  };
  for (const Throw& th : throws) {
    auto model = std::make_shared<SphModel<2>>(*s.model);
    model->mass = Eigen::VectorXd::Constant(1, s.model->mass[0]);
    SphSystem<2> system(model, make_formulation<2>("standard", "cubic-spline", *model, p),
                        make_neighbour_search<2>("cell-list"), 2.0 * model->h, 0.2 * model->h);
    system.add_body_force(std::make_unique<Gravity<2>>(Gravity<2>::downward(kG)));
    system.add_body_force(std::make_unique<LennardJonesWall<2>>(s.boundary, law));
    SundialsContext ctx;
    SerialVector y(system.size(), ctx);
    StateView<2> st(system.layout(), y.data());
    st.x.col(0) = th.x0;
    st.v.col(0) = v * th.direction;
    st.rho[0] = model->eos.rho0;
    auto energy = [&](const StateView<2>& z) {
      return 0.5 * z.v.col(0).squaredNorm() + kG * z.x(1, 0) + wall_potential(s.boundary, law, z.x.col(0));
    };
    const double e0 = energy(st);
    auto integrator = make_integrator("modified-euler");
    StepControl step;  // the default: CFL rule, cfl = 0.3
    step.min_dt = 1e-12;
    integrator->initialize(system, 0.0, y, step);
    // Sampled every 2e-5 s, a fifth of the acoustic step h/c0: the wall is within reach for
    // ~ r0 / v = 1.6e-3 s head-on, so some 80 samples fall inside the collision. The throw ends
    // once the particle moves away from the wall out of its reach (or after 0.2 s).
    double closest = 1e300;
    bool behind = false, back = false;
    for (int k = 1; k <= 10000 && !back; ++k) {
      integrator->advance_to(2e-5 * k);
      const Eigen::Vector2d xk = st.x.col(0);
      behind = behind || tank_place(g, xk.x(), xk.y()) != TankPlace::inside;
      double nearest = 1e300;
      for (long b = 0; b < s.boundary.cols(); ++b) nearest = std::min(nearest, (xk - s.boundary.col(b)).norm());
      closest = std::min(closest, nearest);
      back = nearest > r0 && st.v.col(0).dot(th.normal) > 0.0;
    }
    const double v_in = -v * th.direction.dot(th.normal);  // normal speed towards the wall
    const double v_out = st.v.col(0).dot(th.normal);
    const double e1 = energy(st);
    BOOST_TEST_MESSAGE(th.what << ": closest " << closest / r0 << " r0, normal speed back " << v_out / v_in
                               << " of v, energy change " << (e1 - e0) / e0 << ", steps " << integrator->stats().steps);
    BOOST_TEST(!behind, th.what);
    BOOST_TEST(closest > 0.25 * r0, th.what);     // stopped well before any boundary particle
    BOOST_TEST(back, th.what);
    BOOST_TEST(v_out > 0.9 * v_in, th.what);       // turned back, nearly elastically
    // Modified Euler is second order; at the CFL step the energy error of one collision measured
    // at most 5e-5 of e0 (printed above); 1e-3 bounds it with a margin of 20.
    BOOST_TEST(std::abs(e1 - e0) < 1e-3 * e0, th.what);
  }
}

BOOST_AUTO_TEST_SUITE_END()
