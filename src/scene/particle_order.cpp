#include "molsph/scene/particle_order.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <random>

#include <fmt/format.h>

#include "molsph/core/error.hpp"

namespace molsph {
namespace {

/// Spreads the low 32 bits of v over the even bits of the result (2-D Morton interleave).
std::uint64_t spread_bits(std::uint64_t v) {
  v &= 0xffffffffULL;
  v = (v | (v << 16)) & 0x0000ffff0000ffffULL;
  v = (v | (v << 8)) & 0x00ff00ff00ff00ffULL;
  v = (v | (v << 4)) & 0x0f0f0f0f0f0f0f0fULL;
  v = (v | (v << 2)) & 0x3333333333333333ULL;
  v = (v | (v << 1)) & 0x5555555555555555ULL;
  return v;
}

/// Spreads the low 21 bits of v over every third bit of the result (3-D Morton interleave).
std::uint64_t spread_bits_3(std::uint64_t v) {
  v &= 0x1fffffULL;
  v = (v | (v << 32)) & 0x1f00000000ffffULL;
  v = (v | (v << 16)) & 0x1f0000ff0000ffULL;
  v = (v | (v << 8)) & 0x100f00f00f00f00fULL;
  v = (v | (v << 4)) & 0x10c30c30c30c30c3ULL;
  v = (v | (v << 2)) & 0x1249249249249249ULL;
  return v;
}

/// Distance along the Hilbert curve filling a side^3 grid (side = 2^bits) of cell c, after
/// Skilling (2004, "Programming the Hilbert curve", AIP Conf. Proc. 707, 381): the cell's axes
/// are turned into the curve's "transposed" index by undoing the curve's rotations and
/// reflections level by level and Gray-encoding, then the transposed bits are interleaved
/// (most significant level first).
std::uint64_t hilbert_index_3(int bits, std::array<std::uint64_t, 3> c) {
  const std::uint64_t top = std::uint64_t{1} << (bits - 1);
  for (std::uint64_t q = top; q > 1; q >>= 1) {
    const std::uint64_t low = q - 1;
    for (int i = 0; i < 3; ++i) {
      if (c[i] & q) {
        c[0] ^= low;  // reflect the low bits of the first axis
      } else {
        const std::uint64_t swap = (c[0] ^ c[i]) & low;  // exchange the low bits of axes 0 and i
        c[0] ^= swap;
        c[i] ^= swap;
      }
    }
  }
  for (int i = 1; i < 3; ++i) c[i] ^= c[i - 1];
  std::uint64_t flip = 0;
  for (std::uint64_t q = top; q > 1; q >>= 1)
    if (c[2] & q) flip ^= q - 1;
  for (auto& a : c) a ^= flip;
  std::uint64_t d = 0;
  for (int b = bits - 1; b >= 0; --b)
    for (int i = 0; i < 3; ++i) d = (d << 1) | ((c[i] >> b) & 1U);
  return d;
}

/// Distance along the Hilbert curve filling a side x side grid (side a power of two) of cell
/// (x, y): the classic iterative conversion (rotate the quadrant, accumulate its offset).
std::uint64_t hilbert_index(std::uint64_t side, std::uint64_t x, std::uint64_t y) {
  std::uint64_t d = 0;
  for (std::uint64_t s = side / 2; s > 0; s /= 2) {
    const std::uint64_t rx = (x & s) > 0 ? 1 : 0;
    const std::uint64_t ry = (y & s) > 0 ? 1 : 0;
    d += s * s * ((3 * rx) ^ ry);
    if (ry == 0) {
      if (rx == 1) {
        x = side - 1 - x;
        y = side - 1 - y;
      }
      std::swap(x, y);
    }
  }
  return d;
}

}  // namespace

ParticleOrder parse_particle_order(const std::string& name) {
  if (name == "input") return ParticleOrder::input;
  if (name == "cells") return ParticleOrder::cells;
  if (name == "morton") return ParticleOrder::morton;
  if (name == "hilbert") return ParticleOrder::hilbert;
  if (name == "shuffled") return ParticleOrder::shuffled;
  throw InputError(
      fmt::format("unknown particle order '{}' (choose one of: input, cells, morton, hilbert, shuffled)", name));
}

void declare_particle_order(ParameterSet& p) {
  p.declare_choice("particle_order", "input", {"input", "cells", "morton", "hilbert", "shuffled"},
                   "numbering of the fluid particles, applied once at set-up: the scene's own, or along the cell "
                   "grid / a Morton / Hilbert curve for memory locality, or shuffled (a fixed-seed random "
                   "permutation: the worst case for locality, for benchmarks); outputs keep the scene's ids");
  p.declare_integer("resort_every", 0, 0, 1'000'000'000,
                    "re-number the fluid along resort_order at the first output after every K neighbour-list "
                    "builds (restores locality the flow has mixed; results change by round-off only); 0: never");
  p.declare_choice("resort_order", "morton", {"cells", "morton", "hilbert"},
                   "the order resort_every re-numbers along");
}

template <int Dim>
std::vector<long> locality_permutation(const Points<Dim>& x, double cell, ParticleOrder order) {
  const long n = x.cols();
  std::vector<long> perm(static_cast<std::size_t>(n));
  std::iota(perm.begin(), perm.end(), 0L);
  if (order == ParticleOrder::input || n == 0) return perm;
  if (order == ParticleOrder::shuffled) {
    // Fisher-Yates with the standard's mt19937_64 (its sequence is fixed by the standard, where
    // std::shuffle's use of it is the library's): the same permutation on every platform.
    std::mt19937_64 rng(20260917ULL);
    for (long i = n - 1; i > 0; --i)
      std::swap(perm[static_cast<std::size_t>(i)], perm[static_cast<std::size_t>(rng() % static_cast<std::uint64_t>(i + 1))]);
    return perm;
  }
  if (!(cell > 0.0) || !x.allFinite()) throw InputError("particle ordering needs a positive cell size and finite positions");
  const double side = order == ParticleOrder::cells ? 2.0 * cell : cell;
  const Eigen::Matrix<double, Dim, 1> lo = x.rowwise().minCoeff();
  // Cell coordinates, capped so that a far-flung particle cannot overflow the grid of the
  // 64-bit keys: 32 bits an axis in 2-D, 21 in 3-D.
  constexpr double kMaxCell = Dim == 2 ? 4.0e9 : 2.0e6;
  auto coord = [&](long i, int d) {
    return static_cast<std::uint64_t>(std::min(std::floor((x(d, i) - lo[d]) / side), kMaxCell));
  };
  std::array<std::uint64_t, Dim> cells;
  cells.fill(1);
  for (long i = 0; i < n; ++i)
    for (int d = 0; d < Dim; ++d) cells[d] = std::max(cells[d], coord(i, d) + 1);
  [[maybe_unused]] std::uint64_t pow2 = 1;  // the 2-D Hilbert grid's side; the 3-D curve has `bits` levels
  [[maybe_unused]] int bits = 1;
  while (pow2 < *std::max_element(cells.begin(), cells.end())) pow2 *= 2, ++bits;
  std::vector<std::uint64_t> key(static_cast<std::size_t>(n));
  for (long i = 0; i < n; ++i) {
    std::array<std::uint64_t, Dim> c;
    for (int d = 0; d < Dim; ++d) c[d] = coord(i, d);
    auto& k = key[static_cast<std::size_t>(i)];
    if constexpr (Dim == 2) {
      switch (order) {
        case ParticleOrder::cells: k = c[1] * cells[0] + c[0]; break;
        case ParticleOrder::morton: k = spread_bits(c[0]) | (spread_bits(c[1]) << 1); break;
        case ParticleOrder::hilbert: k = hilbert_index(pow2, c[0], c[1]); break;
        case ParticleOrder::input:
        case ParticleOrder::shuffled: break;
      }
    } else {
      switch (order) {
        case ParticleOrder::cells: k = (c[2] * cells[1] + c[1]) * cells[0] + c[0]; break;
        case ParticleOrder::morton: k = spread_bits_3(c[0]) | (spread_bits_3(c[1]) << 1) | (spread_bits_3(c[2]) << 2); break;
        case ParticleOrder::hilbert: k = hilbert_index_3(bits, c); break;
        case ParticleOrder::input:
        case ParticleOrder::shuffled: break;
      }
    }
  }
  std::stable_sort(perm.begin(), perm.end(),
                   [&](long a, long b) { return key[static_cast<std::size_t>(a)] < key[static_cast<std::size_t>(b)]; });
  return perm;
}

void permute_values(const std::vector<long>& perm, int per_particle, double* data) {
  const auto n = perm.size(), w = static_cast<std::size_t>(per_particle);
  const std::vector<double> old(data, data + n * w);
  for (std::size_t k = 0; k < n; ++k)
    for (std::size_t c = 0; c < w; ++c) data[k * w + c] = old[static_cast<std::size_t>(perm[k]) * w + c];
}

template <int Dim>
void permute_state(const StateLayout<Dim>& layout, const std::vector<long>& perm, double* y) {
  if (static_cast<long>(perm.size()) != layout.particles)
    throw InputError("particle permutation does not match the particle count");
  // The three blocks, each particle-major (core/state_layout.hpp).
  permute_values(perm, Dim, y + layout.offset(StateBlock::velocity));
  permute_values(perm, Dim, y + layout.offset(StateBlock::position));
  permute_values(perm, 1, y + layout.offset(StateBlock::density));
}

template <int Dim>
void permute_masses(SphModel<Dim>& model, const std::vector<long>& perm) {
  permute_values(perm, 1, model.mass.data());
}

template <int Dim>
void permute_particles(SceneSetup<Dim>& s, const std::vector<long>& perm) {
  const long n = s.x.cols();
  if (static_cast<long>(perm.size()) != n || s.v.cols() != n || s.rho.size() != n || s.model->mass.size() != n)
    throw InputError("particle permutation does not match the particle count");
  std::vector<char> seen(static_cast<std::size_t>(n), 0);
  for (long p : perm) {
    if (p < 0 || p >= n || seen[static_cast<std::size_t>(p)]) throw InputError("not a permutation of the particles");
    seen[static_cast<std::size_t>(p)] = 1;
  }
  permute_values(perm, Dim, s.x.data());  // Dim x n column-major: particle-major
  permute_values(perm, Dim, s.v.data());
  permute_values(perm, 1, s.rho.data());
  permute_masses(*s.model, perm);
}

std::vector<long> permuted_ids(const std::vector<long>& ids, const std::vector<long>& perm) {
  std::vector<long> out(perm.size());
  for (std::size_t k = 0; k < perm.size(); ++k) out[k] = ids[static_cast<std::size_t>(perm[k])];
  return out;
}

std::vector<long> permutation_between(const std::vector<long>& from, const std::vector<long>& to) {
  const auto n = from.size();
  if (to.size() != n) throw InputError(fmt::format("{} particle ids where {} were expected", to.size(), n));
  std::vector<long> where(n, -1);
  for (std::size_t k = 0; k < n; ++k) {
    const long id = from[k];
    if (id < 0 || static_cast<std::size_t>(id) >= n) throw InputError(fmt::format("particle id {} out of range", id));
    where[static_cast<std::size_t>(id)] = static_cast<long>(k);
  }
  std::vector<long> perm(n);
  std::vector<char> seen(n, 0);
  for (std::size_t k = 0; k < n; ++k) {
    const long id = to[k];
    if (id < 0 || static_cast<std::size_t>(id) >= n || seen[static_cast<std::size_t>(id)])
      throw InputError(fmt::format("the particle ids are not a permutation (id {} at slot {})", id, k));
    seen[static_cast<std::size_t>(id)] = 1;
    perm[k] = where[static_cast<std::size_t>(id)];
  }
  return perm;
}

template <int Dim>
std::vector<long> order_particles(SceneSetup<Dim>& s, const ParameterSet& p) {
  const ParticleOrder order = parse_particle_order(p.choice("particle_order"));
  std::vector<long> perm = locality_permutation<Dim>(s.x, s.model->h, order);
  if (order != ParticleOrder::input) permute_particles(s, perm);
  return perm;
}

template std::vector<long> locality_permutation<2>(const Points<2>&, double, ParticleOrder);
template std::vector<long> locality_permutation<3>(const Points<3>&, double, ParticleOrder);
template void permute_particles<2>(SceneSetup<2>&, const std::vector<long>&);
template void permute_particles<3>(SceneSetup<3>&, const std::vector<long>&);
template void permute_state<2>(const StateLayout<2>&, const std::vector<long>&, double*);
template void permute_state<3>(const StateLayout<3>&, const std::vector<long>&, double*);
template void permute_masses<2>(SphModel<2>&, const std::vector<long>&);
template void permute_masses<3>(SphModel<3>&, const std::vector<long>&);
template std::vector<long> order_particles<2>(SceneSetup<2>&, const ParameterSet&);
template std::vector<long> order_particles<3>(SceneSetup<3>&, const ParameterSet&);

}  // namespace molsph
