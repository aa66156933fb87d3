// Renumbering the particles for locality (scene/particle_order.hpp) changes nothing physical:
// the orders are permutations, the curves are the curves they claim to be, the right-hand side
// of a renumbered system is the permuted right-hand side, the drop's semi-axes after many steps
// agree, and the driver's outputs report every particle under the id the scene gave it.
#include <boost/test/unit_test.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <numeric>
#include <sstream>
#include <string>
#include <vector>

#include "molsph/system/sph_system.hpp"
#include "molsph/core/sundials_handles.hpp"
#include "molsph/driver/run.hpp"
#include "molsph/formulation/registry.hpp"
#include "molsph/integrator/registry.hpp"
#include "molsph/neighbour/registry.hpp"
#include "molsph/scene/dam_break.hpp"
#include "molsph/scene/elliptical_drop.hpp"
#include "molsph/scene/particle_order.hpp"
#include "molsph/system/make_system.hpp"

using namespace molsph;
namespace fs = std::filesystem;

namespace {

const std::vector<ParticleOrder> kOrders = {ParticleOrder::cells, ParticleOrder::morton, ParticleOrder::hilbert};

bool is_permutation_of_n(const std::vector<long>& p) {
  std::vector<long> s = p;
  std::sort(s.begin(), s.end());
  for (std::size_t k = 0; k < s.size(); ++k)
    if (s[k] != static_cast<long>(k)) return false;
  return true;
}

SceneSetup<2> drop_setup(const std::string& formulation, long particles, ParameterSet& p) {
  EllipticalDrop scene;
  declare_formulation_parameters(formulation, p);
  scene.declare_parameters(p);
  p.set("particles", std::to_string(particles));
  return scene.build(p);
}

SceneSetup<2> dam_setup(const std::string& formulation, ParameterSet& p) {
  DamBreakScene scene(false);
  declare_formulation_parameters(formulation, p);
  scene.declare_parameters(p);
  p.set("dx", "0.05");  // 20 x 40 particles
  SceneSetup<2> s = scene.build(p);
  // The column starts at rest; a smooth velocity field (about 1 m/s) exercises the viscosity,
  // XSPH and continuity terms too.
  s.v.row(0) = (3.0 * s.x.row(1)).array().sin().matrix();
  s.v.row(1) = (2.0 * s.x.row(0)).array().cos().matrix();
  return s;
}

/// dy/dt of the scene's initial state (fresh search, the scene's body forces).
std::vector<double> rhs_of(SceneSetup<2>& s, const std::string& formulation, const ParameterSet& p) {
  const auto system = make_system(s, SystemChoices{formulation, "cubic-spline", "cell-list", 0.0}, p);
  SphSystem<2>& sys = *system;
  std::vector<double> y(static_cast<std::size_t>(sys.size())), f(y.size());
  StateView<2> v(sys.layout(), y.data());
  load_initial_state(s, sys.layout(), y.data());
  sys.rhs(0.0, y.data(), f.data());
  return f;
}

std::string read(const fs::path& p) {
  std::ifstream f(p);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("molsph_test_order_" + name);
  fs::remove_all(d);
  return d;
}

}  // namespace

BOOST_AUTO_TEST_SUITE(particle_order)

BOOST_AUTO_TEST_CASE(orders_are_deterministic_permutations) {
  ParameterSet params;
  const SceneSetup<2> s = drop_setup("standard", 3000, params);
  const std::vector<long> input = locality_permutation(s.x, s.model->h, ParticleOrder::input);
  BOOST_TEST(is_permutation_of_n(input));
  BOOST_TEST(std::is_sorted(input.begin(), input.end()));
  for (ParticleOrder o : kOrders) {
    const std::vector<long> p = locality_permutation(s.x, s.model->h, o);
    BOOST_TEST(static_cast<long>(p.size()) == s.x.cols());
    BOOST_TEST(is_permutation_of_n(p));
    BOOST_TEST((p == locality_permutation(s.x, s.model->h, o)));
    BOOST_TEST((p != input));  // the ring layout is not in any of these orders
  }
  BOOST_CHECK_THROW(parse_particle_order("peano"), InputError);
}

// On one point per cell of a 16 x 16 grid, the Hilbert order steps to an edge-adjacent cell at
// every step (the defining property of the curve), the Morton order visits the 2 x 2 blocks in
// Z order, and the cell order is row-major with x fastest.
BOOST_AUTO_TEST_CASE(curves_visit_cells_as_defined) {
  const long side = 16;
  Vectors2 x(2, side * side);
  for (long k = 0; k < side * side; ++k) x.col(k) << 0.5 + static_cast<double>(k % side), 0.5 + static_cast<double>(k / side);
  // Shuffle the input deterministically so that ties cannot hide a wrong key.
  std::vector<long> mix(static_cast<std::size_t>(side * side));
  std::iota(mix.begin(), mix.end(), 0L);
  std::reverse(mix.begin(), mix.end());
  Vectors2 xs(2, x.cols());
  for (long k = 0; k < x.cols(); ++k) xs.col(k) = x.col(mix[static_cast<std::size_t>(k)]);

  const auto h = locality_permutation(xs, 1.0, ParticleOrder::hilbert);
  for (std::size_t k = 1; k < h.size(); ++k) {
    const double step = (xs.col(h[k]) - xs.col(h[k - 1])).cwiseAbs().sum();
    BOOST_TEST_REQUIRE(step == 1.0);
  }
  const auto m = locality_permutation(xs, 1.0, ParticleOrder::morton);
  const double z[4][2] = {{0.5, 0.5}, {1.5, 0.5}, {0.5, 1.5}, {1.5, 1.5}};
  for (int k = 0; k < 4; ++k) {
    BOOST_TEST(xs(0, m[static_cast<std::size_t>(k)]) == z[k][0]);
    BOOST_TEST(xs(1, m[static_cast<std::size_t>(k)]) == z[k][1]);
  }
  const auto c = locality_permutation(xs, 0.5, ParticleOrder::cells);  // cells of side 2 * 0.5 = 1
  for (long k = 0; k < x.cols(); ++k) {
    BOOST_TEST_REQUIRE(xs(0, c[static_cast<std::size_t>(k)]) == x(0, k));
    BOOST_TEST_REQUIRE(xs(1, c[static_cast<std::size_t>(k)]) == x(1, k));
  }
}

// The same definitions in 3-D, on one point per cell of an 8 x 8 x 8 grid given in reverse
// order: Hilbert steps to a face-adjacent cell at every step and starts in a corner, Morton
// visits the first 2 x 2 x 2 block in Z order (x fastest, then y, then z), and the cell order
// is x fastest, then y, then z.
BOOST_AUTO_TEST_CASE(curves_visit_cells_as_defined_in_3d) {
  const long side = 8, n = side * side * side;
  Points<3> x(3, n), xs(3, n);
  for (long k = 0; k < n; ++k)
    x.col(k) << 0.5 + static_cast<double>(k % side), 0.5 + static_cast<double>((k / side) % side),
        0.5 + static_cast<double>(k / (side * side));
  for (long k = 0; k < n; ++k) xs.col(k) = x.col(n - 1 - k);

  const auto h = locality_permutation<3>(xs, 1.0, ParticleOrder::hilbert);
  BOOST_TEST(is_permutation_of_n(h));
  for (std::size_t k = 1; k < h.size(); ++k) {
    const double step = (xs.col(h[k]) - xs.col(h[k - 1])).cwiseAbs().sum();
    BOOST_TEST_REQUIRE(step == 1.0);
  }
  BOOST_TEST((xs.col(h[0]) - Eigen::Vector3d::Constant(0.5)).norm() == 0.0);
  const auto m = locality_permutation<3>(xs, 1.0, ParticleOrder::morton);
  BOOST_TEST(is_permutation_of_n(m));
  for (int k = 0; k < 8; ++k)
    for (int d = 0; d < 3; ++d) BOOST_TEST(xs(d, m[static_cast<std::size_t>(k)]) == 0.5 + ((k >> d) & 1));
  const auto c = locality_permutation<3>(xs, 0.5, ParticleOrder::cells);
  for (long k = 0; k < n; ++k) BOOST_TEST_REQUIRE((xs.col(c[static_cast<std::size_t>(k)]) - x.col(k)).norm() == 0.0);
}

// The right-hand side of the renumbered system is the permuted right-hand side, for every
// formulation, on the drop and on the dam break (gravity and the wall force included). Only
// the order of the neighbour sums changes, so the agreement is to round-off, not bitwise: each
// of the ~20-term sums moves by a few ulp of its largest term. Measured: at most 4e-15 of the
// block's scale (every formulation, both scenes); the bound, 1e-12, leaves a factor 250 for
// other compilers and flags, while a wrong mass or a mismatched particle would show as an O(1)
// difference.
BOOST_AUTO_TEST_CASE(rhs_permutes) {
  for (const auto& entry : formulations()) {
    const std::string& form = entry.name;
    for (int scene = 0; scene < 2; ++scene) {
      ParameterSet pa, pb;
      SceneSetup<2> a = scene == 0 ? drop_setup(form, 2000, pa) : dam_setup(form, pa);
      SceneSetup<2> b = scene == 0 ? drop_setup(form, 2000, pb) : dam_setup(form, pb);
      const long n = a.x.cols();
      const std::vector<long> perm = locality_permutation(b.x, b.model->h, ParticleOrder::hilbert);
      permute_particles(b, perm);
      const std::vector<double> fa = rhs_of(a, form, pa), fb = rhs_of(b, form, pb);
      const StateLayout<2> layout{n};
      const ConstStateView<2> va(layout, fa.data()), vb(layout, fb.data());
      // drho/dt is a sum of terms of size rho0 |grad v| ~ rho0 v_scale / L_scale; the corrected
      // formulations reproduce the drop's divergence-free affine field, so their sum is ~1e-15 of
      // its terms and the round-off must be judged against the terms, not the sum.
      const double sv = va.v.cwiseAbs().maxCoeff(), sx = va.x.cwiseAbs().maxCoeff();
      const double sr = std::max(va.rho.cwiseAbs().maxCoeff(), a.model->eos.rho0 * a.velocity_scale / a.length_scale);
      double ev = 0, ex = 0, er = 0;
      for (long k = 0; k < n; ++k) {
        const long i = perm[static_cast<std::size_t>(k)];
        ev = std::max(ev, (vb.v.col(k) - va.v.col(i)).cwiseAbs().maxCoeff());
        ex = std::max(ex, (vb.x.col(k) - va.x.col(i)).cwiseAbs().maxCoeff());
        er = std::max(er, std::abs(vb.rho[k] - va.rho[i]));
      }
      BOOST_TEST_MESSAGE(form << (scene == 0 ? " drop" : " dam break") << ": relative differences " << ev / sv
                              << " " << ex / sx << " " << er / sr);
      BOOST_TEST(ev <= 1e-12 * sv);
      BOOST_TEST(ex <= 1e-12 * sx);
      BOOST_TEST(er <= 1e-12 * sr);
    }
  }
}

// The drop's semi-axes after 200 fixed steps of modified Euler agree between the input order and
// the Hilbert order. Round-off differences of 1e-16 could grow through the dynamics over these
// 1.5e-3 s; measured: 3e-16 (a), 8e-16 (b), 4e-16 (kinetic energy) relative. Bound 1e-12;
// a lost or misplaced particle would shift a by about 1e-4 or more.
BOOST_AUTO_TEST_CASE(drop_semi_axes_agree_after_a_run) {
  auto semi_axes = [](bool reorder) {
    ParameterSet p;
    SceneSetup<2> s = drop_setup("standard", 2000, p);
    if (reorder) permute_particles(s, locality_permutation(s.x, s.model->h, ParticleOrder::hilbert));
    const auto system = make_system(s, SystemChoices{"standard", "cubic-spline", "cell-list", 0.1}, p);
    SphSystem<2>& sys = *system;
    SundialsContext ctx;
    SerialVector y(sys.size(), ctx);
    StateView<2> v(sys.layout(), y.data());
    load_initial_state(s, sys.layout(), y.data());
    auto integrator = make_integrator("modified-euler");
    StepControl c;
    c.mode = StepControl::Mode::fixed;
    c.dt = 7.5e-6;
    c.min_dt = 1e-12;
    integrator->initialize(sys, 0.0, y, c);
    integrator->advance_to(200 * 7.5e-6);
    return s.diagnostics->measure(200 * 7.5e-6, ConstStateView<2>(sys.layout(), y.data()), std::nan(""));
  };
  const std::vector<double> a = semi_axes(false), b = semi_axes(true);
  BOOST_TEST_MESSAGE("relative differences: a " << std::abs(b[0] - a[0]) / a[0] << ", b " << std::abs(b[1] - a[1]) / a[1]
                                                 << ", kinetic energy " << std::abs(b[7] - a[7]) / a[7]);
  BOOST_TEST(std::abs(a[0] - 1.0) > 1e-3);  // the drop has deformed: the comparison means something
  BOOST_TEST(std::abs(b[0] - a[0]) <= 1e-12 * a[0]);
  BOOST_TEST(std::abs(b[1] - a[1]) <= 1e-12 * a[1]);
  BOOST_TEST(std::abs(b[7] - a[7]) <= 1e-12 * a[7]);  // kinetic energy
}

// Through the driver: with particle_order = hilbert, final.csv lists the particles in the
// scene's numbering (row k is id k), with the state of the same particle as in the input
// order, and the masses are the scene's. The per-particle state differs by round-off grown over
// the run's ~90 CFL steps: measured 6e-13 of |value| + 1 (densities ~1000, velocities ~100);
// bound 1e-10.
BOOST_AUTO_TEST_CASE(final_csv_keeps_the_scene_ids) {
  auto run = [](const std::string& order) {
    RunOptions o;
    o.scene = "elliptical-drop";
    o.output = fresh_dir(order);
    o.quiet = true;
    o.vtk = false;
    o.t_end = 1e-3;
    o.assignments = {"particles=1000", "particle_order=" + order};
    BOOST_REQUIRE(run_simulation(o).status == "ok");
    std::ifstream f(o.output / "final.csv");
    std::string line;
    std::getline(f, line);
    BOOST_REQUIRE(line == "id,x,y,vx,vy,rho,p,m");
    std::vector<std::vector<double>> rows;
    while (std::getline(f, line)) {
      std::vector<double> r;
      std::stringstream ss(line);
      for (std::string cell; std::getline(ss, cell, ',');) r.push_back(std::stod(cell));
      rows.push_back(r);
    }
    BOOST_TEST(read(o.output / "config.toml").find("particle_order = \"" + order + "\"") != std::string::npos);
    return rows;
  };
  const auto a = run("input"), b = run("hilbert");
  BOOST_REQUIRE(a.size() == b.size());
  BOOST_REQUIRE(a.size() > 900);
  double worst = 0;
  for (std::size_t k = 0; k < a.size(); ++k) {
    BOOST_TEST_REQUIRE(b[k][0] == static_cast<double>(k));
    BOOST_TEST_REQUIRE(b[k][7] == a[k][7]);  // masses are per particle: exactly the scene's
    for (int c = 1; c <= 5; ++c) worst = std::max(worst, std::abs(b[k][c] - a[k][c]) / (std::abs(a[k][c]) + 1.0));
  }
  BOOST_TEST_MESSAGE("largest difference in final.csv (relative to |value| + 1): " << worst);
  BOOST_TEST(worst <= 1e-10);
}

// A renumbered run resumes from its checkpoint bit for bit: the checkpoint holds the state in the
// internal order, and the resumed run rebuilds the same renumbering from the same resolved
// parameters (particle_order is one of them), so final.csv is the uninterrupted run's, bytewise.
BOOST_AUTO_TEST_CASE(renumbered_run_resumes_bit_for_bit) {
  RunOptions o;
  o.scene = "elliptical-drop";
  o.output = fresh_dir("resume");
  o.quiet = true;
  o.vtk = false;
  o.t_end = 2e-3;
  o.output_every = 1e-4;
  o.checkpoint_every = 1.1e-3;
  o.assignments = {"particles=300", "particle_order=hilbert"};
  BOOST_REQUIRE(run_simulation(o).status == "ok");
  BOOST_REQUIRE(fs::exists(o.output / "checkpoint"));
  const std::string uninterrupted = read(o.output / "final.csv");
  BOOST_REQUIRE(resume_simulation(o.output, true).status == "ok");
  BOOST_TEST(read(o.output / "final.csv") == uninterrupted);
}

BOOST_AUTO_TEST_SUITE_END()
