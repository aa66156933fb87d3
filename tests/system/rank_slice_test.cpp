// One rank's share of a distributed right-hand side (system/distributed_rhs.hpp), in process:
// RankSlice::evaluate does no communication, so two slices of a 2-rank split can be evaluated
// side by side in one process (a world of one), and what each would send to rank 0 inspected.
// (That the owned rows are the full system's, bit for bit, is tested through whole runs on ranks:
// driver/ranks_test.cpp.) Here: a non-finite state is reported as the serial right-hand side
// reports it, the lowest such particle, although a rank's local system may meet a higher one
// first in its halo.
#include <boost/test/unit_test.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "molsph/scene/scene.hpp"
#include "molsph/system/distributed_rhs.hpp"
#include "molsph/system/make_system.hpp"

using namespace molsph;

namespace {

struct Split {
  SceneSetup<2> setup;
  ParameterSet parameters;
  std::unique_ptr<SphSystem<2>> full;
  std::vector<std::unique_ptr<RankSlice<2>>> slices;  // ranks 0 and 1 of 2
  std::vector<double> y;
};

std::unique_ptr<Split> split_drop() {
  auto s = std::make_unique<Split>();
  const Scene& scene = find_scene("elliptical-drop");
  s->parameters = scene_parameters(scene, "standard", {"particles=2000"});
  s->setup = as_scene_of<2>(scene).build(s->parameters);
  SystemChoices choices;
  choices.formulation = "standard";
  s->full = make_system<2>(s->setup, choices, s->parameters);
  s->y.assign(static_cast<std::size_t>(s->full->size()), 0.0);
  load_initial_state<2>(s->setup, s->full->layout(), s->y.data());
  for (int r = 0; r < 2; ++r)
    s->slices.push_back(std::make_unique<RankSlice<2>>(s->setup, *s->full, choices, s->parameters, r, 2));
  return s;
}

}  // namespace

BOOST_AUTO_TEST_SUITE(rank_slice)

// A non-finite state at two particles of rank 1's block: p1 inside rank 0's halo, p2 < p1 not.
// The serial rhs names p2. Rank 0's local system meets only p1 (a failure of its evaluation,
// code 1); rank 1's own rows hold both and it names p2 (code 4, found before evaluating). Rank 0
// must report p2, with the serial message, although rank 0's outcome comes first.
BOOST_AUTO_TEST_CASE(a_non_finite_state_is_reported_as_the_serial_rhs_reports_it) {
  auto s = split_drop();
  RankSlice<2>& zero = *s->slices[0];
  RankSlice<2>& one = *s->slices[1];
  BOOST_REQUIRE(zero.evaluate(0.0, s->y.data()).code == 0);  // selects rank 0's halo
  const std::vector<long>& local = zero.local();
  long p1 = -1, p2 = -1;  // the highest of block 1 in the halo; a lower one of block 1 outside it
  for (long i = one.end() - 1; i >= one.begin() && p1 < 0; --i)
    if (std::binary_search(local.begin(), local.end(), i)) p1 = i;
  for (long i = one.begin(); i < p1 && p2 < 0; ++i)
    if (!std::binary_search(local.begin(), local.end(), i)) p2 = i;
  BOOST_REQUIRE_MESSAGE(p1 >= 0 && p2 >= 0, "the drop's split must give such a pair for this test to mean anything");

  std::vector<double> y = s->y;
  StateView<2> v(s->full->layout(), y.data());
  v.rho[p1] = std::numeric_limits<double>::quiet_NaN();
  v.v(0, p2) = std::numeric_limits<double>::infinity();
  std::string serial;
  try {
    std::vector<double> ydot(y.size());
    s->full->rhs(0.0, y.data(), ydot.data());
  } catch (const UnstableError& e) {
    serial = e.what();
    BOOST_TEST(e.particle() == p2);
  }
  BOOST_REQUIRE(!serial.empty());

  const std::vector<mpi::Outcome> outcomes = {zero.evaluate(0.0, y.data()), one.evaluate(0.0, y.data())};
  BOOST_TEST(outcomes[0].code == 1, outcomes[0].message);  // its halo's p1, met by its local rhs
  BOOST_TEST(outcomes[0].particle == p1);
  BOOST_TEST(outcomes[1].code == 4, outcomes[1].message);
  const mpi::Outcome* reported = RankSlice<2>::reported_failure(outcomes);
  BOOST_REQUIRE(reported != nullptr);
  BOOST_TEST(reported->particle == p2);
  BOOST_TEST(reported->message == serial);
  // Without the non-finite state every outcome is ok and nothing is reported.
  BOOST_TEST(RankSlice<2>::reported_failure({zero.evaluate(0.0, s->y.data()), one.evaluate(0.0, s->y.data())}) ==
             nullptr);
}

BOOST_AUTO_TEST_SUITE_END()
