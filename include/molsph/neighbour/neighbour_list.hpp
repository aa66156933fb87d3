// Compressed neighbour lists. For every particle i, indices[offsets[i] .. offsets[i+1]) are the
// particles j (i itself included) with |x_i - x_j| < radius, in ascending order of j.
//
// The ascending order is the contract that makes every search (brute force, nanoflann, cell
// list, a reused Verlet list) hand the formulations the same sums in the same order, hence the
// same bits, and makes the gather loops independent of the thread count.
#pragma once

#include <Eigen/Core>
#include <atomic>
#include <cstdint>
#include <vector>

namespace molsph {

using ParticleIndex = std::int32_t;

struct NeighbourList {
  std::vector<long> offsets{0};       // size particles() + 1
  std::vector<ParticleIndex> indices;  // size pairs()
  double radius = 0.0;                 // every listed pair is closer than this
  // 0: unknown. Otherwise unique in the process to this content of this list (VerletList stamps
  // each build), so that data derived from a list (neighbour_tiles.hpp) is rebuilt only when the
  // list changes. Whoever changes a list without stamping it sets 0.
  std::uint64_t generation = 0;

  [[nodiscard]] long particles() const { return static_cast<long>(offsets.size()) - 1; }
  [[nodiscard]] long pairs() const { return static_cast<long>(indices.size()); }
  [[nodiscard]] long begin(long i) const { return offsets[static_cast<std::size_t>(i)]; }
  [[nodiscard]] long end(long i) const { return offsets[static_cast<std::size_t>(i) + 1]; }
};

/// A fresh generation stamp for NeighbourList::generation.
inline std::uint64_t next_neighbour_list_generation() {
  static std::atomic<std::uint64_t> next{1};
  return next.fetch_add(1, std::memory_order_relaxed);
}

/// Positions as the state views hand them out: Dim x n, column i is particle i.
template <int Dim>
using PositionsRef = Eigen::Ref<const Eigen::Matrix<double, Dim, Eigen::Dynamic>>;

/// Squared distance, accumulated dimension by dimension in the same order as nanoflann's
/// L2_Simple_Adaptor, so that every search classifies a pair at exactly the radius identically.
template <int Dim, class A, class B>
inline double squared_distance(const A& a, const B& b) {
  double d2 = 0.0;
  for (int k = 0; k < Dim; ++k) {
    const double d = a[k] - b[k];
    d2 += d * d;
  }
  return d2;
}

/// A fixed-radius search: fills `out` with the lists of all particles of `x` within `radius`.
template <int Dim>
class NeighbourSearch {
 public:
  virtual ~NeighbourSearch() = default;
  [[nodiscard]] virtual const char* name() const = 0;
  virtual void build(const PositionsRef<Dim>& x, double radius, NeighbourList& out) = 0;
};

}  // namespace molsph
