// The paper's first example (sec. 7.1, Figure 1): a unit circle of water with the affine
// velocity field v0 = (-A0 x, A0 y), A0 = 100 1/s, which stretches into an ellipse (Monaghan
// 1994). No gravity, no walls: the scene composes no body force.
#pragma once

#include <cstdint>

#include "molsph/scene/scene.hpp"

namespace molsph {

class EllipticalDrop final : public SceneOf<2> {
 public:
  [[nodiscard]] std::string name() const override { return "elliptical-drop"; }
  [[nodiscard]] std::string description() const override {
    return "paper sec. 7.1: unit water drop, v0 = (-A0 x, A0 y), exact solution of Monaghan (1994)";
  }
  [[nodiscard]] double default_t_end() const override { return 0.008; }
  void declare_parameters(ParameterSet& p) const override;
  [[nodiscard]] SceneSetup<2> build(const ParameterSet& p) const override;
};

/// Particle layouts of the unit disc, shared with the tests. Each particle owns an exact share
/// of the disc's area, so masses sum to rho0 * pi for a uniform density.
struct DiscLayout {
  Vectors2 x;
  Eigen::VectorXd area;  // area owned by each particle
  double spacing = 0.0;  // mean spacing sqrt(pi / n)
  std::string note;
};
/// Concentric rings of width 1/K, as many particles on each ring as fit at a common spacing;
/// K and the spacing are chosen to give the count nearest to `target`.
DiscLayout ring_layout(long target, double radius = 1.0);
/// Square lattice points inside the disc, lattice spacing chosen for the count nearest `target`.
DiscLayout lattice_layout(long target, double radius = 1.0);
/// The paper's "unstructured" particles, as we read them: lattice_layout(target, radius) with
/// each particle moved by a pseudo-random offset uniform in [-jitter dx, jitter dx)^2 (dx the
/// lattice spacing), drawn from std::mt19937_64 seeded with `seed`. An offset that would put the
/// particle outside the open disc is drawn again (see the definition). Same count, spacing and
/// areas (dx^2 each) as the lattice; bit-reproducible across standard libraries.
DiscLayout jittered_layout(long target, double jitter, std::uint64_t seed, double radius = 1.0);

}  // namespace molsph
