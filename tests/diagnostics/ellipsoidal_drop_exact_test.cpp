// The ellipsoidal drop's exact solution (diagnostics/ellipsoidal_drop_exact.hpp, issue 14 item 3)
// checked against what the derivation must satisfy, each check independent of the ODE it
// integrates: Euler's equation for the claimed pressure field along a particle path, the two
// invariants (volume, kinetic energy), and a second integration of other variables by another
// step size.
#include <boost/test/unit_test.hpp>

#include <array>
#include <cmath>

#include "molsph/core/error.hpp"
#include "molsph/diagnostics/ellipsoidal_drop_exact.hpp"

using namespace molsph;

namespace {

constexpr double kA0 = 100.0;
const std::array<double, 3> kAxisymmetric = {-0.5 * kA0, -0.5 * kA0, kA0};
const std::array<double, 3> kAsymmetric = {-0.8 * kA0, -0.2 * kA0, kA0};  // e = 0.6

}  // namespace

BOOST_AUTO_TEST_SUITE(ellipsoidal_drop_exact)

// Euler's equation, Du/Dt = -grad p / rho, along the particle path x_i(t) = a_i(t) X_i: its
// acceleration a_i''(t) X_i, taken here by a central difference of the integrated a_i(t) over
// +-1e-5 s, against -(1/rho) dp/dx_i = 2 p_c x_i / (rho a_i^2) for p = p_c (1 - sum x_i^2/a_i^2)
// with p_c from central_pressure(). This checks the pressure formula and the ODE together
// against the physics, not against themselves. Error budget, relative to a'' ~ A0^2 = 1e4:
// truncation d^2 a''''/12 ~ 1e-10 * 1e8 / 12 ~ 1e-3, i.e. 1e-7 relative; round-off in the
// difference ~ 1e-16 / 1e-10 = 1e-6 absolute, 1e-10 relative; 1e-6 is the bound.
BOOST_AUTO_TEST_CASE(satisfies_euler_equation_for_its_pressure) {
  for (const auto& A : {kAxisymmetric, kAsymmetric}) {
    for (double t : {0.0, 0.003, 0.008}) {
      const double d = 1e-5;
      EllipsoidalDropExact ex(A);
      const auto mid = ex.at(t + d);  // the middle point of the stencil [t, t + 2d]
      EllipsoidalDropExact lo_ex(A), hi_ex(A);
      const auto lo = lo_ex.at(t), hi = hi_ex.at(t + 2.0 * d);
      const double pc = EllipsoidalDropExact::central_pressure(mid, 1000.0);
      BOOST_TEST(pc > 0.0);  // the pressure decelerates the contracting axes
      for (int i = 0; i < 3; ++i) {
        const double accel = (hi.a[i] - 2.0 * mid.a[i] + lo.a[i]) / (d * d);
        const double euler = 2.0 * pc / (1000.0 * mid.a[i]);  // a_i'' from -grad p / rho at X_i = 1
        BOOST_TEST(accel == euler, boost::test_tools::tolerance(1e-6));
      }
    }
  }
}

// Incompressibility keeps a b c = 1, and the pressure does no work on a free-surface drop, so
// sum a_i'^2 (the kinetic energy over rho V / 10) keeps its start value. RK4 at 1e-8 s has a
// truncation error ~ (1e-6)^4 per step; what remains is round-off over 8e5 steps, ~1e-13:
// 1e-11 is the bound.
BOOST_AUTO_TEST_CASE(keeps_volume_and_kinetic_energy) {
  for (const auto& A : {kAxisymmetric, kAsymmetric}) {
    EllipsoidalDropExact ex(A);
    const double ke0 = A[0] * A[0] + A[1] * A[1] + A[2] * A[2];
    for (double t = 0.001; t <= 0.0080001; t += 0.001) {
      const auto s = ex.at(t);
      BOOST_TEST(s.a[0] * s.a[1] * s.a[2] == 1.0, boost::test_tools::tolerance(1e-11));
      const double ke = s.a_dot[0] * s.a_dot[0] + s.a_dot[1] * s.a_dot[1] + s.a_dot[2] * s.a_dot[2];
      BOOST_TEST(ke == ke0, boost::test_tools::tolerance(1e-11));
    }
  }
}

// A second integration of the same physics in other variables: ln a_i and the strain rates
// A_i = a_i'/a_i, with A_i' = 2 p_c / (rho a_i^2) - A_i^2, by RK4 at 2e-7 s (20x the class's
// step). Its truncation error is ~ (2e-5)^4 ~ 2e-19 a step, so both agree to round-off; 1e-10
// bounds the difference at t = 0.008 s (the axisymmetric case has stretched c to about 1.9).
BOOST_AUTO_TEST_CASE(agrees_with_an_integration_of_the_strain_rates) {
  for (const auto& A0 : {kAxisymmetric, kAsymmetric}) {
    struct S {
      std::array<double, 3> ln_a, A;
    };
    const auto rate = [](const S& s) {
      double num = 0.0, den = 0.0;
      std::array<double, 3> a{};
      for (int i = 0; i < 3; ++i) {
        a[i] = std::exp(s.ln_a[i]);
        num += s.A[i] * s.A[i];
        den += 1.0 / (a[i] * a[i]);
      }
      S d;
      for (int i = 0; i < 3; ++i) {
        d.ln_a[i] = s.A[i];
        d.A[i] = num / den / (a[i] * a[i]) - s.A[i] * s.A[i];
      }
      return d;
    };
    const auto axpy = [](const S& s, double h, const S& d) {
      S r;
      for (int i = 0; i < 3; ++i) r.ln_a[i] = s.ln_a[i] + h * d.ln_a[i], r.A[i] = s.A[i] + h * d.A[i];
      return r;
    };
    S s{{0.0, 0.0, 0.0}, A0};
    const double h = 2e-7;
    for (int k = 0; k < 40000; ++k) {
      const S k1 = rate(s), k2 = rate(axpy(s, 0.5 * h, k1)), k3 = rate(axpy(s, 0.5 * h, k2)), k4 = rate(axpy(s, h, k3));
      for (int i = 0; i < 3; ++i) {
        s.ln_a[i] += h / 6.0 * (k1.ln_a[i] + 2.0 * k2.ln_a[i] + 2.0 * k3.ln_a[i] + k4.ln_a[i]);
        s.A[i] += h / 6.0 * (k1.A[i] + 2.0 * k2.A[i] + 2.0 * k3.A[i] + k4.A[i]);
      }
    }
    EllipsoidalDropExact ex(A0);
    const auto e = ex.at(0.008);
    for (int i = 0; i < 3; ++i) {
      BOOST_TEST(e.a[i] == std::exp(s.ln_a[i]), boost::test_tools::tolerance(1e-10));
      BOOST_TEST(e.a_dot[i] == s.A[i] * std::exp(s.ln_a[i]), boost::test_tools::tolerance(1e-10));
    }
    if (A0 == kAxisymmetric) {
      BOOST_TEST(e.a[0] == e.a[1]);  // the symmetry is kept exactly: the same operations on both
      BOOST_TEST(e.a[2] > 1.8);       // stretched along z to about 1.9 (paper/ellipsoidal_drop.md)
      BOOST_TEST(e.a[2] < 2.0);
    }
  }
}

// At t = 0 (a_i = 1) p_c = (rho / 2) sum A_i^2 / 3, i.e. rho A0^2 / 4 for the axisymmetric start;
// many short calls give the same state as one long one (the integration restarts from where it
// stands); and a start that is not divergence-free is refused.
BOOST_AUTO_TEST_CASE(start_restart_and_refusal) {
  BOOST_TEST(EllipsoidalDropExact::central_pressure({{1.0, 1.0, 1.0}, kAxisymmetric}, 1000.0) ==
             1000.0 * kA0 * kA0 / 4.0, boost::test_tools::tolerance(1e-15));
  EllipsoidalDropExact once(kAsymmetric), steps(kAsymmetric);
  const auto end = once.at(0.008);
  EllipsoidalDropExact::Value last{};
  for (int k = 1; k <= 80; ++k) last = steps.at(0.0001 * k);
  for (int i = 0; i < 3; ++i) BOOST_TEST(std::abs(last.a[i] - end.a[i]) < 1e-12);  // round-off of other step splits
  BOOST_CHECK_THROW(EllipsoidalDropExact({-50.0, -40.0, 100.0}), InputError);
}

BOOST_AUTO_TEST_SUITE_END()
