// dE/dt of a particle system at an output state (physics/energy_rate.hpp), measured without
// touching anything the integration uses. The probe owns a second instance of the run's
// formulation and its own neighbour search: evaluating the system's own formulation would
// overwrite the counters series.csv reports from its last evaluate() (corrected SPH's
// correction_blended, ...), and updating the system's Verlet list could rebuild it, changing
// neighbour_builds and when later rebuilds happen. The probe's list has no skin, so it is
// rebuilt at every measure: a fresh search of radius 2h, whose sums have the bits of the
// system's Verlet list (neighbour/verlet_list.hpp), so the probe's dy/dt is rhs()'s.
//
// Cost: one pair-loop evaluation and one neighbour search per output (100 per run by default),
// against the 2-4 evaluations of every time step; memory: the formulation's scratch once more.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <utility>
#include <vector>

#include "molsph/core/state_layout.hpp"
#include "molsph/formulation/formulation.hpp"
#include "molsph/neighbour/verlet_list.hpp"
#include "molsph/physics/energy_rate.hpp"
#include "molsph/system/sph_system.hpp"

namespace molsph {

template <int Dim>
class EnergyRateProbe {
 public:
  /// `formulation` must be made from the same choices and parameters as the system's.
  /// With wall particles in the system's sums, `formulation` is made for their extended model
  /// and the probe evaluates it on a copy of the system's walls.
  EnergyRateProbe(std::unique_ptr<Formulation<Dim>> formulation, std::unique_ptr<NeighbourSearch<Dim>> search,
                  double support_radius, const WallParticlesInSums<Dim>* walls = nullptr)
      : formulation_(std::move(formulation)), neighbours_(std::move(search), support_radius, 0.0),
        walls_(walls ? std::make_unique<WallParticlesInSums<Dim>>(walls->copy_for_another_list()) : nullptr) {}

  /// dE/dt, W (per metre of depth in 2-D), of `system` at (t, y): its right-hand side split
  /// into the formulation's part and the body forces' accelerations.
  double measure(const SphSystem<Dim>& system, double t, const double* y_data) {
    const StateLayout<Dim>& layout = system.layout();
    const ConstStateView<Dim> y(layout, y_data);
    interaction_.resize(static_cast<std::size_t>(layout.size()));
    StateView<Dim> f(layout, interaction_.data());
    if (walls_) {
      const NeighbourList& nl = walls_->load(y, neighbours_);
      StateView<Dim> extended = walls_->derivative();
      formulation_->evaluate(walls_->state(), nl, extended);
      walls_->copy_fluid_derivative(f);
    } else {
      formulation_->evaluate(y, neighbours_.update(y.x), f);
    }
    return rate(system, t, y_data, interaction_.data());
  }

  /// dE/dt from the formulation's part `f_data` of the right-hand side at (t, y), computed
  /// elsewhere (on several ranks: DistributedSphSystem::interaction_derivative).
  double rate(const SphSystem<Dim>& system, double t, const double* y_data, const double* f_data) {
    const StateLayout<Dim>& layout = system.layout();
    const ConstStateView<Dim> y(layout, y_data);
    body_.setZero(Dim, y.particles());
    for (const auto& force : system.body_forces()) force->add(t, y, body_);
    return energy_rate<Dim>(system.model(), y, ConstStateView<Dim>(layout, f_data), body_);
  }

 private:
  std::unique_ptr<Formulation<Dim>> formulation_;
  VerletList<Dim> neighbours_;
  std::unique_ptr<WallParticlesInSums<Dim>> walls_;
  std::vector<double> interaction_;
  Eigen::Matrix<double, Dim, Eigen::Dynamic> body_;
};

}  // namespace molsph
