// The right-hand side spread over MPI ranks (issue 15, first stage: the state replicated, the
// work distributed). Rank 0 runs the driver and the integrator exactly as a serial run does;
// its OdeSystem is a DistributedSphSystem, whose rhs() broadcasts the state y and lets every
// rank evaluate the particles it owns (a RankSlice), then gathers the owned derivatives into
// ydot. The other ranks sit in serve_right_hand_sides() until rank 0 says stop.
//
// Why the result is the serial run's, bit for bit, at any rank count:
//  - a rank evaluates its owned particles inside a local system (make_system on a sub-set of the
//    scene's particles) that holds the owned particles and a halo of every particle within
//    `hops` kernel supports of them, all in the global numbering's order (a sub-sequence of it);
//  - a formulation's derivative of particle i depends on particles at most `hops` supports away
//    (dependency_hops: 2, as a neighbour's own sums enter, e.g. its XSPH velocity; one more with
//    wall particles whose state is extrapolated from the fluid), so the owned rows see exactly
//    the particles the full system's rows see;
//  - neighbour rows are ascending in the particle number (neighbour/cell_list.hpp), pairs
//    outside the support add exact zeros, and a Verlet list's reuse changes no bit
//    (system/sph_system.hpp): each owned row sums the same terms in the same order as the full
//    system's row, whatever the halo, the local numbering or the list's rebuild times.
// Hence every integrator, adaptive ones included, takes the serial run's steps: the integrator's
// norms are computed by rank 0 on the whole state.
//
// What this stage does not distribute (issue 15's next stage): the state itself (every rank
// holds it, and rank 0 broadcasts it at every evaluation: (2 Dim + 1) n doubles), the set-up, the
// integrator's vector operations and the outputs (rank 0).
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <memory>
#include <new>
#include <string>
#include <utility>
#include <vector>

#include <fmt/format.h>

#include "molsph/core/error.hpp"
#include "molsph/core/mpi_world.hpp"
#include "molsph/system/make_system.hpp"

namespace molsph {

/// A body force owned by the full system, lent to a local system (the forces hold no
/// per-particle state: each particle's force depends on that particle alone).
template <int Dim>
class BorrowedBodyForce final : public BodyForce<Dim> {
 public:
  explicit BorrowedBodyForce(BodyForce<Dim>& owner) : owner_(owner) {}
  [[nodiscard]] const char* name() const override { return owner_.name(); }
  void add(double t, const ConstStateView<Dim>& y,
           Eigen::Ref<Eigen::Matrix<double, Dim, Eigen::Dynamic>> acceleration) override {
    owner_.add(t, y, acceleration);
  }

 private:
  BodyForce<Dim>& owner_;
};

/// How many kernel supports away a particle's derivative can reach (see the file header).
/// Two without walls in the sums: a neighbour's own sums enter particle i's derivative through
/// XSPH (its smoothed velocity u_j in the continuity equation, eq. 29), the density diffusion
/// (its renormalised gradient) and the corrections (its correction matrix). Three with them:
/// a wall particle's state is extrapolated from the fluid around it, and it enters a
/// neighbour's sums. (Found the hard way: with one hop, the drop's XSPH made one particle's
/// drho/dt differ by 4 %.)
inline int dependency_hops(bool walls_in_sums) { return walls_in_sums ? 3 : 2; }

/// The particles one rank evaluates: the block [begin, end) of the global numbering
/// (n r / R .. n (r + 1) / R: with the scenes' lattice or Morton orders, a compact region),
/// inside a local system over those particles and their halo.
template <int Dim>
class RankSlice {
 public:
  /// `setup` is the scene's (its forces already moved into `full`, which lends them).
  RankSlice(const SceneSetup<Dim>& setup, SphSystem<Dim>& full, SystemChoices choices, ParameterSet parameters,
            int rank, int ranks)
      : setup_(setup), full_(full), choices_(std::move(choices)), parameters_(std::move(parameters)),
        n_(full.layout().particles) {
    for (int r = 0; r <= ranks; ++r) bounds_.push_back(n_ * r / ranks);
    begin_ = bounds_[static_cast<std::size_t>(rank)];
    end_ = bounds_[static_cast<std::size_t>(rank) + 1];
    const double support = 2.0 * setup.model->h;
    margin_ = 0.5 * support;
    reach_ = dependency_hops(setup.dummy_walls != nullptr) * support + margin_;
  }

  [[nodiscard]] long begin() const { return begin_; }
  [[nodiscard]] long end() const { return end_; }
  [[nodiscard]] const std::vector<long>& bounds() const { return bounds_; }
  /// Particles in the local system (owned and halo) at the last evaluation.
  [[nodiscard]] long local_particles() const { return static_cast<long>(local_.size()); }
  [[nodiscard]] long halo_selections() const { return selections_; }
  [[nodiscard]] long neighbour_builds() const { return builds_before_ + (local_system_ ? local_system_->neighbour_lists().builds() : 0); }

  /// The owned particles' derivative at the full state y: fills the owned rows of this rank's
  /// local derivative (owned_derivative()) and returns the outcome (never throws).
  mpi::Outcome evaluate(double t, const double* y_full) {
    try {
      const ConstStateView<Dim> y(full_.layout(), y_full);
      if (!local_system_ || moved_past_margin(y)) select(y);
      StateView<Dim> yl(local_layout_, y_local_.data());
      for (long k = 0; k < local_layout_.particles; ++k) {
        const long i = local_[static_cast<std::size_t>(k)];
        yl.v.col(k) = y.v.col(i);
        yl.x.col(k) = y.x.col(i);
        yl.rho[k] = y.rho[i];
      }
      local_system_->rhs(t, y_local_.data(), ydot_local_.data());
      return {};
    } catch (const UnstableError& e) {
      const long k = e.particle();
      return {1, k >= 0 && k < local_layout_.particles ? local_[static_cast<std::size_t>(k)] : -1,
              fmt::format("rank {}: {}", mpi::rank(), e.what())};
    } catch (const std::bad_alloc&) {
      return {2, -1, fmt::format("rank {}: out of memory (std::bad_alloc)", mpi::rank())};
    } catch (const std::exception& e) {
      return {3, -1, fmt::format("rank {}: {}", mpi::rank(), e.what())};
    }
  }

  /// Gathers every rank's owned rows into rank 0's `ydot` (full length; ignored elsewhere) and
  /// every rank's outcome; rank 0 throws the first failure in rank order. A rank whose
  /// evaluation failed sends zeros (every rank takes part in every gather).
  void gather(const mpi::Outcome& mine, double* ydot) {
    const long owned = end_ - begin_;
    const std::array<StateBlock, 3> blocks = {StateBlock::velocity, StateBlock::position, StateBlock::density};
    const StateLayout<Dim>& full = full_.layout();
    for (const StateBlock b : blocks) {
      const long width = b == StateBlock::density ? 1 : Dim;
      std::vector<long>& counts = counts_[static_cast<std::size_t>(b)];
      std::vector<long>& offsets = offsets_[static_cast<std::size_t>(b)];
      if (counts.empty())
        for (std::size_t r = 0; r + 1 < bounds_.size(); ++r) {
          counts.push_back(width * (bounds_[r + 1] - bounds_[r]));
          offsets.push_back(width * bounds_[r]);
        }
      const double* send = nullptr;
      if (mine.code == 0) {
        send = ydot_local_.data() + local_layout_.offset(b) + width * first_owned_;
      } else {
        zeros_.assign(static_cast<std::size_t>(Dim * owned), 0.0);
        send = zeros_.data();
      }
      mpi::gather(send, width * owned, ydot ? ydot + full.offset(b) : nullptr, counts, offsets);
    }
    const std::vector<mpi::Outcome> outcomes = mpi::gather_outcomes(mine);
    for (const mpi::Outcome& o : outcomes) {
      if (o.code == 0) continue;
      if (o.code == 1) throw UnstableError(o.message, o.particle);
      if (o.code == 2) throw std::bad_alloc();
      throw std::runtime_error(o.message);
    }
  }

 private:
  [[nodiscard]] bool moved_past_margin(const ConstStateView<Dim>& y) const {
    const double limit = 0.25 * margin_ * margin_;  // (margin / 2)^2
    for (long i = 0; i < n_; ++i)
      if ((y.x.col(i) - reference_.col(i)).squaredNorm() > limit) return true;
    return false;
  }

  using CellKey = std::uint64_t;
  [[nodiscard]] std::array<long, Dim> cell_of(const Eigen::Matrix<double, Dim, 1>& x) const {
    std::array<long, Dim> c{};
    for (int d = 0; d < Dim; ++d) c[static_cast<std::size_t>(d)] = static_cast<long>(std::floor(x[d] / reach_));
    return c;
  }
  [[nodiscard]] static CellKey key_of(const std::array<long, Dim>& c) {
    CellKey k = 0;
    for (int d = 0; d < Dim; ++d)  // 21 bits a coordinate, offset to be non-negative
      k = (k << 21) | (static_cast<CellKey>(c[static_cast<std::size_t>(d)] + (1L << 20)) & ((CellKey{1} << 21) - 1));
    return k;
  }

  /// The local set: the owned block and every particle within reach_ of an owned one, in the
  /// global order; the local system is composed afresh when the set changes.
  void select(const ConstStateView<Dim>& y) {
    ++selections_;
    reference_ = y.x;
    owned_cells_.clear();
    for (long i = begin_; i < end_; ++i) owned_cells_.emplace_back(key_of(cell_of(y.x.col(i))), i);
    std::sort(owned_cells_.begin(), owned_cells_.end());
    const double reach2 = reach_ * reach_;
    const auto near_owned = [&](long j) {
      const Eigen::Matrix<double, Dim, 1> xj = y.x.col(j);
      const std::array<long, Dim> c = cell_of(xj);
      std::array<long, Dim> o{};
      const int cells = Dim == 2 ? 9 : 27;
      for (int m = 0; m < cells; ++m) {
        int rest = m;
        for (int d = 0; d < Dim; ++d) {
          o[static_cast<std::size_t>(d)] = c[static_cast<std::size_t>(d)] + rest % 3 - 1;
          rest /= 3;
        }
        const CellKey k = key_of(o);
        auto it = std::lower_bound(owned_cells_.begin(), owned_cells_.end(), std::pair<CellKey, long>{k, -1});
        for (; it != owned_cells_.end() && it->first == k; ++it)
          if ((y.x.col(it->second) - xj).squaredNorm() < reach2) return true;
      }
      return false;
    };
    std::vector<long> chosen;
    chosen.reserve(local_.size());
    for (long j = 0; j < n_; ++j)
      if ((j >= begin_ && j < end_) || near_owned(j)) chosen.push_back(j);
    if (local_system_ && chosen == local_) return;  // the same set: keep the system and its lists
    local_ = std::move(chosen);
    first_owned_ = static_cast<long>(std::lower_bound(local_.begin(), local_.end(), begin_) - local_.begin());
    compose();
  }

  void compose() {
    SceneSetup<Dim> sub;
    auto model = std::make_shared<SphModel<Dim>>(*setup_.model);
    model->mass.resize(static_cast<long>(local_.size()));
    for (std::size_t k = 0; k < local_.size(); ++k) model->mass[static_cast<long>(k)] = setup_.model->mass[local_[k]];
    sub.model = model;
    sub.dummy_walls = setup_.dummy_walls;
    for (const auto& f : full_.body_forces()) sub.forces.push_back(std::make_unique<BorrowedBodyForce<Dim>>(*f));
    if (local_system_) builds_before_ += local_system_->neighbour_lists().builds();
    local_system_ = make_system(sub, choices_, parameters_);
    local_layout_ = local_system_->layout();
    y_local_.assign(static_cast<std::size_t>(local_layout_.size()), 0.0);
    ydot_local_.assign(static_cast<std::size_t>(local_layout_.size()), 0.0);
  }

  const SceneSetup<Dim>& setup_;
  SphSystem<Dim>& full_;
  SystemChoices choices_;
  ParameterSet parameters_;
  long n_;
  std::vector<long> bounds_;
  long begin_ = 0, end_ = 0;
  double margin_ = 0.0, reach_ = 0.0;
  std::vector<long> local_;  // global numbers of the local particles, ascending
  long first_owned_ = 0;     // local index of particle begin_
  std::unique_ptr<SphSystem<Dim>> local_system_;
  StateLayout<Dim> local_layout_;
  std::vector<double> y_local_, ydot_local_, zeros_;
  Eigen::Matrix<double, Dim, Eigen::Dynamic> reference_;
  std::vector<std::pair<CellKey, long>> owned_cells_;
  std::array<std::vector<long>, 3> counts_, offsets_;
  long selections_ = 0;
  long builds_before_ = 0;
};

/// Rank 0's ODE system of a distributed run: the full system for everything but the pair
/// loops, which every rank evaluates for its own block (see the file header).
template <int Dim>
class DistributedSphSystem final : public OdeSystem {
 public:
  DistributedSphSystem(SphSystem<Dim>& full, std::unique_ptr<RankSlice<Dim>> own)
      : full_(full), own_(std::move(own)) {}
  ~DistributedSphSystem() override { release(); }
  DistributedSphSystem(const DistributedSphSystem&) = delete;
  DistributedSphSystem& operator=(const DistributedSphSystem&) = delete;

  /// Sends the other ranks home (once; also on destruction, so that no path leaves them waiting).
  void release() noexcept {
    if (released_) return;
    released_ = true;
    try {
      mpi::send_command(mpi::Command::stop, 0.0);
    } catch (...) {
    }
  }

  [[nodiscard]] const RankSlice<Dim>& slice() const { return *own_; }
  [[nodiscard]] long size() const override { return full_.size(); }

  void rhs(double t, const double* y, double* ydot) override {
    // The count lives on the full system, where the driver reads it.
    full_.restore_rhs_evaluations(full_.rhs_evaluations() + 1);
    SphSystem<Dim>::require_finite(ConstStateView<Dim>(full_.layout(), y));  // as the serial rhs, first
    mpi::send_command(mpi::Command::rhs, t);
    mpi::broadcast(const_cast<double*>(y), size());  // NOLINT: MPI_Bcast reads the root's buffer
    own_->gather(own_->evaluate(t, y), ydot);
  }
  [[nodiscard]] double stable_dt(const double* y, const double* ydot, double cfl) const override {
    return full_.unamplified_stable_dt(y, ydot, cfl);
  }
  void check_state(double t, const double* y) const override { full_.check_state(t, y); }
  [[nodiscard]] std::optional<KinematicLayout> kinematics() const override { return full_.kinematics(); }
  void absolute_tolerances(double atol_v, double atol_x, double atol_rho, double* out) const override {
    full_.absolute_tolerances(atol_v, atol_x, atol_rho, out);
  }

 private:
  SphSystem<Dim>& full_;
  std::unique_ptr<RankSlice<Dim>> own_;
  bool released_ = false;
};

/// Ranks > 0: evaluate their block at every state rank 0 broadcasts, until it says stop.
template <int Dim>
void serve_right_hand_sides(RankSlice<Dim>& slice, long state_size) {
  std::vector<double> y(static_cast<std::size_t>(state_size));
  for (;;) {
    double t = 0.0;
    if (mpi::receive_command(t) != mpi::Command::rhs) return;
    mpi::broadcast(y.data(), state_size);
    const mpi::Outcome outcome = slice.evaluate(t, y.data());
    slice.gather(outcome, nullptr);  // rank 0 throws a failure; this rank waits for the next command
  }
}

}  // namespace molsph
