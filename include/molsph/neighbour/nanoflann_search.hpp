// Fixed-radius search through a nanoflann 1.4 KD-tree (radiusSearch takes the squared radius
// and keeps points with d^2 < r^2, strictly). The tree is rebuilt on every call; see the cell
// list for the faster default. All nanoflann API use is confined to this file.
#pragma once

#include <nanoflann.hpp>

#include <algorithm>
#include <memory>
#include <utility>
#include <vector>

#include "molsph/neighbour/neighbour_list.hpp"

namespace molsph {

template <int Dim>
class NanoflannSearch final : public NeighbourSearch<Dim> {
 public:
  [[nodiscard]] const char* name() const override { return "nanoflann"; }

  void build(const PositionsRef<Dim>& x, double radius, NeighbourList& out) override {
    cloud_.x = x.data();
    cloud_.stride = static_cast<std::size_t>(x.outerStride());
    cloud_.n = static_cast<std::size_t>(x.cols());
    Tree tree(Dim, cloud_, nanoflann::KDTreeSingleIndexAdaptorParams(16));
    tree.buildIndex();

    const long n = x.cols();
    out.radius = radius;
    out.offsets.assign(static_cast<std::size_t>(n) + 1, 0);
    out.indices.clear();
    out.generation = 0;  // a new content; VerletList stamps it
    nanoflann::SearchParams params;
    params.sorted = false;  // sorted by index below, not by distance
    const double r2 = radius * radius;
    for (long i = 0; i < n; ++i) {
      tree.radiusSearch(x.col(i).data(), r2, matches_, params);
      const std::size_t first = out.indices.size();
      for (const auto& m : matches_) out.indices.push_back(static_cast<ParticleIndex>(m.first));
      std::sort(out.indices.begin() + static_cast<long>(first), out.indices.end());
      out.offsets[static_cast<std::size_t>(i) + 1] = static_cast<long>(out.indices.size());
    }
  }

 private:
  struct Cloud {
    const double* x = nullptr;
    std::size_t stride = Dim;
    std::size_t n = 0;
    [[nodiscard]] std::size_t kdtree_get_point_count() const { return n; }
    [[nodiscard]] double kdtree_get_pt(std::size_t idx, std::size_t dim) const {
      return x[idx * stride + dim];
    }
    template <class Box>
    bool kdtree_get_bbox(Box&) const { return false; }
  };
  using Tree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, Cloud>,
                                                   Cloud, Dim, std::size_t>;
  Cloud cloud_;
  std::vector<std::pair<std::size_t, double>> matches_;
};

}  // namespace molsph
