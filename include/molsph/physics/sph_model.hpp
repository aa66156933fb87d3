// What a particle system is, apart from its state: masses, smoothing length, equation of state,
// the domain and the walls' containment - what every formulation shares. Built once by a scene;
// read-only afterwards. The constants of a formulation's terms are not here: each term has its
// own parameter struct (e.g. physics/monaghan_artificial_viscosity.hpp), which the formulation's
// file declares and reads (formulation/registry.hpp).
#pragma once

#include <Eigen/Core>
#include <limits>
#include <memory>

#include "molsph/physics/containment.hpp"
#include "molsph/physics/tait_eos.hpp"

namespace molsph {

template <int Dim>
struct SphModel {
  Eigen::VectorXd mass;  // one per fluid particle, constant in time (mass is conserved exactly)
  double h = 0.0;        // smoothing length; kernel support is 2h
  TaitEos eos;

  // Axis-aligned box a fluid particle must stay inside; leaving it ends the run as unstable.
  Eigen::Matrix<double, Dim, 1> domain_lo =
      Eigen::Matrix<double, Dim, 1>::Constant(-std::numeric_limits<double>::infinity());
  Eigen::Matrix<double, Dim, 1> domain_hi =
      Eigen::Matrix<double, Dim, 1>::Constant(std::numeric_limits<double>::infinity());
  // The region the scene's walls hold the fluid in (null: no walls, nothing checked). Checked
  // after every accepted step; a particle outside ends the run as unstable.
  std::shared_ptr<const Containment<Dim>> containment;
  // Particles [0, moving) move; the rest are fixed wall particles inside the sums (the extended
  // model of system/wall_particles_in_sums.hpp). -1: every particle moves.
  long moving = -1;

  [[nodiscard]] long particles() const { return mass.size(); }
  [[nodiscard]] long moving_particles() const { return moving < 0 ? particles() : moving; }
};

}  // namespace molsph
