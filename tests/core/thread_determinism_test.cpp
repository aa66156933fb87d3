// Bit-for-bit identical results for any thread count: every pair loop is a gather over a
// neighbour list in ascending order, each particle's sums are formed by one thread in a fixed
// order; the cell-list build, the Verlet-list check, the integrators' element-wise updates, the
// CFL rule and the state checks run in parallel in fixed blocks (core/parallel.hpp); SUNDIALS'
// vector operations (norms) are serial. Fixed-step runs (modified Euler, midpoint, Verlet, at
// the CFL rule) and an adaptive run of the drop, and a dam break, with 1 and with 2 threads
// must agree in every bit of the final state and in the step counts (an adaptive controller
// amplifies any round-off difference into different steps). The cell list built with 1, 2 and
// 3 threads must be the same list element for element, and the state checks must name the same
// (lowest) failing particle.
#include <boost/test/data/monomorphic.hpp>
#include <boost/test/data/test_case.hpp>
#include <boost/test/unit_test.hpp>

#include <cstring>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#ifdef MOLSPH_HAVE_OPENMP
#include <omp.h>
#endif

#include "molsph/system/sph_system.hpp"
#include "molsph/core/sundials_handles.hpp"
#include "molsph/formulation/registry.hpp"
#include "molsph/integrator/registry.hpp"
#include "molsph/neighbour/registry.hpp"
#include "molsph/neighbour/cell_list.hpp"
#include "molsph/scene/dam_break.hpp"
#include "molsph/scene/elliptical_drop.hpp"
#include "molsph/system/make_system.hpp"

namespace bdata = boost::unit_test::data;
using namespace molsph;

namespace {

struct Outcome {
  std::vector<double> y;
  IntegratorStats stats;
};

void set_threads(int threads) {
#ifdef MOLSPH_HAVE_OPENMP
  omp_set_num_threads(threads);
#else
  (void)threads;  // the suite is disabled without OpenMP
#endif
}

SceneSetup<2> drop_setup(const std::string& formulation, ParameterSet& p) {
  EllipticalDrop scene;
  declare_formulation_parameters(formulation, p);
  scene.declare_parameters(p);
  p.set("particles", "2000");
  return scene.build(p);
}

Outcome run(const std::string& formulation, const std::string& integrator, bool adaptive, int threads,
            bool dam_break = false, const std::string& walls = "lennard-jones") {
  set_threads(threads);
  ParameterSet p;
  SceneSetup<2> s;
  if (dam_break) {  // gravity, the Lennard-Jones walls and the containment check
    DamBreakScene scene(false);
    declare_formulation_parameters(formulation, p);
    scene.declare_parameters(p);
    p.set("dx", "0.04");
    p.set("walls", walls);
    s = scene.build(p);
  } else {
    s = drop_setup(formulation, p);
  }
  const auto system = make_system(s, SystemChoices{formulation, "cubic-spline", "cell-list", 0.1}, p);
  SphSystem<2>& sys = *system;
  SundialsContext ctx;
  SerialVector y(sys.size(), ctx);
  StateView<2> v(sys.layout(), y.data());
  load_initial_state(s, sys.layout(), y.data());
  StepControl c;
  c.min_dt = 1e-12;
  if (adaptive) {
    c.mode = StepControl::Mode::adaptive;
    c.rtol = 1e-7;
    c.atol_velocity = 1e-5;
    c.atol_position = 1e-7;
    c.atol_density = 1e-4;
  }
  auto integ = make_integrator(integrator);
  integ->initialize(sys, 0.0, y, c);
  integ->advance_to(dam_break ? 2e-2 : 1e-3);
  Outcome o{std::vector<double>(y.data(), y.data() + y.size()), integ->stats()};
  set_threads(1);
  return o;
}

#ifdef MOLSPH_HAVE_OPENMP
constexpr bool kHaveOpenMP = true;
#else
constexpr bool kHaveOpenMP = false;  // the sanitizer preset builds without OpenMP
#endif

std::vector<std::string> formulation_names() {
  std::vector<std::string> names;
  for (const auto& f : formulations()) names.push_back(f.name);
  return names;
}

}  // namespace

BOOST_AUTO_TEST_SUITE(thread_determinism, *boost::unit_test::enable_if<kHaveOpenMP>())

BOOST_DATA_TEST_CASE(one_and_two_threads_agree_bit_for_bit, bdata::make(formulation_names()), formulation) {
  for (const auto& [integrator, adaptive] : std::vector<std::pair<std::string, bool>>{
           {"modified-euler", false}, {"midpoint", false}, {"verlet", false}, {"dormand-prince", true}}) {
    const Outcome a = run(formulation, integrator, adaptive, 1), b = run(formulation, integrator, adaptive, 2);
    BOOST_TEST(a.stats.steps == b.stats.steps);
    BOOST_TEST(a.stats.rhs_evaluations == b.stats.rhs_evaluations);
    BOOST_REQUIRE_EQUAL(a.y.size(), b.y.size());
    BOOST_TEST(std::memcmp(a.y.data(), b.y.data(), a.y.size() * sizeof(double)) == 0, integrator);
  }
}

BOOST_AUTO_TEST_CASE(dam_break_one_and_two_threads_agree_bit_for_bit) {
  const Outcome a = run("standard", "modified-euler", false, 1, true);
  const Outcome b = run("standard", "modified-euler", false, 2, true);
  BOOST_TEST(a.stats.steps > 10);
  BOOST_TEST(a.stats.steps == b.stats.steps);
  BOOST_REQUIRE_EQUAL(a.y.size(), b.y.size());
  BOOST_TEST(std::memcmp(a.y.data(), b.y.data(), a.y.size() * sizeof(double)) == 0);
}

// Dummy walls (their state filled in parallel over the wall particles, the fluid's rows of the
// formulation on fluid and walls together), every formulation.
BOOST_DATA_TEST_CASE(dam_break_dummy_walls_one_and_two_threads_agree_bit_for_bit, bdata::make(formulation_names()),
                     formulation) {
  const Outcome a = run(formulation, "modified-euler", false, 1, true, "dummy");
  const Outcome b = run(formulation, "modified-euler", false, 2, true, "dummy");
  BOOST_TEST(a.stats.steps > 10);
  BOOST_TEST(a.stats.steps == b.stats.steps);
  BOOST_REQUIRE_EQUAL(a.y.size(), b.y.size());
  BOOST_TEST(std::memcmp(a.y.data(), b.y.data(), a.y.size() * sizeof(double)) == 0);
}

// The parallel cell-list build (per-thread ranges concatenated in order) is the serial one,
// element for element, also for a team that does not divide the particles evenly, and for a
// scattered (shuffled) numbering with a far-away particle.
// dE/dt (system/energy_rate_probe.hpp, the dam break's energy_rate column) of a dam-break state
// after 0.02 s: the probe's pair loop, neighbour search and body forces run in parallel, its
// sum serially, so the value has the same bits at any thread count.
BOOST_DATA_TEST_CASE(dam_break_energy_rate_is_the_same_for_any_thread_count, bdata::make(formulation_names()),
                     formulation) {
  const Outcome a = run(formulation, "modified-euler", false, 1, true);
  ParameterSet p;
  DamBreakScene scene(false);
  declare_formulation_parameters(formulation, p);
  scene.declare_parameters(p);
  p.set("dx", "0.04");
  SceneSetup<2> s = scene.build(p);
  const SystemChoices choices{formulation, "cubic-spline", "cell-list", 0.1};
  const auto system = make_system(s, choices, p);
  const auto probe = make_energy_rate_probe(*system, choices, p);
  BOOST_REQUIRE_EQUAL(static_cast<long>(a.y.size()), system->size());
  set_threads(1);
  const double one = probe->measure(*system, 2e-2, a.y.data());
  set_threads(2);
  const double two = probe->measure(*system, 2e-2, a.y.data());
  set_threads(1);
  BOOST_TEST(one != 0.0);  // a moving state: the sum is not trivially zero
  BOOST_TEST(std::memcmp(&one, &two, sizeof(double)) == 0, one << " and " << two);
}

BOOST_AUTO_TEST_CASE(cell_list_is_the_same_for_any_thread_count) {
  ParameterSet p;
  const SceneSetup<2> s = drop_setup("standard", p);
  Eigen::Matrix<double, 2, Eigen::Dynamic> x = s.x;
  Eigen::Matrix<double, 2, Eigen::Dynamic> scattered(2, x.cols());
  for (long i = 0; i < x.cols(); ++i) scattered.col(i) = x.col((i * 7919) % x.cols());
  scattered(0, 5) = 40.0;  // a particle far away: coarser cells
  const double radius = 2.2 * s.model->h;
  for (const auto* positions : {&x, &scattered}) {
    NeighbourList reference;
    set_threads(1);
    CellListSearch<2>().build(*positions, radius, reference);
    BOOST_TEST(reference.pairs() > 10 * positions->cols());
    CellListSearch<2> reused;  // one search object reused across thread counts, as a run does
    for (int threads : {2, 3, 1, 2}) {
      set_threads(threads);
      NeighbourList list;
      reused.build(*positions, radius, list);
      BOOST_TEST(list.offsets == reference.offsets, threads << " threads");
      BOOST_TEST(list.indices == reference.indices, threads << " threads");
    }
  }
  set_threads(1);
}

// stable_dt and check_state: the same minimum and the same (lowest) failing particle and
// message at 1 and 2 threads.
BOOST_AUTO_TEST_CASE(step_rule_and_state_checks_are_the_same_for_any_thread_count) {
  ParameterSet p;
  SceneSetup<2> s = drop_setup("standard", p);
  const auto system = make_system(s, SystemChoices{"standard", "cubic-spline", "cell-list", 0.1}, p);
  SphSystem<2>& sys = *system;
  std::vector<double> y(static_cast<std::size_t>(sys.size())), f(y.size());
  StateView<2> v(sys.layout(), y.data());
  load_initial_state(s, sys.layout(), y.data());
  sys.rhs(0.0, y.data(), f.data());
  auto dt_with = [&](int threads) {
    set_threads(threads);
    const double dt = sys.stable_dt(y.data(), f.data(), 0.3);
    set_threads(1);
    return dt;
  };
  const double dt1 = dt_with(1);
  BOOST_TEST(dt1 > 0.0);
  const double dt2 = dt_with(2);
  BOOST_TEST(std::memcmp(&dt1, &dt2, sizeof dt1) == 0);

  auto failure = [&](int threads) {
    set_threads(threads);
    std::pair<long, std::string> r{-2, ""};
    try {
      sys.check_state(1.0, y.data());
      r = {-1, ""};
    } catch (const UnstableError& e) {
      r = {e.particle(), e.what()};
    }
    set_threads(1);
    return r;
  };
  auto agree = [&] {
    const auto a = failure(1), b = failure(2);
    BOOST_TEST(a.first == b.first);
    BOOST_TEST(a.second == b.second);
  };
  BOOST_TEST(failure(1).first == -1);
  BOOST_TEST(failure(2).first == -1);
  // Failures in the second thread's half and in the first: the lowest one is named.
  v.rho[1900] = -1.0;
  agree();
  BOOST_TEST(failure(2).first == 1900);
  v.x(0, 1500) = 1e6;  // leaves the domain
  BOOST_TEST(failure(2).first == 1500);
  agree();
  v.rho[1500] = 0.0;  // the same particle: the domain is reported first, as serially
  agree();
  BOOST_TEST(failure(2).second.find("left the domain") != std::string::npos);
  v.v(1, 1700) = std::numeric_limits<double>::quiet_NaN();  // non-finite is checked first
  BOOST_TEST(failure(2).first == 1700);
  agree();
  v.x(1, 3) = std::numeric_limits<double>::infinity();
  BOOST_TEST(failure(2).first == 3);
  agree();
}

BOOST_AUTO_TEST_SUITE_END()
