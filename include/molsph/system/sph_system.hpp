// An SPH particle system as an ODE system: the method-of-lines right-hand side handed to every
// integrator. It composes what the scene asked for, once, at set-up:
//   neighbour lists (a Verlet list over a search) -> formulation pair loops -> body forces,
// with, for a scene whose walls are particles inside the sums (dummy walls), the formulation
// evaluated on fluid and wall particles together (system/wall_particles_in_sums.hpp).
// rhs() is a pure function of y: the Verlet list only decides whether to re-search, and a reused
// list gives the same bits as a fresh one (see verlet_list.hpp).
#pragma once

#include <cmath>
#include <limits>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <fmt/format.h>

#include "molsph/core/error.hpp"
#include "molsph/core/ode_system.hpp"
#include "molsph/core/parallel.hpp"
#include "molsph/core/state_layout.hpp"
#include "molsph/formulation/formulation.hpp"
#include "molsph/neighbour/verlet_list.hpp"
#include "molsph/physics/body_force.hpp"
#include "molsph/physics/sph_model.hpp"
#include "molsph/system/wall_particles_in_sums.hpp"

namespace molsph {

template <int Dim>
class SphSystem final : public OdeSystem {
 public:
  /// `formulation` is made for `model`, or - with `walls` - for walls->model(), the fluid and
  /// the wall particles together.
  SphSystem(std::shared_ptr<const SphModel<Dim>> model, std::unique_ptr<Formulation<Dim>> formulation,
            std::unique_ptr<NeighbourSearch<Dim>> search, double support_radius, double skin,
            std::unique_ptr<WallParticlesInSums<Dim>> walls = nullptr)
      : model_(std::move(model)), layout_{model_->particles()}, formulation_(std::move(formulation)),
        neighbours_(std::move(search), support_radius, skin), walls_(std::move(walls)) {}

  void add_body_force(std::unique_ptr<BodyForce<Dim>> force) { forces_.push_back(std::move(force)); }

  [[nodiscard]] long size() const override { return layout_.size(); }
  [[nodiscard]] const StateLayout<Dim>& layout() const { return layout_; }
  [[nodiscard]] const SphModel<Dim>& model() const { return *model_; }
  [[nodiscard]] Formulation<Dim>& formulation() { return *formulation_; }
  [[nodiscard]] const Formulation<Dim>& formulation() const { return *formulation_; }
  [[nodiscard]] const VerletList<Dim>& neighbour_lists() const { return neighbours_; }
  void restore_neighbour_builds(long count) { neighbours_.restore_builds(count); }
  /// The Verlet list's count and reference positions as a checkpoint carries them (VerletList::restore).
  void restore_neighbour_lists(long builds, const std::vector<double>& reference) {
    // The list is over the fluid, or over fluid and wall particles with walls in the sums.
    const long fluid_and_walls = layout_.particles + (walls_ ? walls_->walls() : 0);
    if (!reference.empty() && static_cast<long>(reference.size()) != Dim * fluid_and_walls)
      throw InputError(fmt::format("{} neighbour-list reference coordinates for {} particles", reference.size(),
                                   fluid_and_walls));
    neighbours_.restore(builds, Eigen::Map<const Eigen::Matrix<double, Dim, Eigen::Dynamic>>(
                                    reference.data(), Dim, static_cast<long>(reference.size()) / Dim));
  }
  [[nodiscard]] const std::vector<std::unique_ptr<BodyForce<Dim>>>& body_forces() const { return forces_; }
  /// Hands the body forces over (to a system composed afresh for re-numbered particles: they
  /// hold no per-particle state); this system has none afterwards.
  [[nodiscard]] std::vector<std::unique_ptr<BodyForce<Dim>>> release_body_forces() {
    std::vector<std::unique_ptr<BodyForce<Dim>>> f = std::move(forces_);
    forces_.clear();
    return f;
  }
  /// The wall particles inside the sums, or null (walls that act as body forces, or none).
  [[nodiscard]] const WallParticlesInSums<Dim>* walls_in_sums() const { return walls_.get(); }

  void rhs(double t, const double* y_data, double* ydot_data) override {
    ++rhs_evaluations_;
    const ConstStateView<Dim> y(layout_, y_data);
    StateView<Dim> dydt(layout_, ydot_data);
    require_finite(y);
    if (walls_) {
      const NeighbourList& nl = walls_->load(y, neighbours_);
      StateView<Dim> extended = walls_->derivative();
      formulation_->evaluate(walls_->state(), nl, extended);
      walls_->copy_fluid_derivative(dydt);
    } else {
      const NeighbourList& nl = neighbours_.update(y.x);
      formulation_->evaluate(y, nl, dydt);
    }
    for (auto& f : forces_) f->add(t, y, dydt.v);
  }

  /// Time-step rule for the fixed-step methods (documented in paper/methods.md):
  ///   dt = cfl * min_i min( h / (A_i (c_i + |v_i|)),  sqrt(h / |a_i|) )
  /// an acoustic CFL condition on the signal speed c + |v| and Monaghan's force condition, with
  /// A_i >= 1 the formulation's amplification of the fastest signal at particle i (the norm of
  /// its gradient correction for the corrected formulations, Formulation::signal_amplification;
  /// 1 for standard SPH, whose rule is the kernel's own and costs nothing extra). A pure
  /// function of y: the amplification is computed at y from a neighbour list valid for y.
  [[nodiscard]] double stable_dt(const double* y_data, const double* ydot_data,
                                 double cfl) const override {
    if (compute_amplification(y_data))
      return amplified_stable_dt(ConstStateView<Dim>(layout_, y_data), ConstStateView<Dim>(layout_, ydot_data), cfl,
                                 amplification_);
    return unamplified_stable_dt(y_data, ydot_data, cfl);
  }

  /// The amplification A_i of the time-step rule at y into amplification() (the fluid's rows
  /// first; with walls in the sums the wall rows follow); false, and nothing computed, for a
  /// formulation without one (standard SPH).
  bool compute_amplification(const double* y_data) const {
    const ConstStateView<Dim> y(layout_, y_data);
    if (walls_) {
      // The amplification of the operators with the walls in the sums.
      const NeighbourList& nl = walls_->load(y, neighbours_);
      const auto n = static_cast<std::size_t>(walls_->state().particles());
      if (amplification_.size() != n) amplification_.assign(n, 1.0);
      return formulation_->signal_amplification(walls_->state(), nl, amplification_);
    }
    if (amplification_.size() != static_cast<std::size_t>(y.particles()))
      amplification_.assign(static_cast<std::size_t>(y.particles()), 1.0);
    return formulation_->signal_amplification(y, neighbours_.update(y.x), amplification_);
  }
  [[nodiscard]] const std::vector<double>& amplification() const { return amplification_; }

  /// stable_dt with A_i = 1: the rule of a formulation without amplification (standard SPH),
  /// which needs no neighbour list.
  [[nodiscard]] double unamplified_stable_dt(const double* y_data, const double* ydot_data, double cfl) const {
    return step_rule(ConstStateView<Dim>(layout_, y_data), ConstStateView<Dim>(layout_, ydot_data), cfl,
                     [](long) { return 1.0; });
  }

  /// stable_dt with the amplification `amplification[i]` = A_i of each fluid particle.
  [[nodiscard]] double amplified_stable_dt(const ConstStateView<Dim>& y, const ConstStateView<Dim>& dydt, double cfl,
                                           const std::vector<double>& amplification) const {
    return step_rule(y, dydt, cfl, [&](long i) { return amplification[static_cast<std::size_t>(i)]; });
  }

  /// The rule of stable_dt, cfl * min_i min(h / (A_i s_i), sqrt(h / |a_i|)) with s_i = c_i + |v_i|,
  /// taken as cfl * min(h / max_i (A_i s_i), sqrt(h / max_i |a_i|)): division and sqrt are
  /// correctly rounded, hence monotone, so the two are the same number, and the second costs
  /// one division and one root in all instead of two divisions and two roots a particle (the
  /// rule was 5 % of rank 0's time on 2 ranks, 1e5 particles). Maxima skip a NaN as the minima
  /// did (x > m is false for it); the candidates are >= 0, so no signed zero can differ between
  /// block orders: the result is the particle-by-particle loop's, bit for bit, at any thread count.
  template <class Amplification>
  [[nodiscard]] double step_rule(const ConstStateView<Dim>& y, const ConstStateView<Dim>& dydt, double cfl,
                                 Amplification&& amplification) const {
    struct Maxima {
      double signal = 0.0, acceleration = 0.0;
    };
    const auto maxima = parallel::per_block<Maxima>(y.particles(), [&](long begin, long end) {
      Maxima m;
      for (long i = begin; i < end; ++i) {
        const double signal = amplification(i) * (model_->eos.sound_speed(y.rho[i]) + y.v.col(i).norm());
        const double a = dydt.v.col(i).norm();
        if (signal > m.signal) m.signal = signal;
        if (a > m.acceleration) m.acceleration = a;
      }
      return m;
    });
    Maxima all;
    for (const Maxima& m : maxima) {
      if (m.signal > all.signal) all.signal = m.signal;
      if (m.acceleration > all.acceleration) all.acceleration = m.acceleration;
    }
    const double h = model_->h;
    double dt = h / all.signal;  // +inf for no particle or no signal, as the loop's start
    if (all.acceleration > 0.0) dt = std::min(dt, std::sqrt(h / all.acceleration));
    return cfl * dt;
  }

  void check_state(double t, const double* y_data) const override {
    const ConstStateView<Dim> y(layout_, y_data);
    require_finite(y);
    // The lowest failing particle, and for it the first failing test, as the serial loops
    // (domain, then density, for each particle in turn; then the containment) report it.
    const long n = y.particles();
    const auto outside = [&](long i) {
      const auto xi = y.x.col(i);
      return (xi.array() < model_->domain_lo.array()).any() || (xi.array() > model_->domain_hi.array()).any();
    };
    const long bad = parallel::first_index(n, [&](long i) { return outside(i) || !(y.rho[i] > 0.0); });
    if (bad >= 0) {
      if (outside(bad))
        throw UnstableError(fmt::format("particle {} left the domain at t = {:.6g}", bad, t), bad);
      throw UnstableError(fmt::format("particle {} has non-positive density at t = {:.6g}", bad, t), bad);
    }
    if (const auto* region = model_->containment.get()) {
      const long i = parallel::first_index(n, [&](long k) { return !region->violation(y.x.col(k)).empty(); });
      if (i >= 0)
        throw UnstableError(fmt::format("particle {} {} at t = {:.6g}", i, region->violation(y.x.col(i)), t), i);
    }
  }

  [[nodiscard]] std::optional<KinematicLayout> kinematics() const override { return layout_.kinematics(); }

  void absolute_tolerances(double atol_v, double atol_x, double atol_rho, double* out) const override {
    StateView<Dim> tol(layout_, out);
    tol.v.setConstant(atol_v);
    tol.x.setConstant(atol_x);
    tol.rho.setConstant(atol_rho);
  }

  /// Throws UnstableError naming the lowest particle with a non-finite state.
  static void require_finite(const ConstStateView<Dim>& y) {
    const long i = first_non_finite(y, 0, y.particles());
    if (i >= 0) throw UnstableError(non_finite_message(i), i);
  }
  /// The lowest particle of [begin, end) with a non-finite state, or -1.
  [[nodiscard]] static long first_non_finite(const ConstStateView<Dim>& y, long begin, long end) {
    const long k = parallel::first_index(end - begin, [&](long m) {
      const long i = begin + m;
      return !y.v.col(i).allFinite() || !y.x.col(i).allFinite() || !std::isfinite(y.rho[i]);
    });
    return k >= 0 ? begin + k : -1;
  }
  [[nodiscard]] static std::string non_finite_message(long i) {
    return fmt::format("particle {} has a non-finite state", i);
  }

 private:

  std::shared_ptr<const SphModel<Dim>> model_;
  StateLayout<Dim> layout_;
  std::unique_ptr<Formulation<Dim>> formulation_;
  // The Verlet list is a cache of the search: stable_dt (const) brings it up to date for its
  // state too, which changes when it is rebuilt but never a result (a reused list gives the
  // same bits as a fresh one).
  mutable VerletList<Dim> neighbours_;
  mutable std::vector<double> amplification_;  // A_i of stable_dt, scratch
  std::vector<std::unique_ptr<BodyForce<Dim>>> forces_;
  // Scratch rebuilt from y at every use (so stable_dt, const, may use it too); null without
  // wall particles in the sums.
  std::unique_ptr<WallParticlesInSums<Dim>> walls_;
};

}  // namespace molsph
