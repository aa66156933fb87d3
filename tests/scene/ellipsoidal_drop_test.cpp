// The 3-D verification scene `ellipsoidal-drop` (issue 14, item 3) through the whole driver: the
// layout of the ball, the set-up's consistency with the exact solution, the outputs in 3-D, the
// accuracy of every formulation and its ranking, and bit-for-bit thread determinism in 3-D.
#include <boost/test/data/monomorphic.hpp>
#include <boost/test/data/test_case.hpp>
#include <boost/test/unit_test.hpp>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>
#include <vector>
#ifdef MOLSPH_HAVE_OPENMP
#include <omp.h>
#endif

#include "../support/run_outputs.hpp"
#include "molsph/core/sundials_handles.hpp"
#include "molsph/diagnostics/ellipsoidal_drop_exact.hpp"
#include "molsph/driver/run.hpp"
#include "molsph/formulation/registry.hpp"
#include "molsph/integrator/registry.hpp"
#include "molsph/scene/ellipsoidal_drop.hpp"
#include "molsph/system/make_system.hpp"
#include "molsph/system/sph_system.hpp"

using namespace molsph;
using namespace molsph_test;
namespace fs = std::filesystem;
namespace bdata = boost::unit_test::data;

namespace {

fs::path fresh(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("molsph_test_ellipsoid_" + name);
  fs::remove_all(d);
  return d;
}

RunOptions drop_options(const std::string& name, const std::string& formulation, long particles) {
  RunOptions o;
  o.scene = "ellipsoidal-drop";
  o.formulation = formulation;
  o.assignments = {"particles=" + std::to_string(particles)};
  o.output_every = 0.0004;  // 20 outputs: the running maxima are taken there
  o.output = fresh(name + "_" + formulation);
  o.quiet = true;
  return o;
}

}  // namespace

BOOST_AUTO_TEST_SUITE(ellipsoidal_drop)

// The lattice fills the open unit ball: every particle inside, counts near the target. The
// ball's volume 4 pi / 3 is n dx^3 to within the cells the sphere cuts: a site within
// sqrt(3)/2 dx of the sphere may fall either side, a shell of volume 4 pi sqrt(3) dx, so
// |n dx^3 - 4 pi / 3| <= 4 pi sqrt(3) dx bounds it (the count is typically far closer).
// Jittered layouts keep the count and stay inside. The smallest layout is the 8 centres nearest 0.
BOOST_AUTO_TEST_CASE(layouts_fill_the_ball) {
  for (long target : {1L, 100L, 1000L, 4000L, 32000L}) {
    const BallLayout b = ball_lattice_layout(target);
    const long n = b.x.cols();
    BOOST_TEST_REQUIRE(n >= 1);
    BOOST_TEST(b.x.colwise().norm().maxCoeff() < 1.0);
    // The count moves in jumps: the lattice's symmetric shells (up to 48 equidistant cell centres)
    // cross the sphere together, so within 5 % of the target plus one shell.
    BOOST_TEST(std::abs(n - target) <= target / 20 + 48, "target " << target << " gave " << n);
    const double dx = b.spacing;
    BOOST_TEST(std::abs(static_cast<double>(n) * dx * dx * dx - 4.0 * std::numbers::pi / 3.0) <=
               4.0 * std::numbers::pi * std::sqrt(3.0) * dx);
    const BallLayout j = ball_lattice_layout(target, 0.3, 7);
    BOOST_TEST(j.x.cols() == n);
    BOOST_TEST(j.x.colwise().norm().maxCoeff() < 1.0);
    BOOST_TEST(((j.x - b.x).cwiseAbs().maxCoeff() <= 0.3 * dx * (1.0 + 1e-12)));
  }
  BOOST_TEST(ball_lattice_layout(1).x.cols() == 8);
  BOOST_CHECK_THROW(ball_lattice_layout(0), InputError);
  BOOST_CHECK_THROW(ball_lattice_layout(100, 0.5), InputError);
}

// The set-up is the exact solution at t = 0: a divergence-free affine velocity with the
// requested strain rates, densities from p = p_c(0) (1 - r^2) through the EOS (p_c(0) =
// rho0 A0^2 (1 + e^2/3) / 4 for the asymmetry e: sum A_i^2 / 6 with A = A0 (-(1+e)/2, -(1-e)/2, 1)),
// and masses rho_i dx^3. Standard SPH's first right-hand side then approximates the exact
// acceleration Du/Dt = 2 p_c x_i / rho at interior particles (r < 0.5, the support inside the
// ball): at 32104 particles its largest deviation there, relative to the exact |Du/Dt| at r = 0.5,
// is a discretisation error (measured 1.0 % over 4032 interior particles), so 3 % bounds it; a
// wrong sign, factor or EOS constant costs O(1).
BOOST_AUTO_TEST_CASE(set_up_is_the_exact_solution_at_t0) {
  EllipsoidalDrop scene;
  ParameterSet p;
  declare_formulation_parameters("standard", p);
  scene.declare_parameters(p);
  p.set("particles", "32000");
  p.set("asymmetry", "0.4");
  SceneSetup<3> s = scene.build(p);
  const double A0 = 100.0, e = 0.4;
  const double A[3] = {-0.5 * A0 * (1.0 + e), -0.5 * A0 * (1.0 - e), A0};
  const double pc = 1000.0 * A0 * A0 * (1.0 + e * e / 3.0) / 4.0;
  BOOST_TEST(EllipsoidalDropExact::central_pressure({{1, 1, 1}, {A[0], A[1], A[2]}}, 1000.0) == pc,
             boost::test_tools::tolerance(1e-14));
  const long n = s.x.cols();
  for (long i = 0; i < n; ++i) {
    for (int k = 0; k < 3; ++k) BOOST_REQUIRE(s.v(k, i) == A[k] * s.x(k, i));
    BOOST_REQUIRE(std::abs(s.model->eos.pressure(s.rho[i]) - pc * (1.0 - s.x.col(i).squaredNorm())) <= 1e-6 * pc);
  }
  const auto system = make_system(s, SystemChoices{"standard", "cubic-spline", "cell-list", 0.1}, p);
  SundialsContext ctx;
  SerialVector y(system->size(), ctx), dy(system->size(), ctx);
  load_initial_state(s, system->layout(), y.data());
  system->rhs(0.0, y.data(), dy.data());
  const ConstStateView<3> d(system->layout(), dy.data());
  double worst = 0.0;
  long interior = 0;
  for (long i = 0; i < n; ++i) {
    if (s.x.col(i).norm() >= 0.5) continue;
    ++interior;
    const Eigen::Vector3d exact = (2.0 * pc / s.rho[i]) * s.x.col(i);
    worst = std::max(worst, (d.v.col(i) - exact).norm() / (2.0 * pc / 1000.0 * 0.5));  // relative to |a| at r = 0.5
  }
  BOOST_TEST_MESSAGE("largest relative deviation of the interior acceleration: " << worst << " over " << interior);
  BOOST_TEST(interior > 3000);
  BOOST_TEST(worst < 0.03, "largest relative deviation of the interior acceleration " << worst);
}

// The default run (standard SPH, 4032 particles, modified Euler at the CFL rule): measured largest
// errors over the run 0.53 % (semi-axes, moments), 0.62 % (|abc - 1|), 1.05 % (extreme particles);
// bounds of about twice those catch a broken scene or driver (tens of per cent). The outputs are 3-D.
BOOST_AUTO_TEST_CASE(default_run_follows_the_exact_solution) {
  RunOptions o;
  o.scene = "ellipsoidal-drop";
  o.output = fresh("default");
  o.quiet = true;
  const RunResult r = run_simulation(o);
  BOOST_TEST(r.status == "ok");
  BOOST_TEST(r.t_reached == 0.008);
  const std::string summary = read(o.output / "summary.json");
  BOOST_TEST(json_number(summary, "particles") == 4032);
  BOOST_TEST(json_number(summary, "max_axes_error") < 0.011);
  BOOST_TEST(json_number(summary, "max_abc_error") < 0.013);
  BOOST_TEST(json_number(summary, "max_axes_extent_error") < 0.021);
  BOOST_TEST(json_number(summary, "c_exact") > 1.8);  // the exact drop has stretched along z
  std::ifstream fin(o.output / "final.csv");
  std::string header;
  std::getline(fin, header);
  BOOST_TEST(header == "id,x,y,z,vx,vy,vz,rho,p,m");
  std::vector<std::string> columns;
  const auto rows = read_series(o.output / "series.csv", columns);
  BOOST_TEST(rows.size() == 101u);
  BOOST_TEST(columns.at(1) == "a");
  BOOST_TEST(columns.at(3) == "c");
}

// The ranking of the paper's 2-D drop holds in 3-D: corrected SPH, then standard-corrected, are
// more accurate than standard SPH in the moment-based semi-axes (measured at 480 particles, largest
// over the run: 0.14 %, 0.45 %, 1.7 %; at 4032: 0.019 %, 0.19 %, 0.53 %), each by 3x or more; the
// test asks for 2x. By the extreme particles the formulations are alike (2.0 %, 1.6 %, 1.9 % at
// 480; paper/ellipsoidal_drop.md): checked only to stay below 3 %.
BOOST_AUTO_TEST_CASE(corrected_formulations_are_more_accurate) {
  std::vector<double> moment, extent;
  for (const char* f : {"standard", "standard-corrected", "corrected"}) {
    const RunOptions o = drop_options("ranking", f, 500);
    BOOST_REQUIRE(run_simulation(o).status == "ok");
    const std::string summary = read(o.output / "summary.json");
    moment.push_back(json_number(summary, "max_axes_error"));
    extent.push_back(json_number(summary, "max_axes_extent_error"));
  }
  BOOST_TEST(moment[1] < 0.5 * moment[0]);
  BOOST_TEST(moment[2] < 0.5 * moment[1]);
  for (double e : extent) BOOST_TEST(e < 0.03);
}

#ifdef MOLSPH_HAVE_OPENMP
// Bit-for-bit identical 3-D states with 1 and 2 threads (the 2-D promise of
// core/thread_determinism_test.cpp): every formulation, modified Euler, 2000 particles, 1 ms.
BOOST_DATA_TEST_CASE(one_and_two_threads_agree_bit_for_bit_in_3d,
                     bdata::make(std::vector<std::string>{"standard", "corrected", "standard-corrected"}), formulation) {
  auto run = [&](int threads) {
    omp_set_num_threads(threads);
    EllipsoidalDrop scene;
    ParameterSet p;
    declare_formulation_parameters(formulation, p);
    scene.declare_parameters(p);
    p.set("particles", "2000");
    SceneSetup<3> s = scene.build(p);
    const auto system = make_system(s, SystemChoices{formulation, "cubic-spline", "cell-list", 0.1}, p);
    SundialsContext ctx;
    SerialVector y(system->size(), ctx);
    load_initial_state(s, system->layout(), y.data());
    StepControl c;
    c.min_dt = 1e-12;
    auto integ = make_integrator("modified-euler");
    integ->initialize(*system, 0.0, y, c);
    integ->advance_to(1e-3);
    omp_set_num_threads(1);
    return std::make_pair(std::vector<double>(y.data(), y.data() + y.size()), integ->stats().steps);
  };
  const auto one = run(1), two = run(2);
  BOOST_TEST(one.second == two.second);
  BOOST_TEST_REQUIRE(one.first.size() == two.first.size());
  BOOST_TEST(std::memcmp(one.first.data(), two.first.data(), one.first.size() * sizeof(double)) == 0);
}
#endif

BOOST_AUTO_TEST_SUITE_END()
