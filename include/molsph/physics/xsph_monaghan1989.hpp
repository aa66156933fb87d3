// XSPH (Monaghan 1989, "On the problem of penetration in particle methods", J. Comput. Phys.
// 82:1-15), the paper's eq. (28)-(29): particles move with a transport velocity smoothed over
// their neighbours,
//
//   dx_i/dt = v*_i = v_i + eps sum_j m_j (v_j - v_i) / rho_ij W_ij,   rho_ij = (rho_i + rho_j)/2  (28)
//
// and the continuity equation uses v* (eq. 29). Eq. (28) prints v_ij = v_i - v_j, which would
// push a particle's velocity away from its neighbours' mean; Monaghan's XSPH smooths with
// v_j - v_i (paper/equations.md). The sum is symmetric in i, j up to m_j, so it conserves
// linear momentum for equal masses; it keeps particles of different velocity from
// interpenetrating.
//
// A part of a formulation: XsphMonaghan1989 or NoXsph as a template argument. prepare() fills
// v* for every particle (the pair loop reads it for both particles of a pair); velocity() is v*
// or, with NoXsph, the velocity block itself (no copy, nothing evaluated).
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>

#include "molsph/core/parameter_set.hpp"
#include "molsph/core/state_layout.hpp"
#include "molsph/neighbour/neighbour_list.hpp"
#include "molsph/neighbour/neighbour_tiles.hpp"

namespace molsph {

/// eps of eq. (28), the paper's 0.5 (sec. 5.1).
struct XsphParameters {
  double epsilon = 0.5;

  /// eps = 0 removes the smoothing: particles move with v.
  [[nodiscard]] bool enabled() const { return epsilon != 0.0; }
  void declare(ParameterSet& p) const {
    p.declare_real("xsph_epsilon", epsilon, 0.0, 1.0, "XSPH smoothing epsilon, eq. 28 (0: off)");
  }
  [[nodiscard]] static XsphParameters read(const ParameterSet& p) { return {p.real("xsph_epsilon")}; }
};

template <int Dim>
class XsphMonaghan1989 {
 public:
  static constexpr bool enabled = true;
  using Velocities = Eigen::Matrix<double, Dim, Eigen::Dynamic>;

  /// Particles from `moving` on are fixed wall particles (SphModel::moving): they keep u = v = 0,
  /// the walls' velocity, in the continuity sums.
  XsphMonaghan1989(const XsphParameters& p, long particles, long moving)
      : eps_(p.epsilon), moving_(moving), u_(Dim, particles) {}

  /// v* of eq. (28) for every particle, from the formulation's tiling of its neighbour lists
  /// (neighbour_tiles.hpp); must run before the pair loop.
  template <class Kernel, class State>
  void prepare(const Kernel& kernel, const Eigen::VectorXd& m, const State& y, const TiledNeighbourList<kPairLanes>& tiles) {
    const long n = std::min(y.particles(), moving_);
    u_.rightCols(y.particles() - n) = y.v.rightCols(y.particles() - n);
    // The particles of a block in SIMD lanes (neighbour/neighbour_tiles.hpp): each lane sums
    // its neighbours in the list's order; the padding (the self pair, v_j - v_i = 0) adds zeros.
    constexpr int L = kPairLanes;
    const double* const x_all = y.x.data();
    const double* const v_all = y.v.data();
    const double* const rho_all = y.rho.data();
    const double* const m_all = m.data();
    tiles.for_each(n, [&](const NeighbourTile<L>& t) {
      // Local copies: the vectoriser does not analyse loads through the closure's references.
      const double* __restrict const x = x_all;
      const double* __restrict const v = v_all;
      const double* __restrict const rho = rho_all;
      const double* __restrict const mass = m_all;
      // Lane-major registers; the loop over the lanes is the vector loop, one neighbour a pass.
      double xi[Dim][L], vi[Dim][L], rhoi[L], sums[Dim][L];
      load_lanes<Dim>(t, x, xi);
      load_lanes<Dim>(t, v, vi);
#pragma omp simd
      for (int l = 0; l < L; ++l) {
#pragma GCC unroll 3
        for (int k = 0; k < Dim; ++k) sums[k][l] = 0.0;
        rhoi[l] = rho[t.i[l]];
      }
      for (int s = 0; s < t.width; ++s) {
        const ParticleIndex* const js = t.j + s * L;
#pragma omp simd
        for (int l = 0; l < L; ++l) {
          const long j = js[l];
          double r2 = 0.0;
#pragma GCC unroll 3
          for (int k = 0; k < Dim; ++k) {
            const double d = xi[k][l] - x[Dim * j + k];
            r2 += d * d;
          }
          const double w = mass[j] * kernel.value(std::sqrt(r2)) / (0.5 * (rhoi[l] + rho[j]));
#pragma GCC unroll 3
          for (int k = 0; k < Dim; ++k) sums[k][l] += w * (v[Dim * j + k] - vi[k][l]);
        }
      }
      for (int l = 0; l < t.lanes; ++l)
        for (int k = 0; k < Dim; ++k) u_(k, t.first + l) = v[Dim * (t.first + l) + k] + eps_ * sums[k][l];
    });
  }

  /// The transport velocity of the last prepare().
  template <class State>
  [[nodiscard]] Eigen::Ref<const Velocities> velocity(const State& /*y*/) const {
    return u_;
  }

 private:
  double eps_;
  long moving_;
  Velocities u_;
};

/// The stand-in when eps = 0: the particles move with v.
template <int Dim>
struct NoXsph {
  static constexpr bool enabled = false;
  using Velocities = Eigen::Matrix<double, Dim, Eigen::Dynamic>;

  NoXsph(const XsphParameters& /*p*/, long /*particles*/, long /*moving*/) {}
  template <class State>
  [[nodiscard]] Eigen::Ref<const Velocities> velocity(const State& y) const {
    return y.v;
  }
};

/// Calls f with a pointer tag (nullptr) of the part the parameters switch on.
template <int Dim, class F>
auto with_xsph(const XsphParameters& p, F&& f) {
  if (p.enabled()) return f(static_cast<XsphMonaghan1989<Dim>*>(nullptr));
  return f(static_cast<NoXsph<Dim>*>(nullptr));
}

}  // namespace molsph
