// The drop's jittered layout (layout=jittered, issue 11 item 6): the square lattice with each
// particle moved by a seeded pseudo-random offset, the paper's "unstructured" particles as we
// read them. Its geometry (count, disc, spacing bound, reproducibility, jitter = 0) and that
// every formulation runs the drop on it to t_end.
#include <boost/test/unit_test.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>
#include <string>

#include <fmt/format.h>

#include "molsph/core/error.hpp"
#include "molsph/core/parameter_set.hpp"
#include "molsph/driver/run.hpp"
#include "molsph/scene/elliptical_drop.hpp"
#include "../driver/molsph_process.hpp"
#include "../support/run_outputs.hpp"

using namespace molsph;
namespace fs = std::filesystem;

namespace {

bool same_bits(const Vectors2& a, const Vectors2& b) {
  return a.cols() == b.cols() &&
         std::memcmp(a.data(), b.data(), sizeof(double) * static_cast<std::size_t>(a.size())) == 0;
}

double smallest_pair_distance(const Vectors2& x) {
  double d = std::numeric_limits<double>::infinity();
  for (long i = 0; i < x.cols(); ++i)
    for (long k = i + 1; k < x.cols(); ++k) d = std::min(d, (x.col(i) - x.col(k)).norm());
  return d;
}

}  // namespace

BOOST_AUTO_TEST_SUITE(drop_layout)

// The jitter moves particles and nothing else: the count, the spacing (hence h) and the areas
// are the lattice's, bit for bit, at the experiment's counts and the paper's.
BOOST_AUTO_TEST_CASE(jittered_layout_keeps_the_lattice_count_spacing_and_areas) {
  for (long target : {300L, 1308L, 5000L}) {
    const DiscLayout lattice = lattice_layout(target);
    const DiscLayout jit = jittered_layout(target, 0.2, 1);
    BOOST_TEST(jit.x.cols() == lattice.x.cols(), "target " << target);
    BOOST_TEST(jit.spacing == lattice.spacing);
    BOOST_TEST_REQUIRE(jit.area.size() == lattice.area.size());
    BOOST_TEST((jit.area.array() == lattice.area.array()).all());
    BOOST_TEST(jit.note.find("jittered") != std::string::npos, jit.note);
    BOOST_TEST(jit.note.find(fmt::format("{} particles", lattice.x.cols())) != std::string::npos, jit.note);
    BOOST_TEST(jit.note.find("jitter 0.2 dx, seed 1") != std::string::npos, jit.note);
  }
}

// Every particle is inside the open unit disc, and inside its own box [-j dx, j dx]^2 about its
// lattice site. At j = 0.45 (the largest allowed) the box of the outermost lattice sites reaches
// past the rim (checked first), so the disc condition holds because offsets are rejected, not
// because no offset could leave. The box bound allows one rounding of the offset product and one
// of the sum x0 + offset (coordinates below 1, so each rounding is at most 2^-53 ~ 1.1e-16):
// 1e-15 is a few times that and 1e-13 of the box (j dx ~ 0.02), far below any real overstep.
BOOST_AUTO_TEST_CASE(every_particle_stays_in_the_disc_and_in_its_box) {
  for (double j : {0.1, 0.2, 0.45})
    for (std::uint64_t seed : {1ULL, 2ULL, 3ULL, 12345ULL}) {
      const DiscLayout lattice = lattice_layout(1308);
      const DiscLayout jit = jittered_layout(1308, j, seed);
      const double dx = lattice.spacing;
      if (j == 0.45)
        BOOST_TEST_REQUIRE(lattice.x.colwise().norm().maxCoeff() + j * dx * std::sqrt(2.0) > 1.0);
      BOOST_TEST(jit.x.colwise().norm().maxCoeff() < 1.0, "j " << j << " seed " << seed);
      const double box = (jit.x - lattice.x).cwiseAbs().maxCoeff();
      BOOST_TEST(box <= j * dx + 1e-15, "j " << j << " seed " << seed);
    }
}

// Two lattice sites differ by at least dx in one coordinate and each offset is at most j dx in
// that coordinate, so no two particles are closer than (1 - 2j) dx. Tolerance 1e-14: the bound
// is met with equality only in the limit, and the computed positions and distance carry a few
// roundings of numbers below 1 (each at most 1.1e-16), so 1e-14 is ample and still 5e-13 of dx.
// The smallest distance must also be well below the lattice's dx (the offsets really move the
// particles closer); at j = 0.2 the measured value is far under dx - 1e-3.
BOOST_AUTO_TEST_CASE(smallest_pair_distance_respects_the_jitter_bound) {
  for (double j : {0.2, 0.45})
    for (std::uint64_t seed : {1ULL, 7ULL}) {
      const DiscLayout jit = jittered_layout(1308, j, seed);
      const double dx = jit.spacing;
      const double d = smallest_pair_distance(jit.x);
      BOOST_TEST_MESSAGE("j " << j << " seed " << seed << ": smallest distance " << d / dx << " dx");
      BOOST_TEST(d >= (1.0 - 2.0 * j) * dx - 1e-14, "j " << j << " seed " << seed);
      BOOST_TEST(d < dx - 1e-3, "j " << j << " seed " << seed);
    }
}

// The offsets are what the key promises: mean zero, the variance w^2 / 3 of a uniform variable
// on [-w, w) (w = j dx). With N = 2 x 1308 offsets the standard error of the mean is
// w / sqrt(3 N) ~ 0.011 w and that of the mean square 0.0058 w^2 (relative 1.7 %); the bounds
// (0.06 w and 10 %) are five sigma or more, and the rejections at the rim (a few per cent of the
// particles) bias them by less. A one-sided or mis-scaled offset (e.g. [0, w) or [-w/2, w/2))
// fails them. The seed is fixed, so the test is deterministic.
BOOST_AUTO_TEST_CASE(offsets_are_uniform_over_the_box) {
  const DiscLayout lattice = lattice_layout(1308);
  const DiscLayout jit = jittered_layout(1308, 0.3, 1);
  const double w = 0.3 * lattice.spacing;
  const Eigen::ArrayXXd off = (jit.x - lattice.x).array() / w;
  BOOST_TEST(std::abs(off.mean()) < 0.06);
  BOOST_TEST(off.square().mean() == 1.0 / 3.0, boost::test_tools::tolerance(0.10));
}

// The same seed gives the same bits (std::mt19937_64 and our own conversion to doubles are
// specified exactly, unlike std::uniform_real_distribution); another seed gives another layout.
// The first position of seed 1 is pinned to the bit: a change of the generator, of the
// conversion or of the draw order shows here, and on another standard library too.
BOOST_AUTO_TEST_CASE(seed_determines_the_layout_bit_for_bit) {
  const DiscLayout a = jittered_layout(1308, 0.2, 1), b = jittered_layout(1308, 0.2, 1);
  BOOST_TEST(same_bits(a.x, b.x));
  const DiscLayout c = jittered_layout(1308, 0.2, 2);
  BOOST_TEST_REQUIRE(c.x.cols() == a.x.cols());
  BOOST_TEST(!same_bits(a.x, c.x));
  // Nearly every coordinate differs, not only one.
  BOOST_TEST(((a.x.array() != c.x.array()).count()) > a.x.size() * 9 / 10);
  // Pinned: the first particle of seed 1 (its lattice site moved by the first two draws). Exact
  // comparison on purpose: the conversion and the move (one std::fma) are correctly rounded
  // operations, so these are the bits on every build, with or without hardware FMA.
  BOOST_TEST(a.x(0, 0) == -0x1.eac1c058d827ep-1);
  BOOST_TEST(a.x(1, 0) == -0x1.1a0a19a466adfp-2);
}

// jitter = 0 is the lattice exactly: positions, areas, spacing, bit for bit (the offsets are
// +-0, and x + (+-0) = x).
BOOST_AUTO_TEST_CASE(zero_jitter_is_the_lattice) {
  for (long target : {300L, 1308L}) {
    const DiscLayout lattice = lattice_layout(target);
    const DiscLayout jit = jittered_layout(target, 0.0, 99);
    BOOST_TEST(same_bits(jit.x, lattice.x), "target " << target);
    BOOST_TEST((jit.area.array() == lattice.area.array()).all());
    BOOST_TEST(jit.spacing == lattice.spacing);
  }
}

// The keys are declared like the scene's others: listed by --help, range enforced (a value
// outside [0, 0.45] is refused), seed an integer.
BOOST_AUTO_TEST_CASE(keys_are_declared_and_checked) {
  ParameterSet p;
  EllipticalDrop().declare_parameters(p);
  BOOST_TEST(p.real("jitter") == 0.2);
  BOOST_TEST(p.integer("seed") == 1);
  BOOST_CHECK_THROW(p.set("jitter", "0.46"), InputError);
  BOOST_CHECK_THROW(p.set("jitter", "-0.01"), InputError);
  BOOST_CHECK_THROW(p.set("seed", "1.5"), InputError);
  BOOST_CHECK_THROW(p.set("layout", "random"), InputError);
  BOOST_CHECK_THROW(jittered_layout(300, 0.5, 1), InputError);
  const auto help = molsph_test::run_molsph("run elliptical-drop --help");
  BOOST_TEST(help.status == 0);
  for (const char* word : {"jitter", "seed", "jittered"})
    BOOST_TEST(help.output.find(word) != std::string::npos, word);
}

// Each formulation runs the jittered drop (300 particles, jitter 0.2, seed 1, its default step
// rule) to t_end with status ok, and the layout note reaches summary.json. The error bounds are
// about twice what was measured (largest error of a over the run, moments; largest |ab - 1|):
//   standard            5.5 %, 3.7 %  (on the lattice at 300 particles 7.7 %, 7.4 %; rings 1.4 %, 0.41 %)
//   corrected           0.61 %, 0.77 %
//   standard-corrected  0.40 %, 0.88 %
// so that a blow-up, masses that do not match the positions or a layout outside the disc (tens
// of per cent) fail, while the coarse jittered layout's own error sets them.
struct JitteredRun {
  const char* formulation;
  double a_bound, ab_bound;
};

BOOST_AUTO_TEST_CASE(every_formulation_runs_the_jittered_drop) {
  for (const JitteredRun& c : {JitteredRun{"standard", 0.11, 0.075}, JitteredRun{"corrected", 0.012, 0.015},
                               JitteredRun{"standard-corrected", 0.008, 0.018}}) {
    RunOptions o;
    o.scene = "elliptical-drop";
    o.formulation = c.formulation;
    o.assignments = {"layout=jittered", "particles=300"};
    o.output = fs::temp_directory_path() / fmt::format("molsph_test_drop_layout_{}", c.formulation);
    fs::remove_all(o.output);
    o.quiet = true;
    const RunResult r = run_simulation(o);
    BOOST_TEST_REQUIRE(r.status == "ok", c.formulation << ": " << r.message);
    BOOST_TEST(r.t_reached == 0.008);
    const std::string summary = molsph_test::read(o.output / "summary.json");
    BOOST_TEST(summary.find("300 particles on a jittered square lattice") != std::string::npos);
    const double a_error = molsph_test::json_number(summary, "max_a_error");
    const double ab_error = molsph_test::json_number(summary, "max_ab_error");
    BOOST_TEST_MESSAGE(c.formulation << ": max_a_error " << a_error << ", max_ab_error " << ab_error << ", steps "
                                     << molsph_test::json_number(summary, "steps"));
    BOOST_TEST(a_error < c.a_bound, c.formulation);
    BOOST_TEST(ab_error < c.ab_bound, c.formulation);
  }
}

BOOST_AUTO_TEST_SUITE_END()
