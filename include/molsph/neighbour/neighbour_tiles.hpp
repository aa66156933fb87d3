// Neighbour tiles: the compressed lists (neighbour_list.hpp) of `Lanes` consecutive particles
// transposed into one padded, lane-major block (ELLPACK within the block), so that a pair loop
// can run the particles of a block in SIMD lanes (issue 13 item 1): step s of a tile holds the
// s-th neighbour of every lane's particle, j[s * Lanes + l], and the loop over l is a vector
// operation with gathers.
//
// A lane whose particle has fewer neighbours than the widest lane of its block is padded with
// the particle itself. The self pair contributes exactly zero to every pair sum molsph has
// (x_i - x_i = 0, so the kernel gradient and every difference vanish, and a pair term that
// multiplies such a factor adds +-0), so the padded sums are the unpadded ones: each lane sees
// its own neighbours in the list's ascending order, then zeros. The lanes past the last particle
// of the last block repeat that particle; their results are not stored.
//
// The tiles are rebuilt only when the list's content changes (NeighbourList::generation; a list
// of unknown generation is tiled at every call), so a Verlet list reused for several steps is
// tiled once, and every pass of an evaluation (XSPH, then the main pass) shares one tiling. The
// arrays only grow: no allocation once the longest list has been seen. A particle order in space
// (scene/particle_order.hpp) keeps the neighbour counts of consecutive particles alike, hence the
// padding small.
#pragma once

#include <algorithm>
#include <cstdint>
#include <vector>

#include "molsph/neighbour/neighbour_list.hpp"

namespace molsph {

/// Lanes of the vectorised pair loops: eight doubles (two AVX2 registers, one AVX-512 register).
inline constexpr int kPairLanes = 8;

template <int Lanes = kPairLanes>
struct NeighbourTile {
  long first = 0;                    // particle of lane 0
  int lanes = 0;                     // lanes whose results are stored (Lanes but in the last block)
  int width = 0;                     // steps: the largest neighbour count of the block
  ParticleIndex i[Lanes] = {};       // each lane's particle
  const ParticleIndex* j = nullptr;  // j[s * Lanes + l], s < width
};

/// lanes[k][l] = a(k, i_l): each lane's particle's Dim values of a particle-major array (the
/// state's x or v), which a tiled loop holds for particle i while it runs over the neighbours.
template <int Dim, int Lanes>
inline void load_lanes(const NeighbourTile<Lanes>& t, const double* __restrict a, double (&lanes)[Dim][Lanes]) {
#pragma omp simd
  for (int l = 0; l < Lanes; ++l) {
#pragma GCC unroll 3
    for (int k = 0; k < Dim; ++k) lanes[k][l] = a[Dim * t.i[l] + k];
  }
}

template <int Lanes = kPairLanes>
class TiledNeighbourList {
 public:
  /// Tiles the lists of the first n particles of nl, unless they are already those of nl.
  void update(const NeighbourList& nl, long n) {
    if (nl.generation != 0 && nl.generation == generation_ && n == particles_) return;
    particles_ = n;
    const long blocks = (n + Lanes - 1) / Lanes;
    width_.resize(static_cast<std::size_t>(blocks));
    offset_.resize(static_cast<std::size_t>(blocks) + 1);
#pragma omp parallel for schedule(static)
    for (long b = 0; b < blocks; ++b) {
      long widest = 0;
      for (long i = b * Lanes; i < std::min(n, (b + 1) * Lanes); ++i) widest = std::max(widest, nl.end(i) - nl.begin(i));
      width_[static_cast<std::size_t>(b)] = static_cast<int>(widest);
    }
    offset_[0] = 0;
    for (long b = 0; b < blocks; ++b)
      offset_[static_cast<std::size_t>(b) + 1] = offset_[static_cast<std::size_t>(b)] + width_[static_cast<std::size_t>(b)] * Lanes;
    j_.resize(static_cast<std::size_t>(offset_.back()));
#pragma omp parallel for schedule(static)
    for (long b = 0; b < blocks; ++b) {
      ParticleIndex* const tile = j_.data() + offset_[static_cast<std::size_t>(b)];
      const long width = width_[static_cast<std::size_t>(b)];
      for (int l = 0; l < Lanes; ++l) {
        const long i = std::min(b * Lanes + l, n - 1);
        const ParticleIndex* const in = nl.indices.data() + nl.begin(i);
        const long count = nl.end(i) - nl.begin(i);
        long s = 0;
        for (; s < count; ++s) tile[s * Lanes + l] = in[s];
        for (; s < width; ++s) tile[s * Lanes + l] = static_cast<ParticleIndex>(i);
      }
    }
    generation_ = nl.generation;
    ++tilings_;
  }

  /// Calls body(tile) for the blocks that hold particles [0, active), active <= the tiled n, in
  /// parallel (schedule(static): a block's result does not depend on the thread that computes
  /// it); a tile's `lanes` stops at `active`. body must not throw.
  template <class Body>
  void for_each(long active, Body&& body) const {
    const long blocks = (active + Lanes - 1) / Lanes;
#pragma omp parallel for schedule(static)
    for (long b = 0; b < blocks; ++b) {
      NeighbourTile<Lanes> t;
      t.first = b * Lanes;
      t.lanes = static_cast<int>(std::min<long>(Lanes, active - t.first));
      t.width = width_[static_cast<std::size_t>(b)];
      for (int l = 0; l < Lanes; ++l) t.i[l] = static_cast<ParticleIndex>(std::min(t.first + l, particles_ - 1));
      t.j = j_.data() + offset_[static_cast<std::size_t>(b)];
      body(static_cast<const NeighbourTile<Lanes>&>(t));
    }
  }

  /// Tilings done so far (updates that did not find the tiles current).
  [[nodiscard]] long tilings() const { return tilings_; }

 private:
  std::uint64_t generation_ = 0;
  long particles_ = -1;
  long tilings_ = 0;
  std::vector<int> width_;    // per block
  std::vector<long> offset_;  // per block, into j_; blocks + 1
  std::vector<ParticleIndex> j_;
};

}  // namespace molsph
