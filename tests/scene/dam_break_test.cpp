// The dam-break scenes (paper sec. 7.2): geometry validation before any particle is made, the
// wall layout, the hydrostatic start, composition of the body forces (only what a scene
// declares) and the diagnostics on hand-made states; runs through the driver are in
// dam_break_runs_test.cpp.
#include <boost/test/unit_test.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "molsph/core/error.hpp"
#include "molsph/system/sph_system.hpp"
#include "molsph/driver/run.hpp"
#include "molsph/formulation/registry.hpp"
#include "molsph/neighbour/registry.hpp"
#include "molsph/physics/gravity.hpp"
#include "molsph/scene/dam_break.hpp"
#include "molsph/scene/elliptical_drop.hpp"
#include "molsph/wall/lennard_jones_wall.hpp"
#include "molsph/system/make_system.hpp"
#include "../support/run_outputs.hpp"
#include "dam_break_support.hpp"

using namespace molsph;
namespace fs = std::filesystem;

using namespace molsph_test;

BOOST_AUTO_TEST_SUITE(dam_break)

// Every invalid geometry is refused with an InputError that names the problem; the ParameterSet
// refuses negative and zero sizes by their declared range (open at 0: what --help prints)
// before the geometry is even assembled.
BOOST_AUTO_TEST_CASE(invalid_geometry_is_refused) {
  BOOST_TEST(refused(false, {"column_width=-1"}, "column_width=-1 is out of range"));
  BOOST_TEST(refused(false, {"dx=-0.01"}, "dx=-0.01 is out of range"));
  BOOST_TEST(refused(false, {"column_width=0"}, "column_width=0 is out of range (0, 10000]"));
  BOOST_TEST(refused(false, {"tank_height=0"}, "tank_height=0 is out of range (0, 10000]"));
  BOOST_TEST(refused(false, {"column_width=5"}, "column_width = 5 > tank_length = 4"));
  BOOST_TEST(refused(false, {"column_height=9"}, "column_height = 9 > tank_height = 8"));
  BOOST_TEST(refused(false, {"dx=0.03"}, "must divide column_width"));
  BOOST_TEST(refused(false, {"dx=0.02", "lj_r0=0.005"}, "lj_r0 = 0.005 must be at least dx/2"));
  BOOST_TEST(refused(false, {"gravity=0"}, "gravity=0 is out of range (0, 1000]"));
  // A lattice of 2e10 particles is refused from its size alone: nothing is allocated first.
  BOOST_TEST(refused(false, {"dx=0.00001"}, "more than"));
  // The slope: downstream of the column, inside the tank, rising but not vertical.
  BOOST_TEST(refused(true, {"slope_start=0.5"}, "slope_start = 0.5 must lie in [column_width, tank_length)"));
  BOOST_TEST(refused(true, {"slope_start=4"}, "slope_start = 4 must lie in"));
  BOOST_TEST(refused(true, {"slope_angle_deg=0"}, "slope_angle_deg=0 is out of range (0, 90)"));
  BOOST_TEST(refused(true, {"slope_angle_deg=90"}, "slope_angle_deg=90 is out of range (0, 90)"));
  BOOST_TEST(refused(true, {"slope_angle_deg=80"}, "the slope leaves the tank"));  // 2 tan 80 = 11.3 m > 8 m
  BOOST_TEST(refused(true, {"slope_angle_deg=60", "tank_height=3"}, "the slope leaves the tank"));  // 3.46 > 3
}

// Borderline geometries that are valid: a column as wide as the tank (water at rest), a column
// as tall as the walls, a slope whose top meets the top of the far wall, a slope starting at the
// column's face.
BOOST_AUTO_TEST_CASE(borderline_geometry_is_accepted) {
  const DamBreakScene flat(false), slope(true);
  BOOST_CHECK_NO_THROW((void)flat.build(params_for(flat, {"column_width=4", "dx=0.1"})));
  BOOST_CHECK_NO_THROW((void)flat.build(params_for(flat, {"column_height=8", "dx=0.1"})));
  const double top_angle = std::atan(8.0 / 2.0) * 180.0 / M_PI;  // reaches y = 8 at x = 4
  BOOST_CHECK_NO_THROW((void)slope.build(params_for(slope, {"dx=0.1", fmt::format("slope_angle_deg={:.17g}", top_angle - 1e-9)})));
  BOOST_CHECK_NO_THROW((void)slope.build(params_for(slope, {"dx=0.1", "slope_start=1"})));
}

// Composition: the drop declares no body force and no boundary; the dam break exactly gravity
// and the wall force, so the system evaluates nothing else.
BOOST_AUTO_TEST_CASE(only_declared_forces_are_composed) {
  const EllipticalDrop drop;
  ParameterSet pd;
  declare_formulation_parameters("standard", pd);
  drop.declare_parameters(pd);
  const SceneSetup<2> d = drop.build(pd);
  BOOST_TEST(d.forces.empty());
  BOOST_TEST(d.boundary.cols() == 0);

  for (bool slope : {false, true}) {
    const DamBreakScene scene(slope);
    const SceneSetup<2> s = scene.build(params_for(scene, {"dx=0.1"}));
    BOOST_REQUIRE(s.forces.size() == 2u);
    BOOST_TEST(std::string(s.forces[0]->name()) == "gravity");
    BOOST_TEST(std::string(s.forces[1]->name()) == "lennard-jones-wall");
    BOOST_TEST(s.boundary.cols() > 0);
  }
}

// Gravity adds exactly (0, -g) to every particle's acceleration, whatever the state.
BOOST_AUTO_TEST_CASE(gravity_adds_g_to_every_particle) {
  Gravity<2> gravity = Gravity<2>::downward(9.81);
  const StateLayout<2> layout{3};
  std::vector<double> state(layout.size(), 0.37);
  Eigen::Matrix2Xd acc(2, 3);
  acc << 1.0, 2.0, 3.0, 4.0, 5.0, 6.0;
  const Eigen::Matrix2Xd before = acc;
  gravity.add(0.0, ConstStateView<2>(layout, state.data()), acc);
  BOOST_TEST((acc.row(0) - before.row(0)).norm() == 0.0);
  for (long i = 0; i < 3; ++i) BOOST_TEST(acc(1, i) == before(1, i) - 9.81);
}

// The layout: the lattice fills the column exactly (mass = sum rho dx^2 with each cell inside
// the column), boundary particles lie on the lines r0 - dx/2 behind the surfaces, no more than
// r0/2 apart, and the first fluid row is exactly r0 from them, so eq. (40) exerts no force at
// t = 0 (|f| below 1e-9 D / r0: the distances equal r0 up to rounding).
BOOST_AUTO_TEST_CASE(layout_of_column_and_walls) {
  for (bool slope : {false, true}) {
    const DamBreakScene scene(slope);
    const ParameterSet p = params_for(scene, {});
    const SceneSetup<2> s = scene.build(p);
    const DamBreakGeometry g = scene.geometry(p);
    BOOST_TEST(s.x.cols() == 50 * 100);
    BOOST_TEST(s.x.row(0).minCoeff() == 0.5 * g.dx, boost::test_tools::tolerance(1e-12));
    BOOST_TEST(s.x.row(0).maxCoeff() == g.column_width - 0.5 * g.dx, boost::test_tools::tolerance(1e-12));
    BOOST_TEST(s.x.row(1).maxCoeff() == g.column_height - 0.5 * g.dx, boost::test_tools::tolerance(1e-12));
    const double o = g.wall_offset();
    const double a = g.slope_angle_deg * M_PI / 180.0;
    for (long k = 0; k < s.boundary.cols(); ++k) {
      const double bx = s.boundary(0, k), by = s.boundary(1, k);
      const bool on_back = std::abs(bx + o) < 1e-12, on_far = std::abs(bx - g.tank_length - o) < 1e-12;
      const bool on_floor = std::abs(by + o) < 1e-12;
      const bool on_slope = slope && std::abs((bx - g.slope_start) * std::sin(a) - by * std::cos(a) - o) < 1e-12;
      BOOST_TEST((on_back || on_far || on_floor || on_slope), "boundary particle " << k << " off the walls");
      BOOST_TEST(by <= g.tank_height + 1e-12);
    }
    for (long k = 0; k + 1 < s.boundary.cols(); ++k)
      BOOST_TEST((s.boundary.col(k + 1) - s.boundary.col(k)).norm() <= 0.5 * g.r0 * (1.0 + 1e-12));

    LennardJonesWall<2> wall(s.boundary, LennardJonesLaw{98.1, g.r0});
    std::vector<double> state(5 * s.x.cols(), 0.0);
    StateView<2> st(StateLayout<2>{s.x.cols()}, state.data());
    st.x = s.x;
    Eigen::Matrix2Xd acc = Eigen::Matrix2Xd::Zero(2, s.x.cols());
    wall.add(0.0, ConstStateView<2>(st), acc);
    BOOST_TEST(acc.colwise().norm().maxCoeff() < 1e-9 * 98.1 / g.r0);
    for (long i = 0; i < s.x.cols(); ++i) BOOST_TEST((tank_place(g, s.x(0, i), s.x(1, i)) == TankPlace::inside));
  }
}

// The hydrostatic start: dp/dy = -rho g between neighbouring rows (central difference of the
// exact solution: the error is O(dx^2 p''' / p') ~ (dx / (c0^2/g))^2, below 1e-8 relative; 1e-7),
// p ~ rho0 g dx/2 in the top row, and m = rho dx^2.
BOOST_AUTO_TEST_CASE(hydrostatic_initial_density) {
  const DamBreakScene scene(false);
  const ParameterSet p = params_for(scene, {});
  const SceneSetup<2> s = scene.build(p);
  const double g = 9.81, dx = 0.02;
  const TaitEos& eos = s.model->eos;
  const long rows = 100;
  for (long j = 0; j + 1 < rows; ++j) {  // column i = 0: particles j and j + 1
    const double dp = (eos.pressure(s.rho[j + 1]) - eos.pressure(s.rho[j])) / dx;
    BOOST_TEST(dp == -0.5 * (s.rho[j] + s.rho[j + 1]) * g, boost::test_tools::tolerance(1e-7));
  }
  BOOST_TEST(eos.pressure(s.rho[rows - 1]) == eos.rho0 * g * 0.5 * dx, boost::test_tools::tolerance(1e-4));
  BOOST_TEST(s.model->mass[0] == s.rho[0] * dx * dx, boost::test_tools::tolerance(1e-15));
  // c0 = 10 sqrt(2 g H) and the resulting density range: the bottom is 0.5 % denser than rho0.
  BOOST_TEST(eos.c0() == 10.0 * std::sqrt(2.0 * g * 2.0), boost::test_tools::tolerance(1e-12));
  BOOST_TEST(s.rho[0] / eos.rho0 - 1.0 < 0.006);
}

// The diagnostics on a hand-made state (default geometry: dx = r0 = 0.02, boundary lines 0.01
// behind the surfaces, tank 4 x 8): each measure against its definition in paper/dam_break.md.
BOOST_AUTO_TEST_CASE(diagnostics_on_a_hand_made_state) {
  DamBreakGeometry g;
  auto model = std::make_shared<SphModel<2>>();
  model->eos.B = TaitEos::stiffness_for(62.64, 1000.0, 7.0);
  const long n = 8;
  model->mass = Eigen::VectorXd::LinSpaced(n, 1.0, 8.0);
  const Vectors2 b = boundary_particles(g);
  const LennardJonesLaw law{98.1, 0.02};
  DamBreakDiagnostics diag(g, 9.81, model, b, law);

  std::vector<double> state(5 * n, 0.0);
  StateView<2> s(StateLayout<2>{n}, state.data());
  s.x << 0.01, 2.5, 3.0, 0.005, -0.02, 1.0, 1.0, 3.995,   // x
      0.01, 0.015, 0.03, 1.2, 0.5, 8.5, -0.015, 0.5;       // y
  s.v.setZero();
  s.v(0, 1) = 3.0;
  s.v(1, 2) = -4.0;
  s.rho.setConstant(1000.0);
  s.rho[0] = 1010.0;
  const double t = 0.3;
  const std::vector<double> m = diag.measure(t, ConstStateView<2>(s), std::nan(""));
  const std::vector<std::string> c = diag.columns();
  auto col = [&](const std::string& name) {
    for (std::size_t k = 0; k < c.size(); ++k)
      if (c[k] == name) return m[k];
    BOOST_FAIL("no column " << name);
    return 0.0;
  };
  BOOST_TEST(col("T") == t * std::sqrt(2.0 * 9.81 / 1.0), boost::test_tools::tolerance(1e-15));
  // Touching the floor: y < dx = 0.02 (particles 0, 1 and the penetrated 6 at y = -0.015, 0.015
  // from the floor surface); particle 2 at y = 0.03 does not touch. Largest x + dx/2: 2.51.
  BOOST_TEST(col("front") == 2.51, boost::test_tools::tolerance(1e-14));
  BOOST_TEST(col("Z") == 2.51, boost::test_tools::tolerance(1e-14));
  // Touching the back wall: x < dx (particles 0, 3, and 4 behind it); highest y + dx/2 = 1.21.
  BOOST_TEST(col("column_height") == 1.21, boost::test_tools::tolerance(1e-14));
  BOOST_TEST(col("eta") == 0.605, boost::test_tools::tolerance(1e-14));
  BOOST_TEST(col("kinetic_energy") == 0.5 * 2.0 * 9.0 + 0.5 * 3.0 * 16.0, boost::test_tools::tolerance(1e-14));
  double pe = 0.0, we = 0.0;
  for (long i = 0; i < n; ++i) {
    pe += model->mass[i] * 9.81 * s.x(1, i);
    for (long k = 0; k < b.cols(); ++k) we += model->mass[i] * law.potential((s.x.col(i) - b.col(k)).squaredNorm());
  }
  BOOST_TEST(col("potential_energy") == pe, boost::test_tools::tolerance(1e-13));
  BOOST_TEST(col("wall_energy") == we, boost::test_tools::tolerance(1e-12));
  BOOST_TEST(we > 0.0);  // particles 4 (behind the back wall), 6 (under the floor), 7 (at the far wall) are in reach
  // Only particle 0 is compressed: its internal energy by the midpoint rule on 1e5 intervals of
  // int p/rho^2 (error ~1e-11 relative; 1e-8).
  double ie = 0.0;
  const int q = 100000;
  for (int k = 0; k < q; ++k) {
    const double r = 1000.0 + (k + 0.5) * 10.0 / q;
    ie += model->eos.pressure(r) / (r * r) * 10.0 / q;
  }
  BOOST_TEST(col("internal_energy") == model->mass[0] * ie, boost::test_tools::tolerance(1e-8));
  // Particle 4 behind the back wall's line (x < -0.01), 6 under the floor's (y < -0.01):
  // penetrated; particle 5 above the walls: escaped; 7 is 0.005 in front of the far wall: inside.
  BOOST_TEST(col("penetrated") == 2.0);
  BOOST_TEST(col("escaped") == 1.0);
}

// wall_failure = stop (the default): a fluid particle behind a wall or above the walls ends the
// run at the step that put it there, as unstable, naming the particle and what happened; with
// wall_failure = count the same states pass (they are only counted in series.csv).
BOOST_AUTO_TEST_CASE(a_particle_outside_the_tank_stops_the_run) {
  const DamBreakScene scene(true);
  for (const bool stop : {true, false}) {
    ParameterSet p = params_for(scene, {"dx=0.1", stop ? "wall_failure=stop" : "wall_failure=count"});
    SceneSetup<2> s = scene.build(p);
    BOOST_TEST((s.model->containment != nullptr) == stop);
    const auto system = make_system(s, SystemChoices{"standard", "cubic-spline", "cell-list", 0.1}, p);
    SphSystem<2>& sys = *system;
    std::vector<double> y(static_cast<std::size_t>(sys.size()));
    StateView<2> v(sys.layout(), y.data());
    load_initial_state(s, sys.layout(), y.data());
    BOOST_CHECK_NO_THROW(sys.check_state(0.0, y.data()));  // the initial column is inside
    const auto expect = [&](const Eigen::Vector2d& where, const std::string& needle) {
      const Eigen::Vector2d keep = v.x.col(7);
      v.x.col(7) = where;
      if (!stop) {
        BOOST_CHECK_NO_THROW(sys.check_state(0.5, y.data()));
      } else {
        try {
          sys.check_state(0.5, y.data());
          BOOST_ERROR("no UnstableError for a particle at " << where.transpose());
        } catch (const UnstableError& e) {
          const std::string m = e.what();
          BOOST_TEST(m.find("particle 7 ") == 0, m);
          BOOST_TEST(m.find(needle) != std::string::npos, m);
          BOOST_TEST(m.find("t = 0.5") != std::string::npos, m);
        }
      }
      v.x.col(7) = keep;
    };
    // The boundary lines lie r0 - dx/2 = 0.05 behind the surfaces (r0 = dx = 0.1).
    expect({0.5, -0.06}, "passed through a wall");   // under the floor's line
    expect({-0.06, 0.5}, "passed through a wall");   // behind the back wall's
    expect({4.06, 7.0}, "passed through a wall");    // behind the far wall's
    expect({3.5, 1.0}, "passed through a wall");     // under the slope's (foot at x = 2, 45 degrees)
    expect({1.0, 8.01}, "escaped over the walls");   // above tank_height = 8
  }
}

// With the slope, "touching the bottom" follows the slope, and runup is the highest centre of
// fluid touching it; a particle under the slope's boundary line has penetrated it.
BOOST_AUTO_TEST_CASE(slope_diagnostics_on_a_hand_made_state) {
  DamBreakGeometry g;
  g.slope = true;  // foot at x = 2, slope_angle_deg = 45 by default
  auto model = std::make_shared<SphModel<2>>();
  model->eos.B = 1e5;
  const long n = 4;
  model->mass = Eigen::VectorXd::Ones(n);
  DamBreakDiagnostics diag(g, 9.81, model, boundary_particles(g), LennardJonesLaw{98.1, 0.02});
  std::vector<double> state(5 * n, 0.0);
  StateView<2> s(StateLayout<2>{n}, state.data());
  const double a = g.slope_angle_deg * M_PI / 180.0;
  auto on_slope = [&](double along, double off) {  // a point `along` up the slope, `off` above it
    return Eigen::Vector2d(2.0 + along * std::cos(a) - off * std::sin(a), along * std::sin(a) + off * std::cos(a));
  };
  s.x.col(0) = on_slope(1.0, 0.015);   // touching the slope
  s.x.col(1) = on_slope(1.5, 0.03);    // above it, not touching
  s.x.col(2) = on_slope(0.5, -0.015);  // behind the slope's boundary line (0.01 under the surface)
  s.x.col(3) << 1.0, 1.0;              // in the water, touching nothing
  for (long i = 0; i < n; ++i) s.rho[i] = model->eos.rho0;
  const std::vector<double> m = diag.measure(0.0, ConstStateView<2>(s), std::nan(""));
  const std::vector<std::string> c = diag.columns();
  BOOST_REQUIRE(c.back() == "runup");
  BOOST_TEST(m.back() == s.x(1, 0), boost::test_tools::tolerance(1e-15));
  BOOST_TEST(m[1] == std::max(s.x(0, 0), s.x(0, 2)) + 0.01, boost::test_tools::tolerance(1e-14));  // front
  BOOST_TEST(m[10] == 1.0);  // penetrated
  BOOST_TEST(m[11] == 0.0);  // escaped
}

BOOST_AUTO_TEST_SUITE_END()
