// The one composition point of a simulation: from a scene and the user's choices to the ODE
// system an integrator advances. The driver, the benchmark and the tests all compose through
// here, so the system they measure is the system a run integrates.
//
//   scene_parameters(scene, formulation, assignments)   every --set key, declared once and resolved
//   scene.build(parameters)                             particles, model, body forces, diagnostics
//   [order_particles(setup, parameters)]                optional renumbering (scene/particle_order.hpp)
//   make_system(setup, choices, parameters)             formulation (its terms' constants from the
//                                                       parameters) + neighbour search + body forces
//   load_initial_state(setup, layout, y)                the scene's state into the state vector
//
// Each is instantiated for 2-D and 3-D (src/system/make_system.cpp). The steps are separate because the benchmark renumbers particles its own way (a random
// shuffle as the worst case) between building and composing.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "molsph/core/parameter_set.hpp"
#include "molsph/scene/scene.hpp"
#include "molsph/system/energy_rate_probe.hpp"
#include "molsph/system/sph_system.hpp"

namespace molsph {

/// What a run chooses besides the scene and its --set keys.
struct SystemChoices {
  std::string formulation = "standard";
  std::string kernel = "cubic-spline";
  std::string neighbour_search = "cell-list";
  double neighbour_skin = 0.1;  // Verlet-list skin, a fraction of the kernel support 2h
};

/// Refuses an unknown formulation, kernel or neighbour search (InputError naming the choices),
/// before anything is built.
void require_known_choices(const SystemChoices& choices);

/// The keys of the formulation, then the scene's (which may change the formulation's defaults),
/// then the particle order's, with `assignments` (KEY=VALUE) applied. Throws InputError for an
/// unknown formulation, key or value.
ParameterSet scene_parameters(const Scene& scene, const std::string& formulation,
                              const std::vector<std::string>& assignments = {});

/// The system of `setup`: the chosen formulation and kernel with its terms' constants from
/// `parameters` (resolved by scene_parameters), the neighbour search with its Verlet skin, and
/// the scene's body forces (moved out of `setup`). Throws InputError for an unknown kernel or
/// search.
template <int Dim>
std::unique_ptr<SphSystem<Dim>> make_system(SceneSetup<Dim>& setup, const SystemChoices& choices,
                                            const ParameterSet& parameters);

/// The probe of the energy rate of `system` (system/energy_rate_probe.hpp): a second instance of
/// the formulation of `choices` and `parameters`, and a neighbour search of its own. Call with
/// the arguments `system` was made with.
template <int Dim>
std::unique_ptr<EnergyRateProbe<Dim>> make_energy_rate_probe(const SphSystem<Dim>& system, const SystemChoices& choices,
                                                             const ParameterSet& parameters);

/// Copies the scene's initial velocity, position and density into the state array y.
template <int Dim>
void load_initial_state(const SceneSetup<Dim>& setup, const StateLayout<Dim>& layout, double* y);

}  // namespace molsph
