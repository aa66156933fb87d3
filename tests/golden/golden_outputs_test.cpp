// Golden outputs: standard SPH's final.csv and series.csv, for five short runs, byte for byte
// those of commit 4cb45bf (the code before the architecture rework of issue 10). A refactoring
// that reorders one floating-point operation in a pair loop, the time step or a diagnostic
// changes the last digits of these files and fails here; a deliberate change of the numbers
// must regenerate the files and say why in its commit. A column added to series.csv since is
// left out of the comparison (kColumnsSince4cb45bf): every other byte must still be 4cb45bf's.
//
// The reference bits are those of the release preset's flags (-O3 -march=native, where GCC
// contracts a*b+c into FMAs): the sanitizer preset builds without -march=native, so these
// suites carry the label `release_bits` and that preset leaves them out.
#include <boost/test/data/test_case.hpp>
#include <boost/test/unit_test.hpp>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "../driver/molsph_process.hpp"

namespace bdata = boost::unit_test::data;
using namespace molsph_test;

namespace {

struct GoldenRun {
  const char* name;  // folder under tests/golden/data
  const char* args;  // the command line of 4cb45bf's run (without --output)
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

/// Series columns added after 4cb45bf, each a new measure that changes none of the others:
/// series.csv is compared without them (and must have them, past the header's "t").
const char* const kColumnsSince4cb45bf[] = {
    "energy_rate",  // the dam breaks' dE/dt, from a second formulation evaluation (issue 11 item 4)
};

/// `csv` with column `name` removed from every line (a CSV of plain numbers and names).
std::string without_column(const std::string& csv, const std::string& name) {
  std::string out;
  long index = -1;
  std::size_t start = 0;
  while (start < csv.size()) {
    const std::size_t end = std::min(csv.find('\n', start), csv.size());
    std::vector<std::string> fields;
    for (std::size_t f = start;;) {
      const std::size_t comma = std::min(csv.find(',', f), end);
      fields.push_back(csv.substr(f, comma - f));
      if (comma >= end) break;
      f = comma + 1;
    }
    if (start == 0)
      for (std::size_t k = 0; k < fields.size(); ++k)
        if (fields[k] == name) index = static_cast<long>(k);
    if (index >= 0 && static_cast<std::size_t>(index) < fields.size())
      fields.erase(fields.begin() + index);
    for (std::size_t k = 0; k < fields.size(); ++k) out += (k ? "," : "") + fields[k];
    if (end < csv.size()) out += '\n';
    start = end + 1;
  }
  return out;
}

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

BOOST_DATA_TEST_CASE(standard_sph_outputs_are_those_of_4cb45bf, bdata::make(kRuns), run) {
  const auto dir = std::filesystem::temp_directory_path() / (std::string("molsph_golden_") + run.name);
  std::filesystem::remove_all(dir);
  const ProcessResult r = run_molsph(std::string(run.args) + " --output " + dir.string());
  BOOST_TEST_REQUIRE(r.status == 0, r.output);
  const auto golden = std::filesystem::path(MOLSPH_SOURCE_DIR) / "tests" / "golden" / "data" / run.name;
  for (const char* file : {"final.csv", "series.csv"}) {
    const std::string expected = read_file(golden / file);
    BOOST_TEST_REQUIRE(!expected.empty(), "missing golden file " << (golden / file).string());
    std::string now = read_file(dir / file);
    if (std::string(file) == "series.csv" && std::string(run.name).starts_with("dam_break"))
      for (const char* column : kColumnsSince4cb45bf) {
        BOOST_TEST(now.substr(0, now.find('\n')).find(std::string(",") + column + ",") != std::string::npos,
                   run.name << "/series.csv lacks column " << column);
        now = without_column(now, column);
      }
    BOOST_TEST(now == expected, run.name << "/" << file << " differs from 4cb45bf's, "
                                         << first_difference(expected, now));
  }
  std::filesystem::remove_all(dir);
}

BOOST_AUTO_TEST_SUITE_END()
