// Test support: the SPH system of a built scene, composed as the driver composes it (formulation,
// cell-list search, body forces), and the scene's initial state loaded into a state buffer. Many
// suites need both; one definition keeps them in step with the driver's composition.
#pragma once

#include <memory>
#include <string>
#include <utility>

#include "molsph/system/sph_system.hpp"
#include "molsph/formulation/registry.hpp"
#include "molsph/neighbour/registry.hpp"
#include "molsph/scene/scene.hpp"

namespace molsph::test {

/// The system of `s` with `formulation` (cubic spline, cell list, Verlet skin = skin_fraction of
/// the support 2h), its terms' constants from `p`; with_forces moves the scene's body forces into it.
inline std::unique_ptr<SphSystem<kSceneDim>> system_of(SceneSetup& s, const std::string& formulation,
                                                       const ParameterSet& p, double skin_fraction,
                                                       bool with_forces) {
  const double support = 2.0 * s.model->h;
  auto sys = std::make_unique<SphSystem<kSceneDim>>(
      s.model, make_formulation<kSceneDim>(formulation, "cubic-spline", *s.model, p),
      make_neighbour_search<kSceneDim>("cell-list"), support, skin_fraction * support);
  if (with_forces) {
    for (auto& f : s.forces) sys->add_body_force(std::move(f));
    s.forces.clear();
  }
  return sys;
}

/// Copies the scene's initial velocity, position and density into a state view.
inline void set_initial_state(const SceneSetup& s, StateView<kSceneDim>& v) {
  v.v = s.v;
  v.x = s.x;
  v.rho = s.rho;
}

}  // namespace molsph::test
