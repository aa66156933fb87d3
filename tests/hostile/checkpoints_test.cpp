// Hostile checkpoints (issue 12, rows 10 and 14): a checkpoint edited field by field and given
// a valid checksum again (what a user with a hex editor, or a buggy tool, makes). Every decoded
// field is checked against the CLI's ranges and against DIR/config.toml before anything is
// written: exit 2, one line, the folder byte for byte as it was. And every summary counter
// survives resume.
#include <boost/test/unit_test.hpp>

#include <cmath>
#include <functional>
#include <limits>
#include <map>

#include <fmt/format.h>

#include "hostile.hpp"
#include "molsph/driver/checkpoint.hpp"

using namespace molsph_hostile;
using molsph::Checkpoint;

namespace {

std::map<std::string, std::string> snapshot(const fs::path& dir) {
  std::map<std::string, std::string> files;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file()) files[fs::relative(e.path(), dir).string()] = read_file(e.path());
  return files;
}

void set_option(Checkpoint& c, const std::string& key, const std::string& value) {
  for (auto& [k, v] : c.options)
    if (k == key) v = value;
}

}  // namespace

BOOST_AUTO_TEST_SUITE(hostile_checkpoints)

BOOST_AUTO_TEST_CASE(forged_fields_are_refused_before_anything_is_written) {
  const fs::path base = scratch("forge") / "base";
  // 300 particles to 1e-3 s with a checkpoint at 5e-4 s: ~0.3 s; the checkpoint stays after.
  const Outcome made = cli("run elliptical-drop --set particles=300 --t-end 1e-3 --output-every 1e-4 "
                              "--checkpoint-every 5e-4 --quiet --output " + base.string(), 60.0);
  BOOST_REQUIRE(made.status == 0);
  const Checkpoint good = molsph::read_checkpoint(base / "checkpoint");
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::vector<std::pair<std::string, std::function<void(Checkpoint&)>>> forgeries = {
      {"threads=100000", [](Checkpoint& c) { set_option(c, "threads", "100000"); }},
      {"output_every=1e-300", [](Checkpoint& c) { set_option(c, "output_every", "1e-300"); }},
      {"t=NaN", [&](Checkpoint& c) { c.t = nan; }},
      {"t>t_end", [](Checkpoint& c) { c.t = 2 * c.t_end; }},
      {"t<0", [](Checkpoint& c) { c.t = -1e-4; }},
      {"next_output=1e15", [](Checkpoint& c) { c.next_output = 1'000'000'000'000'000; }},
      {"next_output=0", [](Checkpoint& c) { c.next_output = 0; }},
      {"NaN in the state", [&](Checkpoint& c) { c.state[7] = nan; }},
      {"inf in the carried vector", [](Checkpoint& c) {
         c.integrator_state.vectors.at(0).at(3) = std::numeric_limits<double>::infinity();
       }},
      {"t_end of the options", [](Checkpoint& c) { set_option(c, "t_end", "0.002"); }},
      {"t_end of options and header", [](Checkpoint& c) {
         set_option(c, "t_end", "0.002");
         c.t_end = 0.002;
       }},
      {"integrator of the header", [](Checkpoint& c) { c.integrator = "midpoint"; }},
      {"integrator of the options", [](Checkpoint& c) { set_option(c, "integrator", "midpoint"); }},
      {"missing carried vector", [](Checkpoint& c) { c.integrator_state.vectors.clear(); }},
      {"vtk file outside the folder", [](Checkpoint& c) { c.vtk_files.at(1).second = "../../evil.vtp"; }},
      {"series rows", [](Checkpoint& c) { c.series += "1,2,3\n"; }},
      {"negative steps", [](Checkpoint& c) { c.integrator_state.stats.steps = -5; }},
      {"last_dt=inf", [](Checkpoint& c) { c.integrator_state.stats.last_dt = std::numeric_limits<double>::infinity(); }},
      {"skin=5", [](Checkpoint& c) { set_option(c, "skin", "5"); }},
      {"max_steps=0", [](Checkpoint& c) { set_option(c, "max_steps", "0"); }},
      {"max_steps=1e300", [](Checkpoint& c) { set_option(c, "max_steps", "1e300"); }},
      {"controller=7", [](Checkpoint& c) { set_option(c, "controller", "7"); }},
      {"min_dt=nan", [](Checkpoint& c) { set_option(c, "min_dt", "nan"); }},
      {"particles", [](Checkpoint& c) { c.particles += 1; }},
  };
  for (const auto& [name, forge] : forgeries) {
    const fs::path d = scratch("forge_case") / "case";
    fs::remove_all(d);
    fs::copy(base, d, fs::copy_options::recursive);
    Checkpoint c = good;
    forge(c);
    molsph::write_checkpoint(d / "checkpoint", c);
    const auto before = snapshot(d);
    const Outcome r = cli("resume --quiet " + d.string(), 30.0);  // a refusal: ~10 ms
    BOOST_TEST(r.status == 2, name << ": exit " << r.status << ": " << r.output);
    BOOST_TEST(r.output.starts_with("molsph: error: "), name << ": " << r.output);
    BOOST_TEST(r.output.find('\n') == r.output.size() - 1, name << ": one line: " << r.output);
    BOOST_TEST((snapshot(d) == before), name << ": the folder was changed");
    check_folder(d);
  }
  // The unforged checkpoint resumes (the forgeries fail for their field, not for the copy).
  const Outcome r = cli("resume --quiet " + base.string(), 60.0);
  BOOST_TEST(r.status == 0, r.output);
  check_folder(base);
}

// Row 14: interrupted and resumed three times, the summary's counters continue.
BOOST_AUTO_TEST_CASE(counters_survive_resume) {
  const fs::path ref = scratch("counters") / "ref";
  const std::string args = "run elliptical-drop --set particles=500 --t-end 2e-3 --vtk off --quiet --output ";
  BOOST_REQUIRE(cli(args + ref.string(), 60.0).status == 0);  // ~0.5 s
  const fs::path d = scratch("counters_resumed") / "d";
  // Three stops at simulated times 5e-4, 1e-3, 1.5e-3: forged by --max-steps? No: by the
  // checkpoint of a run cut short at each time (--t-end is part of the run, so a SIGTERM is used).
  int resumes = 0;
  pid_t pid = spawn({"run", "elliptical-drop", "--set", "particles=500", "--t-end", "2e-3", "--vtk", "off", "--quiet",
                     "--output", d.string()});
  for (int k = 0; k < 3; ++k) {
    std::this_thread::sleep_for(std::chrono::duration<double>(0.12 * time_scale()));
    kill(pid, SIGTERM);
    const int status = wait_bounded(pid, 60.0);
    if (status == 0) break;  // finished before the signal
    BOOST_REQUIRE(status == 143);
    ++resumes;
    pid = spawn({"resume", "--quiet", d.string()});
  }
  if (resumes == 3 || resumes == 0) BOOST_TEST(wait_bounded(pid, 60.0) == 0);
  else BOOST_TEST(summary_status(d) == "ok");
  BOOST_TEST_MESSAGE(resumes << " resumes");
  BOOST_TEST(summary_status(d) == "ok");
  const std::string a = read_file(ref / "summary.json"), b = read_file(d / "summary.json");
  const long builds_ref = std::stol(molsph_test::json_value(a, "neighbour_builds"));
  const long builds = std::stol(molsph_test::json_value(b, "neighbour_builds"));
  BOOST_TEST_MESSAGE(fmt::format("neighbour_builds: {} uninterrupted, {} after {} resumes", builds_ref, builds, resumes));
  // A resumed run builds its Verlet list afresh at its first evaluation (the list is not in the
  // checkpoint), which also moves its later rebuilds: at most two more builds per resume.
  BOOST_TEST(builds >= builds_ref);
  BOOST_TEST(builds <= builds_ref + 2 * resumes);
  // Fixed-step modified Euler: steps and evaluations continue exactly.
  BOOST_TEST(molsph_test::json_value(a, "steps") == molsph_test::json_value(b, "steps"));
  BOOST_TEST(molsph_test::json_value(a, "rhs_evaluations") == molsph_test::json_value(b, "rhs_evaluations"));
  check_folder(d);
}

BOOST_AUTO_TEST_SUITE_END()
