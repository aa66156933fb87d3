// The one owner of the state layout. A particle system's state a = (v, x, rho) of eq. (1) is a
// single contiguous array (a SUNDIALS N_Vector's data) split into three blocks:
//
//   [ v_0 .. v_{n-1} | x_0 .. x_{n-1} | rho_0 .. rho_{n-1} ]
//     Dim*n doubles    Dim*n doubles    n doubles
//
// Velocity and position are stored particle-major (v_i is Dim consecutive doubles), so the views
// are Dim x n column-major Eigen maps and column i is particle i. Nobody else does index
// arithmetic on the state: formulations, integrators and diagnostics go through these views,
// which alias the vector's memory (no copy is ever made).
#pragma once

#include <Eigen/Core>
#include <cstddef>

#include "molsph/core/kinematic_layout.hpp"

namespace molsph {

enum class StateBlock { velocity, position, density };

template <int Dim>
struct StateLayout {
  static_assert(Dim == 2 || Dim == 3, "molsph supports 2-D and 3-D particle systems");
  static constexpr int dim = Dim;

  long particles = 0;

  [[nodiscard]] long size() const { return (2 * Dim + 1) * particles; }
  [[nodiscard]] long offset(StateBlock b) const {
    switch (b) {
      case StateBlock::velocity: return 0;
      case StateBlock::position: return Dim * particles;
      case StateBlock::density: return 2L * Dim * particles;
    }
    return 0;
  }
  [[nodiscard]] long length(StateBlock b) const {
    return b == StateBlock::density ? particles : Dim * particles;
  }
  [[nodiscard]] BlockRange range(StateBlock b) const { return {offset(b), length(b)}; }
  /// The same blocks for the integrators, without the dimension: the density is "the rest".
  [[nodiscard]] KinematicLayout kinematics() const {
    return {size(), range(StateBlock::velocity), range(StateBlock::position), range(StateBlock::density)};
  }
};

/// Mutable views of one state array.
template <int Dim>
struct StateView {
  using Vectors = Eigen::Map<Eigen::Matrix<double, Dim, Eigen::Dynamic>, Eigen::Aligned8>;
  using Scalars = Eigen::Map<Eigen::VectorXd, Eigen::Aligned8>;
  Vectors v;
  Vectors x;
  Scalars rho;

  StateView(const StateLayout<Dim>& layout, double* data)
      : v(data + layout.offset(StateBlock::velocity), Dim, layout.particles),
        x(data + layout.offset(StateBlock::position), Dim, layout.particles),
        rho(data + layout.offset(StateBlock::density), layout.particles) {}
  [[nodiscard]] long particles() const { return rho.size(); }
};

/// Read-only views of one state array.
template <int Dim>
struct ConstStateView {
  using Vectors = Eigen::Map<const Eigen::Matrix<double, Dim, Eigen::Dynamic>, Eigen::Aligned8>;
  using Scalars = Eigen::Map<const Eigen::VectorXd, Eigen::Aligned8>;
  Vectors v;
  Vectors x;
  Scalars rho;

  ConstStateView(const StateLayout<Dim>& layout, const double* data)
      : v(data + layout.offset(StateBlock::velocity), Dim, layout.particles),
        x(data + layout.offset(StateBlock::position), Dim, layout.particles),
        rho(data + layout.offset(StateBlock::density), layout.particles) {}
  ConstStateView(const StateView<Dim>& s)  // NOLINT(google-explicit-constructor)
      : v(s.v.data(), Dim, s.v.cols()), x(s.x.data(), Dim, s.x.cols()),
        rho(s.rho.data(), s.rho.size()) {}
  [[nodiscard]] long particles() const { return rho.size(); }
};

}  // namespace molsph
