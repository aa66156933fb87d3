// Measured orders of convergence of every integrator on a smooth problem, the nonlinear
// pendulum x'' = -sin x written as (v, x) so that the kinematic-aware modified Euler is tested
// on the path the SPH systems take, and as a generic ODE for the plain path. The error at
// t = 4 is measured against Fehlberg 7(8) at dt = 1e-3 (error ~1e-20, round-off ~1e-15).
// The check follows SUNDIALS' --check-order: the measured order may fall at most 0.5 below
// the nominal one, over a dt range where the error stays well above round-off.
#include <boost/test/data/monomorphic.hpp>
#include <boost/test/data/test_case.hpp>
#include <boost/test/unit_test.hpp>

#include <cmath>
#include <limits>

#include "molsph/core/error.hpp"
#include "molsph/core/sundials_handles.hpp"
#include "molsph/integrator/erk_tables.hpp"
#include "molsph/integrator/registry.hpp"

namespace bdata = boost::unit_test::data;
using namespace molsph;

namespace molsph {
// Names the table in Boost.Test's messages for the data-driven cases.
std::ostream& operator<<(std::ostream& os, const ErkTableInfo& t) { return os << t.name; }
}  // namespace molsph

namespace {

// With damping > 0 the force depends on the velocity too, as SPH's viscosity and continuity
// terms do: the case where a plain kick-drift-kick falls to first order. With transport > 0 the
// position moves with u = v + transport cos x instead of v, as XSPH's transport velocity does
// (eq. 28): dx/dt - v is then a smooth function of the state, the case where a drift that holds
// the increment u - v fixed over the step is first order in x.
class Pendulum final : public OdeSystem {
 public:
  explicit Pendulum(bool kinematic, double damping = 0.0, double transport = 0.0)
      : kinematic_(kinematic), damping_(damping), transport_(transport) {}
  [[nodiscard]] long size() const override { return 2; }
  void rhs(double, const double* y, double* f) override {
    ++rhs_evaluations_;
    f[0] = -std::sin(y[1]) - damping_ * y[0];  // dv/dt
    f[1] = y[0] + transport_ * std::cos(y[1]);  // dx/dt
  }
  [[nodiscard]] double stable_dt(const double*, const double* f, double cfl) const override {
    return cfl * 0.5 / std::max(1.0, std::abs(f[0]));
  }
  void check_state(double, const double* y) const override {
    if (!std::isfinite(y[0]) || !std::isfinite(y[1])) throw UnstableError("non-finite pendulum");
  }
  [[nodiscard]] std::optional<KinematicLayout> kinematics() const override {
    if (!kinematic_) return std::nullopt;
    return KinematicLayout(2, {0, 1}, {1, 1}, {2, 0});  // y = (v, x), nothing else
  }

 private:
  bool kinematic_;
  double damping_, transport_;
};

struct Solution {
  double v, x;
  long evaluations;
};

Solution solve(const std::string& name, StepControl control, double t_end, bool kinematic = true,
               double damping = 0.0, double transport = 0.0) {
  SundialsContext ctx;
  SerialVector y(2, ctx);
  y.data()[0] = 0.0;
  y.data()[1] = 1.0;  // released from 1 rad: strongly nonlinear
  Pendulum p(kinematic, damping, transport);
  auto integrator = make_integrator(name);
  control.min_dt = 1e-12;
  integrator->initialize(p, 0.0, y, control);
  integrator->advance_to(t_end);
  BOOST_TEST(integrator->time() == t_end);  // lands exactly on the end time
  return {y.data()[0], y.data()[1], integrator->stats().rhs_evaluations};
}

StepControl fixed(double dt) {
  StepControl c;
  c.mode = StepControl::Mode::fixed;
  c.dt = dt;
  return c;
}

const Solution& reference(double damping = 0.0) {
  static const Solution r0 = solve("fehlberg-78", fixed(1e-3), 4.0);
  static const Solution r1 = solve("fehlberg-78", fixed(1e-3), 4.0, true, 0.5);
  return damping == 0.0 ? r0 : r1;
}

double error(const Solution& s, double damping = 0.0) {
  return std::hypot(s.v - reference(damping).v, s.x - reference(damping).x);
}

/// Order from the last two of three halvings of dt, starting at dt0.
double measured_order(const std::string& name, double dt0, bool kinematic = true, double damping = 0.0) {
  double e_prev = 0.0, order = 0.0;
  for (int k = 0; k < 3; ++k) {
    const double e = error(solve(name, fixed(dt0 / std::pow(2.0, k)), 4.0, kinematic, damping), damping);
    BOOST_TEST_MESSAGE(name << " dt=" << dt0 / std::pow(2.0, k) << " error=" << e);
    if (k > 0) order = std::log2(e_prev / e);
    e_prev = e;
  }
  BOOST_TEST_REQUIRE(e_prev > 1e-13);  // still above round-off: the slope is meaningful
  return order;
}

}  // namespace

BOOST_AUTO_TEST_SUITE(integrator_order)

BOOST_AUTO_TEST_CASE(hand_written_methods_are_second_order) {
  BOOST_TEST(measured_order("modified-euler", 0.05) > 1.5);
  BOOST_TEST(measured_order("modified-euler", 0.05, false) > 1.5);
  BOOST_TEST(measured_order("midpoint", 0.05) > 1.5);
  BOOST_TEST(measured_order("verlet", 0.05) > 1.5);
  BOOST_TEST(solve("verlet", fixed(0.01), 4.0).evaluations == 401);
  BOOST_TEST(solve("modified-euler", fixed(0.01), 4.0).evaluations == 401);  // one per step (+ F(y_0))
  BOOST_TEST(solve("midpoint", fixed(0.01), 4.0).evaluations == 800);
}

// A force that depends on the velocity (damping 0.5): the schemes molsph offers for SPH, whose
// viscosity, continuity and XSPH terms depend on v, stay second order.
BOOST_AUTO_TEST_CASE(second_order_with_velocity_dependent_forces) {
  for (const char* name : {"modified-euler", "midpoint", "verlet"})
    BOOST_TEST(measured_order(name, 0.05, true, 0.5) > 1.5, name);
}

// A transport velocity (XSPH's u = v + du, eq. 28): the positions must stay second order. The
// position's Taylor term dt^2/2 du/dt includes d(du)/dt, which Verlet's drift with du_n held
// fixed missed (order 0.99 here, from a Python transcription of the old step that reproduces
// the new step's errors to four digits; 1.27-1.43 in x on the drop, measured with the old binary;
// the trapezoidal update of du in velocity_verlet.cpp gives 1.98). The error at t = 4 against Fehlberg 7(8) at dt = 1e-3 of
// the same system (error ~1e-20); the combined error's last pair must exceed 1.5, as above: a
// first-order position (0.99) fails it. Modified Euler is left out: as the paper prints it
// (eq. 37), its XSPH increment is first order in x too (paper/convergence.md).
BOOST_AUTO_TEST_CASE(verlet_and_midpoint_are_second_order_with_a_transport_velocity) {
  const double transport = 0.5;  // the paper's XSPH epsilon
  const Solution ref = solve("fehlberg-78", fixed(1e-3), 4.0, true, 0.0, transport);
  for (const char* name : {"verlet", "midpoint"}) {
    double e_prev = 0.0, order = 0.0;
    for (int k = 0; k < 3; ++k) {
      const Solution s = solve(name, fixed(0.05 / std::pow(2.0, k)), 4.0, true, 0.0, transport);
      const double e = std::hypot(s.v - ref.v, s.x - ref.x);
      BOOST_TEST_MESSAGE(name << " with transport, dt=" << 0.05 / std::pow(2.0, k) << " error=" << e);
      if (k > 0) order = std::log2(e_prev / e);
      e_prev = e;
    }
    BOOST_TEST_REQUIRE(e_prev > 1e-13);  // above round-off
    BOOST_TEST(order > 1.5, name << ": measured " << order);
  }
}

// Every table SUNDIALS ships (through the stepper molsph picks for it) and the custom ones, at
// a dt range where each is in its asymptotic regime and above round-off: the higher the order,
// the larger the steps (Fehlberg 7(8) reaches 2e-12 at dt = 0.2 already).
BOOST_DATA_TEST_CASE(every_erk_table_reaches_its_order, bdata::make(erk_tables()), table) {
  const double dt0 = table.order >= 7 ? 0.8 : table.order >= 6 ? 0.4 : table.order >= 4 ? 0.2 : 0.1;
  const double order = measured_order(table.name, dt0);
  BOOST_TEST_MESSAGE(table.name << ": measured " << order << ", nominal " << table.order);
  BOOST_TEST(order > table.order - 0.5);
}

// The same tables forced through ARKStep in explicit mode.
BOOST_DATA_TEST_CASE(arkstep_explicit_reaches_the_same_orders, bdata::make(erk_tables()), table) {
  const double dt0 = table.order >= 7 ? 0.8 : table.order >= 6 ? 0.4 : table.order >= 4 ? 0.2 : 0.1;
  BOOST_TEST(measured_order("arkstep-" + table.name, dt0) > table.order - 0.5);
}

// The hand-written midpoint and ERKStep running the midpoint tableau are the same method: they
// agree to round-off (different operation order, ~1e-15 per step over 400 steps).
BOOST_AUTO_TEST_CASE(hand_written_midpoint_equals_erkstep_tableau) {
  const Solution a = solve("midpoint", fixed(0.01), 4.0), b = solve("erk-midpoint", fixed(0.01), 4.0);
  BOOST_TEST(std::abs(a.v - b.v) < 1e-12);
  BOOST_TEST(std::abs(a.x - b.x) < 1e-12);
}

// Adaptive error control: the global error falls with the tolerance (by at least 10x per 100x
// in rtol for a 5(4) pair; it typically falls ~60x), and the work grows.
// CVODE's Adams method is variable order, so only the 10x per 100x in rtol is asked of it.
BOOST_DATA_TEST_CASE(adaptive_error_falls_with_tolerance,
                     bdata::make({"dormand-prince", "bogacki-shampine", "arkstep-verner", "cvode-adams"}), name) {
  double e_prev = std::numeric_limits<double>::infinity();
  long work_prev = 0;
  for (double rtol : {1e-4, 1e-6, 1e-8}) {
    StepControl c;
    c.mode = StepControl::Mode::adaptive;
    c.rtol = rtol;
    c.atol_velocity = c.atol_position = rtol;
    const Solution s = solve(name, c, 4.0);
    const double e = error(s);
    BOOST_TEST_MESSAGE("rtol " << rtol << " error " << e << " evaluations " << s.evaluations);
    BOOST_TEST(e < e_prev / 10.0);
    BOOST_TEST(s.evaluations > work_prev);
    e_prev = e;
    work_prev = s.evaluations;
  }
}

// Output times that do not divide the step: every integrator lands on each one exactly, and
// stepping through outputs gives the same answer as one call (the step rule restarts cleanly).
BOOST_AUTO_TEST_CASE(lands_exactly_on_every_output_time) {
  for (const char* name : {"modified-euler", "midpoint", "verlet", "rk4", "dormand-prince"}) {
    SundialsContext ctx;
    SerialVector y(2, ctx);
    y.data()[1] = 1.0;
    Pendulum p(true);
    auto integrator = make_integrator(name);
    StepControl c = fixed(0.03);
    c.min_dt = 1e-12;
    integrator->initialize(p, 0.0, y, c);
    for (double t : {0.1, 0.25, 0.2501, 1.0}) {
      integrator->advance_to(t);
      BOOST_TEST(integrator->time() == t);
    }
  }
}

BOOST_AUTO_TEST_CASE(cfl_rule_and_step_floor) {
  StepControl c;
  c.mode = StepControl::Mode::cfl;
  c.cfl = 0.2;
  BOOST_TEST(error(solve("modified-euler", c, 4.0)) < 1e-2);
  // A step floor above the CFL step ends the run as unstable instead of creeping.
  SundialsContext ctx;
  SerialVector y(2, ctx);
  y.data()[1] = 1.0;
  Pendulum p(true);
  auto integrator = make_integrator("modified-euler");
  c.min_dt = 1.0;
  integrator->initialize(p, 0.0, y, c);
  BOOST_CHECK_THROW(integrator->advance_to(1.0), UnstableError);
}

BOOST_AUTO_TEST_CASE(unknown_names_and_impossible_modes_are_input_errors) {
  BOOST_CHECK_THROW(make_integrator("euler-maruyama"), InputError);
  SundialsContext ctx;
  SerialVector y(2, ctx);
  Pendulum p(true);
  StepControl c;
  c.mode = StepControl::Mode::adaptive;
  BOOST_CHECK_THROW(make_integrator("rk4")->initialize(p, 0.0, y, c), InputError);  // no embedding
  BOOST_CHECK_THROW(make_integrator("modified-euler")->initialize(p, 0.0, y, c), InputError);
  c.mode = StepControl::Mode::fixed;
  c.dt = 0.1;
  BOOST_CHECK_THROW(make_integrator("cvode-adams")->initialize(p, 0.0, y, c), InputError);  // adaptive only
  Pendulum generic(false);
  BOOST_CHECK_THROW(make_integrator("verlet")->initialize(generic, 0.0, y, c), InputError);  // needs (v, x)
}

BOOST_AUTO_TEST_SUITE_END()
