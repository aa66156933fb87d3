// Corrected SPH (eq. 30-33) and standard-corrected SPH (eq. 34-35): the right-hand side is a
// pure function of the state that overwrites every entry and ignores extra pairs beyond the
// support; the velocity gradient of eq. (33) is exact for linear velocity fields; a drop at rest
// stays at rest; the drop's initial pressure accelerates it outwards as the exact solution does;
// degenerate neighbourhoods give finite right-hand sides and are counted; and what each
// formulation conserves, measured on the drop, is stated in the test names.
#include <boost/test/data/monomorphic.hpp>
#include <boost/test/data/test_case.hpp>
#include <boost/test/unit_test.hpp>

#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "../correction/irregular_cloud.hpp"
#include "molsph/system/sph_system.hpp"
#include "molsph/formulation/registry.hpp"
#include "molsph/neighbour/registry.hpp"
#include "molsph/scene/elliptical_drop.hpp"

namespace bdata = boost::unit_test::data;
using namespace molsph;

namespace {

// A formulation with its --set keys: the two momentum forms of corrected SPH are separate
// variants because they conserve different things.
struct Variant {
  const char* label;
  const char* formulation;
  std::vector<std::string> settings;
};
std::ostream& operator<<(std::ostream& os, const Variant& v) { return os << v.label; }

const Variant kVariational{"corrected (variational, default)", "corrected", {}};
const Variant kCollocation{"corrected (collocation)", "corrected", {"momentum_form=collocation"}};
const Variant kAntisymmetric{"standard-corrected (antisymmetric, default)", "standard-corrected", {}};
const Variant kStandardCollocation{"standard-corrected (collocation)", "standard-corrected", {"pair_gradient=collocation"}};
const Variant kTranspose{"standard-corrected (transpose)", "standard-corrected", {"pair_gradient=transpose"}};
const Variant kVariants[] = {kVariational, kCollocation, kAntisymmetric, kStandardCollocation, kTranspose};

struct System {
  std::shared_ptr<SphModel<2>> model;
  std::unique_ptr<SphSystem<2>> system;
  std::vector<double> y;
  [[nodiscard]] StateView<2> state() { return {system->layout(), y.data()}; }
  std::vector<double> rhs() {
    std::vector<double> f(y.size(), std::numeric_limits<double>::quiet_NaN());
    system->rhs(0.0, y.data(), f.data());
    return f;
  }
};

System make_system(const Variant& v, std::shared_ptr<SphModel<2>> model, double skin,
                   const std::string& search = "cell-list") {
  System s;
  s.model = std::move(model);
  const double support = 2.0 * s.model->h;
  ParameterSet p = formulation_defaults(v.formulation);  // the variant's settings on the defaults
  for (const auto& a : v.settings) p.set_assignment(a);
  s.system = std::make_unique<SphSystem<2>>(s.model, make_formulation<2>(v.formulation, "cubic-spline", *s.model, p),
                                            make_neighbour_search<2>(search), support, skin * support);
  s.y.assign(static_cast<std::size_t>(s.system->size()), 0.0);
  return s;
}

/// The paper's drop at its initial state (exact-pressure density, v = (-A0 x, A0 y)), with
/// optional random perturbations of velocity (m/s) and relative density so that no symmetry of
/// the layout hides an imbalance.
System make_drop(const Variant& v, long particles, double skin, double velocity_noise = 0.0,
                 double density_noise = 0.0, unsigned seed = 5) {
  EllipticalDrop scene;
  ParameterSet p;
  declare_formulation_parameters(v.formulation, p);
  scene.declare_parameters(p);
  p.set("particles", std::to_string(particles));
  for (const auto& a : v.settings) p.set_assignment(a);
  SceneSetup<2> setup = scene.build(p);
  System s = make_system(v, setup.model, skin);
  StateView<2> y = s.state();
  y.x = setup.x;
  y.v = setup.v;
  y.rho = setup.rho;
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  for (long i = 0; i < y.particles(); ++i) {
    y.v.col(i) += velocity_noise * Eigen::Vector2d(g(rng), g(rng));
    y.rho[i] *= 1.0 + density_noise * g(rng);
  }
  return s;
}

struct MomentumBalance {
  double linear = 0.0, linear_scale = 0.0;    // |sum_i m_i a_i|, sum_i m_i |a_i|
  double angular = 0.0, angular_scale = 0.0;  // |sum_i m_i x_i x a_i|, sum_i m_i |x_i x a_i|
  [[nodiscard]] double linear_ratio() const { return linear / linear_scale; }
  [[nodiscard]] double angular_ratio() const { return angular / angular_scale; }
};

/// Rates of total linear and angular momentum. dx/dt = v in the corrected formulations, so
/// d/dt sum m x x v = sum m x x a.
MomentumBalance momentum_balance(System& s) {
  const std::vector<double> f = s.rhs();
  const ConstStateView<2> y(s.system->layout(), s.y.data()), dy(s.system->layout(), f.data());
  const auto& m = s.model->mass;
  Eigen::Vector2d p = Eigen::Vector2d::Zero();
  MomentumBalance b;
  double torque = 0.0;
  for (long i = 0; i < y.particles(); ++i) {
    p += m[i] * dy.v.col(i);
    b.linear_scale += m[i] * dy.v.col(i).norm();
    const double t = y.x(0, i) * dy.v(1, i) - y.x(1, i) * dy.v(0, i);
    torque += m[i] * t;
    b.angular_scale += m[i] * std::abs(t);
  }
  b.linear = p.norm();
  b.angular = std::abs(torque);
  return b;
}

/// The default corrected formulation behind a system (for its velocity gradients).
const CorrectedSph<2, CubicSpline<2>, CorrectedMomentum::variational>& as_corrected(const System& s) {
  return dynamic_cast<const CorrectedSph<2, CubicSpline<2>, CorrectedMomentum::variational>&>(
      s.system->formulation());
}

}  // namespace

BOOST_AUTO_TEST_SUITE(corrected_sph)

BOOST_DATA_TEST_CASE(rhs_overwrites_every_entry_and_is_pure, bdata::make(kVariants), variant) {
  System s = make_drop(variant, 400, 0.1, 5.0, 1e-4);
  std::vector<double> f2(s.y.size(), 1e300);
  const std::vector<double> f1 = s.rhs();  // filled with NaN before the call
  s.system->rhs(0.0, s.y.data(), f2.data());
  for (double v : f1) BOOST_REQUIRE(std::isfinite(v));
  BOOST_TEST(f1 == f2, boost::test_tools::per_element());
}

// A Verlet list with stale extra pairs (skin 0.3, particles moved) and a fresh search (skin 0)
// give the same bits: pairs beyond 2h add exact zeros to every sum of the correction (S, grad S,
// L) and of the pair loops, and nothing divides by a neighbour count.
BOOST_DATA_TEST_CASE(extra_pairs_beyond_the_support_change_nothing, bdata::make(kVariants), variant) {
  System reused = make_drop(variant, 600, 0.3, 5.0, 1e-4);
  System fresh = make_drop(variant, 600, 0.0, 5.0, 1e-4);
  reused.rhs();
  StateView<2> a = reused.state(), b = fresh.state();
  a.x += 1e-4 * a.v;
  b.x = a.x;
  const std::vector<double> f1 = reused.rhs(), f2 = fresh.rhs();
  BOOST_TEST(reused.system->neighbour_lists().builds() == 1);
  BOOST_TEST(f1 == f2, boost::test_tools::per_element());
}

// Eq. (33) for the drop's initial field v = (-100 x, 100 y): grad v = diag(-100, 100) at every
// particle, boundary included (no particle of the drop falls back: sigma_min(L) >= 0.46), and
// drho/dt = -rho tr(grad v) = 0. Round-off: ~25 terms V_j (v_j - v_i) G_ij^T of size
// |v_j - v_i| |G| V ~ (100 * 2h)(2.2 / h) h^2 ~ 50 h, cancelling to 100; eps * 25 * 3 ~ 1e-14
// absolute per entry; tolerance 1e-10 (1e-12 relative to the 100 s^-1 entries).
BOOST_AUTO_TEST_CASE(velocity_gradient_of_the_drop_initial_field_is_exact) {
  System s = make_drop(kVariational, 1308, 0.1);
  const std::vector<double> f = s.rhs();
  const auto& form = as_corrected(s);
  BOOST_TEST(form.counters()[1] == 0.0);  // correction_fallbacks
  const ConstStateView<2> y(s.system->layout(), s.y.data()), dy(s.system->layout(), f.data());
  const Eigen::Matrix2d exact{{-100.0, 0.0}, {0.0, 100.0}};
  double worst = 0.0, worst_rho = 0.0;
  for (long i = 0; i < dy.particles(); ++i) {
    worst = std::max(worst, (form.velocity_gradients()[static_cast<std::size_t>(i)] - exact).cwiseAbs().maxCoeff());
    worst_rho = std::max(worst_rho, std::abs(dy.rho[i]) / y.rho[i]);
  }
  BOOST_TEST_MESSAGE("eq. 33 on the drop: max |grad v - exact| = " << worst << " 1/s, max |drho/dt| / rho = " << worst_rho);
  BOOST_TEST(worst < 1e-10);
  BOOST_TEST(worst_rho < 1e-10);  // tr(grad v) to the same round-off
}

// A random linear velocity field v = c + G0 x on seeded irregular clouds (jittered lattice,
// random masses): grad v = G0 at every particle whose correction is complete, and the density
// rate is -rho tr(G0) (a converging field, tr G0 < 0, must compress: drho/dt > 0). Entries of
// G0 are O(30) 1/s; round-off as above, tolerance 1e-9 absolute.
BOOST_AUTO_TEST_CASE(velocity_gradient_of_a_linear_field_is_exact_on_irregular_clouds) {
  for (unsigned seed : {1u, 2u}) {
    const testing::IrregularCloud c = testing::make_irregular_cloud(30, 0.4, seed);
    auto model = std::make_shared<SphModel<2>>();
    model->h = c.h;
    model->mass = 1000.0 * c.volume;
    System s = make_system(kVariational, model, 0.1);
    StateView<2> y = s.state();
    std::mt19937_64 rng(seed + 100);
    std::uniform_real_distribution<double> u(-30.0, 30.0);
    Eigen::Matrix2d g0;
    g0 << u(rng), u(rng), u(rng), u(rng);
    g0(1, 1) = -std::abs(g0(0, 0)) - 10.0;  // tr G0 < 0
    const Eigen::Vector2d c0(u(rng), u(rng));
    y.x = c.x;
    for (long i = 0; i < y.particles(); ++i) y.v.col(i) = c0 + g0 * c.x.col(i);
    y.rho.setConstant(1000.0);
    const std::vector<double> f = s.rhs();
    const ConstStateView<2> dy(s.system->layout(), f.data());
    const auto& form = as_corrected(s);
    long exact_particles = 0;
    for (long i = 0; i < y.particles(); ++i) {
      if (form.corrected_gradients()[static_cast<std::size_t>(i)].safe_weight != 0.0) continue;
      ++exact_particles;
      BOOST_TEST((form.velocity_gradients()[static_cast<std::size_t>(i)] - g0).cwiseAbs().maxCoeff() < 1e-9);
      BOOST_TEST(std::abs(dy.rho[i] + 1000.0 * g0.trace()) < 1e-6);  // rho * 1e-9
      BOOST_TEST(dy.rho[i] > 0.0);
    }
    // A jittered corner may blend (measured: 2 of 900 particles for both seeds); under 1 %.
    BOOST_TEST(exact_particles >= y.particles() - 9);
  }
}

// rho = rho0 (p = 0) and v = 0 on an irregular cloud: every term vanishes identically.
BOOST_DATA_TEST_CASE(state_at_rest_stays_at_rest, bdata::make(kVariants), variant) {
  const testing::IrregularCloud c = testing::make_irregular_cloud(15, 0.4, 3);
  auto model = std::make_shared<SphModel<2>>();
  model->h = c.h;
  model->mass = 1000.0 * c.volume;
  System s = make_system(variant, model, 0.1);
  s.state().x = c.x;
  s.state().rho.setConstant(1000.0);
  for (double v : s.rhs()) BOOST_REQUIRE(v == 0.0);
}

// The drop's initial pressure p = p_c (1 - r^2) accelerates it outwards exactly as the exact
// solution does: at t = 0 (dA/dt = 0) Dv/Dt = A0^2 x, i.e. -(1/rho) grad p = (2 p_c / rho) x.
// This fixes the sign of the pressure term (note 2) and its magnitude. The corrected gradient
// is exact for linear fields, so the collocation form's error comes from the curvature of p
// and from rho varying with p (O(h) relative); the standard-corrected collocation form adds the
// error of (p_i + p_j) / rho^2 with non-uniform rho. Measured in the interior (r < 0.8),
// relative to |A0^2 x| at r = 0.5, at worst: 0.37 % (corrected, collocation) and 3.0 %
// (standard-corrected, collocation); the bounds are 1 % and 6 %. The default forms are not
// first-order consistent (next test).
struct AccelerationCase {
  Variant variant;
  double bound;
};
std::ostream& operator<<(std::ostream& os, const AccelerationCase& c) { return os << c.variant; }

BOOST_DATA_TEST_CASE(initial_pressure_accelerates_the_drop_outwards,
                     bdata::make(std::vector<AccelerationCase>{{kCollocation, 0.01}, {kStandardCollocation, 0.06}}),
                     c) {
  System s = make_drop(c.variant, 1308, 0.1);
  const std::vector<double> f = s.rhs();
  const ConstStateView<2> y(s.system->layout(), s.y.data()), dy(s.system->layout(), f.data());
  const double pc = 0.5 * 1000.0 * 100.0 * 100.0;
  const double reference = 2.0 * pc / 1000.0 * 0.5;  // |A0^2 x| at r = 0.5
  double worst = 0.0;
  for (long i = 0; i < y.particles(); ++i) {
    const Eigen::Vector2d exact = 2.0 * pc / y.rho[i] * y.x.col(i);
    if (y.x.col(i).norm() < 0.8) worst = std::max(worst, (dy.v.col(i) - exact).norm() / reference);
    if (y.x.col(i).norm() > 0.3) BOOST_TEST_REQUIRE(dy.v.col(i).dot(y.x.col(i)) > 0.0);  // outwards
  }
  BOOST_TEST_MESSAGE(c << ": interior acceleration error " << worst << " of |A0^2 x| at r = 0.5");
  BOOST_TEST(worst < c.bound);
}

// The default forms use G_ji, the gradient of i's kernel at x_j, whose sum over j is not zero
// on an irregular layout: like standard SPH, they carry the zeroth-order error
// p_i sum_j V_j G_ji, large where the pressure is large (5 MPa at the drop's centre). On the
// drop's ring layout the interior acceleration error is measured (max, rms) as (169 %, 19 %)
// for the variational form and (169 %, 19 %) for the antisymmetric one (standard SPH:
// 196 %, 25 %; the collocation forms: 0.37 %, 0.07 % and 3.0 %, 1.0 %). The test pins the rms
// below 40 % and the worst above 50 %: sign-correct on average, not consistent, which is the
// price of feeling the free surface and of exact momentum conservation.
BOOST_DATA_TEST_CASE(default_forms_are_not_first_order_consistent,
                     bdata::make(std::vector<Variant>{kVariational, kAntisymmetric}), variant) {
  System s = make_drop(variant, 1308, 0.1);
  const std::vector<double> f = s.rhs();
  const ConstStateView<2> y(s.system->layout(), s.y.data()), dy(s.system->layout(), f.data());
  const double pc = 0.5 * 1000.0 * 100.0 * 100.0, reference = pc / 1000.0;
  double worst = 0.0, sum2 = 0.0, outward = 0.0;
  long count = 0;
  for (long i = 0; i < y.particles(); ++i) {
    if (y.x.col(i).norm() >= 0.8) continue;
    const Eigen::Vector2d exact = 2.0 * pc / y.rho[i] * y.x.col(i);
    const double e = (dy.v.col(i) - exact).norm() / reference;
    worst = std::max(worst, e);
    sum2 += e * e;
    outward += dy.v.col(i).dot(y.x.col(i));
    ++count;
  }
  const double rms = std::sqrt(sum2 / static_cast<double>(count));
  BOOST_TEST_MESSAGE(variant << ": interior acceleration error max " << worst << ", rms " << rms);
  BOOST_TEST(outward > 0.0);
  BOOST_TEST(rms < 0.4);
  BOOST_TEST(worst > 0.5);
}

// Measured on the free drop (1308 particles, random velocity and density noise so that the
// layout's symmetry hides nothing): the rates of total linear and angular momentum, relative to
// sum_i m_i |a_i| and sum_i m_i |x_i x a_i|. Round-off for exact conservation is ~ pairs * eps
// ~ 1e-12; 1e-11 bounds it (as for standard SPH). A formulation that does not conserve shows
// an imbalance many orders above that.
//
// Bonet and Lok's variational form: exact for both (no particle of the drop falls back).
BOOST_AUTO_TEST_CASE(corrected_variational_conserves_linear_and_angular_momentum) {
  System s = make_drop(kVariational, 1308, 0.1, 5.0, 1e-4);
  const MomentumBalance b = momentum_balance(s);
  BOOST_TEST_MESSAGE("variational: linear " << b.linear_ratio() << ", angular " << b.angular_ratio());
  BOOST_TEST(s.system->formulation().counters()[0] == 0.0);  // nothing blended
  BOOST_TEST(b.linear_ratio() < 1e-11);
  BOOST_TEST(b.angular_ratio() < 1e-11);
}

// Where the correction falls back, A L != I and the angular-momentum identity no longer holds,
// while the linear-momentum one (sum_i V_i G_ji = 0 for any A) still does. Stray particles
// around the drop make the fallback: a triangle and a bent row of four, whose L is not
// symmetric (a lone pair or a straight row has a symmetric L and, with a nearly isotropic
// stress, hardly any torque). Measured: linear 3e-17, angular 3.8e-6 of the drop's torque scale
// (6 strays blended, 4 of them fully): the linear balance stays at round-off, the angular one
// is five orders above it.
BOOST_AUTO_TEST_CASE(corrected_variational_keeps_linear_momentum_but_not_angular_where_it_falls_back) {
  System drop = make_drop(kVariational, 1308, 0.1, 5.0, 1e-4);
  const ConstStateView<2> d(drop.system->layout(), drop.y.data());
  const long n = d.particles(), extra = 7;
  auto model = std::make_shared<SphModel<2>>(*drop.model);
  model->mass.conservativeResize(n + extra);
  model->mass.tail(extra).setConstant(model->mass[0]);
  System s = make_system(kVariational, model, 0.1);
  StateView<2> y = s.state();
  y.x.leftCols(n) = d.x;
  y.v.leftCols(n) = d.v;
  y.rho.head(n) = d.rho;
  const double h = model->h;
  // triangle | bent row of four
  y.x.rightCols(extra) << 2.0, 2.0 + 0.9 * h, 2.0 + 0.3 * h, 3.0, 3.0 + 0.7 * h, 3.0 + 1.4 * h, 3.0 + 1.9 * h,
                          0.0, 0.1 * h, 0.8 * h, 0.0, 0.0, 0.1 * h, 0.6 * h;
  y.v.rightCols(extra).setZero();
  y.rho.tail(extra) << 1003.0, 1001.0, 1002.0, 1000.5, 1001.5, 1002.5, 1001.0;
  const MomentumBalance b = momentum_balance(s);
  const std::vector<double> c = s.system->formulation().counters();
  BOOST_TEST_MESSAGE("variational with fallbacks: linear " << b.linear_ratio() << ", angular " << b.angular_ratio()
                                                           << ", blended " << c[0] << ", fallbacks " << c[1]);
  BOOST_TEST(c[0] >= 1.0);
  BOOST_TEST(c[0] <= static_cast<double>(extra));  // only the strays
  BOOST_TEST(b.linear_ratio() < 1e-11);
  BOOST_TEST(b.angular_ratio() > 1e-8);
}

// The paper's eq. (30) as the divergence of T at x_i: first-order consistent but not pairwise
// antisymmetric. Measured: linear 2.8e-3, angular 4.9e-4 of the scales: far above round-off,
// so neither is conserved; the imbalance is a consistency error (O(h) relative), bounded here
// by 5e-2 so that a sign error (imbalance O(1)) would still fail.
BOOST_AUTO_TEST_CASE(corrected_collocation_conserves_neither_linear_nor_angular_momentum_exactly) {
  System s = make_drop(kCollocation, 1308, 0.1, 5.0, 1e-4);
  const MomentumBalance b = momentum_balance(s);
  BOOST_TEST_MESSAGE("collocation: linear " << b.linear_ratio() << ", angular " << b.angular_ratio());
  BOOST_TEST(b.linear_ratio() > 1e-8);
  BOOST_TEST(b.angular_ratio() > 1e-8);
  BOOST_TEST(b.linear_ratio() < 5e-2);
  BOOST_TEST(b.angular_ratio() < 5e-2);
}

// Eq. (34) with (G_ij - G_ji)/2: equal and opposite pair forces, so linear momentum is exact
// (round-off, 1e-11); the pair forces are not along x_i - x_j, so the torques of a pair do not
// cancel. Measured: linear 4e-17, angular 1.3e-5 of the scales.
BOOST_AUTO_TEST_CASE(standard_corrected_conserves_linear_but_not_angular_momentum) {
  System s = make_drop(kAntisymmetric, 1308, 0.1, 5.0, 1e-4);
  const MomentumBalance b = momentum_balance(s);
  BOOST_TEST_MESSAGE("standard-corrected (antisymmetric): linear " << b.linear_ratio() << ", angular "
                                                                    << b.angular_ratio());
  BOOST_TEST(b.linear_ratio() < 1e-11);
  BOOST_TEST(b.angular_ratio() > 1e-8);
  BOOST_TEST(b.angular_ratio() < 5e-2);
}

// Eq. (34) read with G_ij or with -G_ji alone: neither is antisymmetric once corrected.
// Measured: linear 2.6e-3, angular 6.1e-4 (collocation), 2.4e-3, 6.1e-4 (transpose)
// of the scales; bounds as for the collocation form of corrected SPH.
BOOST_DATA_TEST_CASE(standard_corrected_single_gradient_readings_conserve_neither_momentum_exactly,
                     bdata::make(std::vector<Variant>{kStandardCollocation, kTranspose}), variant) {
  System s = make_drop(variant, 1308, 0.1, 5.0, 1e-4);
  const MomentumBalance b = momentum_balance(s);
  BOOST_TEST_MESSAGE(variant << ": linear " << b.linear_ratio() << ", angular " << b.angular_ratio());
  BOOST_TEST(b.linear_ratio() > 1e-8);
  BOOST_TEST(b.angular_ratio() > 1e-8);
  BOOST_TEST(b.linear_ratio() < 5e-2);
  BOOST_TEST(b.angular_ratio() < 5e-2);
}

// Why the collocation readings lose the drop: sum_j V_j G_ij = 0 for every particle, so a
// uniform pressure exerts no force anywhere, also on the free surface, and nothing resists a
// uniform compression. A disc at rest, uniformly compressed (rho = 1.001 rho0, p = 2 MPa):
// the collocation forms give zero acceleration to round-off (terms ~ p V |G| / rho ~ 1e4,
// cancelling: 1e-6 m/s^2 bounds eps * 25 * 1e4); the variational and antisymmetric forms push
// the outer ring outwards, as the surface condition p = 0 outside requires.
BOOST_DATA_TEST_CASE(only_the_default_forms_feel_the_free_surface, bdata::make(kVariants), variant) {
  EllipticalDrop scene;
  ParameterSet p;
  declare_formulation_parameters(variant.formulation, p);
  scene.declare_parameters(p);
  p.set("particles", "1308");
  p.set("v0", "0");
  p.set("initial_density", "uniform");
  for (const auto& a : variant.settings) p.set_assignment(a);
  SceneSetup<2> setup = scene.build(p);
  System s = make_system(variant, setup.model, 0.1);
  s.state().x = setup.x;
  s.state().rho.setConstant(1001.0);
  const std::vector<double> f = s.rhs();
  const ConstStateView<2> y(s.system->layout(), s.y.data()), dy(s.system->layout(), f.data());
  double largest = 0.0, outward_at_rim = 0.0;
  for (long i = 0; i < y.particles(); ++i) {
    largest = std::max(largest, dy.v.col(i).norm());
    if (y.x.col(i).norm() > 0.97) outward_at_rim += dy.v.col(i).dot(y.x.col(i).normalized());
  }
  BOOST_TEST_MESSAGE(variant << ": largest |a| " << largest << ", outward sum at the rim " << outward_at_rim);
  const std::string label = variant.label;
  if (label == kCollocation.label || label == kStandardCollocation.label) {
    BOOST_TEST(largest < 1e-6);
  } else {
    BOOST_TEST(outward_at_rim > 0.0);
  }
}

// A splash: the drop plus stray particles far from it - a lone particle, a pair, a collinear
// row of four, a triangle. Every derivative is finite, every stray particle but the triangle's
// falls back fully (the counters say how many), and the drop's particles are unaffected.
BOOST_DATA_TEST_CASE(degenerate_neighbourhoods_give_finite_rates_and_are_counted, bdata::make(kVariants), variant) {
  System drop = make_drop(variant, 400, 0.1, 5.0, 1e-4);
  const ConstStateView<2> d(drop.system->layout(), drop.y.data());
  const long n = d.particles(), extra = 10;
  auto model = std::make_shared<SphModel<2>>(*drop.model);
  model->mass.conservativeResize(n + extra);
  model->mass.tail(extra).setConstant(model->mass[0]);
  System s = make_system(variant, model, 0.1);
  StateView<2> y = s.state();
  y.x.leftCols(n) = d.x;
  y.v.leftCols(n) = d.v;
  y.rho.head(n) = d.rho;
  const double h = model->h;
  // lone | pair | row of four | triangle
  y.x.rightCols(extra) << 2.0, 3.0, 3.0 + 0.9 * h, 4.0, 4.0 + 0.6 * h, 4.0 + 1.2 * h, 4.0 + 1.8 * h, 5.0, 5.0 + h, 5.0 + 0.5 * h,
                          0.0, 0.0, 0.2 * h, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.9 * h;
  y.v.rightCols(extra).setConstant(3.0);
  y.rho.tail(extra).setConstant(1002.0);
  const std::vector<double> f = s.rhs();
  for (double v : f) BOOST_REQUIRE(std::isfinite(v));
  const std::vector<double> c = s.system->formulation().counters();
  BOOST_TEST(c[1] >= 7.0);       // lone, pair, row: rank(L) <= 1
  BOOST_TEST(c[0] <= 10.0);      // nothing in the drop is blended
  BOOST_TEST(c[2] < 1e-12);      // min sigma_min(L) = 0
  const ConstStateView<2> dy(s.system->layout(), f.data());
  std::vector<double> f_drop = drop.rhs();
  const ConstStateView<2> dd(drop.system->layout(), f_drop.data());
  BOOST_TEST((dy.v.leftCols(n) - dd.v).cwiseAbs().maxCoeff() == 0.0);  // strays are out of reach
}

BOOST_AUTO_TEST_SUITE_END()
