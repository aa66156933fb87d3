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

  /// v* of eq. (28) for every particle; must run before the pair loop.
  template <class Kernel, class State>
  void prepare(const Kernel& kernel, const Eigen::VectorXd& m, const State& y, const NeighbourList& nl) {
    const long n = std::min(y.particles(), moving_);
    u_.rightCols(y.particles() - n) = y.v.rightCols(y.particles() - n);
#pragma omp parallel for schedule(static)
    for (long i = 0; i < n; ++i) {
      Eigen::Matrix<double, Dim, 1> sum = Eigen::Matrix<double, Dim, 1>::Zero();
      for (long s = nl.begin(i); s < nl.end(i); ++s) {
        const long j = nl.indices[static_cast<std::size_t>(s)];
        const double r = std::sqrt(squared_distance<Dim>(y.x.col(i), y.x.col(j)));
        const double w = m[j] * kernel.value(r) / (0.5 * (y.rho[i] + y.rho[j]));
        sum += w * (y.v.col(j) - y.v.col(i));
      }
      u_.col(i) = y.v.col(i) + eps_ * sum;
    }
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
