// Corrected SPH (eq. 30-33) and standard-corrected SPH (eq. 34-35): the right-hand side is a
// pure function of the state that overwrites every entry and ignores extra pairs beyond the
// support; the velocity gradient of eq. (33) is exact for linear velocity fields; a drop at rest
// stays at rest; the drop's initial pressure accelerates it outwards as the exact solution does;
// degenerate neighbourhoods give finite right-hand sides and are counted; and what each
// formulation conserves, measured on the drop, is stated in the test names.
#include <boost/test/data/monomorphic.hpp>
#include <boost/test/data/test_case.hpp>
#include <boost/test/unit_test.hpp>

#include <fmt/format.h>

#include "corrected_variants.hpp"

namespace bdata = boost::unit_test::data;
using namespace molsph;
using namespace molsph_test::corrected;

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
// absolute per entry; tolerance 1e-10 (1e-12 relative to the 100 s^-1 entries). Without density
// diffusion: the drop's exact-pressure density is not linear, so the diffusion term is not 0.
BOOST_AUTO_TEST_CASE(velocity_gradient_of_the_drop_initial_field_is_exact) {
  System s = make_drop(kVariationalWithoutDiffusion, 1308, 0.1);
  const std::vector<double> f = s.rhs();
  const auto& form = as_corrected<false>(s);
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

// Corrected SPH's alpha is Monaghan's artificial viscosity written as a physical one: it adds
// mu_alpha = alpha rho0 h c0 / 8 (2-D) to mu and nothing else, so alpha = 0.1 and
// mu = 1e-3 + mu_alpha (alpha = 0) give the same right-hand side bit for bit (the same double
// mu enters the same arithmetic), and alpha > 0 does change it (the drop's initial field is a
// pure strain, whose viscous stress is 2 mu D != 0).
BOOST_AUTO_TEST_CASE(alpha_is_a_viscosity_of_monaghans_size) {
  System with_alpha = make_drop({"corrected alpha", "corrected", {"alpha=0.1"}}, 600, 0.1);
  const SphModel<2>& m = *with_alpha.model;
  const double mu = 1.0e-3 + 0.1 * m.eos.rho0 * m.h * m.eos.c0() / 8.0;
  System with_mu = make_drop({"corrected mu", "corrected", {fmt::format("mu={:.17g}", mu)}}, 600, 0.1);
  System plain = make_drop(kVariational, 600, 0.1);
  const std::vector<double> fa = with_alpha.rhs(), fm = with_mu.rhs(), f0 = plain.rhs();
  BOOST_TEST(fa == fm, boost::test_tools::per_element());
  BOOST_TEST(fa != f0);
}

BOOST_AUTO_TEST_SUITE_END()
