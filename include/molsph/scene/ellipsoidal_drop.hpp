// The 3-D verification scene (issue 14, item 3): a unit sphere of water with the affine,
// divergence-free velocity v0 = (A_x x, A_y y, A_z z), A_z = A0, A_x = -A0 (1 + e) / 2,
// A_y = -A0 (1 - e) / 2 (e = `asymmetry`; e = 0 is the axisymmetric start v0 = (-A0 x/2,
// -A0 y/2, A0 z)), which stretches into an ellipsoid whose semi-axes have an exact solution
// (diagnostics/ellipsoidal_drop_exact.hpp). Monaghan's 2-D drop (elliptical_drop.hpp) in three
// dimensions: no gravity, no walls, the same water and Tait law.
#pragma once

#include <cstdint>

#include "molsph/scene/scene.hpp"

namespace molsph {

class EllipsoidalDrop final : public SceneOf<3> {
 public:
  [[nodiscard]] std::string name() const override { return "ellipsoidal-drop"; }
  [[nodiscard]] std::string description() const override {
    return "3-D: unit water sphere, v0 = A0 (-(1+e) x/2, -(1-e) y/2, z), exact ellipsoid semi-axes";
  }
  [[nodiscard]] double default_t_end() const override { return 0.008; }
  void declare_parameters(ParameterSet& p) const override;
  [[nodiscard]] SceneSetup<3> build(const ParameterSet& p) const override;
};

/// Particles of the unit ball, shared with the tests: the points of a cubic lattice (cell
/// centres, spacing dx) inside the open ball, dx chosen for the count nearest `target`; with
/// jitter > 0 each particle is moved by an offset uniform in [-jitter dx, jitter dx)^3 from
/// std::mt19937_64(seed), redrawn if it would leave the ball (as the 2-D jittered disc).
/// Each particle owns dx^3 of volume.
struct BallLayout {
  Points<3> x;
  double spacing = 0.0;  // lattice spacing dx
  std::string note;
};
BallLayout ball_lattice_layout(long target, double jitter = 0.0, std::uint64_t seed = 1);

}  // namespace molsph
