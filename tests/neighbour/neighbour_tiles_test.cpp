// Neighbour tiles (neighbour/neighbour_tiles.hpp): every particle is in exactly one lane of one
// tile, each lane holds its particle's list in the list's order, padded with the particle
// itself to the block's widest list, and the lanes past the last particle repeat it.
#include <boost/test/data/monomorphic.hpp>
#include <boost/test/data/test_case.hpp>
#include <boost/test/unit_test.hpp>

#include <random>
#include <vector>

#include "molsph/neighbour/neighbour_tiles.hpp"

namespace bdata = boost::unit_test::data;
using namespace molsph;

namespace {

/// A list of n particles with random counts 1..max_count (the particle itself first, then
/// random others in ascending order): the tiles must not depend on what the entries mean.
NeighbourList random_list(long n, int max_count, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> count(1, max_count);
  std::uniform_int_distribution<ParticleIndex> other(0, static_cast<ParticleIndex>(n - 1));
  NeighbourList nl;
  for (long i = 0; i < n; ++i) {
    nl.indices.push_back(static_cast<ParticleIndex>(i));
    for (int c = count(rng) - 1; c > 0; --c) nl.indices.push_back(other(rng));
    nl.offsets.push_back(static_cast<long>(nl.indices.size()));
  }
  return nl;
}

}  // namespace

BOOST_AUTO_TEST_SUITE(neighbour_tiles)

// n = 1, one block and one lane; 8, one full block; 11, a full and a partial block; 100.
BOOST_DATA_TEST_CASE(each_lane_holds_its_list_then_itself, bdata::make({1L, 8L, 11L, 100L}), n) {
  const NeighbourList nl = random_list(n, 30, static_cast<unsigned>(n));
  NeighbourTileBuffers buffers;
  std::vector<int> visits(static_cast<std::size_t>(n), 0);
  std::vector<int> failures;  // collected in the (possibly parallel) body, checked after it
  for_each_neighbour_tile<kPairLanes>(nl, n, buffers, [&](const NeighbourTile<kPairLanes>& t) {
    int widest = 0;
    bool ok = t.first % kPairLanes == 0 && t.lanes == std::min<long>(kPairLanes, n - t.first);
    for (int l = 0; l < kPairLanes; ++l) {
      const long i = t.first + std::min(l, t.lanes - 1);
      ok = ok && t.i[l] == i;
      const long count = nl.end(i) - nl.begin(i);
      widest = std::max(widest, static_cast<int>(count));
      for (int s = 0; s < t.width; ++s) {
        const ParticleIndex expected = s < count ? nl.indices[static_cast<std::size_t>(nl.begin(i) + s)]
                                                 : static_cast<ParticleIndex>(i);
        ok = ok && t.j[s * kPairLanes + l] == expected;
      }
    }
    ok = ok && t.width == widest;
#pragma omp critical
    {
      for (int l = 0; l < t.lanes; ++l) ++visits[static_cast<std::size_t>(t.first + l)];
      if (!ok) failures.push_back(static_cast<int>(t.first));
    }
  });
  BOOST_TEST(failures.empty(), "a wrong tile starts at particle " << (failures.empty() ? -1 : failures.front()));
  for (long i = 0; i < n; ++i) BOOST_TEST(visits[static_cast<std::size_t>(i)] == 1, "particle " << i);
}

// The buffers only grow: a second pass over the same lists allocates nothing (the hot loops'
// rule), seen as unchanged buffer capacities.
BOOST_AUTO_TEST_CASE(buffers_are_reused) {
  const NeighbourList nl = random_list(64, 40, 3);
  NeighbourTileBuffers buffers;
  auto pass = [&] { for_each_neighbour_tile<kPairLanes>(nl, 64, buffers, [](const NeighbourTile<kPairLanes>&) {}); };
  pass();
  std::vector<std::size_t> capacity;
  for (int t = 0; t < parallel::max_threads(); ++t) capacity.push_back(buffers.for_thread(t).capacity());
  pass();
  for (int t = 0; t < parallel::max_threads(); ++t)
    BOOST_TEST(buffers.for_thread(t).capacity() == capacity[static_cast<std::size_t>(t)]);
}

BOOST_AUTO_TEST_SUITE_END()
