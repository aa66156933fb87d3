// Hostile input (issue 12, rows 1, 7, 11, 12, 17, 18, 19): what a careless user or script
// types. Each is refused in one line with exit 2 before anything is written, or runs as
// documented; nothing reads or writes without bound.
#include <boost/test/unit_test.hpp>

#include <sys/stat.h>

#include <fstream>
#include <iterator>

#include <fmt/format.h>

#include "hostile.hpp"

using namespace molsph_hostile;

namespace {

// A refusal reads nothing large and writes nothing: 10 s covers a loaded CI machine's start-up
// many times over (it takes ~10 ms here).
constexpr double kRefusalBound = 10.0;

/// `molsph ARGS` is refused: exit 2, one line naming `why`, no output folder.
void refused(const std::string& args, const std::string& why, const fs::path& out) {
  const Outcome r = cli(args, kRefusalBound);
  BOOST_TEST(r.status == 2, args << " -> " << r.status << ": " << r.output);
  BOOST_TEST(r.output.find(why) != std::string::npos, args << ": " << r.output);
  BOOST_TEST(r.output.find('\n') == r.output.size() - 1, "one line: " << r.output);
  BOOST_TEST(r.seconds < kRefusalBound);
  BOOST_TEST(!fs::exists(out), args << " wrote " << out);
}

}  // namespace

BOOST_AUTO_TEST_SUITE(hostile_input)

// Row 1: 8e9 outputs asked for; refused naming both values and the bound.
BOOST_AUTO_TEST_CASE(output_every_asking_for_billions_of_files_is_refused) {
  const fs::path d = scratch("output_every");
  refused(fmt::format("run elliptical-drop --output-every 1e-12 --output {}/oe", d.string()),
          "--output-every 1e-12 asks for 8e+09 outputs up to --t-end 0.008; at most 100000", d / "oe");
  // The bound itself is accepted (t_end / output_every = 1e5 exactly is not "more than").
  refused(fmt::format("run elliptical-drop --t-end 1e-3 --output-every 9.9e-9 --output {}/oe", d.string()),
          "at most 100000", d / "oe");
}

// Rows 7, 11, 12: non-regular, unreadable or huge files named as config or checkpoint.
BOOST_AUTO_TEST_CASE(devices_directories_and_huge_files_are_refused_as_input) {
  const fs::path d = scratch("files");
  const std::string out = (d / "x").string();
  refused("run elliptical-drop --config /dev/zero --output " + out, "not a regular file", d / "x");
  refused("run elliptical-drop --config /tmp --output " + out, "not a regular file", d / "x");
  refused("run elliptical-drop --config /proc/self/mem --output " + out, "cannot read config file", d / "x");
  refused("run elliptical-drop --config " + (d / "missing.toml").string() + " --output " + out,
          "No such file", d / "x");
  // A config file over the 1 MiB limit (a resolved config.toml is ~1 kB): refused from its size.
  {
    std::ofstream big(d / "big.toml");
    for (int k = 0; k < 70000; ++k) big << "# a comment line of some length\n";
  }
  refused("run elliptical-drop --config " + (d / "big.toml").string() + " --output " + out,
          "more than the limit of 1048576 bytes", d / "x");
  // DIR/checkpoint a symlink to /dev/zero, a directory, a FIFO: exit 2, one line.
  const fs::path run = d / "run";
  fs::create_directories(run);
  fs::create_symlink("/dev/zero", run / "checkpoint");
  Outcome r = cli("resume " + run.string(), kRefusalBound);
  BOOST_TEST(r.status == 2, r.output);
  BOOST_TEST(r.output.find("not a regular file") != std::string::npos, r.output);
  fs::remove(run / "checkpoint");
  fs::create_directory(run / "checkpoint");
  r = cli("resume " + run.string(), kRefusalBound);
  BOOST_TEST(r.status == 2, r.output);
  BOOST_TEST(r.output.find("not a regular file") != std::string::npos, r.output);
  BOOST_TEST(r.output.find("underflow") == std::string::npos, r.output);
  fs::remove(run / "checkpoint");
  BOOST_REQUIRE(mkfifo((run / "checkpoint").c_str(), 0644) == 0);
  r = cli("resume " + run.string(), kRefusalBound);  // a FIFO would block a plain open forever
  BOOST_TEST(r.status == 2, r.output);
  BOOST_TEST(r.seconds < kRefusalBound);
  BOOST_TEST(std::distance(fs::directory_iterator(run), fs::directory_iterator()) == 1,
             "the folder is left as it was: only the FIFO");
}

// Row 17: inconsistent option sets are refused (exit 2) or accepted, consistently.
BOOST_AUTO_TEST_CASE(inconsistent_option_sets) {
  const fs::path d = scratch("options");
  const std::string out = " --output " + (d / "x").string();
  refused("run elliptical-drop --min-dt 1 --t-end 1e-5" + out, "--min-dt 1 must be below --t-end 1e-05", d / "x");
  refused("run elliptical-drop --dt 1e-7 --min-dt 1e-6" + out, "is not above --min-dt", d / "x");
  refused("run elliptical-drop --integrator cvode-adams --controller pi" + out, "leave --controller out", d / "x");
  refused("run elliptical-drop --max-dt 1e-6" + out, "apply to adaptive stepping only", d / "x");
  refused("run elliptical-drop --integrator rk4 --controller pi" + out, "apply to adaptive stepping only", d / "x");
  // --max-dt and --initial-dt with cvode-adams (adaptive without --rtol) are accepted.
  const Outcome r = cli("run elliptical-drop --integrator cvode-adams --max-dt 1e-6 --initial-dt 1e-8 --t-end 1e-5"
                           " --quiet --vtk off" + out, 60.0);  // ~0.3 s here
  BOOST_TEST(r.status == 0, r.output);
  BOOST_TEST(summary_status(d / "x") == "ok");
  check_folder(d / "x");
}

// Row 18: the step limit stops the run with exactly that many steps taken.
BOOST_AUTO_TEST_CASE(steps_are_exact_after_max_steps) {
  const fs::path d = scratch("max_steps");
  for (const char* integrator : {"modified-euler", "dormand-prince --rtol 1e-6", "verlet"}) {
    const Outcome r =
        cli(fmt::format("run elliptical-drop --integrator {} --max-steps 5 --quiet --output {}/ms", integrator,
                           d.string()),
               60.0);  // five steps of 1308 particles: well under a second
    BOOST_TEST(r.status == 1, integrator << ": " << r.output);
    BOOST_TEST(summary_status(d / "ms") == "unstable");
    BOOST_TEST(molsph_test::json_value(read_file(d / "ms" / "summary.json"), "steps") == "5", integrator);
    BOOST_TEST(r.output.find("the step limit 5 was reached") != std::string::npos, r.output);
    check_folder(d / "ms");
  }
  // A limit the run needs exactly: one output, five fixed steps reach t_end, status ok.
  const Outcome r = cli(fmt::format("run elliptical-drop --dt 1e-6 --t-end 5e-6 --output-every 5e-6 --max-steps 5 "
                                       "--quiet --output {}/exact", d.string()), 60.0);
  BOOST_TEST(r.status == 0, r.output);
  BOOST_TEST(molsph_test::json_value(read_file(d / "exact" / "summary.json"), "steps") == "5");
  check_folder(d / "exact");
}

// Row 19: --help prints each range as it is enforced; out-of-range numbers say why.
BOOST_AUTO_TEST_CASE(help_ranges_are_the_enforced_ones) {
  const Outcome help = cli("run dam-break --help", kRefusalBound);
  BOOST_TEST(help.status == 0);
  for (const char* key : {"column_width", "column_height", "tank_length", "tank_height", "dx", "gravity"}) {
    const auto at = help.output.find(fmt::format("  {} ", key));
    BOOST_REQUIRE(at != std::string::npos);
    const std::string line = help.output.substr(at, help.output.find('\n', at) - at);
    BOOST_TEST(line.find("(0, ") != std::string::npos, line);  // 0 is refused: open at 0
    const fs::path d = scratch(std::string("zero_") + key);
    refused(fmt::format("run dam-break --set {}=0 --output {}/x", key, d.string()), "is out of range (0, ", d / "x");
  }
  const Outcome slope = cli("run dam-break-slope --help", kRefusalBound);
  BOOST_TEST(slope.output.find("(0, 90)") != std::string::npos, slope.output);
  const fs::path d = scratch("underflow");
  refused("run elliptical-drop --set alpha=1e-400 --output " + (d / "x").string(), "'1e-400' underflows", d / "x");
  refused("run elliptical-drop --set alpha=1e400 --output " + (d / "x").string(), "'1e400' overflows", d / "x");
  refused("run elliptical-drop --t-end 1e-400 --output " + (d / "x").string(), "underflows", d / "x");
  refused("run elliptical-drop --set particles=99999999999999999999 --output " + (d / "x").string(),
          "out of the integer range", d / "x");
}

// Probes (issue 11 item 5): every malformed --probe or [probes] entry is refused in one line,
// exit 2, before anything is written; 1000 probes are accepted, 1001 refused.
BOOST_AUTO_TEST_CASE(bad_probes_are_refused) {
  const fs::path d = scratch("probes");
  const std::string run = "run hydrostatic-column --set dx=0.1 --output " + (d / "x").string() + " ";
  refused(run + "--probe floor", "--probe 'floor' has no '='", d / "x");
  refused(run + "--probe =0.5,0.1", "empty probe name", d / "x");
  refused(run + "--probe p.1=0.5,0.1", "probe name 'p.1' must be letters, digits and '_' only", d / "x");
  refused(run + "--probe a=0.5,0.1 --probe a=0.5,0.2", "duplicate probe name 'a'", d / "x");
  refused(run + "--probe a=0.5,0.1,0", "--probe 'a' has 3 coordinates; the scene is 2-dimensional: give NAME=X,Y",
          d / "x");
  refused(run + "--probe a=0.5", "has 1 coordinates", d / "x");
  refused(run + "--probe a=0.5,", "'' is not a finite number", d / "x");
  refused(run + "--probe a=0.5,NaN", "'NaN' is not a finite number", d / "x");
  refused(run + "--probe a=infinity,1", "'infinity' is not a finite number", d / "x");
  refused(run + "--probe a=0x1p3,1", "'0x1p3' is not a finite number", d / "x");
  std::string many;
  for (int k = 0; k < 1001; ++k) many += fmt::format(" --probe p{}=0.5,0.1", k);
  refused(run + many, "1001 probes, more than the limit of 1000", d / "x");
  // A [probes] table: a name TOML quotes but --probe refuses, a table of the wrong type, a
  // string with two points, a value of the wrong type.
  for (const auto& [table, why] : std::vector<std::pair<std::string, std::string>>{
           {"[probes]\n\"a-b\" = [0.5, 0.1]\n", "[probes]: probe name 'a-b' must be letters"},
           {"probes = 3\n", "'probes' must be a table"},
           {"[probes]\na = \"0.5,0.1;b=1,1\"\n", "[probes] a: one point a name"},
           {"[probes]\na = 0.5\n", "[probes] a: expected an array of numbers"},
           {"[probes]\na = [0.5, \"0.1\"]\n", "[probes] a: expected an array of numbers"},
           {"[probes]\na = [0.5, 0.1, 1, 2]\n", "--probe 'a' has 4 coordinates"},
           {"[probes]\na = [0.5, nan]\n", "'nan' is not a finite number"}}) {
    std::ofstream(d / "p.toml") << table << "[run]\nscene = \"hydrostatic-column\"\n";
    refused("run --config " + (d / "p.toml").string() + " --output " + (d / "x").string(), why, d / "x");
  }
  // The cap itself is accepted: 1000 probes of a tiny run (one output interval).
  std::string cap;
  for (int k = 0; k < 1000; ++k) cap += fmt::format(" --probe p{}=0.5,{}", k, 0.001 * k);
  const Outcome r = cli(run + "--t-end 0.002 --output-every 0.002 --vtk off --quiet" + cap, 60.0);  // ~0.1 s
  BOOST_TEST(r.status == 0, r.output);
  check_folder(d / "x");
}

// The 3-D scenes (issue 14) take the same battery: out-of-range and non-finite keys, geometry
// that cannot be built, probes of the wrong dimension and keys of the other wall model are refused
// in one line with exit 2 before anything is written; water that falls through walls without
// strength ends the run as unstable (exit 1) naming the particle and the place, outputs kept.
BOOST_AUTO_TEST_CASE(three_d_scenes_refuse_bad_input) {
  const fs::path d = scratch("three_d");
  const std::string out = " --output " + (d / "x").string();
  refused("run ellipsoidal-drop --set asymmetry=2" + out, "is out of range [-1, 1]", d / "x");
  refused("run ellipsoidal-drop --set particles=0" + out, "is out of range", d / "x");
  refused("run ellipsoidal-drop --set v0=nan" + out, "'nan' is not a finite number", d / "x");
  refused("run ellipsoidal-drop --probe a=0.1,0.2" + out, "the scene is 3-dimensional: give NAME=X,Y,Z", d / "x");
  refused("run dam-break-3d --set water_length=5" + out, "does not fit the tank", d / "x");
  refused("run dam-break-3d --set obstacle_x=0.5" + out, "downstream of the water", d / "x");
  refused("run dam-break-3d --set obstacle_width=2" + out, "must fit the tank", d / "x");
  refused("run dam-break-3d --set dx=0.3" + out, "fewer than two particles", d / "x");
  refused("run dam-break-3d --set dx=0" + out, "is out of range (0, ", d / "x");
  refused("run dam-break-3d --set obstacle=maybe" + out, "maybe", d / "x");
  refused("run dam-break-3d --set walls=dummy --set lj_D=5" + out, "applies to walls = lennard-jones only", d / "x");
  refused("run dam-break-3d --probe P1=2.42,0.5" + out, "the scene is 3-dimensional: give NAME=X,Y,Z", d / "x");
  const Outcome r = cli("run dam-break-3d --set dx=0.1 --set lj_D=1e-9 --t-end 0.5 --quiet" + out, 60.0);  // ~1 s
  BOOST_TEST(r.status == 1, r.output);
  BOOST_TEST(r.output.find("passed through a wall") != std::string::npos, r.output);
  BOOST_TEST(summary_status(d / "x") == "unstable");
  check_folder(d / "x");
}

// Row 3 (threads): more threads than the hardware runs are capped with a note, 1025 refused.
BOOST_AUTO_TEST_CASE(threads_above_the_hardware_are_capped) {
  const fs::path d = scratch("threads");
  const Outcome r = cli(fmt::format("run elliptical-drop --threads 1024 --t-end 1e-5 --vtk off --output {}/t",
                                       d.string()), 60.0);  // 1e-5 s of the drop: ~0.1 s
  BOOST_TEST(r.status == 0, r.output);
  BOOST_TEST(r.output.find("--threads 1024 capped at the") != std::string::npos, r.output);
  const std::string threads = molsph_test::json_value(read_file(d / "t" / "summary.json"), "threads");
  BOOST_TEST(std::stol(threads) <= static_cast<long>(std::thread::hardware_concurrency()), threads);
  check_folder(d / "t");
  refused(fmt::format("run elliptical-drop --threads 1025 --output {}/u", d.string()), "--threads must be in [1, 1024]",
          d / "u");
}

BOOST_AUTO_TEST_SUITE_END()
