// What the benchmark measures: the scenes at a given size and particle order, the cost of one
// right-hand side (search, pair loops, whole), the cost of a step inside a run, composed
// through system/make_system.hpp as the driver composes a run. The measures take a scene of
// either dimension (instantiated for 2-D and 3-D); the scenes measured are the paper's 2-D ones.
#pragma once

#include <string>
#include <vector>

#include "measurement.hpp"
#include "molsph/system/make_system.hpp"

namespace molsph::bench {

/// "input", "cells", "morton", "hilbert", or "shuffled" (a fixed-seed random permutation).
template <int Dim>
void reorder(SceneSetup<Dim>& s, const std::string& order);

/// A scene's set-up with the parameters it was built from (the formulation reads its own).
template <int Dim>
struct BenchSetup : SceneSetup<Dim> {
  ParameterSet params;
};

/// The scene at about `particles` fluid particles: the drop's ring layout, or the dam break's
/// 1 m x 2 m column at dx = 1 / round(sqrt(N / 2)) (2 m^2 fluid particles for m columns).
BenchSetup<2> make_setup(const std::string& scene_name, long particles, const std::string& formulation,
                      const std::string& order);

/// One evaluation's parts with a fresh search (skin 0).
struct RhsCost {
  long particles = 0, pairs = 0;  // pairs i != j within the support
  Timing search, loops, rhs;
};

/// A run as the driver makes it (modified Euler, CFL 0.3, skin 0.1 of 2h, body forces): the
/// mean wall time of `steps` steps after one warm-up step, with the evaluations and list builds
/// of those steps.
struct RunCost {
  long particles = 0, pairs = 0, steps = 0;
  double step_seconds = 0, step_cpu = 0, rhs_per_step = 0, builds_per_step = 0;
  std::vector<double> thread_cpu;  // CPU seconds a step of each OpenMP thread (0 = the master)
};

template <int Dim>
RhsCost measure_rhs(BenchSetup<Dim>& s, const std::string& formulation, const std::string& search, double seconds,
                    bool parts = true);
template <int Dim>
RunCost measure_run(BenchSetup<Dim>& s, const std::string& formulation, const std::string& search, long steps,
                    bool count_pairs = true);

/// Steps timed at N particles (enough to amortise list rebuilds at small N, few at 1e6).
long steps_for(long n, bool quick);

/// Least-squares slope of log(y) against log(x).
double loglog_slope(const std::vector<double>& x, const std::vector<double>& y);

/// --memory-probe: builds the system and integrator, takes 3 steps, prints VmHWM in kB.
int memory_probe(const std::string& scene, const std::string& formulation, long n);

}  // namespace molsph::bench
