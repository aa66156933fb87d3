// Uniform cell-list (linked-cell) search: particles are binned into cubic cells of side >= the
// search radius by a counting sort, and each particle scans the 3^Dim cells around its own.
// O(n) per build and allocation-free once its buffers have grown to the problem size. The
// per-particle gather runs in parallel and gives the same lists, in the same order, at any
// thread count.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <new>
#include <vector>

#include "molsph/core/error.hpp"
#include "molsph/core/parallel.hpp"
#include "molsph/neighbour/neighbour_list.hpp"

namespace molsph {

template <int Dim>
class CellListSearch final : public NeighbourSearch<Dim> {
 public:
  [[nodiscard]] const char* name() const override { return "cell-list"; }

  void build(const PositionsRef<Dim>& x, double radius, NeighbourList& out) override {
    const long n = x.cols();
    out.radius = radius;
    out.offsets.assign(static_cast<std::size_t>(n) + 1, 0);
    out.indices.clear();
    out.generation = 0;  // a new content; VerletList stamps it
    if (n == 0) return;
    bin(x, radius);

    // In parallel: thread t gathers the lists of its contiguous range of particles, in order,
    // into its own buffer (thread 0 straight into out.indices), with offsets relative to that
    // buffer; the buffers are then concatenated in thread order and the offsets shifted. Each
    // particle's list is a fixed function of the positions, so the result is the serial
    // build's, element for element, whatever the thread count.
    const auto threads = static_cast<std::size_t>(parallel::max_threads());
    if (buffers_.size() < threads) buffers_.resize(threads);
    if (bases_.size() < threads + 1) bases_.resize(threads + 1);
    // The buffers grow inside the parallel region; no exception may leave it (that would be
    // std::terminate), so a failed allocation is flagged, every thread still meets every
    // barrier, and std::bad_alloc is thrown after the region (the run ends with status error).
    bool failed = false;
#pragma omp parallel
    {
      const auto t = static_cast<std::size_t>(parallel::thread_index());
      const auto team = static_cast<std::size_t>(parallel::team_size());
      const long first = static_cast<long>(static_cast<std::size_t>(n) * t / team);
      const long last = static_cast<long>(static_cast<std::size_t>(n) * (t + 1) / team);
      std::vector<ParticleIndex>& buffer = t == 0 ? out.indices : buffers_[t];
      const std::size_t reserve = static_cast<std::size_t>(last - first) * 16;
      std::size_t used = 0;  // entries of the buffer in use; the vector is kept larger
      try {
        if (buffer.size() < reserve) buffer.resize(reserve);
        for (long i = first; i < last; ++i) {
          gather(x, i, buffer, used);
          out.offsets[static_cast<std::size_t>(i) + 1] = static_cast<long>(used);
        }
      } catch (const std::bad_alloc&) {
#pragma omp atomic write
        failed = true;
      }
      bases_[t + 1] = static_cast<long>(used);
#pragma omp barrier
#pragma omp single
      {
        for (std::size_t k = 0; k < team; ++k) bases_[k + 1] += bases_[k];
        try {
          if (!failed) out.indices.resize(static_cast<std::size_t>(bases_[team]));  // keeps thread 0's part
        } catch (const std::bad_alloc&) {
          failed = true;
        }
      }  // implicit barrier
      bool skip = false;
#pragma omp atomic read
      skip = failed;
      if (t > 0 && !skip) {
        const long base = bases_[t];
        for (long i = first; i < last; ++i) out.offsets[static_cast<std::size_t>(i) + 1] += base;
        std::copy(buffer.begin(), buffer.begin() + static_cast<long>(used), out.indices.begin() + base);
      }
    }
    if (failed) throw std::bad_alloc();
    // out.indices was shrunk to size: shrinking keeps the capacity for the next build
  }

 private:
  /// Appends particle i's list (ascending j) at buffer[used..), growing the buffer as needed.
  void gather(const PositionsRef<Dim>& x, long i, std::vector<ParticleIndex>& buffer, std::size_t& used) const {
    const double r2 = radius2_;
    std::array<long, Dim> c{};
    std::array<double, Dim> xi{};
    for (int d = 0; d < Dim; ++d) xi[d] = x(d, i);
    cell_coordinates(xi, c);
    const std::size_t first = used;
    // The cells (c0 - 1 .. c0 + 1, c1, ...) are adjacent in the linear cell index, so each
    // row of the 3^Dim block is one contiguous run of the cell-sorted arrays.
    const long lo0 = std::max(0L, c[0] - 1), hi0 = std::min(cells_[0] - 1, c[0] + 1);
    std::array<long, Dim> k{};
    std::array<long, Dim> lo{}, hi{};
    for (int d = 1; d < Dim; ++d) {
      lo[d] = std::max(0L, c[d] - 1);
      hi[d] = std::min(cells_[d] - 1, c[d] + 1);
      k[d] = lo[d];
    }
    while (true) {
      k[0] = lo0;
      const long row = linear(k);
      const long begin = cell_start_[static_cast<std::size_t>(row)];
      const long end = cell_start_[static_cast<std::size_t>(row + (hi0 - lo0)) + 1];
      if (used + static_cast<std::size_t>(end - begin) > buffer.size())
        buffer.resize(2 * (used + static_cast<std::size_t>(end - begin)));
      ParticleIndex* dst = buffer.data();
      for (long s = begin; s < end; ++s) {
        const double* xj = &sorted_x_[static_cast<std::size_t>(s) * Dim];
        double d2 = 0.0;
        for (int d = 0; d < Dim; ++d) {
          const double dd = xi[d] - xj[d];
          d2 += dd * dd;
        }
        // Branch-free append: the test is unpredictable (about a third of candidates pass).
        dst[used] = sorted_[static_cast<std::size_t>(s)];
        used += d2 < r2 ? 1 : 0;
      }
      int d = 1;
      for (; d < Dim; ++d) {
        if (++k[d] <= hi[d]) break;
        k[d] = lo[d];
      }
      if (d >= Dim) break;
    }
    // Ascending j: candidates arrive ascending within each cell run, so insertion sort of
    // these few dozen entries is cheap.
    ParticleIndex* a = buffer.data();
    for (std::size_t p = first + 1; p < used; ++p) {
      const ParticleIndex v = a[p];
      std::size_t q = p;
      while (q > first && a[q - 1] > v) {
        a[q] = a[q - 1];
        --q;
      }
      a[q] = v;
    }
  }
  void cell_coordinates(const std::array<double, Dim>& p, std::array<long, Dim>& c) const {
    for (int d = 0; d < Dim; ++d) {
      const long k = static_cast<long>((p[d] - origin_[d]) * inv_cell_);
      c[d] = std::clamp(k, 0L, cells_[d] - 1);
    }
  }
  [[nodiscard]] long linear(const std::array<long, Dim>& c) const {
    long idx = 0;
    for (int d = Dim - 1; d >= 0; --d) idx = idx * cells_[d] + c[d];
    return idx;
  }

  void bin(const PositionsRef<Dim>& x, double radius) {
    const long n = x.cols();
    radius2_ = radius * radius;
    // Bounding box: per-block extremes combined in block order (exact for finite positions;
    // any non-finite coordinate is reported).
    struct Box {
      std::array<double, Dim> lo, hi;
      bool finite;
    };
    const auto boxes = parallel::per_block<Box>(n, [&](long begin, long end) {
      Box b{};
      b.finite = true;
      for (int d = 0; d < Dim; ++d) b.lo[d] = b.hi[d] = x(d, begin);
      for (long i = begin; i < end; ++i)
        for (int d = 0; d < Dim; ++d) {
          const double v = x(d, i);
          b.finite = b.finite && std::isfinite(v);
          b.lo[d] = std::min(b.lo[d], v);
          b.hi[d] = std::max(b.hi[d], v);
        }
      return b;
    });
    std::array<double, Dim> hi{};
    origin_ = boxes.front().lo;
    hi = boxes.front().hi;
    for (const Box& b : boxes) {
      if (!b.finite) throw UnstableError("non-finite particle position in the neighbour search");
      for (int d = 0; d < Dim; ++d) {
        origin_[d] = std::min(origin_[d], b.lo[d]);
        hi[d] = std::max(hi[d], b.hi[d]);
      }
    }
    // Cells no smaller than the radius; grown if the box is so large (a particle far away)
    // that a fine grid would need more cells than a few per particle.
    double side = radius;
    const double max_cells = 4.0 * static_cast<double>(n) + 64.0;
    while (true) {
      double count = 1.0;
      for (int d = 0; d < Dim; ++d) count *= std::floor((hi[d] - origin_[d]) / side) + 1.0;
      if (count <= max_cells) break;
      side *= 2.0;
    }
    inv_cell_ = 1.0 / side;
    long total = 1;
    for (int d = 0; d < Dim; ++d) {
      cells_[d] = static_cast<long>(std::floor((hi[d] - origin_[d]) * inv_cell_)) + 1;
      total *= cells_[d];
    }
    cell_start_.assign(static_cast<std::size_t>(total) + 1, 0);
    cell_of_.resize(static_cast<std::size_t>(n));
    sorted_.resize(static_cast<std::size_t>(n));
    sorted_x_.resize(static_cast<std::size_t>(n) * Dim);
    // A stable counting sort (particles in index order within a cell), in parallel: thread t
    // counts its contiguous range of particles per cell; a particle's slot is then its cell's
    // start plus the number of lower-numbered particles in that cell - the serial sort's slot,
    // whatever the thread count.
    const auto threads = static_cast<std::size_t>(parallel::max_threads());
    if (fills_.size() < threads) fills_.resize(threads);
    // Grown here, outside the parallel region: an allocation failure must not throw inside it.
    for (auto& f : fills_)
      if (f.size() < static_cast<std::size_t>(total)) f.resize(static_cast<std::size_t>(total));
#pragma omp parallel
    {
      const auto t = static_cast<std::size_t>(parallel::thread_index());
      const auto team = static_cast<std::size_t>(parallel::team_size());
      const long first = static_cast<long>(static_cast<std::size_t>(n) * t / team);
      const long last = static_cast<long>(static_cast<std::size_t>(n) * (t + 1) / team);
      std::vector<long>& fill = fills_[t];
      std::fill(fill.begin(), fill.begin() + total, 0L);
      std::array<long, Dim> c{};
      std::array<double, Dim> p{};
      for (long i = first; i < last; ++i) {
        for (int d = 0; d < Dim; ++d) p[d] = x(d, i);
        cell_coordinates(p, c);
        const long cell = linear(c);
        cell_of_[static_cast<std::size_t>(i)] = cell;
        ++fill[static_cast<std::size_t>(cell)];
      }
#pragma omp barrier
#pragma omp for schedule(static)
      for (long k = 0; k < total; ++k) {
        long sum = 0;
        for (std::size_t u = 0; u < team; ++u) sum += fills_[u][static_cast<std::size_t>(k)];
        cell_start_[static_cast<std::size_t>(k) + 1] = sum;
      }
#pragma omp single
      for (long k = 0; k < total; ++k) cell_start_[k + 1] += cell_start_[k];
#pragma omp for schedule(static)
      for (long k = 0; k < total; ++k) {
        long run = cell_start_[static_cast<std::size_t>(k)];
        for (std::size_t u = 0; u < team; ++u) {
          const long count = fills_[u][static_cast<std::size_t>(k)];
          fills_[u][static_cast<std::size_t>(k)] = run;
          run += count;
        }
      }
      for (long i = first; i < last; ++i) {
        const auto slot = static_cast<std::size_t>(fill[static_cast<std::size_t>(cell_of_[static_cast<std::size_t>(i)])]++);
        sorted_[slot] = static_cast<ParticleIndex>(i);
        for (int d = 0; d < Dim; ++d) sorted_x_[slot * Dim + d] = x(d, i);  // contiguous copy in cell order
      }
    }
  }

  std::array<double, Dim> origin_{};
  std::array<long, Dim> cells_{};
  double inv_cell_ = 1.0;
  double radius2_ = 0.0;
  std::vector<long> cell_start_, cell_of_;
  std::vector<std::vector<long>> fills_;  // per thread: its counts per cell, then its next slots
  std::vector<ParticleIndex> sorted_;
  std::vector<double> sorted_x_;
  std::vector<std::vector<ParticleIndex>> buffers_;  // per thread > 0: its part of the lists
  std::vector<long> bases_;                          // per thread: where its part starts
};

}  // namespace molsph
