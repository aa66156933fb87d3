// Wall particles inside the formulation's sums (the dummy walls of wall/adami_dummy_wall.hpp):
// the formulation is evaluated on an extended particle set, the fluid particles [0, n_f) followed
// by the fixed wall particles [n_f, n_f + n_w), and only the fluid's derivatives are kept. So every
// formulation, with every term, sees the walls without knowing about them: one composition, no
// formulation-specific wall code. Per right-hand side:
//   1. load_fluid(y)        the fluid state into the extended state (the walls' x, v stay fixed)
//   2. the neighbour list   over state().x, fluid and walls together (one Verlet list)
//   3. prepare(list)        the walls' density and velocity from the fluid (Adami et al.'s
//                           extrapolation), and the list without its wall-wall pairs
//   4. evaluate on state()  into derivative(), with that list
//   5. copy_fluid_derivative(dydt), plus the terms added after the formulation, if any
//      (system/fluid_term.hpp: wall_alpha, particle_shifting)
// A pure function of y like every right-hand side: the extended state is rebuilt from y each time.
// Why wall-wall pairs can go: nothing the fluid's rows read from a wall particle depends on its wall
// neighbours. Its corrected gradient is the kernel's own (corrected_sph.hpp, plain_kernel_gradient),
// its stress its pressure (its velocity gradient is not used), its XSPH velocity its own, its
// density-diffusion gradient unused (density_diffusion_antuono2010.hpp), its density and velocity
// the fluid's extrapolation. The tank's tall walls (8 m at the dam break's defaults, 3000
// wall particles beside 5000 fluid ones at dx = 0.02) then cost only the rows of the wall particles
// that have fluid within reach. The wall rows of the formulation's output are computed and
// discarded.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <utility>
#include <vector>

#include "molsph/core/state_layout.hpp"
#include "molsph/neighbour/neighbour_list.hpp"
#include "molsph/neighbour/verlet_list.hpp"
#include "molsph/physics/sph_model.hpp"
#include "molsph/system/fluid_term.hpp"
#include "molsph/wall/adami_dummy_wall.hpp"

namespace molsph {

template <int Dim>
class WallParticlesInSums {
 public:
  /// `fluid` is the system's model; the extended model adds the walls' masses and marks the
  /// particles from fluid.particles() on as fixed (SphModel::moving).
  /// `terms`: added to the fluid's derivatives after the formulation's, in this order.
  WallParticlesInSums(const SphModel<Dim>& fluid, const DummyWallParticles<Dim>& walls,
                      std::shared_ptr<const WallStateRule<Dim>> rule,
                      std::vector<std::shared_ptr<const FluidTerm<Dim>>> terms = {})
      : fluid_(fluid.particles()), wall_volume_(walls.mass / fluid.eos.rho0), rule_(std::move(rule)),
        terms_(std::move(terms)) {
    model_ = std::make_shared<SphModel<Dim>>(fluid);
    const long n = fluid_ + walls.count();
    model_->mass.conservativeResize(n);
    model_->mass.tail(walls.count()).setConstant(walls.mass);
    model_->moving = fluid_;
    model_->containment = nullptr;  // the system checks the fluid against the fluid's model
    layout_ = StateLayout<Dim>{n};
    state_.assign(static_cast<std::size_t>(layout_.size()), 0.0);
    derivative_.assign(state_.size(), 0.0);
    StateView<Dim> s(layout_, state_.data());
    s.x.rightCols(walls.count()) = walls.x;
    s.rho.tail(walls.count()).setConstant(fluid.eos.rho0);
    pressure_.resize(fluid_);
  }

  /// The model of fluid and walls the formulation is made for. prepare() sets the walls' masses
  /// in it (a copy of this object shares it - the energy-rate probe's - and sets them for its own
  /// state before its own evaluation: the masses are always those of the state evaluated).
  [[nodiscard]] std::shared_ptr<const SphModel<Dim>> model() const { return model_; }
  [[nodiscard]] long fluid() const { return fluid_; }
  [[nodiscard]] long walls() const { return layout_.particles - fluid_; }

  /// Step 1: the fluid state y (n_f particles) into the extended state.
  void load_fluid(const ConstStateView<Dim>& y) {
    StateView<Dim> s(layout_, state_.data());
    s.v.leftCols(fluid_) = y.v;
    s.x.leftCols(fluid_) = y.x;
    s.rho.head(fluid_) = y.rho;
  }
  /// The positions of fluid and walls, for the neighbour search.
  [[nodiscard]] ConstStateView<Dim> state() const { return ConstStateView<Dim>(layout_, state_.data()); }
  /// Steps 1-3 in one: the fluid state y into the extended state, `list` (over fluid and walls)
  /// brought up to date for it, the walls filled; returns the list for the formulation. The
  /// system and the energy-rate probe prepare every evaluation through here (the probe's list,
  /// without skin, is rebuilt - and so filtered - every time).
  const NeighbourList& load(const ConstStateView<Dim>& y, VerletList<Dim>& list) {
    load_fluid(y);
    const NeighbourList& full = list.update(state().x);
    return prepare(full, list.builds());
  }

  /// A copy of these walls for another neighbour list (the energy-rate probe's): the filtered
  /// list is not carried over, since the other list's build numbers are its own.
  [[nodiscard]] WallParticlesInSums copy_for_another_list() const {
    WallParticlesInSums c(*this);
    c.filtered_build_ = -1;
    return c;
  }

  /// Step 3: the walls' density from the fluid's, with `neighbours` valid for state().x (ascending
  /// rows), and that list without its wall-wall pairs, for the formulation. `build` numbers the
  /// list's builds (VerletList::builds()): the pairs are filtered again only when it changes.
  const NeighbourList& prepare(const NeighbourList& neighbours, long build) {
    if (build != filtered_build_) {
      filter(neighbours);
      filtered_build_ = build;
    }
    StateView<Dim> s(layout_, state_.data());
    const auto& eos = model_->eos;
#pragma omp parallel for schedule(static)
    for (long i = 0; i < fluid_; ++i) pressure_[i] = eos.pressure(s.rho[i]);
    rule_->fill(fluid_, pressure_, filtered_, s);
    // A wall particle's volume is its lattice cell, dx^Dim, whatever its density (Adami et al.
    // 2012: m_w = rho_w V_w): with a fixed mass instead its volume m_w / rho_w would shrink under
    // the extrapolated pressure, and a fluid particle's zeroth moment sum_j V_j grad W_ij, zero
    // on the complete lattice, would not vanish at the wall (measured at dx = 0.05 on the column at
    // rest: standard SPH's bottom row accelerated at 0.18 g from a volume defect of ~0.5 %).
    model_->mass.tail(walls()) = wall_volume_ * s.rho.tail(walls());
    return filtered_;
  }
  /// Where the formulation writes its derivatives (fluid and walls).
  [[nodiscard]] StateView<Dim> derivative() { return StateView<Dim>(layout_, derivative_.data()); }
  /// Step 5: the fluid's rows of derivative() into dydt (n_f particles), and the added terms,
  /// if any (over the list prepare() returned).
  void copy_fluid_derivative(StateView<Dim>& dydt) const {
    const ConstStateView<Dim> d(layout_, derivative_.data());
    dydt.v = d.v.leftCols(fluid_);
    dydt.x = d.x.leftCols(fluid_);
    dydt.rho = d.rho.head(fluid_);
    for (const auto& term : terms_) term->add(state(), filtered_, fluid_, model_->mass, dydt);
  }

 private:
  /// filtered_ = `full` without the pairs of two wall particles; rows stay ascending.
  void filter(const NeighbourList& full) {
    const long n = full.particles();
    filtered_.radius = full.radius;
    filtered_.offsets.resize(static_cast<std::size_t>(n) + 1);
    filtered_.indices.resize(full.indices.size());
    long k = 0;
    for (long i = 0; i < n; ++i) {
      filtered_.offsets[static_cast<std::size_t>(i)] = k;
      for (long s = full.begin(i); s < full.end(i); ++s) {
        const ParticleIndex j = full.indices[static_cast<std::size_t>(s)];
        if (i >= fluid_ && j >= fluid_) break;  // ascending: the rest of a wall's row is walls
        filtered_.indices[static_cast<std::size_t>(k++)] = j;
      }
    }
    filtered_.offsets[static_cast<std::size_t>(n)] = k;
    filtered_.indices.resize(static_cast<std::size_t>(k));
    filtered_.generation = full.generation == 0 ? 0 : next_neighbour_list_generation();
  }

  long fluid_;
  double wall_volume_;  // dx^Dim
  std::shared_ptr<const WallStateRule<Dim>> rule_;
  std::vector<std::shared_ptr<const FluidTerm<Dim>>> terms_;
  std::shared_ptr<SphModel<Dim>> model_;
  StateLayout<Dim> layout_;
  std::vector<double> state_, derivative_;
  Eigen::VectorXd pressure_;
  NeighbourList filtered_;
  long filtered_build_ = -1;
};

}  // namespace molsph
