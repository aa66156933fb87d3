// Neighbour tiles (neighbour/neighbour_tiles.hpp): every particle is in exactly one lane of one
// tile, each lane holds its particle's list in the list's order, padded with the particle
// itself to the block's widest list, the lanes past the last particle repeat it, and the tiles
// are rebuilt exactly when the list's generation says it changed.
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

/// Checks every tile of `tiles` (tiled from nl's n particles) over the blocks of [0, active).
void check_tiles(const NeighbourList& nl, long n, long active, const TiledNeighbourList<kPairLanes>& tiles) {
  std::vector<int> visits(static_cast<std::size_t>(n), 0);
  std::vector<long> failures;  // collected in the (possibly parallel) body, checked after it
  tiles.for_each(active, [&](const NeighbourTile<kPairLanes>& t) {
    int widest = 0;
    bool ok = t.first % kPairLanes == 0 && t.lanes == std::min<long>(kPairLanes, active - t.first);
    for (int l = 0; l < kPairLanes; ++l) {
      const long i = std::min(t.first + l, n - 1);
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
      if (!ok) failures.push_back(t.first);
    }
  });
  BOOST_TEST(failures.empty(), "a wrong tile starts at particle " << (failures.empty() ? -1L : failures.front()));
  for (long i = 0; i < n; ++i) BOOST_TEST(visits[static_cast<std::size_t>(i)] == (i < active ? 1 : 0), "particle " << i);
}

// n = 1, one block and one lane; 8, one full block; 11, a full and a partial block; 100. Over
// all particles and over a prefix that ends inside a block (XSPH's fluid before the walls).
BOOST_DATA_TEST_CASE(each_lane_holds_its_list_then_itself, bdata::make({1L, 8L, 11L, 100L}), n) {
  const NeighbourList nl = random_list(n, 30, static_cast<unsigned>(n));
  TiledNeighbourList<kPairLanes> tiles;
  tiles.update(nl, n);
  check_tiles(nl, n, n, tiles);
  check_tiles(nl, n, (n + 1) / 2, tiles);
}

// A list of unknown generation (0) is tiled again at every update; a stamped one only when its
// stamp changes: a list changed and restamped is never served stale tiles, an unchanged one is
// not re-tiled.
BOOST_AUTO_TEST_CASE(tiles_follow_the_list_generation) {
  NeighbourList nl = random_list(40, 20, 1);
  TiledNeighbourList<kPairLanes> tiles;
  nl.generation = next_neighbour_list_generation();
  tiles.update(nl, 40);
  tiles.update(nl, 40);  // same stamp: kept
  BOOST_TEST(tiles.tilings() == 1);
  nl = random_list(40, 20, 2);  // new content, restamped
  nl.generation = next_neighbour_list_generation();
  tiles.update(nl, 40);
  BOOST_TEST(tiles.tilings() == 2);
  check_tiles(nl, 40, 40, tiles);
  tiles.update(nl, 30);  // fewer particles of the same list: tiled again
  BOOST_TEST(tiles.tilings() == 3);
  check_tiles(nl, 30, 30, tiles);
  NeighbourList unknown = random_list(40, 20, 3);  // generation 0
  tiles.update(unknown, 40);
  check_tiles(unknown, 40, 40, tiles);
  unknown = random_list(40, 20, 4);
  tiles.update(unknown, 40);
  BOOST_TEST(tiles.tilings() == 5);
  check_tiles(unknown, 40, 40, tiles);
}

BOOST_AUTO_TEST_SUITE_END()
