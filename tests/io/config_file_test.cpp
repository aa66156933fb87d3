// TOML configuration files: keys map to --set assignments and [run] options; malformed files
// are InputErrors naming the file and the problem.
#include <boost/test/unit_test.hpp>

#include <algorithm>
#include <map>
#include <string>

#include "molsph/core/error.hpp"
#include "molsph/io/config_file.hpp"

using namespace molsph;

BOOST_AUTO_TEST_SUITE(config_file)

BOOST_AUTO_TEST_CASE(keys_and_run_options) {
  const ConfigFile c = parse_config(R"(
alpha = 0.05
particles = 5000
layout = "lattice"
[run]
scene = "elliptical-drop"
integrator = "dormand-prince"
t_end = 0.004
rtol = 1e-7
vtk = false
)", "test.toml");
  auto has = [&](const std::string& a) { return std::find(c.assignments.begin(), c.assignments.end(), a) != c.assignments.end(); };
  BOOST_TEST(c.assignments.size() == 3u);
  BOOST_TEST(has("alpha=0.05"));
  BOOST_TEST(has("particles=5000"));
  BOOST_TEST(has("layout=lattice"));
  std::map<std::string, std::string> run(c.run_options.begin(), c.run_options.end());
  BOOST_TEST(run.size() == 5u);
  BOOST_TEST(run["scene"] == "elliptical-drop");
  BOOST_TEST(run["integrator"] == "dormand-prince");
  BOOST_TEST(run["t-end"] == "0.004");  // t_end in the file is the --t-end flag
  BOOST_TEST(run["rtol"] == "1e-07");   // shortest round-trip text of the double
  BOOST_TEST(run["vtk"] == "off");
}

BOOST_AUTO_TEST_CASE(malformed_files_are_input_errors) {
  BOOST_CHECK_THROW(parse_config("alpha = ", "a.toml"), InputError);
  BOOST_CHECK_THROW(parse_config("[run\n", "a.toml"), InputError);
  // An unknown [run] key is the driver's to refuse (tests/driver/run_option_table_test.cpp).
  BOOST_CHECK_THROW(parse_config("alpha = [1, 2]\n", "a.toml"), InputError);  // not a scalar
  BOOST_CHECK_THROW(parse_config("run = 3\n", "a.toml"), InputError);         // run must be a table
  BOOST_CHECK_THROW(read_config_file("/nonexistent/molsph.toml"), InputError);
  try {
    parse_config("x = 1\ny = = 2\n", "where.toml");
    BOOST_FAIL("a syntax error must throw");
  } catch (const InputError& e) {
    BOOST_TEST(std::string(e.what()).starts_with("where.toml:2:"), e.what());  // file and line
  }
}

BOOST_AUTO_TEST_SUITE_END()
