// The method-of-lines contract between physics and time integration. A formulation, wrapped
// with its particle data, is an OdeSystem: dy/dt = F(t, y) over one N_Vector. Integrators see
// nothing else, so the paper's scheme and every SUNDIALS method are interchangeable.
#pragma once

#include <nvector/nvector_serial.h>

#include <optional>
#include <string>

#include "molsph/core/kinematic_layout.hpp"

namespace molsph {

class OdeSystem {
 public:
  virtual ~OdeSystem() = default;

  /// Length of the state vector.
  [[nodiscard]] virtual long size() const = 0;

  /// dy/dt = F(t, y). Must overwrite every entry of ydot and be a pure function of (t, y): the
  /// same input gives the same bits. Throws UnstableError when y is not a valid state.
  virtual void rhs(double t, const double* y, double* ydot) = 0;

  /// The largest stable step of the system's documented time-step rule at state y, given the
  /// derivative ydot at (or near) y, scaled by the CFL number `cfl`. Generic ODEs return +inf.
  [[nodiscard]] virtual double stable_dt(const double* y, const double* ydot, double cfl) const = 0;

  /// Verifies that y is a valid state (finite, inside the domain); throws UnstableError naming
  /// the first particle that is not. Called by the drivers after every accepted step.
  virtual void check_state(double t, const double* y) const = 0;

  /// Present for particle systems: the named velocity, position and remaining blocks, so that
  /// integrators treat positions and velocities apart without knowing the block order.
  [[nodiscard]] virtual std::optional<KinematicLayout> kinematics() const { return std::nullopt; }

  /// Per-entry absolute-tolerance scale: atol_i = atol_for_block. Fills `out` (length size()).
  /// The default is uniform.
  virtual void absolute_tolerances(double atol_velocity, double atol_position, double atol_density,
                                   double* out) const {
    (void)atol_position;
    (void)atol_density;
    for (long i = 0; i < size(); ++i) out[i] = atol_velocity;
  }

  /// Number of right-hand-side evaluations made through rhs() so far.
  [[nodiscard]] long rhs_evaluations() const { return rhs_evaluations_; }
  /// A run resumed from a checkpoint continues the count of the run it continues.
  void restore_rhs_evaluations(long count) { rhs_evaluations_ = count; }

 protected:
  long rhs_evaluations_ = 0;
};

}  // namespace molsph
