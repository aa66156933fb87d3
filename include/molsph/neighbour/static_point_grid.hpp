// A cell grid over a fixed set of points (the boundary particles of eq. 40), built once, queried
// for the points within a fixed radius of an arbitrary position. The fluid-wall pair search uses
// it so that a fluid particle scans only the 3^Dim cells around it - a few boundary particles
// near a wall, none in the bulk - instead of every boundary particle. Queries are const,
// allocation-free and safe to run concurrently (each OpenMP thread queries its own particles).
//
// Memory: the grid spans the bounding box of the walls (for the dam break, the whole tank: 16
// cells a fluid particle at the default geometry), but boundary points lie on lines, so almost
// every cell is empty. Cells are therefore stored as an occupancy bitmap (1 bit a cell) with a
// prefix count per 64-bit word (4 bytes per 64 cells), and cell starts only for occupied cells:
// 0.19 bytes a cell instead of 8.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <utility>
#include <vector>

#include "molsph/core/error.hpp"
#include "molsph/neighbour/neighbour_list.hpp"

namespace molsph {

template <int Dim>
class StaticPointGrid {
 public:
  using Points = Eigen::Matrix<double, Dim, Eigen::Dynamic>;

  StaticPointGrid() = default;

  /// Bins `points` into cells of side >= `radius`. Throws InputError for a non-positive radius
  /// or non-finite points (a scene bug, caught before any step).
  StaticPointGrid(Points points, double radius) : points_(std::move(points)), radius_(radius) {
    if (!(radius > 0.0)) throw InputError("the boundary search radius must be positive");
    const long n = points_.cols();
    if (n == 0) return;
    if (!points_.allFinite()) throw InputError("boundary particles must have finite positions");
    std::array<double, Dim> hi{};
    for (int d = 0; d < Dim; ++d) {
      origin_[d] = points_.row(d).minCoeff();
      hi[d] = points_.row(d).maxCoeff();
    }
    // Boundary particles lie on lines, so most cells of the bounding box are empty; the grid is
    // allowed many more cells than points (256 per point), and coarsened beyond that. A coarser
    // cell only lengthens the scan, never loses a pair (cells stay >= radius).
    double side = radius;
    const double max_cells = 256.0 * static_cast<double>(n) + 4096.0;
    while (true) {
      double count = 1.0;
      for (int d = 0; d < Dim; ++d) count *= std::floor((hi[d] - origin_[d]) / side) + 1.0;
      if (count <= max_cells) break;
      side *= 2.0;
    }
    side_ = side;
    long total = 1;
    for (int d = 0; d < Dim; ++d) {
      cells_[d] = static_cast<long>(std::floor((hi[d] - origin_[d]) / side_)) + 1;
      total *= cells_[d];
    }
    // Occupancy bitmap and its prefix counts: occupied cell c is the rank(c)-th occupied cell.
    std::vector<long> cell_of(static_cast<std::size_t>(n));
    occupied_.assign(static_cast<std::size_t>(total / 64) + 1, 0);
    for (long k = 0; k < n; ++k) {
      std::array<long, Dim> c{};
      for (int d = 0; d < Dim; ++d)
        c[d] = std::clamp(static_cast<long>(std::floor((points_(d, k) - origin_[d]) / side_)), 0L, cells_[d] - 1);
      const long cell = linear(c);
      cell_of[static_cast<std::size_t>(k)] = cell;
      occupied_[static_cast<std::size_t>(cell / 64)] |= std::uint64_t{1} << (cell % 64);
    }
    rank_.resize(occupied_.size());
    std::uint32_t before = 0;
    for (std::size_t w = 0; w < occupied_.size(); ++w) {
      rank_[w] = before;
      before += static_cast<std::uint32_t>(std::popcount(occupied_[w]));
    }
    // Counting sort of the points by occupied cell: start_[r] .. start_[r+1] index order_.
    start_.assign(static_cast<std::size_t>(before) + 1, 0);
    for (long k = 0; k < n; ++k) ++start_[static_cast<std::size_t>(rank(cell_of[static_cast<std::size_t>(k)])) + 1];
    for (std::size_t r = 0; r < before; ++r) start_[r + 1] += start_[r];
    std::vector<long> fill(start_.begin(), start_.end() - 1);
    order_.resize(static_cast<std::size_t>(n));
    for (long k = 0; k < n; ++k)
      order_[static_cast<std::size_t>(fill[static_cast<std::size_t>(rank(cell_of[static_cast<std::size_t>(k)]))]++)] =
          static_cast<ParticleIndex>(k);
  }

  [[nodiscard]] long size() const { return points_.cols(); }
  [[nodiscard]] double radius() const { return radius_; }
  [[nodiscard]] const Points& points() const { return points_; }
  /// Bytes held by the grid's index (bitmap, prefix counts, cell starts, point order).
  [[nodiscard]] std::size_t index_bytes() const {
    return occupied_.capacity() * sizeof(std::uint64_t) + rank_.capacity() * sizeof(std::uint32_t) +
           start_.capacity() * sizeof(long) + order_.capacity() * sizeof(ParticleIndex);
  }

  /// How many points a query at x examines (those in its 3^Dim cells): the cost of the search,
  /// which the tests compare with size().
  template <class P>
  [[nodiscard]] long candidates(const P& x) const {
    long c = 0;
    scan(x, [&](long) { ++c; });
    return c;
  }

  /// Calls f(k, d, r2) for every point k with r2 = |x - p_k|^2 < radius^2, where d = x - p_k,
  /// in ascending cell order (deterministic for a given x).
  template <class P, class F>
  void for_each_within(const P& x, F&& f) const {
    const double r2max = radius_ * radius_;
    scan(x, [&](long j) {
      const Eigen::Matrix<double, Dim, 1> dvec = x - points_.col(j);
      const double r2 = dvec.squaredNorm();
      if (r2 < r2max) f(j, dvec, r2);
    });
  }

 private:
  /// Calls g(k) for every point k in the 3^Dim cells around x.
  template <class P, class G>
  void scan(const P& x, G&& g) const {
    if (points_.cols() == 0) return;
    std::array<long, Dim> lo{}, hi{}, k{};
    for (int d = 0; d < Dim; ++d) {
      // In double first: a far-away (or huge) coordinate must not overflow the integer cast.
      const double c = std::floor((x[d] - origin_[d]) / side_);
      if (!(c >= -1.0 && c <= static_cast<double>(cells_[d]))) return;  // farther than one cell: no point is near
      const long ci = static_cast<long>(c);
      lo[d] = std::max(0L, ci - 1);
      hi[d] = std::min(cells_[d] - 1, ci + 1);
      if (lo[d] > hi[d]) return;
      k[d] = lo[d];
    }
    while (true) {
      const long cell = linear(k);
      const std::uint64_t word = occupied_[static_cast<std::size_t>(cell / 64)];
      if ((word >> (cell % 64)) & 1U) {
        const std::size_t r = rank(cell);
        for (long s = start_[r]; s < start_[r + 1]; ++s) g(static_cast<long>(order_[static_cast<std::size_t>(s)]));
      }
      int d = 0;
      for (; d < Dim; ++d) {
        if (++k[d] <= hi[d]) break;
        k[d] = lo[d];
      }
      if (d == Dim) break;
    }
  }

  /// Index of occupied cell `cell` among the occupied cells (cell must be occupied).
  [[nodiscard]] std::size_t rank(long cell) const {
    const auto w = static_cast<std::size_t>(cell / 64);
    const std::uint64_t below = occupied_[w] & ((std::uint64_t{1} << (cell % 64)) - 1);
    return rank_[w] + static_cast<std::size_t>(std::popcount(below));
  }

  [[nodiscard]] long linear(const std::array<long, Dim>& c) const {
    long idx = 0;
    for (int d = Dim - 1; d >= 0; --d) idx = idx * cells_[d] + c[d];
    return idx;
  }

  Points points_;
  double radius_ = 0.0;
  double side_ = 1.0;
  std::array<double, Dim> origin_{};
  std::array<long, Dim> cells_{};
  std::vector<std::uint64_t> occupied_;  // bit c % 64 of word c / 64: cell c holds a point
  std::vector<std::uint32_t> rank_;      // occupied cells before word w
  std::vector<long> start_;              // per occupied cell, into order_; size occupied + 1
  std::vector<ParticleIndex> order_;
};

}  // namespace molsph
