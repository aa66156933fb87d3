// SPHERIC test 2, the 3-D dam break with an obstacle (scene/dam_break_3d.hpp, issue 14 item 2):
// its geometry's refusals, both wall models' particles (the dummy lattice continues the fluid's
// exactly, no gaps or doubles at edges and corners; the Lennard-Jones planes exert nothing at
// t = 0), the containment, and short runs through the driver with both wall models.
#include <boost/test/unit_test.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "../support/run_outputs.hpp"
#include "molsph/core/error.hpp"
#include "molsph/core/state_layout.hpp"
#include "molsph/driver/run.hpp"
#include "molsph/formulation/registry.hpp"
#include "molsph/kernel/cubic_spline.hpp"
#include "molsph/neighbour/static_point_grid.hpp"
#include "molsph/scene/dam_break_3d.hpp"
#include "molsph/system/make_system.hpp"

using namespace molsph;
using namespace molsph_test;
namespace fs = std::filesystem;

namespace {

/// A tank whose every size is a multiple of dx = 0.04, so that the cells (i + 1/2) dx of a fluid
/// lattice filling it continue into every wall's lattice of dummy particles.
Spheric2Geometry aligned_tank() {
  Spheric2Geometry g;
  g.tank_length = 1.2;
  g.tank_width = 0.6;
  g.tank_height = 0.4;
  g.water_length = 0.4;
  g.water_height = 0.2;
  g.obstacle_x = 0.8;
  g.obstacle_length = 0.16;
  g.obstacle_width = 0.2;  // y in [0.2, 0.4]
  g.obstacle_height = 0.12;
  g.dx = 0.04;
  g.r0 = 0.04;
  return g;
}

double shepard_sum(const Eigen::Vector3d& p, const std::vector<Eigen::Vector3d>& pts, const CubicSpline<3>& w,
                   double volume) {
  double s = 0.0;
  for (const auto& q : pts) s += volume * w.value((p - q).norm());
  return s;
}

}  // namespace

BOOST_AUTO_TEST_SUITE(dam_break_3d)

// Every bad geometry is refused, naming what is wrong.
BOOST_AUTO_TEST_CASE(bad_geometry_is_refused) {
  const auto refused = [](auto change, const std::string& why) {
    Spheric2Geometry g;
    change(g);
    try {
      g.validate();
      BOOST_ERROR("accepted: " << why);
    } catch (const InputError& e) {
      BOOST_TEST(std::string(e.what()).find(why) != std::string::npos, e.what());
    }
  };
  Spheric2Geometry{}.validate();  // the defaults build
  refused([](Spheric2Geometry& g) { g.water_length = 4.0; }, "does not fit the tank");
  refused([](Spheric2Geometry& g) { g.obstacle_x = 1.0; }, "downstream of the water");
  refused([](Spheric2Geometry& g) { g.obstacle_x = 3.1; }, "inside the tank");
  refused([](Spheric2Geometry& g) { g.obstacle_width = 1.5; }, "must fit the tank");
  refused([](Spheric2Geometry& g) { g.dx = 0.3; }, "fewer than two particles");
  refused([](Spheric2Geometry& g) { g.r0 = 0.01; }, "at least half the particle spacing");
  refused([](Spheric2Geometry& g) { g.obstacle_length = 0.03; g.r0 = 0.06; }, "too small for walls");
  refused([](Spheric2Geometry& g) { g.dx = 1e-4; }, "more than");
  refused([](Spheric2Geometry& g) { g.dx = std::nan(""); }, "dx must be positive");
}

// The dummy particles continue the fluid's lattice: on a tank whose sizes are multiples of dx,
// the kernel sum sum_j dx^3 W(x - x_j) over a lattice filling the whole fluid region plus the
// dummy particles, at every fluid site within the support of a wall (edges, corners, the obstacle),
// equals its value deep inside: a missing or doubled particle changes it by dx^3 W(r), at least
// 1e-3 of it within the support. Measured agreement ~1e-15 (the sites coincide to round-off); 1e-9.
// Sites within 2h of the open top (no wall above) are skipped.
BOOST_AUTO_TEST_CASE(dummy_walls_complete_the_fluid_lattice) {
  const Spheric2Geometry g = aligned_tank();
  const double dx = g.dx, h = 1.5 * dx;
  const int layers = 3;  // ceil(2h / dx)
  Points<3> normals;
  const Points<3> wall = spheric2_dummy_wall_particles(g, layers, &normals);
  std::vector<Eigen::Vector3d> all;
  for (long k = 0; k < wall.cols(); ++k) {
    all.emplace_back(wall.col(k));
    BOOST_REQUIRE(std::abs(normals.col(k).norm() - 1.0) < 1e-15);
  }
  const Eigen::Vector3d olo = g.obstacle_lo(), ohi = g.obstacle_hi();
  const auto in_obstacle = [&](const Eigen::Vector3d& p) {
    return (p.array() > olo.array()).all() && (p.array() < ohi.array()).all();
  };
  std::vector<Eigen::Vector3d> fluid;
  for (int i = 0; i < 30; ++i)
    for (int j = 0; j < 15; ++j)
      for (int k = 0; k < 10; ++k) {
        const Eigen::Vector3d p((i + 0.5) * dx, (j + 0.5) * dx, (k + 0.5) * dx);
        if (!in_obstacle(p)) fluid.push_back(p);
      }
  all.insert(all.end(), fluid.begin(), fluid.end());
  const CubicSpline<3> w(h);
  const double deep = shepard_sum(Eigen::Vector3d(0.62, 0.3, 0.22), all, w, dx * dx * dx);
  BOOST_TEST(deep == 1.0, boost::test_tools::tolerance(0.01));  // the lattice sum of a normalised kernel
  long near_walls = 0;
  double worst = 0.0;
  for (const auto& p : fluid) {
    if (p.z() > g.tank_height - 2.0 * h) continue;
    const double to_tank = std::min({p.x(), g.tank_length - p.x(), p.y(), g.tank_width - p.y(), p.z()});
    const Eigen::Vector3d outside = (olo - p).cwiseMax(p - ohi).cwiseMax(0.0);
    if (std::min(to_tank, outside.norm()) >= 2.0 * h) continue;
    ++near_walls;
    worst = std::max(worst, std::abs(shepard_sum(p, all, w, dx * dx * dx) / deep - 1.0));
  }
  BOOST_TEST(near_walls > 1000);
  BOOST_TEST(worst < 1e-9, "largest deviation of the kernel sum near a wall: " << worst);
}

// The Lennard-Jones planes: no two boundary particles closer than a quarter of the spacing (the
// planes' shared edges are merged), and at t = 0 the water feels no wall force (its first rows are
// exactly r0 from the planes): |f| below 1e-9 of g on every particle, where a row 0.5 % inside the
// reach would feel about 3 g.
BOOST_AUTO_TEST_CASE(lennard_jones_planes_are_clean_and_quiet_at_rest) {
  DamBreak3dScene scene;
  ParameterSet p;
  declare_formulation_parameters("standard", p);
  scene.declare_parameters(p);
  p.set("dx", "0.04");
  const SceneSetup<3> s = scene.build(p);
  const Points<3>& b = s.boundary;
  const double spacing = 0.5 * 0.04;
  const StaticPointGrid<3> grid(b, 0.25 * spacing);
  long close = 0;
  for (long i = 0; i < b.cols(); ++i)
    grid.for_each_within(b.col(i), [&](long j, const Eigen::Vector3d&, double) { close += j != i; });
  BOOST_TEST(close == 0);
  Points<3> acc = Points<3>::Zero(3, s.x.cols());
  StateLayout<3> layout;
  layout.particles = s.x.cols();
  std::vector<double> state(static_cast<std::size_t>(layout.size()), 0.0);
  load_initial_state(s, layout, state.data());
  bool found = false;
  for (const auto& f : s.forces)
    if (std::string(f->name()) == "lennard-jones-wall") {
      found = true;
      f->add(0.0, ConstStateView<3>(layout, state.data()), acc);
    }
  BOOST_TEST(found);
  BOOST_TEST(acc.colwise().norm().maxCoeff() < 1e-9 * 9.81);
}

// Containment: a particle behind a plane below the walls' top has penetrated, one above the top
// outside the footprint has escaped, one above the tank is airborne (inside).
BOOST_AUTO_TEST_CASE(containment_names_where_a_particle_is) {
  const Spheric2Geometry g;
  const Tank3Limits t(g);
  BOOST_TEST((tank3_place(t, {1.0, 0.5, 0.3}) == Tank3Place::inside));
  BOOST_TEST((tank3_place(t, {1.0, 0.5, 1.5}) == Tank3Place::inside));   // airborne over the tank
  BOOST_TEST((tank3_place(t, {1.0, 1.2, 1.5}) == Tank3Place::escaped));  // over a side wall's top
  BOOST_TEST((tank3_place(t, {1.0, 0.5, -0.05}) == Tank3Place::penetrated));
  BOOST_TEST((tank3_place(t, {-0.05, 0.5, 0.3}) == Tank3Place::penetrated));
  BOOST_TEST((tank3_place(t, {1.0, 1.05, 0.3}) == Tank3Place::penetrated));
  BOOST_TEST((tank3_place(t, {2.5, 0.5, 0.05}) == Tank3Place::penetrated));  // inside the obstacle
  BOOST_TEST((tank3_place(t, {2.5, 0.5, 0.2}) == Tank3Place::inside));       // above it
  Spheric2Geometry open = g;
  open.obstacle = false;
  BOOST_TEST((tank3_place(Tank3Limits(open), {2.5, 0.5, 0.05}) == Tank3Place::inside));
  const Tank3Containment c(g);
  BOOST_TEST(c.violation(Eigen::Vector3d(2.5, 0.5, 0.05)).find("passed through a wall") != std::string::npos);
}

// Both wall models through the driver at a coarse spacing (dx = 0.1 m, 1 760 particles): the
// column starts to collapse, nothing penetrates, the probe column is written, final.csv is 3-D,
// and the total energy has not grown (the runaway guard's largest rise stays below 1 % of the
// initial potential energy; measured ~1e-4 at dx = 0.04).
BOOST_AUTO_TEST_CASE(both_wall_models_run_through_the_driver) {
  for (const char* walls : {"lennard-jones", "dummy"}) {
    RunOptions o;
    o.scene = "dam-break-3d";
    o.assignments = {"dx=0.1", std::string("walls=") + walls};
    o.t_end = 0.2;
    o.output_every = 0.02;
    o.probes = {"P1=2.42,0.5,0.021"};
    o.output = fs::temp_directory_path() / (std::string("molsph_test_dam_break_3d_") + walls);
    fs::remove_all(o.output);
    o.quiet = true;
    const RunResult r = run_simulation(o);
    BOOST_TEST(r.status == "ok", walls << ": " << r.message);
    const std::string summary = read(o.output / "summary.json");
    BOOST_TEST(json_number(summary, "max_penetrated") == 0);
    BOOST_TEST(json_number(summary, "largest_energy_rise") < 0.01);
    BOOST_TEST(json_number(summary, "front") > 1.3, walls);  // the water has left its 1.2 m of floor
    std::vector<std::string> columns;
    const auto rows = read_series(o.output / "series.csv", columns);
    BOOST_TEST(rows.size() == 11u);
    BOOST_TEST((std::find(columns.begin(), columns.end(), "p_P1") != columns.end()));
    BOOST_TEST(read(o.output / "final.csv").starts_with("id,x,y,z,vx,vy,vz,rho,p,m\n"));
  }
}

// Water filling the whole floor (water_length = tank_length = 1 m, no obstacle) is a column at
// rest: with dummy walls it stays at rest. Measured at dx = 0.1 m over 0.5 s (the largest speed
// comes in the first 0.2 s, the start's small imbalance ringing down): the rms speed
// sqrt(2 KE / M) is at most 0.027 m/s, 1.2 % of sqrt(g H) = 2.32 m/s; the bound 2 % is issue 11's
// criterion for the 2-D column. (The Lennard-Jones walls carry the column on a spring, as in 2-D:
// rms speeds up to 0.38 m/s, measured the same way; not a property to test.)
BOOST_AUTO_TEST_CASE(a_column_at_rest_stays_at_rest) {
  RunOptions o;
  o.scene = "dam-break-3d";
  o.assignments = {"dx=0.1", "tank_length=1", "water_length=1", "obstacle=off", "walls=dummy"};
  o.t_end = 0.5;
  o.output_every = 0.05;
  o.output = fs::temp_directory_path() / "molsph_test_column_3d_dummy";
  fs::remove_all(o.output);
  o.quiet = true;
  const RunResult r = run_simulation(o);
  BOOST_TEST(r.status == "ok", r.message);
  std::vector<std::string> columns;
  const auto rows = read_series(o.output / "series.csv", columns);
  BOOST_TEST_REQUIRE(rows.size() == 11u);
  const auto ke = static_cast<std::size_t>(std::find(columns.begin(), columns.end(), "kinetic_energy") - columns.begin());
  BOOST_REQUIRE(ke < columns.size());
  const double mass = 1000.0 * 1.0 * 1.0 * 0.55;  // within the start's density variation (0.3 %)
  double largest = 0.0;
  for (const auto& row : rows) largest = std::max(largest, std::sqrt(2.0 * row[ke] / mass));
  BOOST_TEST_MESSAGE("largest rms speed " << largest << " m/s");
  BOOST_TEST(largest < 0.02 * std::sqrt(9.81 * 0.55), "rms speed " << largest);
  BOOST_TEST(json_number(read(o.output / "summary.json"), "max_penetrated") == 0);
}

BOOST_AUTO_TEST_SUITE_END()
