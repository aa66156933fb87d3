#include "molsph/system/make_system.hpp"

#include <utility>

#include "molsph/formulation/registry.hpp"
#include "molsph/neighbour/registry.hpp"
#include "molsph/scene/particle_order.hpp"

namespace molsph {

void require_known_choices(const SystemChoices& choices) {
  require_formulation(choices.formulation);
  with_kernel<kSceneDim>(choices.kernel, [](auto*) { return 0; });
  (void)make_neighbour_search<kSceneDim>(choices.neighbour_search);
}

ParameterSet scene_parameters(const Scene& scene, const std::string& formulation,
                              const std::vector<std::string>& assignments) {
  ParameterSet p;
  declare_formulation_parameters(formulation, p);
  scene.declare_parameters(p);  // after the formulation's keys: it may change their defaults
  declare_particle_order(p);
  for (const auto& a : assignments) p.set_assignment(a);
  return p;
}

SceneSetup build_scene(const Scene& scene, const ParameterSet& parameters) {
  SceneSetup s = scene.build(parameters);
  apply_formulation_parameters(parameters, *s.model);
  return s;
}

std::unique_ptr<SphSystem<kSceneDim>> make_system(SceneSetup& setup, const SystemChoices& choices) {
  const double support = 2.0 * setup.model->h;
  auto system = std::make_unique<SphSystem<kSceneDim>>(
      setup.model, make_formulation<kSceneDim>(choices.formulation, choices.kernel, *setup.model),
      make_neighbour_search<kSceneDim>(choices.neighbour_search), support, choices.neighbour_skin * support);
  for (auto& f : setup.forces) system->add_body_force(std::move(f));
  setup.forces.clear();
  return system;
}

void load_initial_state(const SceneSetup& setup, const StateLayout<kSceneDim>& layout, double* y) {
  StateView<kSceneDim> s(layout, y);
  s.v = setup.v;
  s.x = setup.x;
  s.rho = setup.rho;
}

}  // namespace molsph
