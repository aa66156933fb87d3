// SIGKILL at random moments (no handler runs, no output is finished): every file the run left
// must still be whole, because each one is written to a temporary and renamed into place
// (io/atomic_file.hpp). The run checkpoints often and writes VTK at every output, so the kills
// land in every kind of write. Each folder is checked by tests/driver/check_outputs.py (CSV,
// JSON, TOML, XML); a checkpoint left behind must pass its checksum, and some are resumed: the
// resumed run must end bit for bit as the uninterrupted reference.
#include <boost/test/unit_test.hpp>

#include <signal.h>
#include <sys/wait.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <random>
#include <thread>

#include <fmt/format.h>

#include "molsph/core/error.hpp"
#include "molsph/driver/checkpoint.hpp"
#include "molsph_process.hpp"

using namespace molsph;
using namespace molsph_test;
namespace fs = std::filesystem;

namespace {

// The drop at its default 1308 particles: about 2.5 s of wall time on the test machine (most
// of it fsync of the files), 50 outputs with VTK, a checkpoint every 1e-4 s of simulated time
// (80 in the run), so that kills land in every kind of write.
std::vector<std::string> run_args(const fs::path& dir) {
  return {"run", "elliptical-drop", "--checkpoint-every", "1e-4", "--output-every", "1.6e-4", "--quiet",
          "--output", dir.string()};
}

int check_outputs(const fs::path& dir) {
  const std::string cmd =
      fmt::format("'{}' '{}/tests/driver/check_outputs.py' '{}'", MOLSPH_PYTHON, MOLSPH_SOURCE_DIR, dir.string());
  return std::system(cmd.c_str());
}

}  // namespace

BOOST_AUTO_TEST_SUITE(sigkill_leaves_whole_files)

BOOST_AUTO_TEST_CASE(every_file_left_is_whole_and_the_checkpoint_resumes) {
  const fs::path ref = fresh_dir("kill_reference");
  const auto start = std::chrono::steady_clock::now();
  {
    std::vector<std::string> args = run_args(ref);
    std::string line;
    for (const auto& a : args) line += " " + a;
    BOOST_REQUIRE(run_molsph(line).status == 0);
  }
  const double run_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  BOOST_TEST_MESSAGE(fmt::format("uninterrupted run: {:.2f} s", run_seconds));

  // Ten kill times spread over the run's length (seeded: the same moments on every run of the
  // test, relative to the machine's speed), from start-up to near the end.
  std::mt19937 rng(6);
  std::uniform_real_distribution<double> fraction(0.02, 0.95);
  std::vector<double> kills(10);
  for (double& k : kills) k = fraction(rng) * run_seconds;
  std::sort(kills.begin(), kills.end());

  int with_checkpoint = 0, resumed = 0;
  for (std::size_t n = 0; n < kills.size(); ++n) {
    const fs::path dir = fresh_dir(fmt::format("kill_{}", n));
    const pid_t pid = spawn_molsph(run_args(dir));
    BOOST_REQUIRE(pid > 0);
    std::this_thread::sleep_for(std::chrono::duration<double>(kills[n]));
    kill(pid, SIGKILL);
    int status = 0;
    waitpid(pid, &status, 0);
    const bool killed = WIFSIGNALED(status);
    BOOST_TEST_MESSAGE(fmt::format("kill {} at {:.3f} s: {}", n, kills[n], killed ? "killed" : "had finished"));
    if (!fs::exists(dir)) continue;  // killed before the folder was made
    BOOST_TEST(check_outputs(dir) == 0, "a file left by the kill at " << kills[n] << " s is not whole");

    if (!fs::exists(dir / "checkpoint")) {
      // Before the first checkpoint: resume refuses, saying so.
      const auto r = run_molsph("resume " + dir.string());
      BOOST_TEST(r.status == 2);
      BOOST_TEST(r.output.find("no checkpoint") != std::string::npos, r.output);
      continue;
    }
    ++with_checkpoint;
    Checkpoint c;
    BOOST_REQUIRE_NO_THROW(c = read_checkpoint(dir / "checkpoint"));  // magic, length, checksum
    BOOST_TEST(c.particles == 1308);
    BOOST_TEST((c.t > 0.0 && c.t <= c.t_end));
    // Resume every third folder with a checkpoint (all would double the test's time).
    if (with_checkpoint % 3 != 1) continue;
    const auto r = run_molsph("resume " + dir.string() + " --quiet");
    BOOST_TEST(r.status == 0, r.output);
    BOOST_TEST(read_file(dir / "final.csv") == read_file(ref / "final.csv"), "resumed after the kill at " << kills[n]);
    BOOST_TEST(read_file(dir / "series.csv") == read_file(ref / "series.csv"), "resumed after the kill at " << kills[n]);
    BOOST_TEST(read_file(dir / "particles.pvd") == read_file(ref / "particles.pvd"));
    BOOST_TEST(check_outputs(dir) == 0);
    ++resumed;
  }
  BOOST_TEST_MESSAGE(fmt::format("{} of {} kills left a checkpoint, {} resumed", with_checkpoint, kills.size(), resumed));
  BOOST_TEST(with_checkpoint >= 3);  // the kill times reach well past the first checkpoint
  BOOST_TEST(resumed >= 1);
}

BOOST_AUTO_TEST_SUITE_END()
