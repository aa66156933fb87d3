#include "cost_measures.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <numeric>
#include <random>

#include <fmt/format.h>

#include "measurement.hpp"
#include "molsph/core/sundials_handles.hpp"
#include "molsph/integrator/registry.hpp"
#include "molsph/neighbour/registry.hpp"
#include "molsph/scene/particle_order.hpp"

namespace molsph::bench {

/// "input", "cells", "morton", "hilbert", or "shuffled" (a fixed-seed random permutation).
template <int Dim>
void reorder(SceneSetup<Dim>& s, const std::string& order) {
  if (order == "input") return;
  std::vector<long> perm;
  if (order == "shuffled") {
    perm.resize(static_cast<std::size_t>(s.x.cols()));
    std::iota(perm.begin(), perm.end(), 0L);
    std::mt19937_64 rng(12345);
    std::shuffle(perm.begin(), perm.end(), rng);
  } else {
    perm = locality_permutation(s.x, s.model->h, parse_particle_order(order));
  }
  permute_particles(s, perm);
}

/// The scene at about `particles` fluid particles: the drop's ring layout, or the dam break's
/// 1 m x 2 m column at dx = 1 / round(sqrt(N / 2)) (2 m^2 fluid particles for m columns).
BenchSetup<2> make_setup(const std::string& scene_name, long particles, const std::string& formulation,
                      const std::string& order) {
  const bool drop = scene_name == "drop";
  const SceneOf<2>& scene = as_scene_of<2>(find_scene(drop ? "elliptical-drop" : "dam-break"));
  const long m = std::max(2L, std::lround(std::sqrt(0.5 * static_cast<double>(particles))));
  const std::string size =
      drop ? fmt::format("particles={}", particles) : fmt::format("dx={:.17g}", 1.0 / static_cast<double>(m));
  BenchSetup<2> s;
  s.params = scene_parameters(scene, formulation, {size});
  static_cast<SceneSetup<2>&>(s) = scene.build(s.params);
  reorder<2>(s, order);
  return s;
}

template <int Dim>
RhsCost measure_rhs(BenchSetup<Dim>& s, const std::string& formulation, const std::string& search, double seconds,
                    bool parts) {
  auto sys = make_system(s, SystemChoices{formulation, "cubic-spline", search, 0.0}, s.params);
  std::vector<double> y(static_cast<std::size_t>(sys->size())), f(y.size());
  load_initial_state(s, sys->layout(), y.data());
  const ConstStateView<Dim> yv(sys->layout(), y.data());
  StateView<Dim> dydt(sys->layout(), f.data());
  NeighbourList list;
  auto finder = make_neighbour_search<Dim>(search);
  const double support = 2.0 * s.model->h;
  finder->build(yv.x, support, list);
  RhsCost c;
  c.particles = yv.particles();
  c.pairs = list.pairs() - c.particles;
  if (parts) {
    c.search = time_per_call([&] { finder->build(yv.x, support, list); }, seconds / 3);
    c.loops = time_per_call([&] { sys->formulation().evaluate(yv, list, dydt); }, seconds / 3);
  }
  c.rhs = time_per_call([&] { sys->rhs(0.0, y.data(), f.data()); }, parts ? seconds / 3 : seconds);
  return c;
}


struct StopRun {};

template <int Dim>
RunCost measure_run(BenchSetup<Dim>& s, const std::string& formulation, const std::string& search, long steps,
                    bool count_pairs) {
  auto sys = make_system(s, SystemChoices{formulation, "cubic-spline", search, 0.1}, s.params);
  SundialsContext ctx;
  SerialVector y(sys->size(), ctx);
  load_initial_state(s, sys->layout(), y.data());
  auto integrator = make_integrator("modified-euler");
  StepControl control;
  control.min_dt = 1e-12;
  integrator->initialize(*sys, 0.0, y, control);
  Clock::time_point t1;
  double c1 = 0;
  long evals1 = 0, builds1 = 0;
  std::vector<double> team1, team2;
  integrator->set_step_observer([&](const AcceptedStep& step) {
    const IntegratorStats& st = step.stats;
    if (st.steps == 1) {
      team1 = team_cpu_seconds();
      t1 = Clock::now();
      c1 = cpu_seconds();
      evals1 = sys->rhs_evaluations();
      builds1 = sys->neighbour_lists().builds();
    }
    if (st.steps >= steps + 1) throw StopRun{};
  });
  try {
    integrator->advance_to(1.0e3);  // far beyond the steps taken: no step is clipped
  } catch (const StopRun&) {
  }
  const double wall = std::chrono::duration<double>(Clock::now() - t1).count();
  const double cpu = cpu_seconds() - c1;
  team2 = team_cpu_seconds();
  RunCost r;
  for (std::size_t k = 0; k < team2.size() && k < team1.size(); ++k)
    r.thread_cpu.push_back((team2[k] - team1[k]) / static_cast<double>(steps));
  r.particles = sys->layout().particles;
  if (count_pairs) {  // pairs within the support (not the list's support + skin) at the end state
    NeighbourList list;
    make_neighbour_search<Dim>("cell-list")->build(ConstStateView<Dim>(sys->layout(), y.data()).x, 2.0 * s.model->h, list);
    r.pairs = list.pairs() - r.particles;
  }
  if (std::getenv("MOLSPH_BENCH_MEMORY_DETAIL") != nullptr)
    fmt::print(stderr, "list indices capacity {} for {} particles ({} pairs + self), VmHWM {} kB\n",
               sys->neighbour_lists().list().indices.capacity(), r.particles, sys->neighbour_lists().list().pairs(),
               vm_hwm_kb());
  r.steps = steps;
  r.step_seconds = wall / static_cast<double>(steps);
  r.step_cpu = cpu / static_cast<double>(steps);
  r.rhs_per_step = static_cast<double>(sys->rhs_evaluations() - evals1) / static_cast<double>(steps);
  r.builds_per_step = static_cast<double>(sys->neighbour_lists().builds() - builds1) / static_cast<double>(steps);
  return r;
}

/// Steps timed at N particles: enough to amortise list rebuilds at small N, few at 1e6. The
/// drop rebuilds its Verlet list every 6-7 steps (0.15-0.175 builds a step at CFL 0.3, skin 0.1
/// of 2h, at every N), so 7 steps after the warm-up step include one rebuild; fewer would time
/// steps without any search.
long steps_for(long n, bool quick) {
  const double budget = quick ? 2.0e5 : 2.0e6;  // particle-steps per case
  return std::clamp(std::lround(budget / static_cast<double>(n)), 7L, quick ? 20L : 40L);
}

/// Least-squares slope of log(y) against log(x).
double loglog_slope(const std::vector<double>& x, const std::vector<double>& y) {
  const auto n = static_cast<double>(x.size());
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (std::size_t k = 0; k < x.size(); ++k) {
    const double lx = std::log(x[k]), ly = std::log(y[k]);
    sx += lx, sy += ly, sxx += lx * lx, sxy += lx * ly;
  }
  return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

// The benchmark's scenes are the paper's 2-D ones; the measures are dimension-free.
template void reorder<2>(SceneSetup<2>&, const std::string&);
template void reorder<3>(SceneSetup<3>&, const std::string&);
template RhsCost measure_rhs<2>(BenchSetup<2>&, const std::string&, const std::string&, double, bool);
template RhsCost measure_rhs<3>(BenchSetup<3>&, const std::string&, const std::string&, double, bool);
template RunCost measure_run<2>(BenchSetup<2>&, const std::string&, const std::string&, long, bool);
template RunCost measure_run<3>(BenchSetup<3>&, const std::string&, const std::string&, long, bool);

int memory_probe(const std::string& scene, const std::string& formulation, long n) {
  BenchSetup<2> s = make_setup(scene, n, formulation, "input");
  if (std::getenv("MOLSPH_BENCH_MEMORY_DETAIL") != nullptr) fmt::print(stderr, "after set-up VmHWM {} kB\n", vm_hwm_kb());
  const RunCost r = measure_run(s, formulation, "cell-list", 3, false);
  fmt::print("{} {}\n", vm_hwm_kb(), r.particles);
  return 0;
}

}  // namespace molsph::bench
