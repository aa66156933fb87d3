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
// The corrected formulations' step rule (their signal amplification) and correction counters, and
// the energy-rate probe, are computed by the ranks for their own particles in the same way.
//
// What this stage does not distribute (issue 15's next stage): the state itself (every rank
// holds it, and rank 0 broadcasts it at every evaluation: (2 Dim + 1) n doubles), the set-up, the
// integrator's vector operations and the outputs (rank 0).
#pragma once

#include <algorithm>
#include <array>
#include <chrono>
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
  /// local derivative and the counters of its owned particles; returns the outcome (never throws).
  mpi::Outcome evaluate(double t, const double* y_full) {
    // The serial rhs's first check, each rank on its own rows: the lowest rank that finds one
    // has the lowest such particle, which rank 0 reports (throw_first_failure).
    const long bad = SphSystem<Dim>::first_non_finite(ConstStateView<Dim>(full_.layout(), y_full), begin_, end_);
    if (bad >= 0) return {4, bad, SphSystem<Dim>::non_finite_message(bad)};
    return guarded([&] {
      load(y_full);
      local_system_->rhs(t, y_local_.data(), ydot_local_.data());
      counters_mine_ = local_system_->formulation().counters_of_range(first_owned_, first_owned_ + (end_ - begin_));
    });
  }

  /// The owned particles' amplification A_i of the time-step rule at the full state y.
  mpi::Outcome amplify(const double* y_full) {
    return guarded([&] {
      load(y_full);
      if (!local_system_->compute_amplification(y_local_.data()))
        throw std::logic_error("a formulation without signal amplification was asked for it");
    });
  }

  /// Gathers every rank's owned amplification onto rank 0's `amplification` (n values), and
  /// every rank's outcome; rank 0 throws the reported failure (reported_failure).
  void gather_amplification(const mpi::Outcome& mine, std::vector<double>* amplification) {
    block_layout(1, amplification_counts_, amplification_offsets_);
    const long owned = end_ - begin_;
    const double* send = nullptr;
    if (mine.code == 0) {
      send = local_system_->amplification().data() + first_owned_;
    } else {
      zeros_.assign(static_cast<std::size_t>(owned), 0.0);
      send = zeros_.data();
    }
    if (amplification) amplification->resize(static_cast<std::size_t>(n_));
    mpi::gather(send, owned, amplification ? amplification->data() : nullptr, amplification_counts_,
                amplification_offsets_);
    throw_first_failure(mpi::gather_outcomes(mine));
  }

  /// Gathers every rank's owned rows of its local derivative `local_dot` into rank 0's `full`
  /// (the full state's layout; null elsewhere). A failed rank sends zeros.
  void gather_rows(const mpi::Outcome& mine, const std::vector<double>& local_dot, double* full_dot) {
    const long owned = end_ - begin_;
    double* const ydot = full_dot;
    const std::array<StateBlock, 3> blocks = {StateBlock::velocity, StateBlock::position, StateBlock::density};
    const StateLayout<Dim>& full = full_.layout();
    for (const StateBlock b : blocks) {
      const long width = b == StateBlock::density ? 1 : Dim;
      std::vector<long>& counts = counts_[static_cast<std::size_t>(b)];
      std::vector<long>& offsets = offsets_[static_cast<std::size_t>(b)];
      block_layout(width, counts, offsets);
      const double* send = nullptr;
      if (mine.code == 0) {
        send = local_dot.data() + local_layout_.offset(b) + width * first_owned_;
      } else {
        zeros_.assign(static_cast<std::size_t>(width * owned), 0.0);
        send = zeros_.data();
      }
      mpi::gather(send, width * owned, ydot ? ydot + full.offset(b) : nullptr, counts, offsets);
    }
  }

  /// The formulation's part of the owned particles' derivative (no body forces: the energy
  /// probe's split), by a second local system of the same particles, so that the integration's
  /// system, its counters and its lists are untouched (system/energy_rate_probe.hpp).
  mpi::Outcome interact(double t, const double* y_full) {
    return guarded([&] {
      load(y_full);
      if (!probe_system_) {
        SceneSetup<Dim> sub = sub_setup();
        probe_system_ = make_system(sub, choices_, parameters_);
        probe_dot_.assign(static_cast<std::size_t>(local_layout_.size()), 0.0);
      }
      probe_system_->rhs(t, y_local_.data(), probe_dot_.data());
    });
  }
  void gather_interaction(const mpi::Outcome& mine, double* f_full) {
    gather_rows(mine, probe_dot_, f_full);
    throw_first_failure(mpi::gather_outcomes(mine));
  }

  /// The failure rank 0 reports among every rank's outcomes (in rank order), or null when all
  /// succeeded: the first non-finite state found in a rank's own rows (code 4), which is the
  /// lowest such particle since the blocks ascend, as the serial right-hand side reports it
  /// before anything else; otherwise the first failure in rank order. (A rank's local system
  /// also meets a non-finite halo particle, and reports it as its own failure: it must not win.)
  [[nodiscard]] static const mpi::Outcome* reported_failure(const std::vector<mpi::Outcome>& outcomes) {
    for (const mpi::Outcome& o : outcomes)
      if (o.code == 4) return &o;
    for (const mpi::Outcome& o : outcomes)
      if (o.code != 0) return &o;
    return nullptr;
  }
  /// The global numbers of the local particles (owned and halo, ascending) at the last evaluation.
  [[nodiscard]] const std::vector<long>& local() const { return local_; }

  /// Every rank's time for the last gathered evaluation (rank 0; empty elsewhere).
  [[nodiscard]] const std::vector<double>& last_seconds() const { return last_seconds_; }

  /// New blocks (bounds[r] .. bounds[r + 1] for rank r, as rank 0 decided them): the halo is
  /// selected and the local system composed afresh at the next evaluation. Changes no result.
  void set_bounds(const std::vector<long>& bounds) {
    bounds_ = bounds;
    begin_ = bounds_[static_cast<std::size_t>(mpi::rank())];
    end_ = bounds_[static_cast<std::size_t>(mpi::rank()) + 1];
    for (auto& c : counts_) c.clear();
    for (auto& o : offsets_) o.clear();
    amplification_counts_.clear();
    amplification_offsets_.clear();
    if (local_system_) builds_before_ += local_system_->neighbour_lists().builds();
    local_system_.reset();
    probe_system_.reset();
    local_.clear();
  }

  /// The formulation's counters of the last evaluation over all ranks' particles (rank 0).
  [[nodiscard]] const std::vector<double>& counters() const { return counters_; }

  /// Gathers every rank's owned rows into rank 0's `ydot` (full length; ignored elsewhere) and
  /// every rank's outcome; rank 0 throws the first failure in rank order. A rank whose
  /// evaluation failed sends zeros (every rank takes part in every gather).
  void gather(const mpi::Outcome& mine, double* ydot) {
    gather_rows(mine, ydot_local_, ydot);
    // The counters of every rank's own particles, combined as each counter says (sums of
    // counts and a minimum: the one-process run's values exactly).
    const std::vector<CounterReduction> reductions = full_.formulation().counter_reductions();
    if (!reductions.empty()) {
      const auto k = static_cast<long>(reductions.size());
      if (mine.code != 0 || static_cast<long>(counters_mine_.size()) != k)
        counters_mine_.assign(static_cast<std::size_t>(k), 0.0);
      const auto ranks = static_cast<long>(bounds_.size()) - 1;
      std::vector<long> counts(static_cast<std::size_t>(ranks), k), offsets;
      for (long r = 0; r < ranks; ++r) offsets.push_back(r * k);
      std::vector<double> all(static_cast<std::size_t>(ydot ? ranks * k : 0));
      mpi::gather(counters_mine_.data(), k, ydot ? all.data() : nullptr, counts, offsets);
      if (ydot) {
        counters_.assign(counters_mine_.size(), 0.0);
        for (long c = 0; c < k; ++c) {
          double v = all[static_cast<std::size_t>(c)];
          for (long r = 1; r < ranks; ++r) {
            const double w = all[static_cast<std::size_t>(r * k + c)];
            v = reductions[static_cast<std::size_t>(c)] == CounterReduction::sum ? v + w : std::min(v, w);
          }
          counters_[static_cast<std::size_t>(c)] = v;
        }
      }
    }
    throw_first_failure(mpi::gather_outcomes(mine));
  }

 private:
  void throw_first_failure(const std::vector<mpi::Outcome>& outcomes) {
    last_seconds_.clear();
    for (const mpi::Outcome& o : outcomes) last_seconds_.push_back(o.seconds);
    const mpi::Outcome* o = reported_failure(outcomes);
    if (!o) return;
    if (o->code == 1 || o->code == 4) throw UnstableError(o->message, o->particle);
    if (o->code == 2) throw std::bad_alloc();
    throw std::runtime_error(o->message);
  }

  /// The gather's layout of a block-wise quantity with `width` values a particle: rank r's
  /// counts[r] values land at offsets[r]. Filled once for the current blocks (set_bounds clears).
  void block_layout(long width, std::vector<long>& counts, std::vector<long>& offsets) const {
    if (!counts.empty()) return;
    for (std::size_t r = 0; r + 1 < bounds_.size(); ++r) {
      counts.push_back(width * (bounds_[r + 1] - bounds_[r]));
      offsets.push_back(width * bounds_[r]);
    }
  }

  /// Runs `work`, turning what it throws into this rank's outcome.
  template <class Work>
  mpi::Outcome guarded(Work&& work) {
    try {
      const auto start = std::chrono::steady_clock::now();
      work();
      mpi::Outcome ok;
      ok.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      return ok;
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

  /// The local state from the full one (the halo re-selected first if a particle moved far).
  void load(const double* y_full) {
    const ConstStateView<Dim> y(full_.layout(), y_full);
    if (!local_system_ || moved_past_margin(y)) select(y);
    StateView<Dim> yl(local_layout_, y_local_.data());
    for (long k = 0; k < local_layout_.particles; ++k) {
      const long i = local_[static_cast<std::size_t>(k)];
      yl.v.col(k) = y.v.col(i);
      yl.x.col(k) = y.x.col(i);
      yl.rho[k] = y.rho[i];
    }
  }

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

  /// The scene set-up of the local particles, without body forces.
  [[nodiscard]] SceneSetup<Dim> sub_setup() const {
    SceneSetup<Dim> sub;
    auto model = std::make_shared<SphModel<Dim>>(*setup_.model);
    model->mass.resize(static_cast<long>(local_.size()));
    for (std::size_t k = 0; k < local_.size(); ++k) model->mass[static_cast<long>(k)] = setup_.model->mass[local_[k]];
    sub.model = model;
    sub.dummy_walls = setup_.dummy_walls;
    return sub;
  }

  void compose() {
    SceneSetup<Dim> sub = sub_setup();
    for (const auto& f : full_.body_forces()) sub.forces.push_back(std::make_unique<BorrowedBodyForce<Dim>>(*f));
    probe_system_.reset();  // composed again, for the new set, when the energy probe asks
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
  std::unique_ptr<SphSystem<Dim>> probe_system_;  // the same particles, no body forces (interact)
  StateLayout<Dim> local_layout_;
  std::vector<double> y_local_, ydot_local_, probe_dot_, zeros_;
  Eigen::Matrix<double, Dim, Eigen::Dynamic> reference_;
  std::vector<std::pair<CellKey, long>> owned_cells_;
  std::array<std::vector<long>, 3> counts_, offsets_;
  std::vector<long> amplification_counts_, amplification_offsets_;
  std::vector<double> counters_mine_, counters_;
  std::vector<double> last_seconds_;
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
    const Stopwatch inside(distributed_seconds_);
    // The count lives on the full system, where the driver reads it.
    full_.restore_rhs_evaluations(full_.rhs_evaluations() + 1);
    if (balance_count_ == kBalanceEvery) rebalance();
    mpi::send_command(mpi::Command::rhs, t);
    mpi::broadcast(const_cast<double*>(y), size());  // NOLINT: MPI_Bcast reads the root's buffer
    own_->gather(own_->evaluate(t, y), ydot);
    const std::vector<double>& seconds = own_->last_seconds();
    busy_seconds_.resize(seconds.size(), 0.0);
    for (std::size_t r = 0; r < seconds.size(); ++r) busy_seconds_[r] += seconds[r];
    account_evaluations();
    ++balance_count_;
  }
  [[nodiscard]] long rebalances() const { return rebalances_; }
  /// Where rank 0's time went (summary.json; paper/performance.md's breakdown): inside the
  /// distributed calls (broadcast, its own evaluation, waiting for and gathering the others),
  /// and each rank's own work in them (right-hand sides, the corrected step rule's
  /// amplification, the energy probe). The integration time minus the first is rank 0's serial
  /// work, which every other rank waits through.
  [[nodiscard]] double distributed_seconds() const { return distributed_seconds_; }
  [[nodiscard]] const std::vector<double>& evaluation_seconds() const { return evaluation_seconds_; }
  /// The full system's rule; a formulation with signal amplification (the corrected ones) has
  /// every rank compute its particles' A_i at y first.
  [[nodiscard]] double stable_dt(const double* y, const double* ydot, double cfl) const override {
    if (!full_.formulation().amplifies_signals()) return full_.unamplified_stable_dt(y, ydot, cfl);
    const Stopwatch inside(distributed_seconds_);
    mpi::send_command(mpi::Command::amplification, 0.0);
    mpi::broadcast(const_cast<double*>(y), size());  // NOLINT: MPI_Bcast reads the root's buffer
    own_->gather_amplification(own_->amplify(y), &amplification_);
    account_evaluations();
    return full_.amplified_stable_dt(ConstStateView<Dim>(full_.layout(), y), ConstStateView<Dim>(full_.layout(), ydot),
                                     cfl, amplification_);
  }
  /// The formulation's counters of the last evaluation, over every rank's particles.
  [[nodiscard]] const std::vector<double>& counters() const { return own_->counters(); }

  /// The formulation's part of the right-hand side at (t, y) into `f` (full length), every rank
  /// evaluating its own particles: the energy probe's input (EnergyRateProbe::rate).
  void interaction_derivative(double t, const double* y, double* f) {
    const Stopwatch inside(distributed_seconds_);
    mpi::send_command(mpi::Command::interaction, t);
    mpi::broadcast(const_cast<double*>(y), size());  // NOLINT: MPI_Bcast reads the root's buffer
    own_->gather_interaction(own_->interact(t, y), f);
    account_evaluations();
  }
  void check_state(double t, const double* y) const override { full_.check_state(t, y); }
  [[nodiscard]] std::optional<KinematicLayout> kinematics() const override { return full_.kinematics(); }
  void absolute_tolerances(double atol_v, double atol_x, double atol_rho, double* out) const override {
    full_.absolute_tolerances(atol_v, atol_x, atol_rho, out);
  }

 private:
  // Load balance: every kBalanceEvery evaluations, blocks sized so that every rank's predicted
  // time per evaluation is the same: rank r's measured time per particle c_r, n_r = T / c_r,
  // sum n_r = n. (Rank 0's own work between evaluations - the integrator, the step rule, the
  // outputs - does not enter: the other ranks wait for its broadcast, so it overlaps nothing.)
  // Applied when it shortens the slowest rank's predicted time by 5 % or more. The blocks
  // change no result (file header); the timings make them differ between runs.
  static constexpr long kBalanceEvery = 40;
  void rebalance() {
    const std::vector<long>& bounds = own_->bounds();
    const auto ranks = static_cast<long>(bounds.size()) - 1;
    const auto count = static_cast<double>(balance_count_);
    std::vector<double> speed(static_cast<std::size_t>(ranks));  // particles per second of evaluation
    double slowest = 0.0, speed_sum = 0.0;
    for (long r = 0; r < ranks; ++r) {
      const auto rr = static_cast<std::size_t>(r);
      const double per_evaluation = busy_seconds_.size() == static_cast<std::size_t>(ranks) ? busy_seconds_[rr] / count : 0.0;
      const auto owned = static_cast<double>(bounds[rr + 1] - bounds[rr]);
      speed[rr] = per_evaluation > 0.0 && owned > 0.0 ? owned / per_evaluation : 0.0;
      speed_sum += speed[rr];
      slowest = std::max(slowest, per_evaluation);
    }
    balance_count_ = 0;
    busy_seconds_.assign(busy_seconds_.size(), 0.0);
    const auto n = static_cast<double>(bounds.back());
    if (speed_sum <= 0.0 || std::count(speed.begin(), speed.end(), 0.0) > 0) return;
    const double target = n / speed_sum;  // T
    if (target > 0.95 * slowest) return;
    std::vector<long> next = {0};
    double edge = 0.0;
    for (long r = 0; r < ranks; ++r) {
      const auto rr = static_cast<std::size_t>(r);
      edge += target * speed[rr];
      // At least one particle a rank, the last block ends at n.
      const long b = r + 1 == ranks ? bounds.back()
                                    : std::clamp(std::lround(edge), next.back() + 1, bounds.back() - (ranks - r - 1));
      next.push_back(b);
    }
    if (next == bounds) return;
    mpi::send_command(mpi::Command::rebalance, 0.0);
    std::vector<double> message;
    for (const long b : next) message.push_back(static_cast<double>(b));  // exact below 2^53
    mpi::broadcast(message.data(), static_cast<long>(message.size()));
    own_->set_bounds(next);
    ++rebalances_;
  }

  /// Adds every rank's time of the last gathered command to evaluation_seconds_.
  void account_evaluations() const {
    const std::vector<double>& seconds = own_->last_seconds();
    evaluation_seconds_.resize(seconds.size(), 0.0);
    for (std::size_t r = 0; r < seconds.size(); ++r) evaluation_seconds_[r] += seconds[r];
  }

  /// Adds the seconds of its scope to `total`.
  class Stopwatch {
   public:
    explicit Stopwatch(double& total) : total_(total), start_(std::chrono::steady_clock::now()) {}
    ~Stopwatch() { total_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count(); }
    Stopwatch(const Stopwatch&) = delete;
    Stopwatch& operator=(const Stopwatch&) = delete;

   private:
    double& total_;
    std::chrono::steady_clock::time_point start_;
  };

  SphSystem<Dim>& full_;
  std::unique_ptr<RankSlice<Dim>> own_;
  mutable double distributed_seconds_ = 0.0;
  mutable std::vector<double> evaluation_seconds_;
  long balance_count_ = 0;
  std::vector<double> busy_seconds_;
  long rebalances_ = 0;
  mutable std::vector<double> amplification_;  // A_i of every fluid particle, gathered
  bool released_ = false;
};

/// Ranks > 0: evaluate their block at every state rank 0 broadcasts, until it says stop.
template <int Dim>
void serve_right_hand_sides(RankSlice<Dim>& slice, long state_size) {
  std::vector<double> y(static_cast<std::size_t>(state_size));
  for (;;) {
    double t = 0.0;
    const mpi::Command command = mpi::receive_command(t);
    if (command == mpi::Command::stop) return;
    if (command == mpi::Command::rebalance) {
      std::vector<double> message(slice.bounds().size());
      mpi::broadcast(message.data(), static_cast<long>(message.size()));
      std::vector<long> bounds;
      for (const double b : message) bounds.push_back(std::lround(b));
      slice.set_bounds(bounds);
      continue;
    }
    mpi::broadcast(y.data(), state_size);
    // Rank 0 throws a failure; this rank waits for the next command.
    if (command == mpi::Command::rhs) slice.gather(slice.evaluate(t, y.data()), nullptr);
    else if (command == mpi::Command::amplification) slice.gather_amplification(slice.amplify(y.data()), nullptr);
    else slice.gather_interaction(slice.interact(t, y.data()), nullptr);
  }
}

}  // namespace molsph
