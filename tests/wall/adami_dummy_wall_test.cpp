// Dummy walls inside the sums (wall/adami_dummy_wall.hpp, system/wall_particles_in_sums.hpp):
// the layout fills the solid to the support's depth without gaps or duplicates, the walls
// complete every fluid particle's support exactly on the tank's lattice, the extrapolated wall
// pressure continues the hydrostatic field, a column at rest is held at rest by its first
// right-hand side (where the Lennard-Jones walls let the bottom row fall), and the wall
// particles' rows never reach the integrated state. Cheap (dx = 0.1-0.05, no time stepping), so
// the sanitizer preset runs it; the runs are in scene/hydrostatic_column_test.cpp and
// scene/dam_break_runs_test.cpp.
#include <boost/test/data/monomorphic.hpp>
#include <boost/test/data/test_case.hpp>
#include <boost/test/unit_test.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "molsph/core/error.hpp"
#include "molsph/kernel/cubic_spline.hpp"
#include "molsph/scene/dam_break.hpp"
#include "molsph/scene/scene.hpp"
#include "molsph/system/make_system.hpp"
#include "../support/composed_system.hpp"

namespace bdata = boost::unit_test::data;
using namespace molsph;

namespace {

constexpr double kG = 9.81, kH = 2.0, kRho0 = 1000.0;
const std::vector<std::string> kFormulations = {"standard", "corrected", "standard-corrected"};

std::unique_ptr<molsph_test::ComposedSystem> build(const std::string& scene_name, const std::string& formulation,
                                                   const std::vector<std::string>& assignments) {
  return molsph_test::compose_at_start(scene_name, formulation, assignments);
}

DamBreakGeometry tank(double dx, bool slope) {
  DamBreakGeometry g;
  g.dx = dx;
  g.r0 = dx;
  g.slope = slope;
  return g;
}

/// Distance from p to the vertical segment x = x0, y in [y0, y1].
double vertical_distance(const Eigen::Vector2d& p, double x0, double y0, double y1) {
  return std::hypot(p.x() - x0, p.y() - std::clamp(p.y(), y0, y1));
}

/// Depth of a point below the fluid's region (0 inside it): its distance to the nearest surface
/// (back wall, floor and slope, far wall) when it lies in the solid.
double depth_in_solid(const DamBreakGeometry& g, const Eigen::Vector2d& p) {
  const double L = g.tank_length;
  const bool solid = p.x() < 0.0 || p.x() > L || p.y() < g.slope_height(p.x());
  if (!solid) return 0.0;
  return std::min({vertical_distance(p, 0.0, 0.0, g.tank_height), g.bottom_distance(p.x(), p.y()),
                   vertical_distance(p, L, g.slope_height(L), g.tank_height)});
}

/// The exact hydrostatic pressure of the scene's Tait column at height y (dam_break.cpp's
/// start, continued below the floor).
double hydrostatic_pressure(const TaitEos& eos, double y) {
  const double k = (eos.gamma - 1.0) / eos.gamma;
  const double P = std::pow(1.0 + k * eos.rho0 * kG * (kH - y) / eos.B, 1.0 / k);
  return eos.B * (P - 1.0);
}

}  // namespace

BOOST_AUTO_TEST_SUITE(dummy_wall)

// On the flat tank the layers are the fluid's own lattice continued into the walls: three
// layers (2h = 2.6 dx) behind the back wall and the far wall up to the tank's top, under the
// floor, and in each bottom corner the 3 x 3 block without its farthest point (at 3.54 dx from
// the corner, beyond the 3 dx kept): a count known in closed form, no two points closer than dx.
BOOST_DATA_TEST_CASE(flat_tank_layers_are_the_lattice_continued, bdata::make({0.1, 0.05}), dx) {
  const DamBreakGeometry g = tank(dx, false);
  const Vectors2 w = dummy_wall_particles(g, 3);
  const long rows = std::lround(g.tank_height / dx), columns = std::lround(g.tank_length / dx);
  BOOST_TEST(w.cols() == 3 * (2 * rows + columns) + 2 * 8);
  double nearest = std::numeric_limits<double>::infinity();
  for (long a = 0; a < w.cols(); ++a) {
    // Every point on a lattice site (i + 1/2) dx and behind a surface by (k + 1/2) dx, k < 3.
    for (int c = 0; c < 2; ++c) {
      const double site = w(c, a) / dx - 0.5;
      BOOST_TEST(std::abs(site - std::round(site)) < 1e-9);
    }
    const double d = depth_in_solid(g, w.col(a));
    BOOST_TEST((d > 0.0 && d < 3.0 * dx), "point " << a << " at depth " << d);
    for (long b = a + 1; b < w.cols(); ++b) nearest = std::min(nearest, (w.col(a) - w.col(b)).norm());
  }
  BOOST_TEST(nearest == dx, boost::test_tools::tolerance(1e-9));
}

// With the slope the slope's lattice is turned with it and meets the floor's and the far wall's
// along the lines where the nearest surface changes. Two checks: no hole - every point of the
// solid within the kernel support 2h = 2.6 dx of the fluid has a wall particle within 0.9 dx (a
// square lattice's farthest point from its sites is 0.707 dx; the joints add the wedge the two
// lattices leave between them: measured 0.707 dx at dx = 0.1 and 0.750 dx at dx = 0.05 on a
// dx/4 sample grid; one missing site would leave a point at dx from every particle) - and no
// pile-up: no two particles closer than 0.5 dx (the joints bring two lattices' rows to 0.54 dx at
// the closest, measured; a duplicated point or row would give 0).
BOOST_DATA_TEST_CASE(slope_layers_leave_no_hole_and_no_pile_up, bdata::make({0.1, 0.05}), dx) {
  const DamBreakGeometry g = tank(dx, true);
  const Vectors2 w = dummy_wall_particles(g, 3);
  double nearest = std::numeric_limits<double>::infinity();
  for (long a = 0; a < w.cols(); ++a) {
    const double d = depth_in_solid(g, w.col(a));
    BOOST_TEST((d > 0.0 && d < 3.0 * dx), "point " << a << " at depth " << d);
    for (long b = a + 1; b < w.cols(); ++b) nearest = std::min(nearest, (w.col(a) - w.col(b)).norm());
  }
  BOOST_TEST(nearest >= 0.5 * dx);
  double largest_gap = 0.0;
  const double step = 0.25 * dx;
  for (double x = -3.0 * dx; x <= g.tank_length + 3.0 * dx; x += step)
    for (double y = -3.0 * dx; y <= g.tank_height; y += step) {
      const Eigen::Vector2d p(x, y);
      const double d = depth_in_solid(g, p);
      if (!(d > 0.0 && d <= 2.6 * dx)) continue;
      double gap = std::numeric_limits<double>::infinity();
      for (long a = 0; a < w.cols(); ++a) gap = std::min(gap, (w.col(a) - p).norm());
      largest_gap = std::max(largest_gap, gap);
    }
  BOOST_TEST_MESSAGE("slope, dx = " << dx << ": largest gap " << largest_gap / dx << " dx, closest pair "
                                    << nearest / dx << " dx");
  BOOST_TEST(largest_gap <= 0.9 * dx);
}

// The walls complete the support: on the hydrostatic column's lattice with its walls, every
// fluid particle farther than 2h below the free surface has the Shepard sum sum_j dx^2 W_ij of the
// infinite lattice, to round-off (the same lattice points, summed in another order), corners
// and wall rows included.
BOOST_AUTO_TEST_CASE(walls_complete_every_support_on_the_lattice) {
  const double dx = 0.1;
  const auto b = build("hydrostatic-column", "standard", {"walls=dummy", "dx=0.1"});
  const CubicSpline<2> kernel(1.3 * dx);
  double infinite = 0.0;
  for (int i = -4; i <= 4; ++i)
    for (int j = -4; j <= 4; ++j) infinite += dx * dx * kernel.value(dx * std::hypot(i, j));
  const Vectors2& fluid = b->setup.x;
  const Vectors2& walls = b->setup.dummy_walls->x;
  long checked = 0;
  for (long i = 0; i < fluid.cols(); ++i) {
    if (fluid(1, i) > kH - 2.6 * dx) continue;
    double sum = 0.0;
    for (long j = 0; j < fluid.cols(); ++j) sum += dx * dx * kernel.value((fluid.col(i) - fluid.col(j)).norm());
    for (long j = 0; j < walls.cols(); ++j) sum += dx * dx * kernel.value((fluid.col(i) - walls.col(j)).norm());
    BOOST_TEST(sum == infinite, boost::test_tools::tolerance(1e-12));
    ++checked;
  }
  BOOST_TEST(checked == 10 * 17);
}

// Adami et al.'s extrapolation continues the hydrostatic pressure into the wall: at t = 0 the
// wall particles with fluid within their support, more than 2h under the free surface, carry the
// density whose
// pressure is the exact Tait column's at their height, within 1e-3 rho0 g H. For a pressure linear
// in y and a uniform density the extrapolation is exact; the Tait column's density varies by
// 0.2 % over its height and the pressure is not quite linear, which moves p_w by ~1e-5 rho0 g H;
// the bound leaves room for that and is 100 times below the Lennard-Jones walls' error at the
// floor (-11 % to -19 %, hydrostatic_column_test.cpp).
BOOST_DATA_TEST_CASE(wall_pressure_continues_the_hydrostatic_column, bdata::make(kFormulations), formulation) {
  const auto b = build("hydrostatic-column", formulation, {"walls=dummy", "dx=0.05"});
  const auto* walls = b->system->walls_in_sums();
  BOOST_REQUIRE(walls != nullptr);
  const ConstStateView<2> s = walls->state();
  const TaitEos& eos = b->setup.model->eos;
  double worst = 0.0;
  long checked = 0;
  for (long w = walls->fluid(); w < s.particles(); ++w) {
    if (s.x(1, w) > kH - 2.6 * 0.05) continue;
    bool wet = false;  // fluid within 2h: otherwise nothing to extrapolate (p_w = 0) and no fluid sees it
    for (long f = 0; f < walls->fluid() && !wet; ++f) wet = (s.x.col(f) - s.x.col(w)).norm() < 2.6 * 0.05;
    if (!wet) continue;
    BOOST_TEST(s.v.col(w).norm() == 0.0);
    worst = std::max(worst, std::abs(eos.pressure(s.rho[w]) - hydrostatic_pressure(eos, s.x(1, w))));
    ++checked;
  }
  BOOST_TEST(checked > 0);
  BOOST_TEST(worst <= 1e-3 * kRho0 * kG * kH, "largest error " << worst / (kRho0 * kG * kH) << " rho0 g H");
}

// The first right-hand side of the column at rest. With the Lennard-Jones walls, whose force is
// zero at the initial distance r0, the bottom row has fluid only above it, and the one-sided
// pressure sums drive it into the floor at 39 g (standard) and 70 g (the corrected formulations),
// measured at dx = 0.05. With the walls in the sums the support is complete: the largest |dv/dt|
// of every particle more than 2h below the free surface must drop below 1 % of the
// Lennard-Jones walls' for every formulation (measured: 0.0105 g for standard SPH, 0.20 g for
// both corrected formulations, whose bottom row meets the walls' kernel gradient beside the
// fluid's Shepard-normalised corrected one), and below 0.05 g for standard SPH, whose symmetric
// pressure sum on a complete uniform lattice is exact but for the 0.2 % density variation of the
// Tait column. The walls' rows never reach dy/dt: the fluid's derivative has the fluid's size.
BOOST_DATA_TEST_CASE(column_at_rest_is_held_by_the_walls_in_the_sums, bdata::make(kFormulations), formulation) {
  double largest[2] = {0.0, 0.0};
  for (int model = 0; model < 2; ++model) {
    const std::string walls = model == 0 ? "dummy" : "lennard-jones";
    const auto b = build("hydrostatic-column", formulation, {"walls=" + walls, "dx=0.05"});
    BOOST_TEST(b->system->layout().particles == b->setup.x.cols());
    const ConstStateView<2> y(b->system->layout(), b->y.data());
    const ConstStateView<2> d(b->system->layout(), b->ydot.data());
    double interior = 0.0, bottom = 0.0;  // largest |dv/dt| below H - 2h, and in the bottom row
    for (long i = 0; i < y.particles(); ++i) {
      if (y.x(1, i) > kH - 2.6 * 0.05) continue;
      const double a = d.v.col(i).norm();
      interior = std::max(interior, a);
      if (y.x(1, i) < 0.05) bottom = std::max(bottom, a);
    }
    BOOST_TEST_MESSAGE(formulation << ", " << walls << " walls: largest |dv/dt| / g " << interior / kG
                                   << ", in the bottom row " << bottom / kG);
    largest[model] = interior;
  }
  BOOST_TEST(largest[0] <= 0.01 * largest[1]);
  if (formulation == "standard") BOOST_TEST(largest[0] <= 0.05 * kG);
}

// The Lennard-Jones keys have no meaning for dummy walls, nor wall_slip for the Lennard-Jones
// walls: set to anything but their defaults (which every config.toml lists) they are refused,
// naming the key. At the defaults they pass: a config.toml of either wall model reruns.
BOOST_AUTO_TEST_CASE(keys_of_the_other_wall_model_are_refused) {
  const Scene& scene = find_scene("dam-break");
  for (const std::string key : {"lj_r0=0.03", "lj_D=100"}) {
    const ParameterSet p = scene_parameters(scene, "standard", {"walls=dummy", "dx=0.1", key});
    BOOST_CHECK_EXCEPTION((void)as_scene_of<2>(scene).build(p), InputError, [&](const InputError& e) {
      return std::string(e.what()).find("walls = lennard-jones only") != std::string::npos;
    });
  }
  for (const auto& defaults : std::vector<std::vector<std::string>>{{"walls=dummy", "dx=0.1", "lj_D=0", "lj_r0=0"},
                                                                     {"dx=0.1", "wall_slip=no"}})
    BOOST_CHECK_NO_THROW((void)as_scene_of<2>(scene).build(scene_parameters(scene, "standard", defaults)));
  const ParameterSet p = scene_parameters(scene, "standard", {"dx=0.1", "wall_slip=free"});
  BOOST_CHECK_EXCEPTION((void)as_scene_of<2>(scene).build(p), InputError, [](const InputError& e) {
    return std::string(e.what()).find("wall_slip = free applies to walls = dummy only") != std::string::npos;
  });
}

BOOST_AUTO_TEST_SUITE_END()
