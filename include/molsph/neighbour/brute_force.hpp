// O(n^2) reference search, used by the tests to check the fast searches.
#pragma once

#include "molsph/neighbour/neighbour_list.hpp"

namespace molsph {

template <int Dim>
class BruteForceSearch final : public NeighbourSearch<Dim> {
 public:
  [[nodiscard]] const char* name() const override { return "brute-force"; }

  void build(const PositionsRef<Dim>& x, double radius, NeighbourList& out) override {
    const long n = x.cols();
    const double r2 = radius * radius;
    out.radius = radius;
    out.offsets.assign(static_cast<std::size_t>(n) + 1, 0);
    out.indices.clear();
    out.generation = 0;  // a new content; VerletList stamps it
    for (long i = 0; i < n; ++i) {
      for (long j = 0; j < n; ++j)
        if (squared_distance<Dim>(x.col(i), x.col(j)) < r2)
          out.indices.push_back(static_cast<ParticleIndex>(j));
      out.offsets[static_cast<std::size_t>(i) + 1] = static_cast<long>(out.indices.size());
    }
  }
};

}  // namespace molsph
