// The time-step rule knows the formulation (SphSystem::stable_dt, paper/methods.md):
//   dt = C min_i min( h / (A_i (c_i + |v_i|)), sqrt(h / |a_i|) )
// with A_i = 1 for standard SPH and the bound of the gradient correction's norm for the corrected
// formulations. Checked on the dam break's first state, whose corners and free surface are where
// the correction amplifies (issue 11: the corrected formulations' measured CFL limit on the dam
// break was 0.19 under the rule without A_i, below the default 0.3).
#include <boost/test/data/monomorphic.hpp>
#include <boost/test/data/test_case.hpp>
#include <boost/test/unit_test.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "molsph/scene/scene.hpp"
#include "molsph/system/make_system.hpp"
#include "../support/composed_system.hpp"

namespace bdata = boost::unit_test::data;
using namespace molsph;

namespace {

// The flat dam break at dx = 0.1 (200 fluid particles) at t = 0, with its right-hand side.
std::unique_ptr<molsph_test::ComposedSystem> dam_break(const std::string& formulation) {
  return molsph_test::compose_at_start("dam-break", formulation, {"dx=0.1"});
}

}  // namespace

BOOST_AUTO_TEST_SUITE(step_rule)

// At t = 0 the fluid is at rest (v = 0) and the force condition sqrt(h/|a|) >= sqrt(0.13/10) =
// 0.11 s is far above the acoustic h/c ~ 2e-3 s, so the ratio of the two formulations' steps is
// the amplification A at the particle that sets the step. With the default threshold 0.25,
// A = 1/q <= 4 where the correction is used in full (q >= 0.25), and in the blend towards the
// Shepard gradient (0.125 < q < 0.25) A = (1 - s)/q + s peaks at 4.126 (q = 0.234, computed from
// fallback_blend.hpp's smoothstep): the ratio lies in [1, 4.13]. At the column's right-angled
// corners q = 0.45-0.47 (fallback_blend.hpp's measured values), so A >= 2.1 there: the ratio is
// at least 2, where a rule that ignored the correction would give exactly 1.
BOOST_DATA_TEST_CASE(corrected_formulations_shrink_the_step_by_the_correction,
                     bdata::make(std::vector<std::string>{"corrected", "standard-corrected"}), name) {
  const auto standard = dam_break("standard");
  const auto corrected = dam_break(name);
  const double cfl = 0.3;
  const double dt_standard = standard->system->stable_dt(standard->y.data(), standard->ydot.data(), cfl);
  const double dt_corrected = corrected->system->stable_dt(corrected->y.data(), corrected->ydot.data(), cfl);
  const double ratio = dt_standard / dt_corrected;
  BOOST_TEST_MESSAGE(name << ": standard dt " << dt_standard << " s, " << name << " dt " << dt_corrected
                          << " s, ratio " << ratio);
  BOOST_TEST(ratio >= 2.0);
  BOOST_TEST(ratio <= 4.13);  // the largest A the blend allows, 4.126
}

// stable_dt is a pure function of its state: evaluating the right-hand side at another state in
// between (as every integrator's stages do) changes nothing, and calling it twice gives the same
// bits. Resume and thread determinism rest on this (the rule runs at the step's own state).
BOOST_DATA_TEST_CASE(the_rule_is_a_pure_function_of_the_state,
                     bdata::make(std::vector<std::string>{"standard", "corrected", "standard-corrected"}), name) {
  const auto b = dam_break(name);
  const double first = b->system->stable_dt(b->y.data(), b->ydot.data(), 0.3);
  std::vector<double> moved = b->y, f(b->y.size());
  StateView<2> m(b->system->layout(), moved.data());
  m.x.array() += 0.01;  // a tenth of dx: a different state, the same neighbours
  b->system->rhs(0.0, moved.data(), f.data());
  const double after = b->system->stable_dt(b->y.data(), b->ydot.data(), 0.3);
  BOOST_TEST(after == first);
  BOOST_TEST(b->system->stable_dt(b->y.data(), b->ydot.data(), 0.3) == first);
  // And the rule scales linearly with C (the CFL number multiplies the minimum).
  BOOST_TEST(b->system->stable_dt(b->y.data(), b->ydot.data(), 0.6) == 2.0 * first);
}

// The rule is computed as cfl min(h / max_i A_i s_i, sqrt(h / max_i |a_i|)) (one division and one
// root in all); it must be the particle-by-particle minimum of the formula above, bit for bit
// (division and sqrt are correctly rounded, so monotone: the equality is exact, no tolerance).
// Checked on the drop's first state (every particle moving, a_i of every size) and on a state
// with a few particles made fast and strongly accelerated, so that the particle setting each
// maximum is not the one setting the minimum of the other term.
BOOST_DATA_TEST_CASE(the_maximum_form_is_the_particle_by_particle_minimum,
                     bdata::make(std::vector<std::string>{"standard", "corrected", "standard-corrected"}), name) {
  const auto b = molsph_test::compose_at_start("elliptical-drop", name, {"particles=1308"});
  SphSystem<2>& sys = *b->system;
  const auto reference = [&](const std::vector<double>& y_data, const std::vector<double>& ydot_data, double cfl) {
    const ConstStateView<2> y(sys.layout(), y_data.data()), dydt(sys.layout(), ydot_data.data());
    const bool amplified = sys.compute_amplification(y_data.data());
    const double h = b->setup.model->h;
    double m = std::numeric_limits<double>::infinity();
    for (long i = 0; i < y.particles(); ++i) {
      const double amplification = amplified ? sys.amplification()[static_cast<std::size_t>(i)] : 1.0;
      const double signal = b->setup.model->eos.sound_speed(y.rho[i]) + y.v.col(i).norm();
      const double a = dydt.v.col(i).norm();
      m = std::min(m, h / (amplification * signal));
      if (a > 0.0) m = std::min(m, std::sqrt(h / a));
    }
    return cfl * m;
  };
  BOOST_TEST(sys.stable_dt(b->y.data(), b->ydot.data(), 0.3) == reference(b->y, b->ydot, 0.3));
  std::vector<double> y = b->y, ydot = b->ydot;
  StateView<2> v(sys.layout(), y.data()), f(sys.layout(), ydot.data());
  v.v.col(17) *= 40.0;   // the largest signal
  v.rho[300] *= 1.02;    // the largest sound speed, elsewhere
  f.v.col(900) *= 1e4;   // the largest acceleration, elsewhere
  sys.rhs(0.0, y.data(), std::vector<double>(y.size()).data());  // another state in between
  BOOST_TEST(sys.stable_dt(y.data(), ydot.data(), 0.3) == reference(y, ydot, 0.3));
  f.v.setZero();  // no force condition at all: the acoustic term alone
  BOOST_TEST(sys.stable_dt(y.data(), ydot.data(), 0.3) == reference(y, ydot, 0.3));
}

BOOST_AUTO_TEST_SUITE_END()
