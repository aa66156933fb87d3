// Golden outputs: standard SPH's final.csv and series.csv for five short runs.
//
// tests/golden/data holds them byte for byte as the vectorised pair loops of issue 13 make them
// (neighbour/neighbour_tiles.hpp). A refactoring that reorders one floating-point operation in a
// pair loop, the time step or a diagnostic changes the last digits of these files and fails
// here; a deliberate change of the numbers must regenerate the files and say why in its commit.
//
// tests/golden/data_4cb45bf holds the same runs as commit 4cb45bf wrote them (the code before
// the architecture rework of issue 10, with scalar pair loops). Since then the vectorised loops
// contract a*b+c into FMAs differently from the scalar ones, and the Tait EOS takes whole powers
// by repeated squaring instead of pow (physics/tait_eos.hpp), so the runs agree with 4cb45bf to
// round-off only: measured when those changed, at most 1.5e-13 of a column's largest magnitude
// in final.csv and 7.4e-13 in series.csv, except the adaptive step size of the Dormand-Prince
// run, 3.1e-9: the controller divides by an error estimate that is a difference of two
// solutions, ~rtol = 1e-5 of the state, so it amplifies the state's round-off by ~1e4-1e5.
// The second test holds the columns to 1e-9 of their largest magnitude (1300x the largest
// measured difference) and dt to 1e-6 (300x), while a changed term, sign or coefficient of the
// physics moves these runs' outputs by far more: a 1 % larger alpha (0.0101 on the drop, 0.101
// on the dam break) moves final.csv's p by 3.5e-4 and 8.0e-3 of its largest magnitude (measured).
// Columns added since 4cb45bf are not in its files and are not compared there.
//
// The reference bits are those of the release preset's flags (-O3 -march=native, where GCC
// contracts a*b+c into FMAs): the sanitizer preset builds without -march=native, so these
// suites carry the label `release_bits` and that preset leaves them out.
#include <boost/test/data/test_case.hpp>
#include <boost/test/unit_test.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "../driver/molsph_process.hpp"

namespace bdata = boost::unit_test::data;
using namespace molsph_test;

namespace {

struct GoldenRun {
  const char* name;  // folder under tests/golden/data and data_4cb45bf
  const char* args;  // the command line of the run (without --output), also 4cb45bf's
};

std::ostream& operator<<(std::ostream& os, const GoldenRun& g) { return os << g.name; }

const GoldenRun kRuns[] = {
    {"drop_modified_euler", "run elliptical-drop --set particles=500 --t-end 0.002 --vtk off --quiet"},
    {"drop_rk4", "run elliptical-drop --set particles=500 --t-end 0.002 --integrator rk4 --dt 2e-6 --vtk off --quiet"},
    {"drop_dormand_prince",
     "run elliptical-drop --set particles=500 --t-end 0.002 --integrator dormand-prince --rtol 1e-5 --vtk off --quiet"},
    {"dam_break", "run dam-break --set dx=0.1 --t-end 0.3 --vtk off --quiet"},
    {"dam_break_slope", "run dam-break-slope --set dx=0.1 --t-end 0.3 --vtk off --quiet"},
};

/// A CSV of a header and rows of numbers, by column.
struct NumericCsv {
  std::vector<std::string> names;
  std::vector<std::vector<double>> columns;

  explicit NumericCsv(const std::string& text) {
    std::istringstream in(text);
    std::string line;
    std::getline(in, line);
    for (std::istringstream h(line); std::getline(h, line, ',');) names.push_back(line);
    columns.resize(names.size());
    while (std::getline(in, line)) {
      std::istringstream row(line);
      std::string field;
      for (std::size_t k = 0; k < names.size() && std::getline(row, field, ','); ++k)
        columns[k].push_back(std::stod(field));
    }
  }
  [[nodiscard]] long index(const std::string& name) const {
    const auto it = std::find(names.begin(), names.end(), name);
    return it == names.end() ? -1 : static_cast<long>(it - names.begin());
  }
};

/// The first line where two texts differ, for the failure message.
std::string first_difference(const std::string& a, const std::string& b) {
  std::size_t line = 1, start = 0;
  for (std::size_t i = 0; i < std::min(a.size(), b.size()); ++i) {
    if (a[i] != b[i]) {
      const auto end_a = a.find('\n', i), end_b = b.find('\n', i);
      return "line " + std::to_string(line) + ":\n  golden: " + a.substr(start, end_a - start) +
             "\n  now:    " + b.substr(start, end_b - start);
    }
    if (a[i] == '\n') {
      ++line;
      start = i + 1;
    }
  }
  return "one file is a prefix of the other (" + std::to_string(a.size()) + " and " + std::to_string(b.size()) +
         " bytes)";
}

}  // namespace

BOOST_AUTO_TEST_SUITE(golden_outputs)

/// Runs `run` into a fresh temporary folder and returns it.
std::filesystem::path run_into_temporary(const GoldenRun& run) {
  const auto dir = std::filesystem::temp_directory_path() / (std::string("molsph_golden_") + run.name);
  std::filesystem::remove_all(dir);
  const ProcessResult r = run_molsph(std::string(run.args) + " --output " + dir.string());
  BOOST_TEST_REQUIRE(r.status == 0, r.output);
  return dir;
}

BOOST_DATA_TEST_CASE(standard_sph_outputs_are_the_golden_bytes, bdata::make(kRuns), run) {
  const auto dir = run_into_temporary(run);
  const auto golden = std::filesystem::path(MOLSPH_SOURCE_DIR) / "tests" / "golden" / "data" / run.name;
  for (const char* file : {"final.csv", "series.csv"}) {
    const std::string expected = read_file(golden / file);
    BOOST_TEST_REQUIRE(!expected.empty(), "missing golden file " << (golden / file).string());
    const std::string now = read_file(dir / file);
    BOOST_TEST(now == expected, run.name << "/" << file << " differs from the golden file, "
                                         << first_difference(expected, now));
  }
  std::filesystem::remove_all(dir);
}

BOOST_DATA_TEST_CASE(standard_sph_outputs_agree_with_4cb45bf_to_round_off, bdata::make(kRuns), run) {
  constexpr double tolerance = 1e-9;       // of a column's largest magnitude; see the file's comment
  constexpr double dt_tolerance = 1e-6;    // the adaptive step size's; see the file's comment
  const auto dir = run_into_temporary(run);
  const auto old = std::filesystem::path(MOLSPH_SOURCE_DIR) / "tests" / "golden" / "data_4cb45bf" / run.name;
  for (const char* file : {"final.csv", "series.csv"}) {
    const std::string expected_text = read_file(old / file);
    BOOST_TEST_REQUIRE(!expected_text.empty(), "missing 4cb45bf file " << (old / file).string());
    const NumericCsv expected(expected_text), now(read_file(dir / file));
    for (std::size_t k = 0; k < expected.names.size(); ++k) {
      const long c = now.index(expected.names[k]);
      BOOST_TEST_REQUIRE(c >= 0, run.name << "/" << file << " lacks 4cb45bf's column " << expected.names[k]);
      const auto& a = expected.columns[k];
      const auto& b = now.columns[static_cast<std::size_t>(c)];
      BOOST_TEST_REQUIRE(a.size() == b.size(), run.name << "/" << file << ": " << b.size() << " rows, 4cb45bf "
                                                        << a.size());
      double scale = 0.0, worst = 0.0;
      for (std::size_t r = 0; r < a.size(); ++r) {
        scale = std::max(scale, std::abs(a[r]));
        worst = std::max(worst, std::abs(a[r] - b[r]));
      }
      const double allowed = (expected.names[k] == "dt" ? dt_tolerance : tolerance) * scale;
      BOOST_TEST(worst <= allowed, run.name << "/" << file << " column " << expected.names[k]
                                                     << ": largest difference " << worst << " against "
                                                     << allowed);
    }
  }
  std::filesystem::remove_all(dir);
}

BOOST_AUTO_TEST_SUITE_END()
