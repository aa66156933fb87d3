// The hydrostatic column (scene/hydrostatic_column.hpp) through the driver with a pressure probe
// at the floor, for each formulation: 2 m of water at rest in a tank 1 m wide, for 2 s, at the
// coarse spacing dx = 0.05 m (20 x 40 particles: seconds a run). The column must stay at rest
// and the probe must read the hydrostatic pressure.
//
// With the Lennard-Jones walls none of the three formulations passes: the walls are outside the
// sums, so the rows next to them have a one-sided support, loaded into the walls at 17-54 g and
// 3.5-23 % short of vertical support at t = 0 (paper/dam_break.md, "The column at rest", with a
// gravity ramp and a stiffer wall tried, neither enough). Each case is marked with the number of
// its assertions that fail (expected_failures: the case fails if more fail, and Boost reports it
// when fewer do), with the measured values below, so that a fix shows and a regression fails.
// The tolerances are not loosened. Measured (Release, modified Euler, CFL 0.3, 2026-12-17):
//   standard:            ok to 2 s; largest speed 0.232 sqrt(g H) (1.03 m/s at t = 0.3 s: the
//                        column drops onto the walls, which only push, and rings; 0.062 sqrt(gH)
//                        over the last 0.5 s); probe -11.3 % at the end, -18.5 % averaged over the
//                        last 0.5 s: the bottom rows rearrange (the first row at y = 0.02 m reads
//                        38.6 kPa, the second 17.7 kPa) and the probe at y = dx sits in that layer.
//                        Higher up standard SPH holds: mean errors +3.0 % at y = 2 dx, +1.4 % at
//                        4 dx, -0.5 % at 6 dx, -0.1 % at 10 dx, -1.4 % at 20 dx.
//   corrected:           (defaults since issue 11: density diffusion, the step rule with the
//                        correction's amplification, alpha = 0.1 as a viscosity) ok to 2 s; largest
//                        speed 0.647 sqrt(g H) (2.87 m/s); probe -23.1 % at the end, -23.6 % over
//                        the last 0.5 s. Before those defaults: unstable at t = 0.12 s (runaway
//                        energy). Its sums have no particles beyond the walls and the
//                        Lennard-Jones walls only push.
//   standard-corrected:  (same defaults) ok to 2 s; largest speed 0.376 sqrt(g H) (1.67 m/s);
//                        probe -59.6 % at the end, -56.1 % over the last 0.5 s. Before: unstable at
//                        t = 0.60 s (runaway energy).
// With the walls inside the sums (walls = dummy, wall/adami_dummy_wall.hpp) the same checks, same
// tolerances, measured (2026-12-17): standard largest speed 0.0053 sqrt(g H), probe -1.14 % at the
// end, -1.07 % over the last 0.5 s: passes. With the corrected formulations' wall viscosity
// (wall_alpha = 1, wall/wall_artificial_viscosity.hpp): standard-corrected 0.0076, +0.54 %, -0.10 %
// (before it: 0.0076, +1.02 %, -0.14 %): passes. corrected, with particle shifting (its default,
// physics/particle_shifting.hpp, zeta = 0.1, measured 2026-12-18): 0.0126 sqrt(g H), +1.84 %,
// +2.07 %: passes; without shifting 0.026 (a mode at the side walls and the floor's centre grows
// from t = 0.3 s; energy rate negative, so a rearrangement, not an energy source), +0.21 %,
// -0.03 %, failing the largest speed; with zeta = 0.4, 0.067 and +8.8 %.
#include <boost/test/unit_test.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "molsph/driver/run.hpp"
#include "../support/run_outputs.hpp"

using namespace molsph;
using namespace molsph_test;
namespace fs = std::filesystem;

namespace {

constexpr double kG = 9.81, kH = 2.0, kRho0 = 1000.0, kDx = 0.05;
// The probe one spacing above the floor, at the centre: the first fluid row is at dx/2 (the
// wall's boundary particles a further r0 - dx/2 = dx/2 below the floor), so the probe's
// support reaches the first row 0.5 dx below it and three rows above. On the initial lattice
// the Shepard reading is 0.30 % below rho0 g (H - y) (the support is cut by the floor, so the
// weights' centre is 0.012 dx above the probe: computed with the lattice of this test).
constexpr double kProbeY = kDx;

struct Reading {
  std::string status;
  double largest_speed = 0.0;  // m/s, largest particle speed over the outputs
  double p_end = 0.0;          // the probe at t = 2 s, Pa
  double p_mean = 0.0;         // the probe averaged over the outputs of the last 0.5 s, Pa
};

Reading run_column(const std::string& formulation, const std::string& walls) {
  const fs::path dir = fs::temp_directory_path() / ("molsph_hydrostatic_" + formulation + "_" + walls);
  fs::remove_all(dir);
  RunOptions o;
  o.scene = "hydrostatic-column";
  o.formulation = formulation;
  o.assignments = {"dx=0.05", "walls=" + walls};
  o.probes = {"floor=0.5,0.05"};
  o.vtk = false;
  o.quiet = true;
  o.output = dir;
  Reading r;
  r.status = run_simulation(o).status;
  r.largest_speed = json_number(read(dir / "summary.json"), "largest_speed");
  std::vector<std::string> header;
  const auto rows = read_series(dir / "series.csv", header);
  const auto column = std::find(header.begin(), header.end(), "p_floor") - header.begin();
  BOOST_REQUIRE(column < static_cast<long>(header.size()));
  BOOST_REQUIRE(!rows.empty());
  r.p_end = rows.back()[static_cast<std::size_t>(column)];
  double sum = 0.0;
  long n = 0;
  for (const auto& row : rows)
    if (row[0] >= 1.5 - 1e-9) {
      sum += row[static_cast<std::size_t>(column)];
      ++n;
    }
  r.p_mean = n > 0 ? sum / static_cast<double>(n) : std::nan("");  // a run that ended before 1.5 s has none
  BOOST_TEST_MESSAGE(formulation << ", " << walls << " walls: status " << r.status << ", largest speed / sqrt(g H) = "
                                 << r.largest_speed / std::sqrt(kG * kH) << ", probe error at the end "
                                 << 100.0 * (r.p_end / (kRho0 * kG * (kH - kProbeY)) - 1.0) << " %, over the last 0.5 s "
                                 << 100.0 * (r.p_mean / (kRho0 * kG * (kH - kProbeY)) - 1.0) << " %");
  return r;
}

void check_column(const std::string& formulation, const std::string& walls = "lennard-jones") {
  const Reading r = run_column(formulation, walls);
  BOOST_TEST(r.status == "ok");
  // A column at rest moves only by its numerical errors: the start's acoustic settling and the
  // walls' spring. 2 % of sqrt(g H) (0.089 m/s) is a fortieth of the free-fall speed sqrt(2 g H)
  // of a dam break of the same column, and a velocity of that size held for the 2 s would move
  // a particle ~4 dx: a column that starts to slosh, collapse or leak fails it.
  BOOST_TEST(r.largest_speed <= 0.02 * std::sqrt(kG * kH), "largest speed " << r.largest_speed << " m/s");
  // The probe against p = rho0 g (H - y) within 3 %: the reading's own lattice bias is 0.30 %
  // (above), the weakly compressible column is shorter than H by p / (rho0 c0^2) ~ 0.5 % at the
  // floor, which changes p there by less (the weight above the floor is fixed); a wrong EOS,
  // volume or kernel, or a column not supported by its floor, is off by far more. The mean over
  // the last 0.5 s (25 outputs, ~4 of the column's acoustic periods 4 H / c0 = 0.13 s) is the
  // equilibrium the column has settled to; the end value also holds it, the ringing being damped.
  const double expected = kRho0 * kG * (kH - kProbeY);
  BOOST_TEST(std::abs(r.p_mean / expected - 1.0) <= 0.03, "mean " << r.p_mean << " Pa against " << expected);
  BOOST_TEST(std::abs(r.p_end / expected - 1.0) <= 0.03, "end " << r.p_end << " Pa against " << expected);
}

}  // namespace

BOOST_AUTO_TEST_SUITE(hydrostatic_column)

// Failing in each case: the largest speed, the mean and the end reading (3 of 4; the status,
// ok, passes).
BOOST_AUTO_TEST_CASE(standard, *boost::unit_test::expected_failures(3)) { check_column("standard"); }
BOOST_AUTO_TEST_CASE(standard_dummy_walls) { check_column("standard", "dummy"); }

BOOST_AUTO_TEST_SUITE_END()

// The corrected formulations in a suite of their own (about 28 s each in Release: their step is
// the correction's, about 4 times smaller here), so that CTest runs it beside the others and the
// sanitizer preset can leave it out (tests/CMakeLists.txt, label sanitizer_repeat).
BOOST_AUTO_TEST_SUITE(hydrostatic_column_corrected)

BOOST_AUTO_TEST_CASE(corrected, *boost::unit_test::expected_failures(3)) { check_column("corrected"); }
BOOST_AUTO_TEST_CASE(standard_corrected, *boost::unit_test::expected_failures(3)) {
  check_column("standard-corrected");
}

BOOST_AUTO_TEST_SUITE_END()

// The corrected formulations with dummy walls (about 16 s each in Release), beside the others.
// Corrected SPH at its defaults includes particle shifting (physics/particle_shifting.hpp);
// without it the largest speed failed (0.026 sqrt(g H)).
BOOST_AUTO_TEST_SUITE(hydrostatic_column_corrected_dummy_walls)

BOOST_AUTO_TEST_CASE(corrected) { check_column("corrected", "dummy"); }
BOOST_AUTO_TEST_CASE(standard_corrected) { check_column("standard-corrected", "dummy"); }

BOOST_AUTO_TEST_SUITE_END()
