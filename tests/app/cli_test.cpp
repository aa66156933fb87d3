// The command line as a user meets it: bad input gives one clear line naming the problem and
// exit status 2, before anything is computed; list and --help work.
#include <boost/test/data/monomorphic.hpp>
#include <boost/test/data/test_case.hpp>
#include <boost/test/unit_test.hpp>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <thread>

#include <array>
#include <cstdio>
#include <filesystem>
#include <string>
#include <utility>

#include "molsph/driver/checkpoint.hpp"

namespace bdata = boost::unit_test::data;

namespace {

struct Result {
  int status;
  std::string output;  // stdout and stderr
};

Result molsph_cli(const std::string& args) {
  const std::string cmd = std::string(MOLSPH_BINARY) + " " + args + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  BOOST_REQUIRE(p);
  std::string out;
  std::array<char, 4096> buf{};
  while (const auto n = std::fread(buf.data(), 1, buf.size(), p)) out.append(buf.data(), n);
  const int rc = pclose(p);
  return {WIFEXITED(rc) ? WEXITSTATUS(rc) : -1, out};
}

const std::string kOut = (std::filesystem::temp_directory_path() / "molsph_cli_test").string();

// (arguments, a fragment the one-line message must contain)
const std::pair<std::string, std::string> kBadInput[] = {
    {"run nowhere", "unknown scene 'nowhere'"},
    {"run elliptical-drop --integrator foo", "unknown integrator 'foo'"},
    {"run elliptical-drop --formulation bar", "unknown formulation 'bar'"},
    {"run elliptical-drop --kernel gauss", "unknown kernel 'gauss'"},
    {"run elliptical-drop --set nokey=1", "unknown key 'nokey'"},
    {"run elliptical-drop --set particles", "KEY=VALUE"},
    {"run elliptical-drop --set particles=abc", "'abc' is not an integer"},
    {"run elliptical-drop --set particles=0", "out of range"},
    {"run elliptical-drop --set v0=nan", "not a finite number"},
    {"run elliptical-drop --set layout=hex", "is not one of"},
    {"run elliptical-drop --dt -1", "--dt must be positive"},
    {"run elliptical-drop --dt 0", "--dt must be positive"},
    {"run elliptical-drop --dt 1e-3x", "not a finite number"},
    {"run elliptical-drop --rtol 0", "--rtol must be positive"},
    {"run elliptical-drop --t-end", "needs a value"},
    {"run elliptical-drop --dt 1e-6 --cfl 0.2", "at most one of"},
    {"run elliptical-drop --atol 1e-6", "apply to adaptive stepping only"},
    {"run elliptical-drop --integrator rk4 --rtol 1e-5", "no embedded error estimate"},
    {"run elliptical-drop --integrator cvode-adams --dt 1e-6", "adaptive only"},
    {"run elliptical-drop --threads 0", "--threads"},
    {"run elliptical-drop --bogus", "unknown option '--bogus'"},
    {"run elliptical-drop --output /proc/molsph-cannot-write", "cannot create output folder"},
    {"run elliptical-drop --checkpoint-every 0", "--checkpoint-every must be positive, got 0"},
    {"run elliptical-drop --checkpoint-every -1e-3", "--checkpoint-every must be positive, got -1e-3"},
    {"run elliptical-drop --checkpoint-every inf", "--checkpoint-every: 'inf' is not a finite number"},
    {"run elliptical-drop --probe a", "--probe 'a' has no '='"},
    {"run elliptical-drop --probe =0,0", "empty probe name"},
    {"run elliptical-drop --probe a.b=0,0", "probe name 'a.b' must be letters, digits and '_' only"},
    {"run elliptical-drop --probe a=0,0 --probe a=1,1", "duplicate probe name 'a'"},
    {"run elliptical-drop --probe a=0,0,0", "--probe 'a' has 3 coordinates; the scene is 2-dimensional"},
    {"run elliptical-drop --probe a=0", "--probe 'a' has 1 coordinates: give 2 (X,Y) or 3 (X,Y,Z)"},
    {"run elliptical-drop --probe a=0,nan", "--probe 'a' coordinate: 'nan' is not a finite number"},
    {"run elliptical-drop --probe a=0,-inf", "'-inf' is not a finite number"},
    {"run elliptical-drop --probe a=0,1e999", "'1e999' overflows"},
    {"frobnicate", "unknown command"},
};

}  // namespace

namespace std {
std::ostream& operator<<(std::ostream& os, const std::pair<std::string, std::string>& p) { return os << p.first; }
}  // namespace std

BOOST_AUTO_TEST_SUITE(command_line)

BOOST_DATA_TEST_CASE(bad_input_is_one_line_and_exit_2, bdata::make(kBadInput), c) {
  const std::string dir = kOut + "_bad_input";
  std::filesystem::remove_all(dir);
  const Result r = molsph_cli(c.first + (c.first.find("--output") == std::string::npos &&
                                             c.first.find("--t-end") == std::string::npos
                                         ? " --output " + dir
                                         : ""));
  BOOST_TEST(r.status == 2);
  BOOST_TEST(r.output.find(c.second) != std::string::npos, r.output);
  BOOST_TEST(r.output.starts_with("molsph: error: "), r.output);
  BOOST_TEST(r.output.find('\n') == r.output.size() - 1, "exactly one line: " << r.output);
  BOOST_TEST(!std::filesystem::exists(dir), "bad input must be refused before any output is written");
}

BOOST_AUTO_TEST_CASE(list_and_help) {
  const Result list = molsph_cli("list");
  BOOST_TEST(list.status == 0);
  for (const char* name : {"elliptical-drop", "standard", "modified-euler", "dormand-prince", "cubic-spline"})
    BOOST_TEST(list.output.find(name) != std::string::npos, name);
  const Result help = molsph_cli("run elliptical-drop --help");
  BOOST_TEST(help.status == 0);
  for (const char* key : {"particles", "v0", "alpha", "beta", "xsph_epsilon"})
    BOOST_TEST(help.output.find(key) != std::string::npos, key);
}

// A run past the stability limit exits 1 (not 0, not a crash) and says why.
BOOST_AUTO_TEST_CASE(unstable_run_exits_1) {
  const Result r = molsph_cli("run elliptical-drop --cfl 3 --set particles=300 --output " + kOut + "_unstable");
  BOOST_TEST(r.status == 1);
  BOOST_TEST(r.output.find("unstable") != std::string::npos, r.output);
}

// Every run writes DIR/config.toml; running it again reproduces the run bit for bit, and flags
// given beside --config override the file.
BOOST_AUTO_TEST_CASE(resolved_config_reruns_exactly) {
  const std::string a = kOut + "_config_a", b = kOut + "_config_b", c = kOut + "_config_c";
  BOOST_TEST(molsph_cli("run elliptical-drop --integrator bogacki-shampine --rtol 1e-5 --set particles=300 --set alpha=0.05 "
                    "--t-end 0.002 --vtk off --output " + a).status == 0);
  BOOST_TEST(molsph_cli("run --config " + a + "/config.toml --output " + b).status == 0);
  auto read = [](const std::string& p) {
    std::ifstream f(p);
    return std::string((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  };
  BOOST_TEST(read(a + "/final.csv") == read(b + "/final.csv"));
  BOOST_TEST(molsph_cli("run --config " + a + "/config.toml --dt 1e-5 --set alpha=0.1 --output " + c).status == 0);
  const std::string summary = read(c + "/summary.json");
  BOOST_TEST(summary.find("fixed dt = 1e-05 s") != std::string::npos);
  BOOST_TEST(summary.find("\"alpha\": \"0.1\"") != std::string::npos);
  BOOST_TEST(summary.find("bogacki-shampine") != std::string::npos);  // kept from the file
}

// Probes: a column p_NAME each, ordered by name; config.toml records them as a [probes] table
// that reruns the same series.csv; a --config file's [probes] table is read the same way.
BOOST_AUTO_TEST_CASE(probes_add_series_columns_and_rerun_from_config) {
  const std::string a = kOut + "_probes_a", b = kOut + "_probes_b", c = kOut + "_probes_c";
  const std::string run = "run hydrostatic-column --set dx=0.1 --t-end 0.02 --output-every 0.01 --vtk off --quiet ";
  BOOST_TEST(molsph_cli(run + "--probe top=0.5,1.9 --probe floor=0.5,0.1 --output " + a).status == 0);
  auto read = [](const std::string& p) {
    std::ifstream f(p);
    return std::string((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  };
  const std::string series = read(a + "/series.csv");
  BOOST_TEST(series.find(",max_speed,p_floor,p_top,") != std::string::npos, series.substr(0, series.find('\n')));
  const std::string config = read(a + "/config.toml");
  BOOST_TEST(config.find("\n[probes]\nfloor = [0.5, 0.1]\ntop = [0.5, 1.9]\n") != std::string::npos, config);
  BOOST_TEST(read(a + "/summary.json").find("\"probe\": \"floor=0.5,0.1;top=0.5,1.9\"") != std::string::npos);
  BOOST_TEST(molsph_cli("run --config " + a + "/config.toml --output " + b).status == 0);
  BOOST_TEST(read(b + "/series.csv") == series);
  // A hand-written table: arrays or "X,Y" strings, in any order; a bad one names the key.
  const std::string toml = kOut + "_probes.toml";
  std::ofstream(toml) << "dx = 0.1\n[run]\nscene = \"hydrostatic-column\"\n[probes]\ntop = \"0.5,1.9\"\n"
                         "floor = [0.5, 0.1]\n";
  const Result r =
      molsph_cli("run --config " + toml + " --t-end 0.02 --output-every 0.01 --vtk off --quiet --output " + c);
  BOOST_TEST(r.status == 0, r.output);
  BOOST_TEST(read(c + "/series.csv").substr(0, 200) == series.substr(0, 200));
  std::ofstream(toml) << "[run]\nscene = \"hydrostatic-column\"\n[probes]\n\"a b\" = [0.5, 0.1]\n";
  const Result bad = molsph_cli("run --config " + toml + " --output " + c + "_bad");
  BOOST_TEST(bad.status == 2);
  BOOST_TEST(bad.output.find("[probes]: probe name 'a b' must be letters") != std::string::npos, bad.output);
  std::ofstream(toml) << "[run]\nscene = \"hydrostatic-column\"\n[probes]\na = [0.5, true]\n";
  const Result bad2 = molsph_cli("run --config " + toml + " --output " + c + "_bad");
  BOOST_TEST(bad2.status == 2);
  BOOST_TEST(bad2.output.find("[probes] a: expected an array of numbers") != std::string::npos, bad2.output);
}

// SIGTERM during a run: the step under way finishes, every output is written whole with
// status interrupted, and the exit status is 128 + 15. Files are written by rename, so each
// one left behind is complete: final.csv has a row per particle, series.csv whole rows. A
// checkpoint of the interrupted state is written too, without --checkpoint-every (resuming it
// is tested in tests/driver/resume_test.cpp, at a size that finishes quickly).
BOOST_AUTO_TEST_CASE(sigterm_ends_the_run_cleanly) {
  const std::string dir = kOut + "_sigterm";
  std::filesystem::remove_all(dir);
  const pid_t pid = fork();
  BOOST_REQUIRE(pid >= 0);
  if (pid == 0) {
    execl(MOLSPH_BINARY, MOLSPH_BINARY, "run", "elliptical-drop", "--set", "particles=20000", "--output",
          dir.c_str(), "--quiet", static_cast<char*>(nullptr));
    _exit(127);
  }
  // Wait until the run is under way (its first series row exists), then interrupt it.
  for (int k = 0; k < 200 && !std::filesystem::exists(dir + "/series.csv"); ++k)
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  kill(pid, SIGTERM);
  int status = 0;
  waitpid(pid, &status, 0);
  BOOST_TEST(WIFEXITED(status));
  BOOST_TEST(WEXITSTATUS(status) == 128 + SIGTERM);
  std::ifstream summary(dir + "/summary.json");
  const std::string text((std::istreambuf_iterator<char>(summary)), std::istreambuf_iterator<char>());
  BOOST_TEST(text.find("\"status\": \"interrupted\"") != std::string::npos, text);
  std::ifstream final_csv(dir + "/final.csv");
  long lines = 0;
  for (std::string line; std::getline(final_csv, line);) ++lines;
  BOOST_TEST(lines == 20000 + 1);
  std::ifstream series(dir + "/series.csv");
  std::string header, line;
  std::getline(series, header);
  const auto columns = std::count(header.begin(), header.end(), ',');
  while (std::getline(series, line)) BOOST_TEST(std::count(line.begin(), line.end(), ',') == columns);
  const molsph::Checkpoint c = molsph::read_checkpoint(dir + "/checkpoint");  // passes its checksum
  BOOST_TEST(c.particles == 20000);
  const auto at = text.find("\"t_reached\": ");
  BOOST_REQUIRE(at != std::string::npos);
  BOOST_TEST(c.t == std::stod(text.substr(at + 13)));  // 17 digits: the very state of final.csv
  BOOST_TEST(text.find("molsph resume") != std::string::npos, "the message says how to continue");
}

BOOST_AUTO_TEST_SUITE_END()
