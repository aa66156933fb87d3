// Issue 12, row 20: tight-tolerance reference runs (dormand-prince and verner at rtol 1e-8 down
// to 1e-12) used to end `unstable` at t = 0, because SUNDIALS' first-step estimate at such a
// tolerance is below the step floor (1e-9 t_end) and was taken for a collapse. The floor now
// applies once a step has reached it (or after the stepper's first 1000 steps); these runs end
// ok without --initial-dt, and a real collapse is still caught (tests/integrator and the
// blow-up cases of the driver suites).
#include <boost/test/unit_test.hpp>

#include <fmt/format.h>

#include "hostile.hpp"

using namespace molsph_hostile;

BOOST_AUTO_TEST_SUITE(hostile_tight_tolerance)

BOOST_AUTO_TEST_CASE(tight_tolerances_end_ok_on_the_drop_and_the_dam_break) {
  const fs::path d = scratch("tight");
  // Each run takes 2-5 s here; 120 s is the hang bound on a loaded machine under sanitizers.
  const std::vector<std::string> runs = {
      // The reproduction: the drop at its default t_end (floor 8e-12 s).
      "elliptical-drop --integrator dormand-prince --rtol 1e-8",
      // 1e-3 s of the drop (floor 1e-12 s; first estimates of 8e-14 and 3e-15 s).
      "elliptical-drop --integrator dormand-prince --rtol 1e-10 --t-end 1e-3",
      "elliptical-drop --integrator verner --rtol 1e-10 --t-end 1e-3",
      "elliptical-drop --integrator dormand-prince --rtol 1e-12 --t-end 1e-3",
      "elliptical-drop --integrator verner --rtol 1e-12 --t-end 1e-3",
      // A short, coarse dam break (800 particles; first estimate 9e-16 s, floor 1e-11 s).
      "dam-break --set dx=0.05 --integrator dormand-prince --rtol 1e-12 --t-end 0.01",
      "dam-break --set dx=0.05 --integrator verner --rtol 1e-12 --t-end 0.01",
  };
  // Under the sanitizers (10-20x slower) one short case of the same failure: the drop's first
  // estimate at rtol 1e-12 is below the floor at any t_end (2.6e-15 s against 1e-13 s here).
  const std::vector<std::string> sanitized = {"elliptical-drop --integrator verner --rtol 1e-12 --t-end 1e-4"};
  int k = 0;
  for (const auto& run : MOLSPH_TEST_ASAN ? sanitized : runs) {
    const fs::path out = d / fmt::format("r{}", k++);
    const Outcome r = cli(fmt::format("run {} --vtk off --quiet --output {}", run, out.string()), 120.0);
    BOOST_TEST(r.status == 0, run << ": " << r.output);
    BOOST_TEST(summary_status(out) == "ok", run);
    BOOST_TEST(r.seconds < 120.0);
    check_folder(out);
  }
}

BOOST_AUTO_TEST_SUITE_END()
