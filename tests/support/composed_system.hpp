// A scene composed through make_system (system/make_system.hpp), as a run composes it, at its
// initial state with its first right-hand side evaluated: for suites that inspect the system at
// t = 0 without time stepping.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "molsph/scene/scene.hpp"
#include "molsph/system/make_system.hpp"

namespace molsph_test {

struct ComposedSystem {
  molsph::SceneSetup<2> setup;
  std::unique_ptr<molsph::SphSystem<2>> system;
  std::vector<double> y, ydot;  // the initial state and dy/dt there
};

/// Scene `scene_name` with `formulation` and the --set `assignments`, at t = 0.
inline std::unique_ptr<ComposedSystem> compose_at_start(const std::string& scene_name, const std::string& formulation,
                                                        const std::vector<std::string>& assignments) {
  using namespace molsph;
  const Scene& scene = find_scene(scene_name);
  const ParameterSet p = scene_parameters(scene, formulation, assignments);
  auto b = std::make_unique<ComposedSystem>();
  b->setup = as_scene_of<2>(scene).build(p);
  SystemChoices choices;
  choices.formulation = formulation;
  b->system = make_system<2>(b->setup, choices, p);
  b->y.assign(static_cast<std::size_t>(b->system->size()), 0.0);
  b->ydot.assign(b->y.size(), 0.0);
  load_initial_state<2>(b->setup, b->system->layout(), b->y.data());
  b->system->rhs(0.0, b->y.data(), b->ydot.data());
  return b;
}

}  // namespace molsph_test
