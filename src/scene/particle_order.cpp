#include "molsph/scene/particle_order.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>

#include <fmt/format.h>

#include "molsph/core/error.hpp"

namespace molsph {
namespace {

/// Spreads the low 32 bits of v over the even bits of the result (Morton interleave).
std::uint64_t spread_bits(std::uint64_t v) {
  v &= 0xffffffffULL;
  v = (v | (v << 16)) & 0x0000ffff0000ffffULL;
  v = (v | (v << 8)) & 0x00ff00ff00ff00ffULL;
  v = (v | (v << 4)) & 0x0f0f0f0f0f0f0f0fULL;
  v = (v | (v << 2)) & 0x3333333333333333ULL;
  v = (v | (v << 1)) & 0x5555555555555555ULL;
  return v;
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
  throw InputError(fmt::format("unknown particle order '{}' (choose one of: input, cells, morton, hilbert)", name));
}

void declare_particle_order(ParameterSet& p) {
  p.declare_choice("particle_order", "input", {"input", "cells", "morton", "hilbert"},
                   "numbering of the fluid particles, applied once at set-up: the scene's own, or along the cell "
                   "grid / a Morton / Hilbert curve for memory locality (outputs keep the scene's ids)");
}

std::vector<long> locality_permutation(const Vectors2& x, double cell, ParticleOrder order) {
  const long n = x.cols();
  std::vector<long> perm(static_cast<std::size_t>(n));
  std::iota(perm.begin(), perm.end(), 0L);
  if (order == ParticleOrder::input || n == 0) return perm;
  if (!(cell > 0.0) || !x.allFinite()) throw InputError("particle ordering needs a positive cell size and finite positions");
  const double side = order == ParticleOrder::cells ? 2.0 * cell : cell;
  const double x0 = x.row(0).minCoeff(), y0 = x.row(1).minCoeff();
  // Cell coordinates, capped so that a far-flung particle cannot overflow the 32-bit grid.
  constexpr double kMaxCell = 4.0e9;
  auto coord = [&](double v, double lo) {
    return static_cast<std::uint64_t>(std::min(std::floor((v - lo) / side), kMaxCell));
  };
  std::uint64_t nx = 1, ny = 1;
  for (long i = 0; i < n; ++i) {
    nx = std::max(nx, coord(x(0, i), x0) + 1);
    ny = std::max(ny, coord(x(1, i), y0) + 1);
  }
  std::uint64_t pow2 = 1;
  while (pow2 < std::max(nx, ny)) pow2 *= 2;
  std::vector<std::uint64_t> key(static_cast<std::size_t>(n));
  for (long i = 0; i < n; ++i) {
    const std::uint64_t cx = coord(x(0, i), x0), cy = coord(x(1, i), y0);
    auto& k = key[static_cast<std::size_t>(i)];
    switch (order) {
      case ParticleOrder::cells: k = cy * nx + cx; break;
      case ParticleOrder::morton: k = spread_bits(cx) | (spread_bits(cy) << 1); break;
      case ParticleOrder::hilbert: k = hilbert_index(pow2, cx, cy); break;
      case ParticleOrder::input: break;
    }
  }
  std::stable_sort(perm.begin(), perm.end(),
                   [&](long a, long b) { return key[static_cast<std::size_t>(a)] < key[static_cast<std::size_t>(b)]; });
  return perm;
}

void permute_particles(SceneSetup& s, const std::vector<long>& perm) {
  const long n = s.x.cols();
  if (static_cast<long>(perm.size()) != n || s.v.cols() != n || s.rho.size() != n || s.model->mass.size() != n)
    throw InputError("particle permutation does not match the particle count");
  std::vector<char> seen(static_cast<std::size_t>(n), 0);
  for (long p : perm) {
    if (p < 0 || p >= n || seen[static_cast<std::size_t>(p)]) throw InputError("not a permutation of the particles");
    seen[static_cast<std::size_t>(p)] = 1;
  }
  Vectors2 x(kSceneDim, n), v(kSceneDim, n);
  Eigen::VectorXd rho(n), mass(n);
  for (long k = 0; k < n; ++k) {
    const long p = perm[static_cast<std::size_t>(k)];
    x.col(k) = s.x.col(p);
    v.col(k) = s.v.col(p);
    rho[k] = s.rho[p];
    mass[k] = s.model->mass[p];
  }
  s.x = std::move(x);
  s.v = std::move(v);
  s.rho = std::move(rho);
  s.model->mass = std::move(mass);
}

std::vector<long> order_particles(SceneSetup& s, const ParameterSet& p) {
  const ParticleOrder order = parse_particle_order(p.choice("particle_order"));
  std::vector<long> perm = locality_permutation(s.x, s.model->h, order);
  if (order != ParticleOrder::input) permute_particles(s, perm);
  return perm;
}

}  // namespace molsph
