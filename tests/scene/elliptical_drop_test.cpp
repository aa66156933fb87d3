// The elliptical drop (paper sec. 7.1) through the whole driver: layouts, the exact solution,
// the output contract (summary.json, series.csv, final.csv) and the accuracy of the default run.
#include <boost/test/unit_test.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "molsph/diagnostics/elliptical_drop_exact.hpp"
#include "molsph/driver/run.hpp"
#include "molsph/scene/elliptical_drop.hpp"
#include "../support/run_outputs.hpp"

using namespace molsph;
namespace fs = std::filesystem;

using namespace molsph_test;

namespace {

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("molsph_test_" + name);
  fs::remove_all(d);
  return d;
}

}  // namespace

BOOST_AUTO_TEST_SUITE(elliptical_drop)

// Each particle owns an exact share of the unit disc: the areas sum to pi to round-off, and
// the layouts hit the requested count closely (the paper's 1308 exactly, for rings).
BOOST_AUTO_TEST_CASE(layouts_partition_the_disc) {
  const DiscLayout rings = ring_layout(1308);
  BOOST_TEST(rings.x.cols() == 1308);
  BOOST_TEST(rings.area.sum() == std::numbers::pi, boost::test_tools::tolerance(1e-12));
  BOOST_TEST(rings.x.colwise().norm().maxCoeff() < 1.0);
  for (long target : {50L, 5000L, 20000L}) {
    const DiscLayout r = ring_layout(target);
    BOOST_TEST(std::abs(r.x.cols() - target) <= target / 100 + 2);
  }
  const DiscLayout lattice = lattice_layout(1308);
  BOOST_TEST(std::abs(lattice.x.cols() - 1308) <= 13);
  // A lattice cell straddling the circle is counted whole: the total area is pi to O(dx).
  BOOST_TEST(std::abs(lattice.area.sum() - std::numbers::pi) < 4.0 * lattice.spacing);
}

// Every target count from 1 to 6000 (step 37) and some large ones: the ring layout builds
// exactly what it reports (areas sum to pi, every particle inside the disc, no column left
// unset). Found by a crash at 5025 particles, where two roundings of one ring's count differed.
BOOST_AUTO_TEST_CASE(ring_layout_is_consistent_for_every_count) {
  std::vector<long> targets;
  for (long t = 1; t <= 6000; t += 37) targets.push_back(t);
  for (long t : {5025L, 20081L, 50000L}) targets.push_back(t);
  for (long target : targets) {
    const DiscLayout r = ring_layout(target);
    BOOST_TEST_REQUIRE(r.x.allFinite());
    BOOST_TEST(r.area.sum() == std::numbers::pi, boost::test_tools::tolerance(1e-11));
    BOOST_TEST(r.x.colwise().norm().maxCoeff() < 1.0);
    BOOST_TEST(std::abs(r.x.cols() - target) <= target / 50 + 3, "target " << target);
  }
}

// Note 6: check the exact solution's integration against what is known in closed form: at
// t = 0, da/dt = -A0 (a forward difference over 1e-6 s carries the curvature term A0 t / 2 =
// 5e-5 relative, hence the 1e-4 tolerance); the central pressure at t = 0 is rho0 A0^2 / 2
// (note 8); and many short calls give the same a(0.008) as one long one (the RK4 error is
// ~1e-14, so 1e-12 bounds the difference).
BOOST_AUTO_TEST_CASE(exact_solution_is_consistent) {
  EllipticalDropExact exact(100.0);
  const auto s0 = exact.at(0.0);
  BOOST_TEST(EllipticalDropExact::central_pressure(s0, 1000.0) == 5.0e6);
  const auto s1 = exact.at(1e-6);
  BOOST_TEST((s1.a - 1.0) / 1e-6 == -100.0, boost::test_tools::tolerance(1e-4));
  const auto end = exact.at(0.008);
  BOOST_TEST(end.a < 0.6);   // the drop has stretched to about a = 0.5
  BOOST_TEST(end.a > 0.4);
  EllipticalDropExact again(100.0);
  double a_prev = 0.0;
  for (double t = 0.0; t <= 0.0080001; t += 0.0001) a_prev = again.at(t).a;  // many short calls
  BOOST_TEST(std::abs(a_prev - end.a) < 1e-12);
}

// The default run: standard SPH, modified Euler under the CFL rule, 1308 particles, t = 0.008.
// Tolerances come from the convergence run in paper/elliptical_drop.md: the error of a at
// t_end against the exact solution is 0.82 % at 1308 particles, 0.55 % at 5000 and 0.40 % at
// 20000 (spatial error, falling with resolution; the temporal error, measured against
// Dormand-Prince at rtol 1e-6, is 0.004 %). |ab - 1| is 0.54 %, 0.47 %, 0.37 %. The bounds
// below (1.5 % and 1 %) allow about twice the measured 1308-particle error and would catch a
// wrong sign, a wrong EOS constant or a broken integrator, each of which costs tens of percent.
BOOST_AUTO_TEST_CASE(default_run_follows_the_exact_solution) {
  RunOptions o;
  o.scene = "elliptical-drop";
  o.output = fresh_dir("drop_default");
  o.quiet = true;
  const RunResult r = run_simulation(o);
  BOOST_TEST(r.status == "ok");
  BOOST_TEST(r.t_reached == 0.008);
  const std::string summary = read(o.output / "summary.json");
  BOOST_TEST(json_number(summary, "particles") == 1308);
  BOOST_TEST(json_number(summary, "a_error") < 0.015);
  BOOST_TEST(json_number(summary, "max_ab_error") < 0.01);
  BOOST_TEST(json_number(summary, "steps") > 100);
  BOOST_TEST(json_number(summary, "rhs_evaluations") == json_number(summary, "steps") + 1);
  BOOST_TEST(summary.find("\"status\": \"ok\"") != std::string::npos);

  // series.csv: header, t first, the contract's columns, one row per output (101 rows).
  std::ifstream series(o.output / "series.csv");
  std::string header;
  std::getline(series, header);
  BOOST_TEST(header.starts_with("t,a,b,ab,a_exact,b_exact,"));
  BOOST_TEST(header.find("kinetic_energy") != std::string::npos);
  long rows = 0;
  for (std::string line; std::getline(series, line);) ++rows;
  BOOST_TEST(rows == 101);

  // final.csv: one row per particle, ids in layout order.
  std::ifstream fin(o.output / "final.csv");
  std::getline(fin, header);
  BOOST_TEST(header == "id,x,y,vx,vy,rho,p,m");
  long particles = 0;
  for (std::string line; std::getline(fin, line); ++particles)
    BOOST_REQUIRE(line.starts_with(std::to_string(particles) + ","));
  BOOST_TEST(particles == 1308);
}

// Resolution helps: at 300 particles the error of a is larger than at the default 1308.
BOOST_AUTO_TEST_CASE(error_falls_with_resolution) {
  auto error_at = [](long n) {
    RunOptions o;
    o.scene = "elliptical-drop";
    o.output = fresh_dir("drop_" + std::to_string(n));
    o.assignments = {"particles=" + std::to_string(n)};
    BOOST_REQUIRE(run_simulation(o).status == "ok");
    return json_number(read(o.output / "summary.json"), "a_error");
  };
  BOOST_TEST(error_at(300) > error_at(1308));
}

// An unstable run (CFL far past the modified Euler's limit) ends cleanly: status unstable, the
// failing particle named, outputs up to the last good state kept and finite.
BOOST_AUTO_TEST_CASE(unstable_run_keeps_its_outputs) {
  RunOptions o;
  o.scene = "elliptical-drop";
  o.output = fresh_dir("drop_unstable");
  o.step.cfl = 3.0;
  const RunResult r = run_simulation(o);
  BOOST_TEST(r.status == "unstable");
  BOOST_TEST(r.t_reached < 0.008);
  const std::string summary = read(o.output / "summary.json");
  BOOST_TEST(summary.find("\"status\": \"unstable\"") != std::string::npos);
  BOOST_TEST(summary.find("failed_particle") != std::string::npos);
  const std::string final_csv = read(o.output / "final.csv");
  BOOST_TEST(final_csv.find("nan") == std::string::npos);
  BOOST_TEST(final_csv.find("inf") == std::string::npos);
}

BOOST_AUTO_TEST_SUITE_END()
