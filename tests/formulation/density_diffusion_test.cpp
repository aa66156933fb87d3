// The delta-SPH density diffusion of Antuono et al. (2010) (formulation/density_diffusion_antuono2010.hpp),
// composed into each of the three formulations: its pair arithmetic on hand-made clouds (zero on a
// uniform field, zero in the interior of a linear field with the renormalised gradient, the
// volume-weighted sum conserved), a hydrostatic column at rest with it on, and its run-level
// effect on the dam break (less energy gained) and the drop (smaller error of a).
//
// On the clouds the velocity is zero, so the continuity equation's own part is exactly zero (it
// is a sum of velocity differences) and drho_i/dt is D_i alone; the switch-off case is checked
// to give exactly zero there too.
#include <boost/test/data/monomorphic.hpp>
#include <boost/test/data/test_case.hpp>
#include <boost/test/unit_test.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <span>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "molsph/driver/run.hpp"
#include "molsph/formulation/registry.hpp"
#include "molsph/kernel/cubic_spline.hpp"
#include "molsph/neighbour/brute_force.hpp"
#include "molsph/neighbour/neighbour_tiles.hpp"
#include "molsph/formulation/density_diffusion_antuono2010.hpp"
#include "molsph/scene/dam_break.hpp"
#include "../correction/irregular_cloud.hpp"
#include "../support/run_outputs.hpp"

namespace bdata = boost::unit_test::data;
using namespace molsph;
namespace fs = std::filesystem;

using namespace molsph_test;

namespace {

const std::vector<std::string> kFormulations = {"standard", "corrected", "standard-corrected"};

/// A cloud with density rho(x) and zero velocity; masses m_i = rho_i V_i with the cloud's volumes.
struct CloudState {
  std::shared_ptr<SphModel<2>> model = std::make_shared<SphModel<2>>();
  bool diffusion = false;
  std::vector<double> data;
  long n = 0;
};

template <class Rho>
CloudState cloud_state(const testing::IrregularCloud& c, Rho rho, bool diffusion) {
  CloudState s;
  s.n = c.x.cols();
  s.model->h = c.h;
  s.model->eos.B = TaitEos::stiffness_for(60.0, 1000.0, 7.0);
  s.diffusion = diffusion;
  s.model->mass.resize(s.n);
  s.data.assign(static_cast<std::size_t>(5 * s.n), 0.0);
  StateView<2> y(StateLayout<2>{s.n}, s.data.data());
  y.x = c.x;
  for (long i = 0; i < s.n; ++i) {
    y.rho[i] = rho(c.x.col(i));
    s.model->mass[i] = y.rho[i] * c.volume[i];
  }
  return s;
}

/// drho/dt of every particle from the formulation `name` (cubic spline).
Eigen::VectorXd density_rate(const std::string& name, const CloudState& s, const NeighbourList& nl) {
  ParameterSet p = formulation_defaults(name);
  p.set("density_diffusion", s.diffusion ? "antuono2010" : "off");
  auto f = make_formulation<2>(name, "cubic-spline", *s.model, p);
  std::vector<double> out(s.data.size(), 0.0);
  StateView<2> dydt(StateLayout<2>{s.n}, out.data());
  f->evaluate(ConstStateView<2>(StateLayout<2>{s.n}, s.data.data()), nl, dydt);
  return dydt.rho;
}

std::size_t column(const std::vector<std::string>& header, const std::string& name) {
  const auto it = std::find(header.begin(), header.end(), name);
  BOOST_REQUIRE_MESSAGE(it != header.end(), "series.csv lacks column " << name);
  return static_cast<std::size_t>(it - header.begin());
}

RunOptions run_options(const std::string& scene, const std::string& formulation, bool diffusion, double cfl,
                       const std::string& tag) {
  RunOptions o;
  o.scene = scene;
  o.formulation = formulation;
  o.step.cfl = cfl;
  o.vtk = false;
  o.quiet = true;
  o.assignments = {diffusion ? "density_diffusion=antuono2010" : "density_diffusion=off"};
  o.output = fs::temp_directory_path() /
             fmt::format("molsph_test_density_diffusion_{}_{}_{}_{}", tag, formulation, diffusion ? "on" : "off", cfl);
  fs::remove_all(o.output);
  return o;
}

/// Largest rise of the total energy (kinetic + potential + wall + internal) over the run's
/// outputs above its initial value, from series.csv; last_change: the last output's minus the first's.
double largest_energy_rise(const fs::path& series_csv, double* last_change) {
  std::vector<std::string> h;
  const auto rows = read_series(series_csv, h);
  BOOST_REQUIRE(!rows.empty());
  const std::size_t ke = column(h, "kinetic_energy"), pe = column(h, "potential_energy"),
                    we = column(h, "wall_energy"), ie = column(h, "internal_energy");
  const auto total = [&](const std::vector<double>& r) { return r[ke] + r[pe] + r[we] + r[ie]; };
  double rise = 0.0;
  for (const auto& r : rows) rise = std::max(rise, total(r) - total(rows.front()));
  *last_change = total(rows.back()) - total(rows.front());
  return rise;
}

}  // namespace

BOOST_AUTO_TEST_SUITE(density_diffusion)

// A uniform density: every rho_j - rho_i and every renormalised gradient is exactly 0 (sums of
// exact zeros), so D_i is exactly 0, not merely small, on an irregular cloud with irregular
// volumes, boundary particles included.
BOOST_DATA_TEST_CASE(uniform_density_gives_exactly_zero, bdata::make(kFormulations), name) {
  const auto c = testing::make_irregular_cloud(16, 0.3, 11);
  const CloudState s = cloud_state(c, [](const auto&) { return 1003.0; }, true);
  const Eigen::VectorXd d = density_rate(name, s, c.neighbours);
  BOOST_TEST(d.cwiseAbs().maxCoeff() == 0.0);
}

// A linear density rho = rho0 + g . x. Where the renormalised gradient is exact (the correction
// is full at i and at every neighbour j: boundary distance > 4h), the pair term sums to
//   2 delta h c0 sum_j V_j W'(r) (g . d) eta^2 / (r (r^2 + eta^2))
// (derivation in the header): zero on the regular lattice, whose supports are symmetric, to
// round-off; on the irregular cloud bounded by the same expression in absolute value. The
// switched-off formulation gives exactly 0 with v = 0.
BOOST_DATA_TEST_CASE(linear_density_vanishes_in_the_interior, bdata::make(kFormulations), name) {
  const Eigen::Vector2d g(12.0, -7.0);  // kg/m^4: rho varies by about 2 % over the unit square
  const auto rho = [&](const auto& x) { return 1000.0 + g.dot(x); };
  for (const double jitter : {0.0, 0.3}) {
    auto c = testing::make_irregular_cloud(30, jitter, 5);
    // On the lattice the volumes are uniform too, so that every interior support is symmetric.
    if (jitter == 0.0) c.volume.setConstant(c.dx * c.dx);
    const CloudState on = cloud_state(c, rho, true), off = cloud_state(c, rho, false);
    const Eigen::VectorXd d = density_rate(name, on, c.neighbours);
    BOOST_TEST(density_rate(name, off, c.neighbours).cwiseAbs().maxCoeff() == 0.0);
    const CubicSpline<2> kernel(c.h);
    const double coefficient = DensityDiffusionParameters{}.delta * c.h * on.model->eos.c0(), eta2 = 0.01 * c.h * c.h;
    double worst_lattice = 0.0, worst_excess = 0.0;
    long interior = 0;
    for (long i = 0; i < on.n; ++i) {
      if (c.boundary_distance(i) <= 4.0 * c.h + c.dx) continue;
      ++interior;
      // scale: delta h c0 sum_j V_j |2 g| |grad W| (the size of one part of psi times grad W);
      // eta_bound: the eta^2 residual bounded term by term.
      double scale = 0.0, eta_bound = 0.0;
      for (long s = c.neighbours.begin(i); s < c.neighbours.end(i); ++s) {
        const long j = c.neighbours.indices[static_cast<std::size_t>(s)];
        const Eigen::Vector2d dx = c.x.col(i) - c.x.col(j);
        const double r = dx.norm();
        const double wprime = std::abs(kernel.gradient_factor(r)) * r;  // |W'(r)|
        scale += c.volume[j] * 2.0 * g.norm() * wprime;
        if (r > 0.0) eta_bound += c.volume[j] * 2.0 * wprime * std::abs(g.dot(dx)) * eta2 / (r * (r * r + eta2));
      }
      if (jitter == 0.0) {
        worst_lattice = std::max(worst_lattice, std::abs(d[i]) / (coefficient * scale));
      } else {
        // The renormalised gradients carry round-off of rho ~ 1000 differenced to ~0.1: 1e-12
        // relative to the scale, so the bound is checked with that slack.
        worst_excess = std::max(worst_excess, (std::abs(d[i]) - coefficient * eta_bound) / (coefficient * scale));
      }
    }
    BOOST_TEST(interior > 100);
    BOOST_TEST_MESSAGE(name << ", jitter " << jitter << ": |D_i| / scale in the interior " << worst_lattice
                            << ", excess over the eta^2 bound " << worst_excess);
    // Round-off: differences of densities ~1000 resolved to ~1e-13 against g dx ~ 0.4: 1e-12
    // relative per term, a few hundred terms: 1e-10 is safe and 1e6 below the O(1) size of
    // the boundary particles' D_i (measured there for contrast in the next test).
    BOOST_TEST(worst_lattice < 1e-10);
    BOOST_TEST(worst_excess < 1e-10);
  }
}

// Mass is conserved trivially (m_i constant). What the pairwise form conserves is the volume-
// weighted sum: psi_ij is symmetric, grad_i W_ij antisymmetric, so V_i V_j psi_ij . grad_i W_ij
// cancels pair by pair and sum_i V_i D_i = 0 to round-off, on an irregular cloud with a noisy
// density field, boundary particles (where D_i is largest) included. Tolerance: 1e-12 of
// sum_i V_i |D_i| (round-off of a sum of ~1e4 terms of either sign).
BOOST_DATA_TEST_CASE(volume_weighted_sum_is_conserved, bdata::make(kFormulations), name) {
  const auto c = testing::make_irregular_cloud(20, 0.35, 3);
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<double> noise(static_cast<std::size_t>(c.x.cols()));
  for (auto& e : noise) e = u(rng);
  long k = 0;
  const CloudState s = cloud_state(
      c, [&](const auto& x) { return 1000.0 * (1.0 + 0.003 * x[1] + 0.001 * noise[static_cast<std::size_t>(k++)]); },
      true);
  const Eigen::VectorXd d = density_rate(name, s, c.neighbours);
  Eigen::VectorXd vol(s.n);
  for (long i = 0; i < s.n; ++i) vol[i] = s.model->mass[i] / s.data[static_cast<std::size_t>(4 * s.n + i)];
  const double sum = vol.dot(d), abs_sum = vol.dot(d.cwiseAbs());
  BOOST_TEST_MESSAGE(name << ": sum V_i D_i = " << sum << ", sum V_i |D_i| = " << abs_sum);
  BOOST_TEST(abs_sum > 0.0);
  BOOST_TEST(std::abs(sum) < 1e-12 * abs_sum);
}

// Standard SPH's own pass for the renormalised density gradient (DensityDiffusionWithCorrection,
// tiled over 8 particles with the correction's moments and the gradient's raw sums in one sweep)
// against the pair-by-pair reference it replaced (GradientCorrection::at, then
// DensityDiffusionAntuono2010::prepare with the corrected gradient of every pair), on an
// irregular cloud whose edge makes the correction fall back, with a noisy density. The two sum
// the same terms in the same order; the tiled pass applies the correction matrix once to the
// sums instead of to every pair, and GCC contracts differently into FMAs: round-off of a sum of
// ~20 terms of size V |rho_j - rho_i| |grad W| (1e-13 relative to the largest gradient here,
// bounded at 1e-11).
BOOST_AUTO_TEST_CASE(tiled_gradient_pass_equals_the_pairwise_one) {
  const auto c = testing::make_irregular_cloud(20, 0.35, 3);
  std::mt19937_64 rng(23);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const CloudState s =
      cloud_state(c, [&](const auto& x) { return 1000.0 * (1.0 + 0.003 * x[1] + 0.001 * u(rng)); }, true);
  const SphModel<2>& model = *s.model;
  const ConstStateView<2> y(StateLayout<2>{s.n}, s.data.data());
  const NeighbourList& nl = c.neighbours;
  const CubicSpline<2> kernel(c.h);
  const FallbackBlendParameters blend{};

  GradientCorrection<2, CubicSpline<2>> correction(kernel, blend.blend());
  Eigen::VectorXd volume(s.n);
  for (long i = 0; i < s.n; ++i) volume[i] = model.mass[i] / y.rho[i];
  std::vector<CorrectedGradient<2>> corrected(static_cast<std::size_t>(s.n));
  long fallbacks = 0;
  for (long i = 0; i < s.n; ++i) {
    const std::span<const ParticleIndex> list(nl.indices.data() + nl.begin(i),
                                              static_cast<std::size_t>(nl.end(i) - nl.begin(i)));
    corrected[static_cast<std::size_t>(i)] = correction.at(y.x.col(i), list, y.x, volume);
    fallbacks += corrected[static_cast<std::size_t>(i)].safe_weight > 0.0 ? 1 : 0;
  }
  DensityDiffusionAntuono2010<2> reference(DensityDiffusionParameters{}, model);
  reference.prepare(kernel, y, nl, volume, corrected);

  DensityDiffusionWithCorrection<2, CubicSpline<2>> tiled(DensityDiffusionParameters{}, blend, model);
  TiledNeighbourList<kPairLanes> tiles;
  tiles.update(nl, s.n);
  tiled.prepare(model, y, nl, tiles);

  const auto& a = reference.density_gradients();
  const auto& b = tiled.term().density_gradients();
  const double largest = a.cwiseAbs().maxCoeff();
  BOOST_TEST(largest > 0.0);
  BOOST_TEST(fallbacks > 0, "the cloud's edge must exercise the fallback blend");
  BOOST_TEST((a - b).cwiseAbs().maxCoeff() <= 1e-11 * largest);
}

BOOST_AUTO_TEST_SUITE_END()

// The column runs, a suite of their own so that the sanitizer preset can leave them out (label
// sanitizer_repeat in tests/CMakeLists.txt): the term's code is the one the cases above test.
BOOST_AUTO_TEST_SUITE(density_diffusion_column)

// The hydrostatic start of a full-width column (the dam-break scene with column_width =
// tank_length, dx = 0.1 m, 40 x 20 particles, H = 2 m), v = 0: drho/dt is D_i alone. In the
// interior (more than 4h from every edge of the fluid, so that i's and every neighbour's
// renormalised gradient is exact for a linear field) the hydrostatic density is linear up to
// the Tait curvature, and D_i integrated over 2 s must change rho by less than 1e-3 of the
// column's density range rho(0) - rho(H) (about 5 kg/m^3): a term that diffused the hydrostatic
// gradient would change it by O(1) of the range (measured value printed).
BOOST_DATA_TEST_CASE(hydrostatic_start_is_left_alone_in_the_interior, bdata::make(kFormulations), name) {
  const DamBreakScene scene(false);
  ParameterSet p;
  declare_formulation_parameters(name, p);
  scene.declare_parameters(p);
  for (const char* a : {"dx=0.1", "column_width=4", "density_diffusion=antuono2010"}) p.set_assignment(a);
  const SceneSetup<2> setup = scene.build(p);
  const SphModel<2> model = *setup.model;
  BOOST_REQUIRE(DensityDiffusionParameters::read(p).on);
  const long n = model.particles();
  std::vector<double> data(static_cast<std::size_t>(5 * n), 0.0), out(data.size(), 0.0);
  StateView<2> y(StateLayout<2>{n}, data.data());
  y.x = setup.x;
  y.rho = setup.rho;
  NeighbourList nl;
  BruteForceSearch<2> search;
  search.build(setup.x, 2.0 * model.h, nl);
  auto f = make_formulation<2>(name, "cubic-spline", model, p);
  StateView<2> dydt(StateLayout<2>{n}, out.data());
  f->evaluate(ConstStateView<2>(y), nl, dydt);
  const double range = setup.rho.maxCoeff() - setup.rho.minCoeff(), margin = 4.0 * model.h;
  double worst = 0.0, edge = 0.0;
  long interior = 0;
  for (long i = 0; i < n; ++i) {
    const double x = y.x(0, i), z = y.x(1, i);
    const bool inside = x > margin && x < 4.0 - margin && z > margin && z < 2.0 - margin;
    if (inside) {
      worst = std::max(worst, std::abs(dydt.rho[i]) * 2.0 / range);
      ++interior;
    } else {
      edge = std::max(edge, std::abs(dydt.rho[i]) * 2.0 / range);
    }
  }
  BOOST_TEST_MESSAGE(name << ": hydrostatic start, 2 s x |D_i| / density range: interior " << worst
                          << ", at the edges of the fluid " << edge << " (" << interior << " interior particles)");
  BOOST_TEST(interior > 100);
  BOOST_TEST(worst < 1e-3);
}

// The same column run for 0.5 s through the driver with Lennard-Jones walls. With these walls
// the column is not at rest with or without the term: the bottom rows settle onto the wall
// force and the column rings (measured largest KE / PE without the term: standard 0.51 %,
// standard-corrected 2.8 %, corrected runaway at t = 0.22 s), so the bound of 2 % of
// sqrt(g H) on the speed is not met by any formulation with these walls (it is a criterion for
// the dummy walls of item 2). What is asserted: with the term on every formulation ends ok, its
// largest kinetic energy over the run is no more than 10 % above the run without the term
// (where that one ends ok; 10 % allows for a different phase of the ringing at the outputs),
// and standard SPH stays within the existing at-rest bound (KE < 1 % of PE).
BOOST_DATA_TEST_CASE(hydrostatic_column_is_no_less_at_rest, bdata::make(kFormulations), name) {
  double ke[2] = {0.0, 0.0};
  bool ok[2] = {false, false};
  double pe0 = 0.0;
  for (const bool on : {false, true}) {
    RunOptions o = run_options("dam-break", name, on, 0.3, "column");
    o.assignments.insert(o.assignments.end(), {"dx=0.1", "column_width=4"});
    o.t_end = 0.5;
    o.output_every = 0.05;
    const RunResult r = run_simulation(o);
    ok[on ? 1 : 0] = r.status == "ok";
    if (on) BOOST_TEST_REQUIRE(r.status == "ok", r.message);
    std::vector<std::string> h;
    const auto rows = read_series(o.output / "series.csv", h);
    const std::size_t k = column(h, "kinetic_energy"), pe = column(h, "potential_energy");
    for (const auto& row : rows) ke[on ? 1 : 0] = std::max(ke[on ? 1 : 0], row[k]);
    pe0 = rows.front()[pe];
  }
  BOOST_TEST_MESSAGE(name << " column, largest KE / PE: without " << ke[0] / pe0 << (ok[0] ? "" : " (not ok)")
                          << ", with density diffusion " << ke[1] / pe0);
  if (ok[0]) BOOST_TEST(ke[1] <= 1.1 * ke[0]);
  if (name == "standard") BOOST_TEST(ke[1] < 0.01 * pe0);
}

BOOST_AUTO_TEST_SUITE_END()

// The run-level effect on the dam break (dx = 0.05, 800 particles, CFL 0.6 of the step rule that
// knows the correction's amplification, modified Euler, to t = 0.4 s; corrected SPH with mu only,
// alpha = 0, as the paper writes it): the corrected formulations gain energy without the term
// (issue 11's diagnosis) and the term cuts the gain. Asserted conservatively: the largest rise of
// the total energy above its initial value, over outputs every 0.02 s, is smaller with the term.
// Measured: corrected +3728 J without, +544 J with (the last output -277 J below the start);
// standard-corrected +2951 J without, +56 J with (last output -506 J). At CFL 0.3 of this rule
// corrected SPH gains nothing in 0.4 s either way (0 J, 0 J), so the test runs at 0.6, where the
// undamped modes show within 0.4 s (before the rule knew the amplification the test ran at CFL
// 0.1: +12.9 J without, 0 with). The run without the term is not required to end ok (the guard may
// stop it: its rise is then above 0.5 of the potential energy, which only strengthens the
// comparison). One suite a formulation, so that CTest runs them side by side.
static void check_dam_break_energy(const std::string& name) {
  double rise[2] = {0.0, 0.0}, change[2] = {0.0, 0.0};
  for (const bool on : {false, true}) {
    RunOptions o = run_options("dam-break", name, on, 0.6, "dam");
    o.assignments.emplace_back("dx=0.05");
    if (name == "corrected") o.assignments.emplace_back("alpha=0");  // the paper's corrected SPH: mu only
    o.t_end = 0.4;
    o.output_every = 0.02;
    const RunResult r = run_simulation(o);
    if (on) BOOST_TEST_REQUIRE(r.status == "ok", r.message);
    rise[on ? 1 : 0] = largest_energy_rise(o.output / "series.csv", &change[on ? 1 : 0]);
  }
  BOOST_TEST_MESSAGE(name << " dam break to 0.4 s: largest energy rise " << rise[0] << " J without, " << rise[1]
                          << " J with density diffusion; last output minus initial " << change[0] << " J, "
                          << change[1] << " J");
  BOOST_TEST(rise[1] < rise[0]);
}

BOOST_AUTO_TEST_SUITE(density_diffusion_dam_break_corrected)
BOOST_AUTO_TEST_CASE(dam_break_gains_less_energy) { check_dam_break_energy("corrected"); }
BOOST_AUTO_TEST_SUITE_END()

BOOST_AUTO_TEST_SUITE(density_diffusion_dam_break_standard_corrected)
BOOST_AUTO_TEST_CASE(dam_break_gains_less_energy) { check_dam_break_energy("standard-corrected"); }
BOOST_AUTO_TEST_SUITE_END()

BOOST_AUTO_TEST_SUITE(density_diffusion_drop)

// The run-level effect on the drop (1308 particles, corrected SPH, modified Euler at CFL 0.3,
// where the undamped pressure noise of the corrected operator grows late in the run): the
// largest error of a over the run is smaller with the term (issue 11: 0.79 % -> 0.032 %).
// Asserted conservatively as "smaller", the measured numbers printed.
BOOST_AUTO_TEST_CASE(drop_error_is_smaller_for_corrected_at_cfl_0_3) {
  double err[2] = {0.0, 0.0};
  for (const bool on : {false, true}) {
    RunOptions o = run_options("elliptical-drop", "corrected", on, 0.3, "drop");
    const RunResult r = run_simulation(o);
    BOOST_TEST_REQUIRE(r.status == "ok", r.message);
    err[on ? 1 : 0] = json_number(read(o.output / "summary.json"), "max_a_error");
  }
  BOOST_TEST_MESSAGE("corrected drop at cfl 0.3: max a error " << err[0] << " without, " << err[1]
                                                               << " with density diffusion");
  BOOST_TEST(err[1] < err[0]);
}

BOOST_AUTO_TEST_SUITE_END()
