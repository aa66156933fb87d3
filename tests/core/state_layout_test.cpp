// The state views alias the N_Vector's memory (no copies), and the layout is the documented one.
#include <boost/test/unit_test.hpp>

#include "molsph/core/sundials_handles.hpp"
#include "molsph/core/state_layout.hpp"

#include <span>
#include <stdexcept>

using namespace molsph;

BOOST_AUTO_TEST_SUITE(state_layout)

BOOST_AUTO_TEST_CASE(views_alias_the_vector_data) {
  SundialsContext ctx;
  const StateLayout<2> layout{5};
  SerialVector y(layout.size(), ctx);
  BOOST_TEST(y.size() == 25);
  StateView<2> s(layout, y.data());
  BOOST_TEST(s.v.data() == y.data());
  BOOST_TEST(s.x.data() == y.data() + 10);
  BOOST_TEST(s.rho.data() == y.data() + 20);
  s.v(1, 3) = 7.0;   // particle 3, y component
  s.x(0, 4) = -2.0;  // particle 4, x component
  s.rho[2] = 999.0;
  BOOST_TEST(y.data()[2 * 3 + 1] == 7.0);
  BOOST_TEST(y.data()[10 + 2 * 4] == -2.0);
  BOOST_TEST(y.data()[20 + 2] == 999.0);
  const ConstStateView<2> c(s);
  BOOST_TEST(c.v.data() == s.v.data());
  BOOST_TEST(c.particles() == 5);
}

BOOST_AUTO_TEST_CASE(three_dimensional_layout) {
  const StateLayout<3> layout{4};
  BOOST_TEST(layout.size() == 28);
  BOOST_TEST(layout.offset(StateBlock::position) == 12);
  BOOST_TEST(layout.offset(StateBlock::density) == 24);
}

// Integrators see the blocks only through the kinematic description (core/kinematic_layout.hpp).
BOOST_AUTO_TEST_CASE(kinematic_views_name_the_blocks) {
  SundialsContext ctx;
  const StateLayout<2> layout{3};
  SerialVector y(layout.size(), ctx), f(layout.size(), ctx);
  const KinematicLayout kin = layout.kinematics();
  const std::span<double> state(y.data(), static_cast<std::size_t>(y.size()));
  BOOST_TEST(kin.size() == 15);
  BOOST_TEST(kin.block_length() == 6);
  BOOST_TEST(kin.velocity(state).data() == StateView<2>(layout, y.data()).v.data());
  BOOST_TEST(kin.position(state).data() == StateView<2>(layout, y.data()).x.data());
  BOOST_TEST(kin.rest(state).data() == StateView<2>(layout, y.data()).rho.data());
  BOOST_TEST(kin.rest(state).size() == 3u);
  // dx/dt - v: the XSPH increment, read from F's position block and the evaluated velocity.
  StateView<2> s(layout, y.data()), d(layout, f.data());
  s.v(0, 1) = 2.0;
  d.x(0, 1) = 2.5;
  const std::span<const double> rates(f.data(), static_cast<std::size_t>(f.size()));
  const TransportCorrection du = kin.transport_correction(rates, kin.velocity(std::span<const double>(state)));
  BOOST_TEST(du.size() == 6u);
  BOOST_TEST(du[2] == 0.5);
  BOOST_TEST(du[0] == 0.0);
  BOOST_CHECK_THROW(KinematicLayout(3, {0, 1}, {1, 2}, {3, 0}), std::invalid_argument);
}

BOOST_AUTO_TEST_CASE(copy_from_copies_without_allocating) {
  SundialsContext ctx;
  SerialVector a(4, ctx), b(4, ctx), c(3, ctx);
  for (int i = 0; i < 4; ++i) a.data()[i] = 0.1 * i - 1e-300;
  double* before = b.data();
  b.copy_from(a);
  BOOST_TEST(b.data() == before);
  for (int i = 0; i < 4; ++i) BOOST_TEST(b.data()[i] == a.data()[i]);
  BOOST_CHECK_THROW(c.copy_from(a), std::invalid_argument);
}

BOOST_AUTO_TEST_SUITE_END()
