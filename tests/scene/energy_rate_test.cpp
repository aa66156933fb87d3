// The energy budget of the semi-discrete dam break (issue 11 item 4): dE/dt along f(y)
// (physics/energy_rate.hpp, measured by system/energy_rate_probe.hpp) at states of a coarse flat
// dam break advanced by a fixed-step integrator, for the three formulations at the scene's
// resolved defaults and the corrected ones without density diffusion.
#include <boost/test/data/test_case.hpp>
#include <boost/test/unit_test.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

#include "molsph/core/sundials_handles.hpp"
#include "molsph/integrator/registry.hpp"
#include "molsph/physics/energy_rate.hpp"
#include "molsph/scene/scene.hpp"
#include "molsph/system/make_system.hpp"

namespace bdata = boost::unit_test::data;
using namespace molsph;

namespace {

struct Variant {
  const char* formulation;
  const char* assignment;  // "" for the resolved defaults
};

std::ostream& operator<<(std::ostream& os, const Variant& v) {
  return os << v.formulation << (*v.assignment ? " " : "") << v.assignment;
}

/// The flat dam break at dx = 0.1 (10 x 20 = 200 fluid particles), composed as a run composes
/// it (system/make_system.hpp), advanced by RK4 at a fixed step.
struct DamBreak {
  SystemChoices choices;
  ParameterSet params;
  SceneSetup<2> setup;
  std::unique_ptr<SphSystem<2>> system;
  std::unique_ptr<EnergyRateProbe<2>> probe;
  SundialsContext ctx;
  SerialVector y;
  std::unique_ptr<Integrator> integrator;

  explicit DamBreak(const Variant& v) {
    const auto& scene = as_scene_of<2>(find_scene("dam-break"));
    choices.formulation = v.formulation;
    std::vector<std::string> assignments = {"dx=0.1"};
    // v.assignment: KEY=VALUE pairs separated by spaces.
    for (std::string rest = v.assignment; !rest.empty();) {
      const std::size_t space = rest.find(' ');
      assignments.emplace_back(rest.substr(0, space));
      rest = space == std::string::npos ? "" : rest.substr(space + 1);
    }
    params = scene_parameters(scene, v.formulation, assignments);
    setup = scene.build(params);
    system = make_system(setup, choices, params);
    probe = make_energy_rate_probe(*system, choices, params);
    y = SerialVector(system->size(), ctx);
    load_initial_state(setup, system->layout(), y.data());
    // RK4 at 4e-4 s: CFL number 0.2 on h / (c0 + |v|) = 0.13 / (63 + 6) s.
    integrator = make_integrator("rk4");
    StepControl c;
    c.mode = StepControl::Mode::fixed;
    c.dt = 4e-4;
    c.min_dt = 1e-12;
    integrator->initialize(*system, 0.0, y, c);
  }

  [[nodiscard]] ConstStateView<2> state() const { return {system->layout(), y.data()}; }
  [[nodiscard]] double energy(const double* data) const {
    const ConstStateView<2> s(system->layout(), data);
    return setup.diagnostics->mechanical_energy(s) + setup.diagnostics->stored_energy(s);
  }
};

/// The terms of dE/dt at a state, from the full right-hand side and the body forces alone.
struct Budget {
  double rate = 0.0;         // the probe's dE/dt (option a)
  double kinetic = 0.0;      // sum m v . (a + b): dKE/dt along f
  double exchange = 0.0;     // sum m v . a + sum m p / rho^2 rho': the pair terms' power
  double advection = 0.0;    // sum m b . (v - u): the body forces' work on the XSPH drift
  double gross = 0.0;        // sum_i m_i (|v_i . a_i| + |p_i / rho_i^2 rho_i'|): the exchanged power
  double potential = 0.0;    // the potential energy sum m g y, J
  double kinetic_energy = 0.0;
};

Budget budget(DamBreak& d, double t) {
  SphSystem<2>& sys = *d.system;
  const ConstStateView<2> y = d.state();
  std::vector<double> fdata(static_cast<std::size_t>(sys.size()));
  sys.rhs(t, d.y.data(), fdata.data());
  const ConstStateView<2> f(sys.layout(), fdata.data());
  Eigen::Matrix<double, 2, Eigen::Dynamic> b = Eigen::Matrix<double, 2, Eigen::Dynamic>::Zero(2, y.particles());
  for (const auto& force : sys.body_forces()) force->add(t, y, b);
  Budget out;
  out.rate = d.probe->measure(sys, t, d.y.data());
  const auto& m = sys.model().mass;
  for (long i = 0; i < y.particles(); ++i) {
    const auto v = y.v.col(i);
    const double power = v.dot(f.v.col(i) - b.col(i));
    const double rho = y.rho[i];
    const double compression = sys.model().eos.pressure(rho) / (rho * rho) * f.rho[i];
    out.kinetic += m[i] * v.dot(f.v.col(i));
    out.exchange += m[i] * (power + compression);
    out.advection += m[i] * b.col(i).dot(v - f.x.col(i));
    out.gross += m[i] * (std::abs(power) + std::abs(compression));
    out.potential += m[i] * 9.81 * y.x(1, i);
    out.kinetic_energy += 0.5 * m[i] * v.squaredNorm();
  }
  return out;
}

const Variant kVariants[] = {
    {"standard", ""},
    {"corrected", ""},
    {"standard-corrected", ""},
    {"corrected", "density_diffusion=off alpha=0"},
    {"standard-corrected", "density_diffusion=off"},
};

/// The budget every 0.02 s from 0.02 to 0.5 s: the column collapses, the surge runs along the
/// floor (front near x = 2.5 m at 0.5 s), the back wall and the floor are loaded throughout.
std::vector<std::pair<double, Budget>> sampled_budget(const Variant& v) {
  DamBreak d(v);
  std::vector<std::pair<double, Budget>> out;
  for (int k = 1; k <= 25; ++k) {
    const double t = 0.02 * k;
    d.integrator->advance_to(t);
    out.emplace_back(t, budget(d, t));
    const Budget& e = out.back().second;
    BOOST_TEST_MESSAGE(v << " t = " << t << ": dE/dt = " << e.rate << " W (pair terms " << e.exchange
                         << ", XSPH advection " << e.advection << "), dKE/dt = " << e.kinetic << " W, KE = "
                         << e.kinetic_energy << " J, PE = " << e.potential << " J, E = " << d.energy(d.y.data())
                         << " J");
  }
  return out;
}

// The tolerance on a source: dE/dt <= 0.01 |dKE/dt|. The collapse turns potential into kinetic
// energy; a spatial source below 1 % of that power adds, integrated over the run, at most 1 % of
// the kinetic energy exchanged (the integral of |dKE/dt|): a budget that closes to 1 %, where
// the runaway guard stops a run only at +50 % of the initial potential energy
// (energy_growth_limit = 0.5) and the issue-11 source reached 7 % by T = 1.92. A conservative pair (corrected SPH, eq. 30-33) stays far inside it
// (|dE/dt| <= 5e-6 |dKE/dt|, measured below); a real source (standard-corrected, eq. 34-35)
// goes far past it (1.6 |dKE/dt|).
constexpr double kSourceFraction = 0.01;

/// The largest dE/dt / |dKE/dt| over the samples.
double largest_source_ratio(const std::vector<std::pair<double, Budget>>& samples) {
  double r = -std::numeric_limits<double>::infinity();
  for (const auto& [t, e] : samples) r = std::max(r, e.rate / std::abs(e.kinetic));
  return r;
}

}  // namespace

BOOST_AUTO_TEST_SUITE(energy_rate)

// Standard SPH (eq. 22-29) at the scene's defaults: artificial viscosity (alpha = 0.1, eq. 29)
// dissipates; XSPH (eq. 28) is not energy-conserving: the particles move at u, not v, and the
// walls do work b . (u - v) on that drift (physics/energy_rate.hpp), measured -17 to +4100 W
// over 0.02-0.5 s (dx = 0.1, RK4 at 4e-4 s), a source up to 0.9 of the pair terms' loss (-42
// to -11000 W, viscosity and eq. 23's rho_i / rho_j, which keeps the pair terms from being
// exactly conjugate). dE/dt: -450 to -9500 W, once +8.9 W (at 0.06 s, 7.6e-4 of dKE/dt =
// 11800 W); KE grows to 8900 J while PE falls from 19650 J to 9200 J and E to 18260 J.
// Corrected SPH (eq. 30-33, variational momentum form) at its defaults (density diffusion, and
// on the dam break alpha = 0.1 as mu += alpha rho0 h c0 / 8): it dissipates, largest dE/dt
// -197 W (at 0.04 s) over the samples. Without the two it conserves energy and does not damp
// (the case corrected_without_density_diffusion_conserves_energy below).
BOOST_DATA_TEST_CASE(defaults_create_no_energy, bdata::make({Variant{"standard", ""}, Variant{"corrected", ""}}),
                     variant) {
  for (const auto& [t, e] : sampled_budget(variant))
    BOOST_TEST(e.rate <= kSourceFraction * std::abs(e.kinetic), variant << " at t = " << t);
}

// Standard-corrected SPH (momentum eq. 34 with X_ij = (G_ij - G_ji) / 2, continuity eq. 35
// with G_ij: not a conjugate pair) at its defaults, density diffusion on since issue 11: it
// dissipates, largest dE/dt -232 W (at 0.06 s) over the samples. Without density diffusion (the
// defaults before issue 11; the scene's alpha = 0.1, no XSPH) it did not: dE/dt from -180 to
// -3700 W up to 0.36 s (the viscosity outweighs the source), then +4600 W at 0.38 s (0.14 of
// dKE/dt), +100000 W at 0.42 s (1.6 of it), +160000 W at 0.46 s, swinging to -43000 W between;
// E rose from 19685 J to 22400 J by 0.5 s (+1360 J by 0.42 s, T = 1.86: issue 11's +1300 J by
// T = 1.92): the case standard_corrected_without_density_diffusion_creates_energy below.
BOOST_AUTO_TEST_CASE(standard_corrected_defaults_create_no_energy) {
  const double ratio = largest_source_ratio(sampled_budget({"standard-corrected", ""}));
  BOOST_TEST_MESSAGE("standard-corrected at its defaults: largest dE/dt / |dKE/dt| = " << ratio);
  BOOST_TEST(ratio <= kSourceFraction);
}

// Corrected SPH without density diffusion and without alpha (mu = 1e-3 Pa s, water's, which
// damps nothing at this scale), the paper's eq. 30-33: nothing dissipates and
// nothing creates, dE/dt is a residual of 1e-6 of the exchanged power (its origin, round-off or
// the correction's fallback blend, not investigated): measured -0.001 to -0.1 W, at most 4.7e-6
// of |dKE/dt|; bound 1e-4 of it (20 times that), two orders below kSourceFraction.
BOOST_AUTO_TEST_CASE(corrected_without_density_diffusion_conserves_energy) {
  for (const auto& [t, e] : sampled_budget({"corrected", "density_diffusion=off alpha=0"}))
    BOOST_TEST(std::abs(e.rate) <= 1e-4 * std::abs(e.kinetic), "t = " << t);
}

// The measure detects a real source: standard-corrected SPH without density diffusion creates
// energy in its spatial discretisation (measured above: up to +160000 W, 0.14 to 1.6 times
// |dKE/dt| at 0.38-0.46 s). If this fails, dE/dt no longer sees the eq. 34-35 mismatch.
BOOST_AUTO_TEST_CASE(standard_corrected_without_density_diffusion_creates_energy) {
  const double ratio = largest_source_ratio(sampled_budget({"standard-corrected", "density_diffusion=off"}));
  BOOST_TEST_MESSAGE("standard-corrected, density_diffusion = off: largest dE/dt / |dKE/dt| = " << ratio);
  BOOST_TEST(ratio > kSourceFraction);
}

// Option (a), the probe's closed form, against option (b), the central difference
// (E(y + eps f) - E(y - eps f)) / (2 eps) of the scene's own total energy (the diagnostics'
// mechanical + stored energy, series.csv's four energy columns) along the full right-hand side
// f(y), body forces included, at t = 0.2 s (the surge running, the walls loaded).
// The difference's error is c eps^2 + r / eps: its truncation c eps^2, estimated from the same
// difference at 2 eps (b(2 eps) - b(eps) = 3 c eps^2, so |b(2 eps) - b(eps)| bounds it with a
// factor 3 to spare), and the round-off of E's sum, at most n u sum|E_i| per evaluation (n
// terms, u = 2^-53), divided by eps. eps = 1e-6 s moves a particle by 1e-5 m, the density by
// 1e-5 of its range: near the minimum of c eps^2 + r / eps measured at dx = 0.05 (from eps =
// 1e-4 to 1e-7: 0.95, -0.013, -1.4e-4, +9e-5 W of 3100 W for standard-corrected, the truncation
// falling as eps^2 down to 1e-6). Measured here (dx = 0.1): |a - b| <= 1e-5 W at rates up to
// 1440 W, bound 9e-4 W (mostly the round-off estimate); a term missing from (a), say XSPH's
// b . (v - u) (+595 W for standard SPH at this state), would be off by far more.
BOOST_DATA_TEST_CASE(probe_agrees_with_a_central_difference, bdata::make(kVariants), variant) {
  DamBreak d(variant);
  const double t = 0.2;
  d.integrator->advance_to(t);
  const double a = d.probe->measure(*d.system, t, d.y.data());
  const long size = d.system->size();
  std::vector<double> f(static_cast<std::size_t>(size)), yp(f.size()), ym(f.size());
  d.system->rhs(t, d.y.data(), f.data());
  auto difference = [&](double eps) {
    for (long k = 0; k < size; ++k) {
      const auto q = static_cast<std::size_t>(k);
      yp[q] = d.y.data()[k] + eps * f[q];
      ym[q] = d.y.data()[k] - eps * f[q];
    }
    return (d.energy(yp.data()) - d.energy(ym.data())) / (2.0 * eps);
  };
  const double eps = 1e-6;
  const double b = difference(eps), b2 = difference(2.0 * eps);
  // sum |E_i| <= E + 2 |internal and wall parts|: E itself (every term but the internal energy
  // is >= 0, and that is 1e-3 of E), doubled for the margin.
  const double roundoff = static_cast<double>(d.system->model().particles()) * 0x1p-53 * 2.0 *
                          std::abs(d.energy(d.y.data())) / eps;
  const double bound = std::abs(b2 - b) + roundoff;
  BOOST_TEST_MESSAGE(variant << ": (a) " << a << " W, (b) " << b << " W, |a - b| = " << std::abs(a - b)
                             << ", bound " << bound << " (truncation " << std::abs(b2 - b) << ", round-off " << roundoff
                             << ")");
  BOOST_TEST(std::abs(a - b) <= bound);
}

BOOST_AUTO_TEST_SUITE_END()
