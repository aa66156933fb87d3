// Neighbour tiles: the compressed lists (neighbour_list.hpp) of `Lanes` consecutive particles
// transposed into one padded, lane-major block, so that a pair loop can run the particles of a
// block in SIMD lanes (issue 13 item 1): step s of the tile holds the s-th neighbour of every
// lane's particle, j[s * Lanes + l], and the loop over l is a vector operation with gathers.
//
// A lane whose particle has fewer neighbours than the widest lane of its block is padded with
// the particle itself. The self pair contributes exactly zero to every pair sum molsph has
// (x_i - x_i = 0, so the kernel gradient and every difference vanish, and a pair term that
// multiplies such a factor adds +-0), so the padded sums are the unpadded ones: each lane sees
// its own neighbours in the list's ascending order, then zeros. The lanes past the last particle
// of the last block repeat that particle; their results are not stored.
//
// The tile is built in a per-thread buffer that only grows (no allocation once the widest block
// has been seen), one block at a time, while the block's lists are in cache. A particle order
// in space (scene/particle_order.hpp) keeps the neighbour counts of consecutive particles alike,
// hence the padding small; the tile reports how much there was.
#pragma once

#include <algorithm>
#include <vector>

#include "molsph/core/parallel.hpp"
#include "molsph/neighbour/neighbour_list.hpp"

namespace molsph {

/// Lanes of the vectorised pair loops: eight doubles, one AVX-512 register (two AVX2 registers).
inline constexpr int kPairLanes = 8;

template <int Lanes = kPairLanes>
struct NeighbourTile {
  long first = 0;                  // particle of lane 0
  int lanes = 0;                   // lanes with a particle of their own (Lanes but in the last block)
  int width = 0;                   // steps: the largest neighbour count of the block
  ParticleIndex i[Lanes] = {};     // each lane's particle
  const ParticleIndex* j = nullptr;  // j[s * Lanes + l], s < width
};

/// The per-thread buffers of the tiles; one per formulation pass that tiles, kept across calls.
class NeighbourTileBuffers {
 public:
  std::vector<ParticleIndex>& for_thread(int t) { return buffers_[static_cast<std::size_t>(t)]; }
  void ensure_threads(int threads) {
    if (static_cast<int>(buffers_.size()) < threads) buffers_.resize(static_cast<std::size_t>(threads));
  }

 private:
  std::vector<std::vector<ParticleIndex>> buffers_;
};

/// Calls body(tile) for the blocks of particles [0, n) of `nl`, in parallel (schedule(static):
/// a block's result does not depend on the thread that computes it). body must not throw.
template <int Lanes = kPairLanes, class Body>
void for_each_neighbour_tile(const NeighbourList& nl, long n, NeighbourTileBuffers& buffers, Body&& body) {
  const long blocks = (n + Lanes - 1) / Lanes;
  buffers.ensure_threads(parallel::max_threads());
#pragma omp parallel
  {
    std::vector<ParticleIndex>& buffer = buffers.for_thread(parallel::thread_index());
#pragma omp for schedule(static)
    for (long b = 0; b < blocks; ++b) {
      NeighbourTile<Lanes> tile;
      tile.first = b * Lanes;
      tile.lanes = static_cast<int>(std::min<long>(Lanes, n - tile.first));
      long begin[Lanes], count[Lanes];
      for (int l = 0; l < Lanes; ++l) {
        const long i = tile.first + std::min(l, tile.lanes - 1);
        tile.i[l] = static_cast<ParticleIndex>(i);
        begin[l] = nl.begin(i);
        count[l] = nl.end(i) - begin[l];
        tile.width = std::max(tile.width, static_cast<int>(count[l]));
      }
      const std::size_t size = static_cast<std::size_t>(tile.width) * Lanes;
      if (buffer.size() < size) buffer.resize(size);
      for (int l = 0; l < Lanes; ++l) {
        ParticleIndex* out = buffer.data() + l;
        const ParticleIndex* in = nl.indices.data() + begin[l];
        long s = 0;
        for (; s < count[l]; ++s) out[s * Lanes] = in[s];
        for (; s < tile.width; ++s) out[s * Lanes] = tile.i[l];
      }
      tile.j = buffer.data();
      body(static_cast<const NeighbourTile<Lanes>&>(tile));
    }
  }
}

}  // namespace molsph
