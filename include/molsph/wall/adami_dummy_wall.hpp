// Dummy wall particles after Adami, Hu and Adams (2012, J. Comput. Phys. 231:7057), the second
// wall model beside the paper's Lennard-Jones walls (`--set walls=dummy`; wall_model.hpp says
// what a wall model provides). Several layers of fixed particles fill the solid behind every
// surface to the depth of the kernel support, so a fluid particle next to a wall has a full
// neighbourhood: the wall particles enter the formulation's sums - pressure, viscosity,
// continuity, XSPH, density diffusion and the correction matrices - as particles with
//   - the fixed position of their lattice site and zero velocity (the walls do not move),
//   - the volume dx^Dim of one lattice cell (their mass follows their density, m_w = rho_w dx^Dim),
//   - the density the equation of state gives for the pressure extrapolated from the fluid
//     (Adami et al. 2012, eq. 27, with the walls' acceleration a_w = 0):
//       p_w = [ sum_f p_f W_wf + g . sum_f rho_f (x_w - x_f) W_wf ] / sum_f W_wf,
//     the sums over the fluid particles f within the support of w; p_w = 0 with no fluid near.
// The extrapolation holds a column at rest in equilibrium: for p_f = rho g (H - y_f) and uniform
// rho it gives p_w = rho g (H - y_w) exactly, the hydrostatic pressure continued into the wall.
// p_w is clamped at 0 from below (not in Adami et al.): a wall under suction holds the fluid that
// leaves it like glue. Measured without the clamp on the dam break (dx = 0.1 and 0.05): corrected
// SPH's column top, sliding down the back wall, is sucked through it at t = 0.28-0.41 s.
//
// The velocity of a wall particle, in every term, is set by `wall_slip`:
//   no (default): v_w = 0, a no-slip wall at the first layer, dx/2 behind the surface (Adami et
//     al. use 2 v_wall - v~ in the viscous term for the no-slip wall at the surface itself).
//   free: the tangential part of the fluid's Shepard-averaged velocity near it,
//     v_w = v~ - (v~ . n) n,  v~ = sum_f v_f W_wf / sum_f W_wf,  n the surface's normal:
//     no normal velocity, so a fluid particle approaching the wall is compressed by the continuity
//     sum and pushed back by the pressure, and no tangential jump, so the wall exerts no shear -
//     the free-slip wall of Adami et al.'s sec. 2.3 (their v~ for the viscous term), applied to
//     every sum. Measured on the dam break (dx = 0.1 and 0.05, t <= 0.5 s): every formulation then
//     lets a particle at the foot of the spreading front sink through the first wall layer at
//     t = 0.24-0.36 s, where with v_w = 0 standard SPH runs to the end (the wall's zero velocity
//     in the artificial viscosity and XSPH sums is what holds the front's foot up); kept as an
//     option for that study, not as a working wall.
// The derivatives the formulation computes at the wall particles are discarded
// (system/wall_particles_in_sums.hpp): nothing about a wall particle is integrated.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <memory>
#include <utility>

#include "molsph/core/state_layout.hpp"
#include "molsph/neighbour/neighbour_list.hpp"
#include "molsph/physics/tait_eos.hpp"
#include "molsph/wall/wall_model.hpp"

namespace molsph {

/// What a scene gives for dummy walls: the wall particles and what their extrapolation needs.
template <int Dim>
struct DummyWallParticles {
  Eigen::Matrix<double, Dim, Eigen::Dynamic> x;  // fixed positions, layered behind the surfaces
  Eigen::Matrix<double, Dim, Eigen::Dynamic> n;  // unit normal of each one's surface, into the fluid
  double mass = 0.0;  // per wall particle at rest, rho0 dx^Dim, kg (per m in 2-D); the volume dx^Dim is kept
  Eigen::Matrix<double, Dim, 1> gravity = Eigen::Matrix<double, Dim, 1>::Zero();  // g, m/s^2
  int layers = 0;                                // layers behind each surface (for the record)
  bool free_slip = false;                        // wall_slip = free or no (above)

  [[nodiscard]] long count() const { return x.cols(); }
};

/// The dummy walls as a wall model (wall_model.hpp): they store no energy - the fluid's pressure
/// on them does no work on fixed walls.
template <int Dim>
class AdamiDummyWall final : public WallModel<Dim> {
 public:
  using Points = typename WallModel<Dim>::Points;
  explicit AdamiDummyWall(std::shared_ptr<const DummyWallParticles<Dim>> walls) : walls_(std::move(walls)) {}
  [[nodiscard]] const char* name() const override { return "adami-dummy-wall"; }
  [[nodiscard]] const Points& boundary() const override { return walls_->x; }
  [[nodiscard]] double potential_energy(const ConstStateView<Dim>&, const Eigen::VectorXd&) const override {
    return 0.0;
  }

 private:
  std::shared_ptr<const DummyWallParticles<Dim>> walls_;
};

/// Fills the wall particles' state (density and velocity) from the fluid's, for one kernel (the run's).
template <int Dim>
class WallStateRule {
 public:
  virtual ~WallStateRule() = default;
  /// `state` holds fluid particles [0, fluid) and wall particles [fluid, n); `pressure` the fluid's
  /// p_f. Sets the walls' density and velocity (positions are fixed). `neighbours` is a list valid
  /// for state.x, ascending in each row (so a wall's fluid neighbours come first).
  virtual void fill(long fluid, const Eigen::VectorXd& pressure, const NeighbourList& neighbours,
                    StateView<Dim>& state) const = 0;
};

/// Adami et al.'s eq. (27) with a_w = 0, the kernel of the run.
template <int Dim, class Kernel>
class AdamiWallPressure final : public WallStateRule<Dim> {
 public:
  /// `walls` for the normals and the slip condition; the wall particles are state columns
  /// [fluid, fluid + walls.count()).
  AdamiWallPressure(double h, TaitEos eos, std::shared_ptr<const DummyWallParticles<Dim>> walls)
      : kernel_(h), eos_(eos), walls_(std::move(walls)) {}

  void fill(long fluid, const Eigen::VectorXd& pressure, const NeighbourList& nl,
            StateView<Dim>& state) const override {
    const long n = state.particles();
#pragma omp parallel for schedule(static)
    for (long w = fluid; w < n; ++w) {
      double weight = 0.0, weighted_pressure = 0.0;
      Eigen::Matrix<double, Dim, 1> weighted_offset = Eigen::Matrix<double, Dim, 1>::Zero();
      Eigen::Matrix<double, Dim, 1> weighted_velocity = Eigen::Matrix<double, Dim, 1>::Zero();
      const auto xw = state.x.col(w);
      for (long s = nl.begin(w); s < nl.end(w); ++s) {
        const long f = nl.indices[static_cast<std::size_t>(s)];
        if (f >= fluid) break;  // ascending: the rest are wall particles
        const Eigen::Matrix<double, Dim, 1> d = xw - state.x.col(f);
        const double wf = kernel_.value(d.norm());
        weight += wf;
        weighted_pressure += pressure[f] * wf;
        weighted_offset += (state.rho[f] * wf) * d;
        if (walls_->free_slip) weighted_velocity += wf * state.v.col(f);
      }
      const double p = weight > 0.0 ? (weighted_pressure + walls_->gravity.dot(weighted_offset)) / weight : 0.0;
      state.rho[w] = eos_.density(std::max(p, 0.0));
      if (walls_->free_slip) {
        const auto normal = walls_->n.col(w - fluid);
        const Eigen::Matrix<double, Dim, 1> mean =
            weight > 0.0 ? Eigen::Matrix<double, Dim, 1>(weighted_velocity / weight) : Eigen::Matrix<double, Dim, 1>::Zero();
        state.v.col(w) = mean - mean.dot(normal) * normal;
      }
    }
  }

 private:
  Kernel kernel_;
  TaitEos eos_;
  std::shared_ptr<const DummyWallParticles<Dim>> walls_;
};

}  // namespace molsph
