// A scene builds a particle system (the paper's examples: sec. 7.1 drop, sec. 7.2 dam break)
// and measures it. It declares its parameters, composes only the physics it needs (body forces,
// domain), and owns the diagnostics that go into series.csv and summary.json.
//
// The dimension is a compile-time parameter of what a scene builds (SceneOf<Dim>, SceneSetup<Dim>,
// SceneDiagnostics<Dim>); the registry and the driver see the dimension-free Scene and dispatch
// on Scene::dimension() once (driver/run.cpp), so the same driver runs 2-D and 3-D scenes.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "molsph/core/state_layout.hpp"
#include "molsph/core/parameter_set.hpp"
#include "molsph/physics/body_force.hpp"
#include "molsph/physics/sph_model.hpp"
#include "molsph/wall/adami_dummy_wall.hpp"

namespace molsph {

/// Dim x n points or vectors, one column a particle.
template <int Dim>
using Points = Eigen::Matrix<double, Dim, Eigen::Dynamic>;
using Vectors2 = Points<2>;  // the paper's examples are two-dimensional

/// The energy a scene's runaway bound is measured in: energy_growth_limit is a fraction of
/// `value` (J, per metre of depth in 2-D), named in the message as `name`.
struct EnergyScale {
  double value = 0.0;
  std::string name;
};

/// Measures a scene reports: one row of series.csv per output time, and scalars for the summary.
template <int Dim>
class SceneDiagnostics {
 public:
  virtual ~SceneDiagnostics() = default;
  /// The total energy of a state, J (per metre of depth in 2-D), is mechanical + stored energy:
  /// what the runaway guard (driver/runaway_guard.hpp) watches. The mechanical energy (kinetic,
  /// and potential in a body force) is a few flops a particle and read after every accepted
  /// step; the stored energy (the fluid's compression energy, a pow() a particle, and the walls'
  /// potential, a walk of the wall grid) is read every few steps. No side effects.
  [[nodiscard]] virtual double mechanical_energy(const ConstStateView<Dim>& y) const = 0;
  [[nodiscard]] virtual double stored_energy(const ConstStateView<Dim>& y) const = 0;
  /// The scale the energy growth bound is a fraction of, from the initial state y0.
  [[nodiscard]] virtual EnergyScale energy_scale(const ConstStateView<Dim>& y0) const = 0;
  /// Column names of series.csv after `t`.
  [[nodiscard]] virtual std::vector<std::string> columns() const = 0;
  /// Whether measure() reports `energy_rate`, dE/dt of the semi-discrete system at y
  /// (physics/energy_rate.hpp): then the driver evaluates the formulation once more at every
  /// output (system/energy_rate_probe.hpp) to pass it. A scene opts in only if its total energy
  /// is kinetic + m e(rho) + the potentials of its body forces, the energy that formula
  /// differentiates.
  [[nodiscard]] virtual bool measures_energy_rate() const { return false; }
  /// Values for those columns at time t; called at every output time, in order. `energy_rate`
  /// is dE/dt at y when measures_energy_rate(), else NaN.
  virtual std::vector<double> measure(double t, const ConstStateView<Dim>& y, double energy_rate) = 0;
  /// Scalars for summary.json, for the last state measured (and maxima over all outputs).
  [[nodiscard]] virtual std::vector<std::pair<std::string, double>> summary() const = 0;
  /// What measure() carries from one output to the next (the last measures, running maxima),
  /// for a checkpoint: a resumed run restores it and reports the same summary as an
  /// uninterrupted one. Empty for diagnostics without memory.
  [[nodiscard]] virtual std::vector<double> running_state() const { return {}; }
  /// Takes a vector running_state() gave; throws InputError if it does not fit.
  virtual void restore_running_state(const std::vector<double>& state) { (void)state; }
};

template <int Dim>
struct SceneSetup {
  std::shared_ptr<SphModel<Dim>> model;
  Points<Dim> v, x;              // initial velocity and position of the fluid particles
  Eigen::VectorXd rho;           // initial density
  Points<Dim> boundary;          // fixed boundary particles (not integrated), may be empty
  // Wall particles inside the formulation's sums (walls = dummy), or null: then `boundary`
  // holds their positions and no body force stands for the walls.
  std::shared_ptr<const DummyWallParticles<Dim>> dummy_walls;
  std::vector<std::unique_ptr<BodyForce<Dim>>> forces;
  std::unique_ptr<SceneDiagnostics<Dim>> diagnostics;
  std::string layout_note;       // e.g. "1308 particles on 20 rings"
  // Reference magnitudes for the per-block absolute tolerances of adaptive integrators.
  double velocity_scale = 1.0;   // m/s
  double length_scale = 1.0;     // m
};

class Scene {
 public:
  virtual ~Scene() = default;
  [[nodiscard]] virtual std::string name() const = 0;
  [[nodiscard]] virtual std::string description() const = 0;
  [[nodiscard]] virtual double default_t_end() const = 0;
  /// Declares the scene's keys, and may change the defaults of formulation keys already
  /// declared in `p` (a scene choosing its own viscosity, say).
  virtual void declare_parameters(ParameterSet& p) const = 0;
  /// 2 or 3: the Dim of the SceneOf<Dim> this scene is.
  [[nodiscard]] virtual int dimension() const = 0;
};

/// A scene in Dim dimensions.
template <int Dim>
class SceneOf : public Scene {
 public:
  [[nodiscard]] int dimension() const final { return Dim; }
  /// Builds the system from resolved parameters; throws InputError for invalid geometry
  /// before any particle is made.
  [[nodiscard]] virtual SceneSetup<Dim> build(const ParameterSet& p) const = 0;
};

/// `scene` as the Dim-dimensional scene it is; throws std::logic_error if it is of another
/// dimension (callers dispatch on scene.dimension() first).
template <int Dim>
const SceneOf<Dim>& as_scene_of(const Scene& scene) {
  if (const auto* s = dynamic_cast<const SceneOf<Dim>*>(&scene)) return *s;
  throw std::logic_error("scene '" + scene.name() + "' is not " + std::to_string(Dim) + "-dimensional");
}

/// Scenes by name; throws InputError naming the valid choices for an unknown name.
const Scene& find_scene(const std::string& name);
const std::vector<std::unique_ptr<Scene>>& scenes();

/// Adds a scene to the registry (a test's scene, or an extension's): from then on
/// find_scene, `molsph list` and the driver know it. Throws InputError if the name is taken.
/// Not thread-safe: call it before any run starts.
void register_scene(std::unique_ptr<Scene> scene);

}  // namespace molsph
