// OpenMP helpers whose results do not depend on the thread count, for the element-wise and
// per-particle passes outside the formulations' pair loops (integrator updates, the CFL rule,
// state checks, the neighbour search's binning, the Verlet-list displacement check).
//
// Every helper cuts [0, n) into blocks of a fixed size (kBlock, whatever the thread count) and
// hands whole blocks to the threads (schedule(static)). Each element is therefore computed by
// the same instruction sequence at any thread count - the same vectorised body, the same
// scalar remainder, at the same alignment - so even a compiler that contracts a * b + c into
// an FMA in one and not the other cannot make the bits depend on the number of threads.
// Reductions combine per-block results in block order (min) or are order-free (lowest index).
// Without OpenMP the pragmas are ignored and the same blocks run in order.
#pragma once

#include <algorithm>
#include <utility>
#include <vector>

#ifdef MOLSPH_HAVE_OPENMP
#include <omp.h>
#endif

namespace molsph::parallel {

inline constexpr long kBlock = 1024;

[[nodiscard]] inline long blocks(long n) { return n > 0 ? (n + kBlock - 1) / kBlock : 0; }

[[nodiscard]] inline int max_threads() {
#ifdef MOLSPH_HAVE_OPENMP
  return omp_get_max_threads();
#else
  return 1;
#endif
}

[[nodiscard]] inline int thread_index() {
#ifdef MOLSPH_HAVE_OPENMP
  return omp_get_thread_num();
#else
  return 0;
#endif
}

[[nodiscard]] inline int team_size() {
#ifdef MOLSPH_HAVE_OPENMP
  return omp_get_num_threads();
#else
  return 1;
#endif
}

/// f(begin, end) for the blocks of [lo, hi) (blocks counted from lo). f must not throw.
template <class F>
void for_blocks(long lo, long hi, F&& f) {
  const long nb = blocks(hi - lo);
#pragma omp parallel for schedule(static)
  for (long b = 0; b < nb; ++b) f(lo + b * kBlock, std::min(hi, lo + (b + 1) * kBlock));
}

template <class F>
void for_blocks(long n, F&& f) {
  for_blocks(0, n, std::forward<F>(f));
}

/// The lowest i in [0, n) with pred(i), or -1: what a serial loop breaking at the first hit
/// finds. pred must not throw.
template <class P>
[[nodiscard]] long first_index(long n, P&& pred) {
  const long nb = blocks(n);
  long first = n;
#pragma omp parallel for schedule(static) reduction(min : first)
  for (long b = 0; b < nb; ++b) {
    const long begin = b * kBlock, end = std::min(n, begin + kBlock);
    if (begin >= first) continue;  // this thread already has a hit in an earlier block
    for (long i = begin; i < end; ++i)
      if (pred(i)) {
        first = i;
        break;
      }
  }
  return first < n ? first : -1;
}

/// Per-block results r[b] = f(begin, end), in block order, for a reduction the caller
/// combines serially in that order (so its result is the serial loop's, bit for bit).
template <class T, class F>
[[nodiscard]] std::vector<T> per_block(long n, F&& f) {
  const long nb = blocks(n);
  std::vector<T> r(static_cast<std::size_t>(nb));
#pragma omp parallel for schedule(static)
  for (long b = 0; b < nb; ++b) r[static_cast<std::size_t>(b)] = f(b * kBlock, std::min(n, (b + 1) * kBlock));
  return r;
}

}  // namespace molsph::parallel
