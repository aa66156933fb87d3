// Re-numbering the particles during a run (`resort_every`, scene/particle_order.hpp; issue 13
// item 2). What is promised, and tested here (the resume of a re-numbered run bit for bit is in
// resume_test.cpp, suite resume_resort):
// - a re-numbered run is the same computation in another order: its final.csv, row by row in id
//   order, agrees with a run that never re-numbers to round-off (only the order of the sums
//   over neighbours differs), for both wall models, the corrected formulations and 3-D;
// - it is deterministic: 1 and 2 threads give the same bytes;
// - the shuffled start is a fixed permutation;
// - a checkpoint whose ids are not a permutation of the particles is refused.
#include <boost/test/data/monomorphic.hpp>
#include <boost/test/data/test_case.hpp>
#include <boost/test/unit_test.hpp>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <sstream>
#include <vector>

#include "molsph/core/error.hpp"
#include "molsph/driver/checkpoint.hpp"
#include "molsph/driver/run.hpp"
#include "molsph/scene/particle_order.hpp"
#include "molsph_process.hpp"

using namespace molsph;
using namespace molsph_test;
namespace bdata = boost::unit_test::data;
namespace fs = std::filesystem;

namespace {

struct ResortCase {
  const char* name;
  const char* scene;
  const char* formulation;
  const char* assignments;  // ';'-joined --set assignments besides the order
  double t_end;
  double length;            // the scene's length scale, m (positions are compared relative to it)
};

std::ostream& operator<<(std::ostream& os, const ResortCase& c) { return os << c.name; }

const ResortCase kCases[] = {
    // Short runs (a few hundred steps, 20 outputs): the suite also runs under the sanitizers.
    {"drop_standard", "elliptical-drop", "standard", "particles=600", 0.002, 1.0},
    {"drop_corrected", "elliptical-drop", "corrected", "particles=600", 0.002, 1.0},
    {"dam_break_dummy_walls_standard_corrected", "dam-break", "standard-corrected", "dx=0.1;walls=dummy", 0.2, 1.0},
    {"dam_break_lennard_jones", "dam-break", "standard", "dx=0.1", 0.2, 1.0},
    {"ellipsoidal_drop_3d", "ellipsoidal-drop", "standard", "particles=500", 0.002, 1.0},
};

RunOptions options(const ResortCase& c, const fs::path& dir, const std::vector<std::string>& order, int threads = 1) {
  RunOptions o;
  o.scene = c.scene;
  o.formulation = c.formulation;
  o.integrator = "modified-euler";
  o.step.mode = StepControl::Mode::cfl;
  o.step.cfl = c.formulation == std::string("standard") ? 0.3 : 0.15;
  std::stringstream list(c.assignments);
  for (std::string a; std::getline(list, a, ';');) o.assignments.push_back(a);
  for (const auto& a : order) o.assignments.push_back(a);
  o.t_end = c.t_end;
  o.output_every = c.t_end / 20.0;
  o.threads = threads;
  o.quiet = true;
  o.output = dir;
  return o;
}

/// Largest |a - b| of final.csv column k over all rows (both in id order).
double max_difference(const fs::path& a, const fs::path& b, const std::string& column) {
  const auto ra = csv_rows(read_file(a / "final.csv")), rb = csv_rows(read_file(b / "final.csv"));
  BOOST_REQUIRE_EQUAL(ra.size(), rb.size());
  const auto k = static_cast<std::size_t>(std::find(ra[0].begin(), ra[0].end(), column) - ra[0].begin());
  BOOST_REQUIRE(k < ra[0].size());
  double d = 0.0;
  for (std::size_t i = 1; i < ra.size(); ++i) {
    BOOST_REQUIRE(ra[i][0] == rb[i][0]);  // the same id on the same row
    d = std::max(d, std::abs(std::stod(ra[i][k]) - std::stod(rb[i][k])));
  }
  return d;
}

}  // namespace

BOOST_AUTO_TEST_SUITE(particle_resort)

// A: Morton order at set-up, never re-numbered. B: shuffled at set-up, re-numbered along Morton
// at every output after a neighbour-list build. The physics is the same; each right-hand side
// differs by the round-off of a reordered sum (~1e-16 relative per term, the sums having ~20-90
// terms), which 20-400 steps of a smooth flow carry into the state without exponential growth
// over these times: measured (drop, 600 particles, 0.008 s) 2e-12 m in x. The bound, 1e-8 of the length
// scale, is 5000 times that and still 1e-6 of a particle spacing, far below any physical
// difference (a different set-up, or a lost or duplicated particle, moves positions by O(dx)).
BOOST_DATA_TEST_CASE(renumbering_changes_only_the_order_of_the_sums, bdata::make(kCases), c) {
  const fs::path a = fresh_dir(std::string("resort_a_") + c.name), b = fresh_dir(std::string("resort_b_") + c.name);
  BOOST_REQUIRE(run_simulation(options(c, a, {"particle_order=morton"})).status == "ok");
  BOOST_REQUIRE(run_simulation(options(c, b, {"particle_order=shuffled", "resort_every=1"})).status == "ok");
  const std::string sb = read_file(b / "summary.json");
  BOOST_TEST(std::stol(json_value(sb, "particle_resorts")) >= 3, "B must re-number several times");
  BOOST_TEST(std::stol(json_value(read_file(a / "summary.json"), "particle_resorts")) == 0);
  for (const char* x : {"x", "y"}) BOOST_TEST(max_difference(a, b, x) <= 1e-8 * c.length, x);
  // Velocities to the same relative size (the drop's and the dam break's scales are O(1) m/s);
  // densities relative to rho0.
  BOOST_TEST(max_difference(a, b, "vx") <= 1e-6);
  BOOST_TEST(max_difference(a, b, "rho") <= 1e-8 * 1000.0);
  if (std::string(c.scene) == "ellipsoidal-drop") BOOST_TEST(max_difference(a, b, "z") <= 1e-8 * c.length);
}

// Re-numbering is a function of the state alone, so the thread count changes nothing.
BOOST_AUTO_TEST_CASE(renumbered_runs_are_the_same_on_one_and_two_threads) {
  const ResortCase& c = kCases[2];  // dummy walls: the wall-fluid lists are re-made at every re-numbering
  const fs::path one = fresh_dir("resort_threads_1"), two = fresh_dir("resort_threads_2");
  const std::vector<std::string> order = {"particle_order=shuffled", "resort_every=1", "resort_order=hilbert"};
  BOOST_REQUIRE(run_simulation(options(c, one, order, 1)).status == "ok");
  BOOST_REQUIRE(run_simulation(options(c, two, order, 2)).status == "ok");
  BOOST_TEST(read_file(one / "final.csv") == read_file(two / "final.csv"));
  BOOST_TEST(read_file(one / "series.csv") == read_file(two / "series.csv"));
}

BOOST_AUTO_TEST_CASE(the_shuffled_order_is_a_fixed_permutation) {
  Points<2> x(2, 1000);
  for (long i = 0; i < x.cols(); ++i) x.col(i) << static_cast<double>(i % 40), static_cast<double>(i / 40);
  const auto p = locality_permutation<2>(x, 1.0, ParticleOrder::shuffled);
  BOOST_TEST(p == locality_permutation<2>(x, 1.0, ParticleOrder::shuffled));
  std::vector<long> sorted = p;
  std::sort(sorted.begin(), sorted.end());
  std::vector<long> identity(p.size());
  std::iota(identity.begin(), identity.end(), 0L);
  BOOST_TEST(sorted == identity, "a permutation of 0 .. n-1");
  long fixed = 0;
  for (std::size_t k = 0; k < p.size(); ++k) fixed += p[k] == static_cast<long>(k) ? 1 : 0;
  // A random permutation fixes about one point; ten would be a broken shuffle (p < 1e-7).
  BOOST_TEST(fixed < 10);
}

BOOST_AUTO_TEST_CASE(permutation_between_numberings) {
  const std::vector<long> from = {3, 0, 2, 1}, to = {0, 1, 2, 3};
  const auto perm = permutation_between(from, to);
  for (std::size_t k = 0; k < to.size(); ++k) BOOST_TEST(from[static_cast<std::size_t>(perm[k])] == to[k]);
  BOOST_CHECK_THROW(permutation_between(from, {0, 1, 1, 3}), InputError);
  BOOST_CHECK_THROW(permutation_between(from, {0, 1, 2}), InputError);
  BOOST_CHECK_THROW(permutation_between(from, {0, 1, 2, 7}), InputError);
}

// A checkpoint whose ids repeat a particle (written by hand: the checksum is recomputed, so only
// the driver's check can catch it) is refused as corrupt, with one line and exit status 2.
BOOST_AUTO_TEST_CASE(a_checkpoint_with_ids_that_are_not_a_permutation_is_refused) {
  const fs::path dir = fresh_dir("resort_bad_ids");
  const auto r = run_molsph("run elliptical-drop --set particles=300 --set particle_order=shuffled --set resort_every=1 "
                            "--t-end 0.002 --checkpoint-every 0.0011 --quiet --output " + dir.string());
  BOOST_REQUIRE_MESSAGE(r.status == 0, r.output);
  Checkpoint c = read_checkpoint(dir / "checkpoint");
  BOOST_REQUIRE(c.ids.size() > 2);
  c.ids[1] = c.ids[0];
  write_checkpoint(dir / "checkpoint", c);
  const std::string summary = read_file(dir / "summary.json");
  const auto resumed = run_molsph("resume " + dir.string());
  BOOST_TEST(resumed.status == 2, resumed.output);
  BOOST_TEST(resumed.output.find("is corrupt") != std::string::npos, resumed.output);
  BOOST_TEST(resumed.output.find("not a permutation") != std::string::npos, resumed.output);
  BOOST_TEST(read_file(dir / "summary.json") == summary, "a refused resume must write nothing");
}

BOOST_AUTO_TEST_SUITE_END()
