// All three formulations of the paper run the elliptical drop (sec. 7.1: 1308 particles,
// t_end = 0.008 s) to the end time through the driver, with every integrator family at its
// default settings: the hand-written modified Euler (the paper's), explicit midpoint and
// velocity Verlet under the CFL rule (cfl 0.3), classic RK4 under the CFL rule, and the
// adaptive Dormand-Prince (ERKStep) and CVODE Adams at rtol 1e-6. The corrected formulations
// report their fallback counters in series.csv. The readings of eq. (30) and (34) that have no
// free-surface condition (collocation, transpose) lose the drop before t_end: tested as such.
#include <boost/test/data/monomorphic.hpp>
#include <boost/test/data/test_case.hpp>
#include <boost/test/unit_test.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "molsph/driver/run.hpp"
#include "../support/run_outputs.hpp"

namespace bdata = boost::unit_test::data;
using namespace molsph;
namespace fs = std::filesystem;

using namespace molsph_test;

namespace {

struct Case {
  const char* formulation;
  const char* integrator;
  bool adaptive;
  double a_bound, ab_bound;  // bounds on the error of a(t_end) and on max_t |ab - 1|
  double cfl = 0.0;          // 0: the default step rule (CFL 0.3 for the fixed-step methods)
};
std::ostream& operator<<(std::ostream& os, const Case& c) { return os << c.formulation << " + " << c.integrator; }

// Bounds: about twice the error measured with each pair (paper/figure1.md), so that a wrong
// sign, a wrong constant or a blow-up (tens of per cent) fails while the spatial error of the
// formulation (the point of the comparison) is what sets them. Measured, a(t_end) error and
// max |ab - 1|:
//   standard, every integrator:                     0.81 %, 0.54 %
//   corrected, midpoint / rk4 / dormand-prince / cvode-adams: 0.011 %, 0.087 %
//   corrected, modified-euler / verlet:             0.0105 %, 0.087 %
//   standard-corrected, every integrator:           0.11 %, 0.09 %
// (measured before density diffusion became the corrected formulations' default; the re-measured
// values are in paper/figure1.md). Every case runs at the default step rule: the rule accounts for
// the correction's amplification (SphSystem::stable_dt), so the corrected formulations are
// inside their stability limit without a step flag. Before it, modified Euler and Verlet had to
// run corrected SPH at CFL 0.15: at 0.3 they were at their limit (0.31-0.375), and the total
// energy gained 0.499 of its initial value.
std::vector<Case> cases(const std::string& formulation) {
  std::vector<Case> out;
  for (const char* i : {"modified-euler", "midpoint", "verlet", "rk4", "dormand-prince", "cvode-adams"}) {
    const bool adaptive = std::string(i) == "dormand-prince" || std::string(i) == "cvode-adams";
    if (formulation == "standard") out.push_back({"standard", i, adaptive, 0.015, 0.01});
    if (formulation == "corrected")
      out.push_back({"corrected", i, adaptive, 3e-4, 2e-3});
    if (formulation == "standard-corrected") out.push_back({"standard-corrected", i, adaptive, 2.5e-3, 2e-3});
  }
  return out;
}

RunOptions drop_options(const std::string& formulation, const std::string& integrator, bool adaptive,
                        const std::string& tag) {
  RunOptions o;
  o.scene = "elliptical-drop";
  o.formulation = formulation;
  o.integrator = integrator;
  if (adaptive) o.step.mode = StepControl::Mode::adaptive;  // default rtol 1e-6
  o.output = fs::temp_directory_path() / fmt::format("molsph_test_corrected_runs_{}_{}_{}", formulation, integrator, tag);
  fs::remove_all(o.output);
  o.quiet = true;
  return o;
}

}  // namespace

static void check_drop_run(const Case& c) {
  RunOptions o = drop_options(c.formulation, c.integrator, c.adaptive, "default");
  if (c.cfl > 0.0) o.step.cfl = c.cfl;
  const RunResult r = run_simulation(o);
  BOOST_TEST_REQUIRE(r.status == "ok", r.message);
  BOOST_TEST(r.t_reached == 0.008);
  const std::string summary = read(o.output / "summary.json");
  const double a_error = json_number(summary, "a_error"), ab_error = json_number(summary, "max_ab_error");
  BOOST_TEST_MESSAGE(c << ": a_error " << a_error << ", max |ab-1| " << ab_error << ", steps "
                       << json_number(summary, "steps") << ", rhs " << json_number(summary, "rhs_evaluations"));
  BOOST_TEST(a_error < c.a_bound);
  BOOST_TEST(ab_error < c.ab_bound);

  std::ifstream series(o.output / "series.csv");
  std::string header;
  std::getline(series, header);
  const bool corrected = std::string(c.formulation) != "standard";
  BOOST_TEST((header.find("correction_fallbacks") != std::string::npos) == corrected);
}

// One suite a formulation, so that CTest runs them side by side (each is a minute or more under
// the sanitizers).
BOOST_AUTO_TEST_SUITE(corrected_drop_runs_standard)
BOOST_DATA_TEST_CASE(drop_reaches_the_end_time, bdata::make(cases("standard")), c) { check_drop_run(c); }
BOOST_AUTO_TEST_SUITE_END()

BOOST_AUTO_TEST_SUITE(corrected_drop_runs_corrected)
BOOST_DATA_TEST_CASE(drop_reaches_the_end_time, bdata::make(cases("corrected")), c) { check_drop_run(c); }
BOOST_AUTO_TEST_SUITE_END()

BOOST_AUTO_TEST_SUITE(corrected_drop_runs_standard_corrected)
BOOST_DATA_TEST_CASE(drop_reaches_the_end_time, bdata::make(cases("standard-corrected")), c) { check_drop_run(c); }
BOOST_AUTO_TEST_SUITE_END()

BOOST_AUTO_TEST_SUITE(corrected_drop_readings)

// The readings without a free-surface condition: a uniform pressure exerts no force
// (collocation), and the drop is lost before t_end. Measured (modified Euler, the default step
// rule, no density diffusion): corrected collocation unstable at t = 0.0023 s, standard-corrected
// collocation at 0.0027 s (before the rule knew the correction's amplification: 0.0045 s and
// 0.0041 s). The test pins "unstable before 0.006 s". These are readings of the paper's
// equations, so they run without the corrected formulations' default density diffusion. The
// transpose reading (standard-corrected, -G_ji), which blew up at t = 0.0034 s at the old rule's
// CFL 0.3, reaches t_end at the new rule, with or without density diffusion: its failure was the
// step's, so it is no longer listed here.
BOOST_DATA_TEST_CASE(readings_without_a_free_surface_condition_lose_the_drop,
                     bdata::make(std::vector<std::string>{"momentum_form=collocation", "pair_gradient=collocation"}),
                     setting) {
  const std::string formulation = setting.starts_with("momentum_form") ? "corrected" : "standard-corrected";
  RunOptions o = drop_options(formulation, "modified-euler", false, setting.substr(setting.find('=') + 1));
  o.assignments = {setting, "density_diffusion=off"};
  const RunResult r = run_simulation(o);
  BOOST_TEST_MESSAGE(formulation << " " << setting << ": " << r.status << " at t = " << r.t_reached);
  BOOST_TEST(r.status == "unstable");
  BOOST_TEST(r.t_reached < 0.006);
}

BOOST_AUTO_TEST_SUITE_END()
