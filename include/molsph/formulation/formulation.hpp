// A spatial discretisation of eq. (1): given the state and its neighbour lists, fill dy/dt.
// Each formulation of the paper is one class implementing this, in its own file:
//   standard_sph.hpp            (eq. 22-29)
//   corrected_sph.hpp           (eq. 30-33)
//   standard_corrected_sph.hpp  (eq. 34-35)
#pragma once

#include <span>
#include <string>
#include <vector>

#include "molsph/core/state_layout.hpp"
#include "molsph/neighbour/neighbour_list.hpp"

namespace molsph {

/// How a per-evaluation counter combines over parts of the particles.
enum class CounterReduction { sum, min };

template <int Dim>
class Formulation {
 public:
  virtual ~Formulation() = default;
  [[nodiscard]] virtual const char* name() const = 0;

  /// Overwrites every entry of dydt with the interaction terms (body forces are added after
  /// by the system). `neighbours` lists, for each particle, at least every particle within the
  /// kernel support, in ascending order; extra pairs beyond the support contribute exactly 0.
  virtual void evaluate(const ConstStateView<Dim>& y, const NeighbourList& neighbours,
                        StateView<Dim>& dydt) = 0;

  /// Per-evaluation counters a formulation reports in series.csv (e.g. particles whose
  /// correction fell back). Names are fixed at construction; values refer to the last call.
  [[nodiscard]] virtual std::vector<std::string> counter_names() const { return {}; }
  [[nodiscard]] virtual std::vector<double> counters() const { return {}; }
  /// The same counters over the particles [begin, end) only (a run on several ranks combines
  /// each rank's own particles' by counter_reductions()).
  [[nodiscard]] virtual std::vector<double> counters_of_range(long /*begin*/, long /*end*/) const { return {}; }
  /// How each counter combines over parts of the particles: a sum or a minimum.
  [[nodiscard]] virtual std::vector<CounterReduction> counter_reductions() const { return {}; }

  /// True when signal_amplification computes something (the corrected formulations).
  [[nodiscard]] virtual bool amplifies_signals() const { return false; }

  /// For the time-step rule (SphSystem::stable_dt): fills amplification[i] >= 1, the factor by
  /// which this discretisation raises the fastest signal of particle i above the h / (c + |v|)
  /// of the kernel's own operators, for the state y (a pure function of y: `neighbours` is a
  /// list valid for y). A formulation whose operators are the kernel's own (standard SPH)
  /// fills nothing and returns false: factor 1 everywhere, nothing computed.
  virtual bool signal_amplification(const ConstStateView<Dim>& /*y*/, const NeighbourList& /*neighbours*/,
                                    std::span<double> /*amplification*/) {
    return false;
  }
};

}  // namespace molsph
