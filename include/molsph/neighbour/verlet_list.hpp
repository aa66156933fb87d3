// Neighbour-list reuse with a skin (a Verlet list). The list is built with radius R + skin and
// kept until some particle has moved more than skin/2 from where it was at the build; until
// then every pair closer than R is guaranteed to be in it. Pairs in the list but beyond R meet
// a kernel that is exactly zero there, so the sums - and, the list being in ascending order like
// a fresh search, their bits - are those of a fresh search with radius R.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <utility>

#include "molsph/core/parallel.hpp"
#include "molsph/neighbour/neighbour_list.hpp"

namespace molsph {

template <int Dim>
class VerletList {
 public:
  VerletList(std::unique_ptr<NeighbourSearch<Dim>> search, double radius, double skin)
      : search_(std::move(search)), radius_(radius), skin_(skin) {}

  /// The list valid for positions x; rebuilds only when x has moved too far from the last build.
  const NeighbourList& update(const PositionsRef<Dim>& x) {
    if (!valid_for(x)) {
      search_->build(x, radius_ + skin_, list_);
      list_.generation = next_neighbour_list_generation();
      built_at_.resize(Dim, x.cols());
      parallel::for_blocks(x.cols(), [&](long begin, long end) {
        built_at_.middleCols(begin, end - begin) = x.middleCols(begin, end - begin);
      });
      ++builds_;
    }
    return list_;
  }

  [[nodiscard]] long builds() const { return builds_; }
  /// Continues the count of a run resumed from a checkpoint (the summary's neighbour_builds).
  void restore_builds(long count) { builds_ = count; }
  /// The positions of the last build (Dim x n; empty before the first), for a checkpoint.
  [[nodiscard]] const Eigen::Matrix<double, Dim, Eigen::Dynamic>& reference_positions() const { return built_at_; }
  /// A resumed run continues as the uninterrupted one would: the list is built at the
  /// checkpoint's reference positions (the same list, the search being a function of them) and
  /// kept or rebuilt by the same test from then on, so neighbour_builds - and whatever is
  /// scheduled on it (resort_every) - counts as without the interruption. Not counted as a build.
  void restore(long builds, const Eigen::Matrix<double, Dim, Eigen::Dynamic>& reference) {
    builds_ = builds;
    built_at_ = reference;
    if (reference.cols() > 0) {
      search_->build(built_at_, radius_ + skin_, list_);
      list_.generation = next_neighbour_list_generation();
    }
  }
  /// The list as last built (radius + skin), for inspection (memory accounting in the benchmark).
  [[nodiscard]] const NeighbourList& list() const { return list_; }
  [[nodiscard]] double radius() const { return radius_; }
  [[nodiscard]] double skin() const { return skin_; }
  [[nodiscard]] const NeighbourSearch<Dim>& search() const { return *search_; }
  void invalidate() { built_at_.resize(Dim, 0); }  // the next update() rebuilds

 private:
  [[nodiscard]] bool valid_for(const PositionsRef<Dim>& x) const {
    if (built_at_.cols() != x.cols() || skin_ <= 0.0) return false;
    const double limit2 = 0.25 * skin_ * skin_;
    return parallel::first_index(x.cols(), [&](long i) {
             return !((x.col(i) - built_at_.col(i)).squaredNorm() <= limit2);  // NaN too
           }) < 0;
  }

  std::unique_ptr<NeighbourSearch<Dim>> search_;
  double radius_, skin_;
  NeighbourList list_;
  Eigen::Matrix<double, Dim, Eigen::Dynamic> built_at_;
  long builds_ = 0;
};

}  // namespace molsph
