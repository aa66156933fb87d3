// The artificial viscosity's switch (physics/monaghan_artificial_viscosity.hpp; issue 13 item 3).
// sharp is eq. (24) as printed: Pi_ij only while v_ij . x_ij < 0, a kink in the right-hand side.
// smooth multiplies Pi_ij by S(-mu_ij / w), the clamped degree-9 smoothstep, C^4 at both ends of
// its ramp; smooth-c2 by the quintic smoothstep, C^2 (the first smooth switch). Checked here: the weight's values and monotonicity, its continuity to second order at
// mu = 0 and mu = -w by one-sided finite differences (with the sharp switch as the control that
// the check sees a kink), that `av_switch=sharp` (the default) gives the right-hand side of a run
// without the key bit for bit, that smooth tends to sharp as w -> 0, and which formulations
// declare the keys.
#include <boost/test/unit_test.hpp>

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "molsph/physics/monaghan_artificial_viscosity.hpp"
#include "molsph/scene/scene.hpp"
#include "molsph/system/make_system.hpp"

using namespace molsph;

namespace {

// The right-hand side of the drop (300 particles) at t = 0 with the given --set assignments.
// The drop's initial field v = (-A x, A y) puts pairs on both sides of mu_ij = 0, and at
// alpha = 0.5 (fifty times the paper's) the viscosity's share of the acceleration is far above
// round-off, so a difference in the switch shows.
std::vector<double> drop_rhs(const std::vector<std::string>& extra, const std::string& formulation = "standard") {
  const Scene& scene = find_scene("elliptical-drop");
  std::vector<std::string> assignments = {"particles=300", "alpha=0.5"};
  assignments.insert(assignments.end(), extra.begin(), extra.end());
  const ParameterSet p = scene_parameters(scene, formulation, assignments);
  SceneSetup<2> setup = as_scene_of<2>(scene).build(p);
  SystemChoices choices;
  choices.formulation = formulation;
  const auto system = make_system<2>(setup, choices, p);
  std::vector<double> y(static_cast<std::size_t>(system->size())), ydot(y.size());
  load_initial_state<2>(setup, system->layout(), y.data());
  system->rhs(0.0, y.data(), ydot.data());
  return ydot;
}

double max_abs_difference(const std::vector<double>& a, const std::vector<double>& b) {
  double d = 0.0;
  for (std::size_t k = 0; k < a.size(); ++k) d = std::max(d, std::abs(a[k] - b[k]));
  return d;
}

// The shape of Pi_ij in z = -mu / w, up to the positive factor alpha c_ij w / rho_ij (beta = 0):
// z S(z) for the smooth switch, max(z, 0) for the sharp one.
double quintic(double z) { return av_switch_smoothstep(z, kQuinticSmoothstep); }
double pi_smooth(double z) { return z * quintic(z); }
double pi_sharp(double z) { return z > 0.0 ? z : 0.0; }

// Jump estimates at z0 from one-sided differences of step d. J1 = |forward - backward first
// difference| = |f(z0 + d) - 2 f(z0) + f(z0 - d)| / d; J2 = |forward - backward second
// difference| / d^2. For f in C^2 with |f''| <= M2 and |f'''| <= M3 near z0, Taylor gives
// J1 <= M2 d and J2 <= 2 M3 d (each one-sided second difference is f''(z0) + O(M3 d)); a jump of
// f' (a kink) leaves J1 at the jump size as d -> 0, a jump of f'' leaves J2 at its size.
template <class F>
double jump1(F f, double z0, double d) {
  return std::abs(f(z0 + d) - 2.0 * f(z0) + f(z0 - d)) / d;
}
template <class F>
double jump2(F f, double z0, double d) {
  const double forward = f(z0 + 2.0 * d) - 2.0 * f(z0 + d) + f(z0);
  const double backward = f(z0) - 2.0 * f(z0 - d) + f(z0 - 2.0 * d);
  return std::abs(forward - backward) / (d * d);
}

// The k-th order jump estimate J_k = |forward k-th difference - backward k-th difference| / d^k
// at z0. Each one-sided difference / d^k is f^(k) at a point within k d of z0 on its side (the
// mean value theorem for divided differences), so for f whose k-th derivative is continuous at
// z0, J_k <= 2 k d M_{k+1} with M_{k+1} the bound of |f^(k+1)| there; a jump of f^(k) leaves J_k
// at the jump's size as d -> 0.
template <class F>
double jump(F f, int k, double z0, double d) {
  double forward = 0.0, backward = 0.0, binomial = 1.0;
  for (int m = 0; m <= k; ++m) {
    const double sign = (k - m) % 2 == 0 ? 1.0 : -1.0;
    forward += sign * binomial * f(z0 + m * d);
    backward += (m % 2 == 0 ? 1.0 : -1.0) * binomial * f(z0 - m * d);
    binomial = binomial * (k - m) / (m + 1);
  }
  return std::abs(forward - backward) / std::pow(d, k);
}
double nonic(double z) { return av_switch_smoothstep(z, kNonicSmoothstep); }

}  // namespace

BOOST_AUTO_TEST_SUITE(av_switch)

BOOST_AUTO_TEST_CASE(the_weight_is_zero_for_separating_pairs_one_beyond_the_width_and_monotone) {
  const double w = 1.4;  // about the drop's default width, 1e-3 c0, m/s
  // The quintic (smooth-c2); the degree-9 ramp (smooth) has the same checks in the C^4 case below.
  const SmoothstepCoefficients& a = kQuinticSmoothstep;
  for (double mu : {0.0, 1e-300, 1e-12, 0.01, 1.4, 7.0, 1e6}) BOOST_TEST(av_switch_weight(mu, w, a) == 0.0);
  for (double mu : {-1.4, -1.5, -10.0, -1e6}) BOOST_TEST(av_switch_weight(mu, w, a) == 1.0);
  BOOST_TEST(av_switch_weight(-0.5 * w, w, a) == 0.5);  // S(1/2) = 1/2 (6/32 - 15/16 + 10/8), exact in binary
  // Non-increasing in mu (non-decreasing in z) on a fine grid through the ramp and past both ends;
  // S'(z) = 30 z^2 (1 - z)^2 >= 0, so any decrease would be a defect, not round-off: the Horner
  // form z^3 (10 + z (-15 + 6 z)) is evaluated with errors of a few ulps, far below the grid's
  // increments S' dz >= 30 (1e-3)^2 (1 - 1e-3)^2 1e-3 ~ 3e-8 away from the exact ends.
  double previous = 1.0;
  for (int k = 0; k <= 3000; ++k) {
    const double mu = -2.0 * w + k * (3.0 * w / 3000.0);
    const double s = av_switch_weight(mu, w, a);
    BOOST_TEST(s <= previous);
    BOOST_TEST(s >= 0.0);
    BOOST_TEST(s <= 1.0);
    previous = s;
  }
  // The weight of the degree-9 ramp: the same ends (its own checks in z are below).
  for (double mu : {0.0, 1e-12, 1.4, 1e6}) BOOST_TEST(av_switch_weight(mu, w, kNonicSmoothstep) == 0.0);
  for (double mu : {-1.4, -10.0}) BOOST_TEST(av_switch_weight(mu, w, kNonicSmoothstep) == 1.0);
}

BOOST_AUTO_TEST_CASE(the_smooth_viscosity_is_c2_at_both_ends_of_the_ramp_and_the_sharp_one_is_not) {
  // Bounds on the ramp: S' = 30 z^2 (1-z)^2 <= 30/16, S'' = 60 z (1-z)(1-2z), |S''| <= 10/sqrt(3)
  // = 5.78, S''' = 60 (6 z^2 - 6 z + 1), |S'''| <= 60. For g(z) = z S(z): g'' = 2 S' + z S'',
  // |g''| <= 3.75 + 5.78 < 10; g''' = 3 S'' + z S''', |g'''| <= 17.4 + 60 < 80. Outside the ramp
  // S and g are polynomials of degree <= 1 (second and third derivatives 0), so the bounds hold
  // on both sides. With d = 1e-3 the estimates must stay below M d (J1) and 2 M d (J2); the
  // round-off in J2, a few 1e-16 / d^2 ~ 1e-9, is far below those bounds.
  const double d = 1e-3;
  for (double z0 : {0.0, 1.0}) {
    BOOST_TEST_CONTEXT("z0 = " << z0) {
      BOOST_TEST(jump1(quintic, z0, d) <= 5.78 * d);
      BOOST_TEST(jump2(quintic, z0, d) <= 2.0 * 60.0 * d);
      BOOST_TEST(jump1(pi_smooth, z0, d) <= 10.0 * d);
      BOOST_TEST(jump2(pi_smooth, z0, d) <= 2.0 * 80.0 * d);
      // Halving d halves the estimates at most (they are O(d)): no jump hides below the bound.
      BOOST_TEST(jump2(pi_smooth, z0, d / 2.0) <= 2.0 * 80.0 * d / 2.0);
    }
  }
  // The control: the same estimate sees the sharp switch's kink at z = 0 (f' jumps from 0 to 1),
  // J1 = 1 at every d, a thousand times the smooth bound.
  BOOST_TEST(jump1(pi_sharp, 0.0, d) == 1.0, boost::test_tools::tolerance(1e-12));
  // And the smoothstep alone without the factor z would still be C^2, but a C^1-only ramp (the
  // cubic smoothstep 3 z^2 - 2 z^3, S'' jumps from 0 to 6 at z = 0) fails the J2 bound: the check
  // distinguishes C^1 from C^2.
  const auto cubic = [](double z) { return z <= 0.0 ? 0.0 : z >= 1.0 ? 1.0 : z * z * (3.0 - 2.0 * z); };
  BOOST_TEST(jump2(cubic, 0.0, d) > 2.0 * 60.0 * d);
}

// smooth's ramp (C^4 since 2026-12-18), the degree-9 smoothstep: values, monotone (S' = 630 z^4 (1 - z)^4 >= 0, so a
// decrease on the grid would be a defect: the grid's increments exceed 630 (1e-3)^4 1e-3 ~ 6e-13
// away from the ends, far above the Horner form's few-ulp error of ~1e-16 there), and C^4 at
// both ends. Bounds of its derivatives on [0, 1] (computed from the polynomial's coefficients):
// |S''| <= 9.38, |S'''| <= 78.8, |S''''| <= 623, |S^(5)| <= 15120 (at the ends, where it jumps to
// 0 outside: C^4, not C^5). With d = 1e-3: J_k <= 2 k d M_{k+1}, i.e. J_1 <= 0.019, J_2 <= 0.32,
// J_3 <= 3.8, J_4 <= 121; round-off in J_4 is ~16 ulp / d^4 ~ 2e-3. The control: the quintic's
// third derivative jumps by 60 at z = 0, and J_3 sees it (about 60, sixteen times the C^4 bound).
BOOST_AUTO_TEST_CASE(the_c4_ramp_is_c4_at_both_ends_and_the_quintic_is_not) {
  BOOST_TEST(nonic(0.0) == 0.0);
  BOOST_TEST(nonic(1.0) == 1.0);
  BOOST_TEST(nonic(0.5) == 0.5);  // symmetric about 1/2: 1/2 in exact binary arithmetic
  double previous = 0.0;
  for (int k = 0; k <= 3000; ++k) {
    const double s = nonic(-1.0 + k * (3.0 / 3000.0));
    BOOST_TEST(s >= previous);
    BOOST_TEST(s <= 1.0);
    previous = s;
  }
  const double d = 1e-3;
  const double bound[5] = {0.0, 2 * 1 * d * 9.38, 2 * 2 * d * 78.8, 2 * 3 * d * 623.0, 2 * 4 * d * 15120.0};
  for (double z0 : {0.0, 1.0})
    for (int k = 1; k <= 4; ++k)
      BOOST_TEST(jump(nonic, k, z0, d) <= bound[k], "z0 = " << z0 << ", k = " << k);
  const double quintic_j3 = jump(quintic, 3, 0.0, d);
  BOOST_TEST(quintic_j3 > bound[3]);
  // The jump itself: the forward difference is S''' at a point of [0, 3 d], within 3 d M4 = 1.08
  // of 60 (the quintic's |S''''| <= 360), the backward one 0: J_3 within 1.8 % of 60; 5 % allowed.
  BOOST_TEST(quintic_j3 == 60.0, boost::test_tools::tolerance(0.05));
  // The quintic coefficients through the general Horner form are the old code's bits.
  for (double z : {1e-3, 0.1, 0.25, 0.5, 0.7, 0.999})
    BOOST_TEST(quintic(z) == z * z * z * (10.0 + z * (-15.0 + 6.0 * z)));
}

BOOST_AUTO_TEST_CASE(sharp_is_the_default_and_gives_the_bits_of_a_run_without_the_key) {
  const std::vector<double> without = drop_rhs({});
  // The default and the explicit key: the same code path, the same bits (the golden outputs check
  // those bits against the code before the switch existed). The width is not read by sharp.
  BOOST_TEST((drop_rhs({"av_switch=sharp"}) == without));
  BOOST_TEST((drop_rhs({"av_switch=sharp", "av_switch_width=0.5"}) == without));
  // The control: smooth changes the right-hand side (a test that could not fail otherwise).
  BOOST_TEST(max_abs_difference(drop_rhs({"av_switch=smooth"}), without) > 0.0);
  BOOST_TEST(max_abs_difference(drop_rhs({"av_switch=smooth-c2"}), drop_rhs({"av_switch=smooth"})) > 0.0);
  // standard-corrected SPH has the same term and the same key.
  const std::vector<double> sc = drop_rhs({}, "standard-corrected");
  BOOST_TEST((drop_rhs({"av_switch=sharp"}, "standard-corrected") == sc));
  BOOST_TEST(max_abs_difference(drop_rhs({"av_switch=smooth"}, "standard-corrected"), sc) > 0.0);
}

BOOST_AUTO_TEST_CASE(smooth_tends_to_sharp_as_the_width_shrinks) {
  // The two switches differ only for pairs with -w < mu_ij < 0, by Pi_ij (1 - S) with |mu_ij| < w,
  // so each pair's difference is below alpha c_ij w / rho_ij and the number of such pairs falls
  // with w: the largest difference of the right-hand side must fall at least linearly in w. Over
  // four decades (1e-2 to 1e-6 of c0 = 1414 m/s; the drop's |mu_ij| reach 6.4 m/s = 4.5e-3 c0)
  // we require a monotone fall and a factor of at least 1e2, where linearity alone gives 1e4.
  const std::vector<double> sharp = drop_rhs({});
  double previous = 0.0;
  double first = 0.0;
  for (const char* width : {"1e-2", "1e-3", "1e-4", "1e-5", "1e-6"}) {
    const double diff = max_abs_difference(drop_rhs({"av_switch=smooth", std::string("av_switch_width=") + width}), sharp);
    BOOST_TEST_MESSAGE("av_switch_width " << width << ": max |rhs_smooth - rhs_sharp| = " << diff);
    if (first == 0.0) {
      first = diff;
      BOOST_TEST(first > 0.0);
    } else {
      BOOST_TEST(diff <= previous);
    }
    previous = diff;
  }
  BOOST_TEST(previous <= 1e-2 * first);
}

BOOST_AUTO_TEST_CASE(the_formulations_with_the_term_declare_the_keys) {
  const Scene& scene = find_scene("elliptical-drop");
  for (const char* f : {"standard", "standard-corrected"}) {
    const ParameterSet p = scene_parameters(scene, f, {"av_switch=smooth", "av_switch_width=0.002"});
    const MonaghanViscosityParameters v = MonaghanViscosityParameters::read(p);
    BOOST_TEST((v.av_switch == MonaghanViscosityParameters::Switch::smooth));
    BOOST_TEST(v.av_switch_width == 0.002);
    BOOST_TEST(p.help().find("av_switch_width") != std::string::npos);
    const ParameterSet d = scene_parameters(scene, f);
    BOOST_TEST(d.choice("av_switch") == "sharp");
    BOOST_TEST(d.real("av_switch_width") == 1e-3);
  }
  // Corrected SPH has no Monaghan term (its alpha is a physical viscosity): no switch to set.
  BOOST_TEST(!scene_parameters(scene, "corrected").has("av_switch"));
  BOOST_TEST((MonaghanViscosityParameters::read(scene_parameters(scene, "standard", {"av_switch=smooth-c2"})).av_switch ==
              MonaghanViscosityParameters::Switch::smooth_c2));
  BOOST_CHECK_THROW(scene_parameters(scene, "standard", {"av_switch=soft"}), std::exception);
  BOOST_CHECK_THROW(scene_parameters(scene, "standard", {"av_switch_width=0"}), std::exception);
}

BOOST_AUTO_TEST_SUITE_END()
