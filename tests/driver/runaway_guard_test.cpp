// The runaway guard (driver/runaway_guard.hpp) and its running median
// (diagnostics/log_binned_median.hpp): a blown-up run ends `unstable` within a bounded number
// of steps of the moment its energy crosses the bound, as an independent reading of the energy
// (the dam break's series.csv columns, summed by other code) shows; a crawling step is caught; a
// stable run of every scene and formulation is not stopped; --max-wall-seconds stops a run
// resumably.
#include <boost/test/data/monomorphic.hpp>
#include <boost/test/data/test_case.hpp>
#include <boost/test/unit_test.hpp>

#include <cmath>
#include <sstream>

#include <fmt/format.h>

#include "molsph/core/error.hpp"
#include "molsph/driver/runaway_guard.hpp"
#include "molsph_process.hpp"

using namespace molsph;
using namespace molsph_test;
namespace bdata = boost::unit_test::data;
namespace fs = std::filesystem;

namespace {

/// Energies set by the test, for the guard alone.
class SetEnergies final : public SceneDiagnostics<2> {
 public:
  double mechanical = 1.0, stored = 0.0, scale = 1.0;
  mutable long stored_reads = 0;
  [[nodiscard]] double mechanical_energy(const ConstStateView<2>&) const override { return mechanical; }
  [[nodiscard]] double stored_energy(const ConstStateView<2>&) const override {
    ++stored_reads;
    return stored;
  }
  [[nodiscard]] EnergyScale energy_scale(const ConstStateView<2>&) const override {
    return {scale, "the test's scale"};
  }
  [[nodiscard]] std::vector<std::string> columns() const override { return {}; }
  std::vector<double> measure(double, const ConstStateView<2>&, double) override { return {}; }
  [[nodiscard]] std::vector<std::pair<std::string, double>> summary() const override { return {}; }
};

/// Three particles at rest but particle 1, the fastest.
struct ThreeParticles {
  StateLayout<2> layout{3};
  std::vector<double> y = std::vector<double>(static_cast<std::size_t>(layout.size()), 1.0);
  ThreeParticles() {
    StateView<2> s(layout, y.data());
    s.v.setZero();
    s.v(0, 1) = 5.0;
  }
  [[nodiscard]] ConstStateView<2> view() const { return {layout, y.data()}; }
};

/// Feeds the guard one accepted step of size dt ending at t.
void step(RunawayGuard<2>& g, const ThreeParticles& p, IntegratorStats& st, double dt, bool on_output = false) {
  ++st.steps;
  st.last_dt = dt;
  g.check(AcceptedStep{static_cast<double>(st.steps) * dt, p.y.data(), st, on_output}, p.view());
}

std::string unstable_message(RunawayGuard<2>& g, const ThreeParticles& p, IntegratorStats& st, double dt) {
  try {
    step(g, p, st, dt);
  } catch (const UnstableError& e) {
    BOOST_TEST(e.particle() == 1, "the fastest particle is named");
    return e.what();
  }
  return {};
}

std::size_t column(const std::vector<std::string>& header, const std::string& name) {
  for (std::size_t k = 0; k < header.size(); ++k)
    if (header[k] == name) return k;
  BOOST_FAIL("no column " << name);
  return 0;
}

}  // namespace

BOOST_AUTO_TEST_SUITE(runaway_guard)

BOOST_AUTO_TEST_CASE(median_of_a_stream_is_within_one_bin) {
  LogBinnedMedian m;
  BOOST_TEST(m.median() == 0.0);
  // 1, 2, ..., 1001 (shuffled order must not matter): the median is 501.
  for (int k = 0; k < 1001; ++k) m.add(static_cast<double>((k * 389) % 1001 + 1));
  const double bin = std::pow(10.0, 1.0 / LogBinnedMedian::kBinsPerDecade);  // one bin's ratio
  BOOST_TEST(m.median() / 501.0 <= bin);
  BOOST_TEST(501.0 / m.median() <= bin);
  m.add(-1.0);  // not a step: ignored
  m.add(std::nan(""));
  BOOST_TEST(m.count() == 1001);
  LogBinnedMedian r;
  BOOST_REQUIRE(r.restore(m.state()));
  BOOST_TEST(r.median() == m.median());
  BOOST_TEST(r.count() == m.count());
  BOOST_TEST(!r.restore({1.5, 2.0}));        // a bin index must be whole
  BOOST_TEST(!r.restore({1.0}));             // pairs only
  BOOST_TEST(!r.restore({1e9, 1.0}));        // outside the bins
  BOOST_TEST(r.median() == m.median(), "a refused state changes nothing");
}

BOOST_AUTO_TEST_CASE(energy_rise_above_the_limit_ends_the_run) {
  SetEnergies e;
  e.mechanical = 10.0;
  e.scale = 4.0;
  ThreeParticles p;
  RunawayGuard<2> g({true, 0.5, 1e-3}, e, p.view());
  BOOST_TEST(g.initial_energy() == 10.0);
  IntegratorStats st;
  e.mechanical = 11.99;  // a rise of 1.99 = 0.4975 x the scale: allowed
  BOOST_CHECK_NO_THROW(step(g, p, st, 1e-4));
  BOOST_TEST(std::abs(g.largest_energy_rise() - 0.4975) < 1e-12);
  e.mechanical = 12.01;
  const std::string what = unstable_message(g, p, st, 1e-4);
  BOOST_TEST(what.find("runaway energy") != std::string::npos, what);
  BOOST_TEST(what.find("energy_growth_limit = 0.5") != std::string::npos, what);
  BOOST_TEST(what.find("fastest particle 1 at 5 m/s") != std::string::npos, what);
}

// The stored energy is read every kStoredEnergyEvery steps and before the criterion fails: a
// rise in it alone is caught within that many steps, and a stale value never fails a run.
BOOST_AUTO_TEST_CASE(stored_energy_is_read_within_a_bounded_number_of_steps) {
  SetEnergies e;
  ThreeParticles p;
  RunawayGuard<2> g({true, 0.5, 0.0}, e, p.view());
  IntegratorStats st;
  e.stored = 0.6;  // a rise of 0.6 x the scale, unseen until the next read
  long steps = 0;
  try {
    for (; steps < 100; ++steps) step(g, p, st, 1e-4);
  } catch (const UnstableError&) {
  }
  BOOST_TEST(steps < RunawayGuard<2>::kStoredEnergyEvery);
  // A stale stored energy that is gone when re-read does not end the run.
  SetEnergies e2;
  RunawayGuard<2> g2({true, 0.5, 0.0}, e2, p.view());
  IntegratorStats st2;
  st2.steps = RunawayGuard<2>::kStoredEnergyEvery - 1;
  e2.stored = 0.3;
  BOOST_CHECK_NO_THROW(step(g2, p, st2, 1e-4));  // read on a multiple of the period: rise 0.3
  e2.stored = 0.0;                               // unseen until the next read
  e2.mechanical = 1.3;                           // stale 0.3 + 0.3 = 0.6 > 0.5; fresh: 0.3
  const long reads = e2.stored_reads;
  BOOST_CHECK_NO_THROW(step(g2, p, st2, 1e-4));
  BOOST_TEST(e2.stored_reads == reads + 1, "re-read before failing");
  BOOST_TEST(std::abs(g2.largest_energy_rise() - 0.3) < 1e-12);
}

BOOST_AUTO_TEST_CASE(a_crawling_step_ends_the_run_after_the_warm_up) {
  SetEnergies e;
  ThreeParticles p;
  RunawayGuard<2> g({true, 0.5, 1e-3}, e, p.view());
  IntegratorStats st;
  // Tiny first steps (an adaptive stepper's first estimate) are not judged: warm-up.
  for (long k = 0; k < RunawayGuard<2>::kWarmupSteps; ++k) BOOST_CHECK_NO_THROW(step(g, p, st, k < 3 ? 1e-12 : 1e-4));
  BOOST_CHECK_NO_THROW(step(g, p, st, 2e-7));   // 2e-3 of the median: allowed
  BOOST_CHECK_NO_THROW(step(g, p, st, 1e-15, true));  // shortened to an output time: not judged
  BOOST_TEST(g.smallest_step_ratio() > 1e-3);
  const std::string what = unstable_message(g, p, st, 5e-8);
  BOOST_TEST(what.find("crawling step") != std::string::npos, what);
  BOOST_TEST(what.find("step_crawl_fraction = 0.001") != std::string::npos, what);
}

BOOST_AUTO_TEST_CASE(off_and_zero_disable_the_criteria) {
  SetEnergies e;
  ThreeParticles p;
  RunawayGuard<2> off({false, 0.5, 1e-3}, e, p.view());
  RunawayGuard<2> no_crawl({true, 0.5, 0.0}, e, p.view());
  IntegratorStats a, b;
  for (int k = 0; k < 50; ++k) {
    step(off, p, a, 1e-4);
    step(no_crawl, p, b, 1e-4);
  }
  e.mechanical = 100.0;
  BOOST_CHECK_NO_THROW(step(off, p, a, 1e-12));
  e.mechanical = 1.0;
  BOOST_CHECK_NO_THROW(step(no_crawl, p, b, 1e-12));
  BOOST_TEST(std::isnan(off.largest_energy_rise()));
}

// What a checkpoint keeps: the restored guard decides the next steps exactly as the original.
BOOST_AUTO_TEST_CASE(running_state_restores_the_same_decisions) {
  SetEnergies e;
  ThreeParticles p;
  RunawayGuard<2> a({true, 0.5, 1e-3}, e, p.view());
  IntegratorStats st;
  for (int k = 0; k < 40; ++k) step(a, p, st, 1e-4 * (1.0 + 0.01 * k));
  RunawayGuard<2> b({true, 0.5, 1e-3}, e, p.view());
  b.restore_running_state(a.running_state(), "test");
  BOOST_TEST(b.running_state() == a.running_state());
  IntegratorStats sa = st, sb = st;
  BOOST_CHECK_THROW(step(a, p, sa, 1e-7), UnstableError);
  BOOST_CHECK_THROW(step(b, p, sb, 1e-7), UnstableError);
  BOOST_CHECK_THROW(b.restore_running_state({0.0}, "test"), InputError);
}

// The dam break with corrected SPH as the paper writes it (no density diffusion, no artificial
// viscosity) at a fixed step twice its stability limit (dt = 8e-4 s at dx = 0.1 is CFL 0.4 of
// the rule without the correction's amplification; modified Euler's limit there is CFL
// 0.19-0.22, paper/stability.md), walls only counted: the unguarded run's own series
// (energies summed column by column by the scene's measures) shows the total energy crossing
// E(0) + 0.5 PE(0) between two outputs; the guarded run must stop in that interval: not
// before the energy is over the bound, and no later than the first output that shows it.
BOOST_AUTO_TEST_CASE(a_blown_up_dam_break_stops_where_its_energy_crosses_the_bound) {
  const fs::path on = fresh_dir("runaway_on"), off = fresh_dir("runaway_off");
  const std::string common =
      "run dam-break --formulation corrected --dt 8e-4 --set dx=0.1 --set density_diffusion=off --set alpha=0 "
      "--set wall_failure=count --t-end 0.3 "
      "--output-every 0.002 --vtk off --quiet";
  const auto r_off = run_molsph(common + " --set runaway_guard=off --output " + off.string());
  BOOST_REQUIRE_MESSAGE(r_off.status == 0 || r_off.status == 1, r_off.output);
  const auto rows = csv_rows(read_file(off / "series.csv"));
  BOOST_REQUIRE(rows.size() > 3);
  const auto& h = rows[0];
  const std::size_t kt = column(h, "t"), ks = column(h, "steps"), kk = column(h, "kinetic_energy"),
                    kp = column(h, "potential_energy"), kw = column(h, "wall_energy"), ki = column(h, "internal_energy");
  const auto total = [&](const std::vector<std::string>& r) {
    return std::stod(r[kk]) + std::stod(r[kp]) + std::stod(r[kw]) + std::stod(r[ki]);
  };
  const double e0 = total(rows[1]), pe0 = std::stod(rows[1][kp]);
  std::size_t cross = 0;
  for (std::size_t i = 1; i < rows.size() && !cross; ++i)
    if (total(rows[i]) - e0 > 0.5 * pe0) cross = i;
  BOOST_REQUIRE_MESSAGE(cross > 1, "the unguarded run must blow up (and not at once) for this test to mean anything");

  const auto r_on = run_molsph(common + " --output " + on.string());
  BOOST_TEST(r_on.status == 1, r_on.output);
  BOOST_TEST(r_on.output.find("runaway energy") != std::string::npos, r_on.output);
  const std::string summary = read_file(on / "summary.json");
  BOOST_TEST(json_value(summary, "status") == "\"unstable\"");
  const double t_failed = std::stod(json_value(summary, "t_failed"));
  const long steps = std::stol(json_value(summary, "steps"));
  BOOST_TEST(t_failed > std::stod(rows[cross - 1][kt]));
  BOOST_TEST(t_failed <= std::stod(rows[cross][kt]));
  BOOST_TEST(steps > std::stol(rows[cross - 1][ks]));
  BOOST_TEST(steps <= std::stol(rows[cross][ks]));
  // The outputs before the failure are those of the unguarded run, bit for bit.
  const auto rows_on = csv_rows(read_file(on / "series.csv"));
  BOOST_REQUIRE(rows_on.size() == cross);
  for (std::size_t i = 0; i < cross; ++i) BOOST_TEST(rows_on[i] == rows[i], "row " << i);
}

// The case in small: standard-corrected SPH without density diffusion on the drop
// beyond its stability limit (CFL 1.3 of the rule with the correction's amplification, which
// takes 2.6 times standard SPH's steps on this drop: about CFL 0.5 of the rule without it, where
// modified Euler's limit was 0.375-0.44). Unguarded it computes for thousands of steps until a
// particle leaves the domain; guarded it stops within 100 steps (48 measured).
BOOST_AUTO_TEST_CASE(a_blown_up_drop_stops_soon) {
  const fs::path on = fresh_dir("runaway_drop_on"), off = fresh_dir("runaway_drop_off");
  const std::string common = "run elliptical-drop --formulation standard-corrected --cfl 1.3 --set density_diffusion=off --vtk off --quiet";
  const auto r_on = run_molsph(common + " --output " + on.string());
  BOOST_TEST(r_on.status == 1, r_on.output);
  BOOST_TEST(r_on.output.find("runaway energy") != std::string::npos, r_on.output);
  const long steps_on = std::stol(json_value(read_file(on / "summary.json"), "steps"));
  BOOST_TEST(steps_on < 100);
  const auto r_off = run_molsph(common + " --set runaway_guard=off --max-steps 3000 --output " + off.string());
  const std::string s_off = read_file(off / "summary.json");
  const auto rows = csv_rows(read_file(off / "series.csv"));
  const std::size_t kk = column(rows[0], "kinetic_energy");
  double ke_max = 0.0;
  for (std::size_t i = 1; i < rows.size(); ++i) ke_max = std::max(ke_max, std::stod(rows[i][kk]));
  BOOST_TEST(ke_max > 1.5 * std::stod(rows[1][kk]), "the unguarded run blows up: kinetic energy " << ke_max);
  BOOST_TEST(std::stol(json_value(s_off, "steps")) > 10 * steps_on);
}

// --max-wall-seconds: exit 3, status interrupted, a checkpoint; the resumed run ends as an
// uninterrupted one, bit for bit (a fixed-step run).
BOOST_AUTO_TEST_CASE(max_wall_seconds_stops_resumably) {
  const fs::path a = fresh_dir("wall_limit_uninterrupted"), b = fresh_dir("wall_limit_stopped");
  const std::string common =
      "run elliptical-drop --set particles=300 --dt 2e-7 --t-end 0.004 --output-every 0.0004 --vtk off --quiet";
  BOOST_REQUIRE_EQUAL(run_molsph(common + " --output " + a.string()).status, 0);
  const auto r = run_molsph(common + " --max-wall-seconds 0.3 --output " + b.string());
  BOOST_REQUIRE_MESSAGE(r.status == 3, r.output);
  BOOST_TEST(r.output.find("--max-wall-seconds limit of 0.3 s") != std::string::npos, r.output);
  BOOST_TEST(json_value(read_file(b / "summary.json"), "status") == "\"interrupted\"");
  BOOST_REQUIRE(fs::exists(b / "checkpoint"));
  // The limit belongs to the invocation: not recorded, so the resume runs to the end.
  BOOST_TEST(read_file(b / "config.toml").find("max_wall_seconds") == std::string::npos);
  const auto resumed = run_molsph("resume " + b.string() + " --quiet --max-wall-seconds 600");
  BOOST_REQUIRE_MESSAGE(resumed.status == 0, resumed.output);
  BOOST_TEST(read_file(a / "final.csv") == read_file(b / "final.csv"));
  BOOST_TEST(run_molsph(common + " --max-wall-seconds -1 --output " + b.string()).status == 2);
}

BOOST_AUTO_TEST_SUITE_END()

// The stable runs, a suite of their own so that the sanitizer preset can leave these nine
// physics runs out (label sanitizer_repeat in tests/CMakeLists.txt): the guard's code runs in
// every sanitized run through the driver and in the cases above.
BOOST_AUTO_TEST_SUITE(runaway_guard_stable_runs)

struct StableCase {
  const char* scene;
  const char* formulation;
  double cfl;
};
std::ostream& operator<<(std::ostream& os, const StableCase& c) { return os << c.scene << "/" << c.formulation; }

// Every scene and formulation inside its stability limit (the corrected formulations at CFL 0.1
// on the dam breaks, paper/stability.md): the guard must not stop them.
const StableCase kStable[] = {
    {"elliptical-drop", "standard", 0.3},        {"elliptical-drop", "corrected", 0.15},
    {"elliptical-drop", "standard-corrected", 0.15}, {"dam-break", "standard", 0.3},
    {"dam-break", "corrected", 0.1},             {"dam-break", "standard-corrected", 0.1},
    {"dam-break-slope", "standard", 0.3},        {"dam-break-slope", "corrected", 0.1},
    {"dam-break-slope", "standard-corrected", 0.1}};

BOOST_DATA_TEST_CASE(stable_runs_are_not_stopped, bdata::make(kStable), c) {
  const fs::path dir = fresh_dir(fmt::format("runaway_stable_{}_{}", c.scene, c.formulation));
  const bool drop = std::string(c.scene) == "elliptical-drop";
  const std::string args = fmt::format("run {} --formulation {} --cfl {} {} --vtk off --quiet --output {}", c.scene,
                                       c.formulation, c.cfl, drop ? "--set particles=500" : "--set dx=0.1 --t-end 0.5",
                                       dir.string());
  const auto r = run_molsph(args);
  BOOST_TEST(r.status == 0, r.output);
  const std::string summary = read_file(dir / "summary.json");
  BOOST_TEST(std::stod(json_value(summary, "largest_energy_rise")) < 0.5);
  BOOST_TEST(std::stod(json_value(summary, "smallest_step_ratio")) > 1e-3);
}

BOOST_AUTO_TEST_SUITE_END()
