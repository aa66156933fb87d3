// What a wall model provides. A wall holds the fluid in at fixed solid surfaces, represented by
// boundary particles that are not part of the integrated state. A wall model gives
//   - its boundary particles (positions; written with the output and used by the diagnostics),
//   - what it adds to the fluid's equations: a force on the fluid particles (a BodyForce, as the
//     Lennard-Jones walls of the paper's eq. 40, lennard_jones_wall.hpp), or - for a model whose
//     boundary particles enter the formulation's sums, as the dummy particles of Adami, Hu and
//     Adams (2012) will - the boundary particles' state for those sums,
//   - the energy it stores (the wall potential of eq. 40; zero for a model without one), which
//     the scene's energy balance counts.
// Which region the wall holds the fluid in (the containment check) belongs to the scene's
// geometry (physics/containment.hpp), not to the wall model. Each model is one file in this
// folder, named after its method, implementing WallModel.
#pragma once

#include <Eigen/Core>

#include "molsph/core/state_layout.hpp"

namespace molsph {

template <int Dim>
class WallModel {
 public:
  using Points = Eigen::Matrix<double, Dim, Eigen::Dynamic>;

  virtual ~WallModel() = default;
  [[nodiscard]] virtual const char* name() const = 0;
  /// The boundary particles, fixed in space.
  [[nodiscard]] virtual const Points& boundary() const = 0;
  /// The energy the wall stores for the fluid state y, J (per metre of depth in 2-D).
  [[nodiscard]] virtual double potential_energy(const ConstStateView<Dim>& y, const Eigen::VectorXd& mass) const = 0;
};

}  // namespace molsph
