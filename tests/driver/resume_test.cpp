// Resuming from DIR/checkpoint (driver/run.hpp, driver/checkpoint.hpp). The promise, tested here:
// with a fixed-step method (the one-step methods, and every SUNDIALS table at --dt or --cfl) a
// resumed run ends bit for bit as an uninterrupted one: final.csv, every series.csv value, every
// VTK file and the summary's running maxima. The one exception is the SUNDIALS tables'
// rhs_evaluations column, which counts exactly one evaluation more per resume (the first stage
// at the restart, which SUNDIALS cannot take from a checkpoint). Adaptive steppers restart and
// agree within the tolerance. A checkpoint that is missing, damaged or of another run, scene,
// format or version is refused with one line and exit status 2, before anything is written.
#include <boost/test/data/monomorphic.hpp>
#include <boost/test/data/test_case.hpp>
#include <boost/test/unit_test.hpp>

#include <signal.h>
#include <sys/wait.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <sstream>
#include <thread>

#include <fmt/format.h>

#include "molsph/driver/run.hpp"
#include "molsph/driver/checkpoint.hpp"
#include "molsph_process.hpp"

using namespace molsph;
using namespace molsph_test;
namespace bdata = boost::unit_test::data;
namespace fs = std::filesystem;

namespace {

struct Case {
  const char* name;
  const char* scene;
  const char* integrator;
  StepControl::Mode mode;
  double value;           // dt or cfl
  bool sundials;          // counts one more evaluation per resume
  const char* formulation = "standard";
  bool vtk = false;
  const char* probes = nullptr;  // --probe, ';'-joined: the p_NAME columns must resume bit for bit too
  const char* walls = "lennard-jones";  // the dam-break scenes' wall model
  const char* extra = nullptr;          // more --set assignments, ';'-joined
};

std::ostream& operator<<(std::ostream& os, const Case& c) { return os << c.name; }

const Case kFixedStep[] = {
    {"modified_euler_cfl_vtk", "elliptical-drop", "modified-euler", StepControl::Mode::cfl, 0.3, false, "standard", true},
    {"modified_euler_dt", "elliptical-drop", "modified-euler", StepControl::Mode::fixed, 1e-5, false},
    {"midpoint_cfl", "elliptical-drop", "midpoint", StepControl::Mode::cfl, 0.3, false},
    {"verlet_cfl", "elliptical-drop", "verlet", StepControl::Mode::cfl, 0.3, false},
    {"corrected_modified_euler", "elliptical-drop", "modified-euler", StepControl::Mode::cfl, 0.15, false, "corrected"},
    {"rk4_arkstep_dt", "elliptical-drop", "rk4", StepControl::Mode::fixed, 1e-5, true},
    {"dormand_prince_erkstep_cfl", "elliptical-drop", "dormand-prince", StepControl::Mode::cfl, 0.3, true},
    {"heun_euler_arkstep_cfl", "elliptical-drop", "heun-euler", StepControl::Mode::cfl, 0.3, true},
    {"dam_break_slope", "dam-break-slope", "modified-euler", StepControl::Mode::cfl, 0.3, false},
    {"hydrostatic_column_probes", "hydrostatic-column", "modified-euler", StepControl::Mode::cfl, 0.3, false,
     "standard", false, "floor=0.5,0.1;top=0.5,1.95"},
    // Dummy walls: the walls' state is rebuilt from the fluid's at every evaluation, and the
    // filtered neighbour list after every rebuild of the Verlet list, so a resume starts them fresh.
    {"dam_break_dummy_walls", "dam-break", "modified-euler", StepControl::Mode::cfl, 0.3, false, "standard", false,
     nullptr, "dummy"},
    {"dam_break_dummy_walls_corrected", "dam-break", "modified-euler", StepControl::Mode::cfl, 0.3, false,
     "corrected", false, nullptr, "dummy"},
    // 3-D (issue 14): the ellipsoidal drop, its x,y,z state, VTK with three components, and its
    // diagnostics' running state (the exact solution's six variables) through a checkpoint.
    {"ellipsoidal_drop_3d_vtk", "ellipsoidal-drop", "modified-euler", StepControl::Mode::cfl, 0.3, false, "standard", true},
    {"ellipsoidal_drop_3d_corrected", "ellipsoidal-drop", "modified-euler", StepControl::Mode::cfl, 0.15, false,
     "corrected"},
    {"ellipsoidal_drop_3d_rk4", "ellipsoidal-drop", "rk4", StepControl::Mode::fixed, 1e-5, true},
    {"dam_break_3d_dummy_walls_probe", "dam-break-3d", "modified-euler", StepControl::Mode::cfl, 0.3, false, "standard",
     false, "floor=0.5,0.5,0.05;top=2.42,0.5,0.021", "dummy"},
};

const Case kResort[] = {
    // Re-numbering during the run (resort_every, issue 13 item 2) from a shuffled start: the
    // resumed run must re-number at the same outputs into the same order (the checkpoint carries
    // the ids and the Verlet list's reference positions), for a one-step method, a SUNDIALS table
    // (its re-created stepper), dummy walls (the wall-fluid lists) and 3-D.
    {"modified_euler_resort", "elliptical-drop", "modified-euler", StepControl::Mode::cfl, 0.3, false, "standard",
     true, nullptr, "lennard-jones", "particle_order=shuffled;resort_every=1"},
    {"rk4_resort", "elliptical-drop", "rk4", StepControl::Mode::fixed, 1e-5, true, "standard", false, nullptr,
     "lennard-jones", "particle_order=shuffled;resort_every=2;resort_order=hilbert"},
    {"dam_break_dummy_walls_resort", "dam-break", "modified-euler", StepControl::Mode::cfl, 0.3, false, "corrected",
     false, "floor=0.5,0.1", "dummy", "particle_order=shuffled;resort_every=1;resort_order=cells"},
    {"ellipsoidal_drop_3d_resort", "ellipsoidal-drop", "verlet", StepControl::Mode::cfl, 0.3, false, "standard", false,
     nullptr, "lennard-jones", "particle_order=shuffled;resort_every=1"},
};

bool is_drop(const Case& c) { return std::string(c.scene).ends_with("-drop"); }

RunOptions options(const Case& c, const fs::path& dir) {
  RunOptions o;
  o.scene = c.scene;
  o.formulation = c.formulation;
  o.integrator = c.integrator;
  o.step.mode = c.mode;
  if (c.mode == StepControl::Mode::fixed) o.step.dt = c.value;
  else o.step.cfl = c.value;
  if (is_drop(c)) {
    o.assignments = {"particles=300"};
  } else {
    o.assignments = {"dx=0.1", std::string("walls=") + c.walls};
    o.t_end = 0.4;
  }
  // 20 outputs, not the default 100: a run's time here is mostly the fsync of each output.
  o.output_every = (is_drop(c) ? 0.008 : 0.4) / 20.0;
  if (c.extra) {
    std::stringstream list(c.extra);
    for (std::string a; std::getline(list, a, ';');) o.assignments.push_back(a);
  }
  o.vtk = c.vtk;
  if (c.probes) {
    std::stringstream list(c.probes);
    for (std::string probe; std::getline(list, probe, ';');) o.probes.push_back(probe);
  }
  o.quiet = true;
  o.output = dir;
  return o;
}

/// Largest |a - b| of final.csv columns [first, last] over all particles.
double max_difference(const std::string& a, const std::string& b, int first, int last) {
  const auto ra = csv_rows(a), rb = csv_rows(b);
  BOOST_REQUIRE_EQUAL(ra.size(), rb.size());
  double d = 0.0;
  for (std::size_t i = 1; i < ra.size(); ++i)
    for (int k = first; k <= last; ++k) d = std::max(d, std::abs(std::stod(ra[i][k]) - std::stod(rb[i][k])));
  return d;
}

/// A small finished run with a checkpoint at about half of its t_end, and its folder.
fs::path run_with_checkpoint(const std::string& name, const std::vector<std::string>& extra = {}) {
  const fs::path dir = fresh_dir(name);
  std::string args = "run elliptical-drop --set particles=300 --t-end 0.002 --checkpoint-every 0.0011 --vtk off --quiet";
  for (const auto& e : extra) args += " " + e;
  const auto r = run_molsph(args + " --output " + dir.string());
  BOOST_REQUIRE_MESSAGE(r.status == 0, r.output);
  BOOST_REQUIRE(fs::exists(dir / "checkpoint"));
  return dir;
}

/// Expects `molsph resume DIR` to refuse with one line containing `fragment`, exit 2, and to
/// leave the folder's outputs as they were.
void expect_refused(const fs::path& dir, const std::string& fragment) {
  const std::string summary = read_file(dir / "summary.json"), series = read_file(dir / "series.csv");
  const auto r = run_molsph("resume " + dir.string());
  BOOST_TEST(r.status == 2, r.output);
  BOOST_TEST(r.output.starts_with("molsph: error: "), r.output);
  BOOST_TEST(r.output.find(fragment) != std::string::npos, "expected '" << fragment << "' in: " << r.output);
  BOOST_TEST(r.output.find('\n') == r.output.size() - 1, "exactly one line: " << r.output);
  BOOST_TEST(read_file(dir / "summary.json") == summary, "a refused resume must write nothing");
  BOOST_TEST(read_file(dir / "series.csv") == series, "a refused resume must write nothing");
}

/// An uninterrupted run (A), the same run writing a checkpoint at 0.55 t_end (B: checkpointing
/// must not change it), and B's folder resumed from that checkpoint (C): all bit-identical.
void check_resume_is_bit_identical(const Case& c) {
  const fs::path a = fresh_dir(std::string("resume_a_") + c.name), b = fresh_dir(std::string("resume_b_") + c.name),
                 r = fresh_dir(std::string("resume_c_") + c.name);
  BOOST_REQUIRE(run_simulation(options(c, a)).status == "ok");
  RunOptions ob = options(c, b);
  const double t_end = is_drop(c) ? 0.008 : 0.4;
  // One checkpoint: at output 11 of 20, or - re-numbering at outputs - half-way to it, so that
  // the resumed SUNDIALS stepper's one extra evaluation is not also one of run A's re-numberings.
  ob.checkpoint_every = (c.extra ? 0.525 : 0.55) * t_end;
  BOOST_REQUIRE(run_simulation(ob).status == "ok");
  BOOST_REQUIRE(fs::exists(b / "checkpoint"));
  fs::copy(b, r, fs::copy_options::recursive);
  const double t_checkpoint = read_checkpoint(r / "checkpoint").t;
  BOOST_TEST(t_checkpoint > 0.5 * t_end);
  BOOST_TEST(t_checkpoint < 0.6 * t_end);
  const RunResult resumed = resume_simulation(r, true);
  BOOST_REQUIRE(resumed.status == "ok");

  for (const fs::path& d : {b, r}) {
    BOOST_TEST(read_file(a / "final.csv") == read_file(d / "final.csv"), d);
    const auto sa = csv_rows(read_file(a / "series.csv")), sd = csv_rows(read_file(d / "series.csv"));
    BOOST_REQUIRE_EQUAL(sa.size(), sd.size());
    const std::size_t evaluations = sa[0].size() - 2;  // ...,steps,rhs_evaluations,dt
    if (c.probes) BOOST_TEST(std::count(sd[0].begin(), sd[0].end(), "p_floor") == 1, d << ": no p_floor column");
    BOOST_REQUIRE(sa[0][evaluations] == "rhs_evaluations");
    for (std::size_t i = 0; i < sa.size(); ++i) {
      BOOST_REQUIRE_EQUAL(sa[i].size(), sd[i].size());
      for (std::size_t k = 0; k < sa[i].size(); ++k) {
        if (k == evaluations && i > 0) {
          // A SUNDIALS stepper created afresh evaluates once more (at a resume, as at a
          // re-numbering, which the uninterrupted run A counts too).
          const bool after_resume = d == r && std::stod(sa[i][0]) > t_checkpoint;
          const long extra = c.sundials && after_resume ? 1 : 0;
          BOOST_TEST(std::stol(sd[i][k]) == std::stol(sa[i][k]) + extra, d << " row " << i);
        } else {
          BOOST_TEST(sa[i][k] == sd[i][k], d << " row " << i << " column " << sa[0][k]);
        }
      }
    }
    const std::string ja = read_file(a / "summary.json"), jd = read_file(d / "summary.json");
    for (const char* key : {"t_reached", "steps", "max_a_error", "max_b_error", "max_ab_error", "max_a_extent_error",
                            "max_ab_extent_error", "a_error", "max_runup", "max_penetrated", "max_escaped",
                            "max_energy_rate", "front", "largest_energy_rise", "smallest_step_ratio", "max_axes_error",
                            "max_abc_error", "max_axes_extent_error", "max_abc_extent_error", "c_error",
                            "neighbour_builds", "particle_resorts"})
      BOOST_TEST(json_value(ja, key) == json_value(jd, key), d << " " << key);
    if (c.extra && std::string(c.extra).find("resort_every") != std::string::npos)
      BOOST_TEST(std::stol(json_value(ja, "particle_resorts")) >= 3, "the run must re-number (several times)");
    if (c.vtk) {
      BOOST_TEST(read_file(a / "particles.pvd") == read_file(d / "particles.pvd"));
      long files = 0;
      for (const auto& e : fs::directory_iterator(a / "vtk")) {
        BOOST_TEST(read_file(e.path()) == read_file(d / "vtk" / e.path().filename()), e.path().filename());
        ++files;
      }
      BOOST_TEST(files == std::distance(fs::directory_iterator(d / "vtk"), fs::directory_iterator()));
    }
  }
  BOOST_TEST(json_value(read_file(r / "summary.json"), "resumed_at") != "<missing resumed_at>");
}

}  // namespace

BOOST_AUTO_TEST_SUITE(resume)

BOOST_DATA_TEST_CASE(fixed_step_resume_is_bit_identical, bdata::make(kFixedStep), c) {
  check_resume_is_bit_identical(c);
}

// Adaptive steppers cannot restore SUNDIALS' history (error estimates, CVODE's Nordsieck array
// and order); they restart from the checkpointed state with the last step as the first one. The
// guarantee: the resumed result is a solution at the same tolerance, i.e. it differs from the
// uninterrupted one by no more than the uninterrupted one's own integration error. That error is
// measured against a reference at rtol 1e-9 (1000x tighter: its own error is negligible here).
// Measured with 300 particles at rtol 1e-6: resume difference / integration error = 0.21 (x),
// 0.18 (v), 0.17 (rho) for cvode-adams, so the bound holds with a margin of about 5;
// dormand-prince happens to retake the uninterrupted steps from this checkpoint (difference 0),
// and differs by up to a third of its error from others.
BOOST_DATA_TEST_CASE(adaptive_resume_agrees_within_the_tolerance,
                     bdata::make(std::vector<std::string>{"cvode-adams", "dormand-prince"}), integrator) {
  const auto make = [&](const fs::path& dir, double rtol) {
    RunOptions o;
    o.scene = "elliptical-drop";
    o.integrator = integrator;
    o.step.mode = StepControl::Mode::adaptive;
    o.step.rtol = rtol;
    o.assignments = {"particles=300"};
    o.output_every = 0.008 / 20.0;
    o.vtk = false;
    o.quiet = true;
    o.output = dir;
    return o;
  };
  const fs::path a = fresh_dir("adaptive_a_" + integrator), b = fresh_dir("adaptive_b_" + integrator),
                 ref = fresh_dir("adaptive_ref_" + integrator);
  BOOST_REQUIRE(run_simulation(make(a, 1e-6)).status == "ok");
  BOOST_REQUIRE(run_simulation(make(ref, 1e-9)).status == "ok");
  RunOptions ob = make(b, 1e-6);
  ob.checkpoint_every = 0.0043;  // one checkpoint, past the middle, off the output grid
  BOOST_REQUIRE(run_simulation(ob).status == "ok");
  BOOST_TEST(read_file(a / "final.csv") == read_file(b / "final.csv"), "checkpointing must not change the run");
  BOOST_REQUIRE(resume_simulation(b, true).status == "ok");
  const std::string fa = read_file(a / "final.csv"), fb = read_file(b / "final.csv"), fr = read_file(ref / "final.csv");
  const char* blocks[] = {"position", "velocity", "density"};
  const int first[] = {1, 3, 5}, last[] = {2, 4, 5};
  for (int k = 0; k < 3; ++k) {
    const double resume_difference = max_difference(fa, fb, first[k], last[k]);
    const double integration_error = max_difference(fa, fr, first[k], last[k]);
    BOOST_TEST_MESSAGE(integrator << " " << blocks[k] << ": resume difference " << resume_difference
                                  << ", integration error " << integration_error);
    BOOST_TEST(integration_error > 0.0);
    BOOST_TEST(resume_difference <= integration_error, blocks[k]);
  }
  // The restart is cheap: at most a few percent more steps than the uninterrupted run (measured
  // 2% for cvode-adams, which restarts at order 1).
  const double steps_a = std::stod(json_value(read_file(a / "summary.json"), "steps"));
  const double steps_b = std::stod(json_value(read_file(b / "summary.json"), "steps"));
  BOOST_TEST(steps_b <= 1.1 * steps_a);
}

// SIGTERM ends the run with a checkpoint of the interrupted state; resuming it gives the
// uninterrupted run's files bit for bit, wherever the signal landed.
BOOST_AUTO_TEST_CASE(sigterm_then_resume_is_bit_identical) {
  const fs::path ref = fresh_dir("sigterm_resume_ref"), dir = fresh_dir("sigterm_resume");
  BOOST_REQUIRE(run_molsph("run elliptical-drop --quiet --output " + ref.string()).status == 0);
  const pid_t pid = spawn_molsph({"run", "elliptical-drop", "--quiet", "--output", dir.string()});
  for (int k = 0; k < 400 && !fs::exists(dir / "series.csv"); ++k) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  kill(pid, SIGTERM);
  int status = 0;
  waitpid(pid, &status, 0);
  BOOST_REQUIRE(WIFEXITED(status));
  if (WEXITSTATUS(status) == 0) {
    BOOST_TEST_MESSAGE("the run finished before the signal; nothing to resume");
    return;
  }
  BOOST_REQUIRE(WEXITSTATUS(status) == 128 + SIGTERM);
  const std::string summary = read_file(dir / "summary.json");
  BOOST_TEST(json_value(summary, "status") == "\"interrupted\"");
  const Checkpoint c = read_checkpoint(dir / "checkpoint");
  BOOST_TEST(c.t == std::stod(json_value(summary, "t_reached")));  // 17 digits: the same double
  BOOST_TEST(c.t < c.t_end);
  const auto r = run_molsph("resume " + dir.string() + " --quiet");
  BOOST_REQUIRE_MESSAGE(r.status == 0, r.output);
  BOOST_TEST(read_file(ref / "final.csv") == read_file(dir / "final.csv"));
  BOOST_TEST(read_file(ref / "series.csv") == read_file(dir / "series.csv"));
  BOOST_TEST(read_file(ref / "particles.pvd") == read_file(dir / "particles.pvd"));
  for (const auto& e : fs::directory_iterator(ref / "vtk"))
    BOOST_TEST(read_file(e.path()) == read_file(dir / "vtk" / e.path().filename()), e.path().filename());
}

BOOST_AUTO_TEST_CASE(refuses_a_missing_checkpoint) {
  const fs::path dir = run_with_checkpoint("refuse_missing");
  fs::remove(dir / "checkpoint");
  expect_refused(dir, "no checkpoint");
  const auto r = run_molsph("resume");
  BOOST_TEST(r.status == 2);
  BOOST_TEST(r.output.find("resume needs the run's output folder") != std::string::npos, r.output);
}

BOOST_AUTO_TEST_CASE(refuses_a_truncated_checkpoint) {
  const fs::path dir = run_with_checkpoint("refuse_truncated");
  const std::string bytes = read_file(dir / "checkpoint");
  for (const std::size_t keep : {std::size_t{0}, std::size_t{20}, bytes.size() / 2, bytes.size() - 1}) {
    write_file(dir / "checkpoint", bytes.substr(0, keep));
    expect_refused(dir, "is truncated");
  }
}

BOOST_AUTO_TEST_CASE(refuses_a_corrupt_checkpoint) {
  const fs::path dir = run_with_checkpoint("refuse_corrupt");
  std::string bytes = read_file(dir / "checkpoint");
  bytes[bytes.size() / 2] = static_cast<char>(bytes[bytes.size() / 2] ^ 0x10);  // one bit of the state
  write_file(dir / "checkpoint", bytes);
  expect_refused(dir, "is corrupt: checksum mismatch");
  write_file(dir / "checkpoint", "a text file, not a checkpoint\n");
  expect_refused(dir, "is not a molsph checkpoint");
}

// Another format version, with a valid checksum: what a future molsph would write.
BOOST_AUTO_TEST_CASE(refuses_another_format_version) {
  const fs::path dir = run_with_checkpoint("refuse_format");
  std::string bytes = read_file(dir / "checkpoint");
  const std::uint32_t format = kCheckpointFormat + 1;
  std::memcpy(bytes.data() + 8, &format, 4);
  const std::uint64_t sum = fnv1a64(std::string_view(bytes).substr(0, bytes.size() - 8));
  std::memcpy(bytes.data() + bytes.size() - 8, &sum, 8);
  write_file(dir / "checkpoint", bytes);
  expect_refused(dir, fmt::format("has format version {}", format));
}

BOOST_AUTO_TEST_CASE(refuses_another_molsph_version_or_commit) {
  const fs::path dir = run_with_checkpoint("refuse_version");
  const Checkpoint good = read_checkpoint(dir / "checkpoint");
  Checkpoint c = good;
  c.molsph_version = "0.0.0-other";
  write_checkpoint(dir / "checkpoint", c);
  expect_refused(dir, "was written by molsph 0.0.0-other");
  c = good;
  c.git_commit = "0123456789ab";
  write_checkpoint(dir / "checkpoint", c);
  expect_refused(dir, "(0123456789ab)");
}

// A checkpoint copied into the folder of another run: of another scene, or of the same scene
// with another configuration.
BOOST_AUTO_TEST_CASE(refuses_another_scene_or_run) {
  const fs::path drop = run_with_checkpoint("refuse_scene_drop");
  const fs::path dam = fresh_dir("refuse_scene_dam");
  BOOST_REQUIRE(run_molsph("run dam-break --set dx=0.1 --t-end 0.05 --checkpoint-every 0.03 --vtk off --quiet --output " +
                           dam.string())
                    .status == 0);
  fs::copy_file(dam / "checkpoint", drop / "checkpoint", fs::copy_options::overwrite_existing);
  expect_refused(drop, "is of scene 'dam-break', but the run in");
  const fs::path other = run_with_checkpoint("refuse_scene_other", {"--set alpha=0.05"});
  fs::copy_file(other / "checkpoint", drop / "checkpoint", fs::copy_options::overwrite_existing);
  expect_refused(drop, "is of another run");
}

BOOST_AUTO_TEST_SUITE_END()

// The re-numbering cases in a suite of their own, which CTest runs beside `resume`.
BOOST_AUTO_TEST_SUITE(resume_resort)

BOOST_DATA_TEST_CASE(resume_with_renumbering_is_bit_identical, bdata::make(kResort), c) {
  check_resume_is_bit_identical(c);
}

BOOST_AUTO_TEST_SUITE_END()
