// The kinematic description of a state, for the integrators that exploit dx/dt ~ v (the
// paper's modified Euler, eq. 37-39, and velocity Verlet). It is not templated on the
// dimension: an integrator asks it for named spans of any array laid out as the state (y, F(y),
// a predicted state) and never computes an offset itself. A particle system's description is
// built by StateLayout::kinematics() (core/state_layout.hpp), which owns the offsets; a generic
// ODE has none (OdeSystem::kinematics() returns nullopt).
#pragma once

#include <cstddef>
#include <span>
#include <stdexcept>

namespace molsph {

/// A contiguous run of doubles inside a state array.
struct BlockRange {
  long offset = 0;
  long length = 0;
};

/// dx/dt - v at one evaluation: the transport correction (the XSPH increment u - v of eq. 28),
/// element k of the position block. Zero without XSPH. A view: it reads the two spans it holds.
class TransportCorrection {
 public:
  TransportCorrection(std::span<const double> dxdt, std::span<const double> velocity)
      : dxdt_(dxdt), velocity_(velocity) {}
  [[nodiscard]] double operator[](std::size_t k) const { return dxdt_[k] - velocity_[k]; }
  [[nodiscard]] std::size_t size() const { return dxdt_.size(); }

 private:
  std::span<const double> dxdt_;      // the position block of F(y)
  std::span<const double> velocity_;  // the velocity block of the y F was evaluated at
};

/// Velocity, position and "the rest" (everything else, e.g. the density) of a state array.
/// The velocity and position blocks have the same length (entry k of one belongs to entry k of
/// the other); the three blocks are disjoint and cover the state.
class KinematicLayout {
 public:
  KinematicLayout(long size, BlockRange velocity, BlockRange position, BlockRange rest)
      : size_(size), velocity_(velocity), position_(position), rest_(rest) {
    if (velocity.length != position.length || velocity.length + position.length + rest.length != size)
      throw std::invalid_argument("KinematicLayout: blocks must cover the state, velocity and position alike");
  }

  [[nodiscard]] long size() const { return size_; }
  /// Length of the velocity block, which is also the position block's.
  [[nodiscard]] long block_length() const { return velocity_.length; }

  [[nodiscard]] std::span<double> velocity(std::span<double> state) const { return slice(state, velocity_); }
  [[nodiscard]] std::span<const double> velocity(std::span<const double> state) const {
    return slice(state, velocity_);
  }
  [[nodiscard]] std::span<double> position(std::span<double> state) const { return slice(state, position_); }
  [[nodiscard]] std::span<const double> position(std::span<const double> state) const {
    return slice(state, position_);
  }
  [[nodiscard]] std::span<double> rest(std::span<double> state) const { return slice(state, rest_); }
  [[nodiscard]] std::span<const double> rest(std::span<const double> state) const { return slice(state, rest_); }

  /// dx/dt - v for the derivative `ydot` evaluated at a state whose velocity block was
  /// `velocity_at_evaluation` (a velocity-block span, e.g. velocity(y_evaluated)).
  [[nodiscard]] TransportCorrection transport_correction(std::span<const double> ydot,
                                                         std::span<const double> velocity_at_evaluation) const {
    return {position(ydot), velocity_at_evaluation};
  }

 private:
  template <class T>
  [[nodiscard]] static std::span<T> slice(std::span<T> state, BlockRange b) {
    return state.subspan(static_cast<std::size_t>(b.offset), static_cast<std::size_t>(b.length));
  }

  long size_;
  BlockRange velocity_, position_, rest_;
};

}  // namespace molsph
