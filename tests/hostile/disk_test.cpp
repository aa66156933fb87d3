// Hostile disks (issue 12, rows 4 and 5): the output folder on a small tmpfs that fills up
// during the run. A write that fails after the run began is an error of the run (exit 1,
// `status: error`, the message naming the file), not bad input (exit 2, which stays for a
// folder unwritable before anything is written); SIGTERM on a full disk still ends the run as
// interrupted (143) with what could not be written named. Needs root to mount (CI runs the
// tests as root); skipped with the reason where the mount fails.
#include <boost/test/unit_test.hpp>

#include <fstream>

#include <fmt/format.h>

#include "hostile.hpp"

using namespace molsph_hostile;

BOOST_AUTO_TEST_SUITE(hostile_disk)

// Row 4: 64 kB hold the first few outputs of a 50-particle drop with VTK, not all 101.
BOOST_AUTO_TEST_CASE(disk_full_mid_run_is_status_error_naming_the_file) {
  const Tmpfs tiny(scratch("disk_full") / "tiny", 64 * 1024);
  if (!tiny.mounted) return;
  const fs::path out = tiny.dir / "r";
  const Outcome r = cli("run elliptical-drop --set particles=50 --t-end 1e-5 --quiet --output " + out.string(),
                           60.0);  // ~0.1 s of computing; the bound catches a hang on ENOSPC
  BOOST_TEST(r.status == 1, r.output);
  BOOST_TEST(summary_status(out) == "error");
  const std::string summary = read_file(out / "summary.json");
  BOOST_TEST(summary.find("No space left on device") != std::string::npos, summary);
  BOOST_TEST(summary.find("cannot write '" + out.string()) != std::string::npos, summary);
  BOOST_TEST(r.output.find("No space left on device") != std::string::npos, r.output);
  BOOST_TEST(fs::exists(out / "series.csv"), "the outputs written before the disk filled are kept");
  check_folder(out);
}

// The disk full before the first file: nothing of the run exists yet, so it is refused (exit 2).
BOOST_AUTO_TEST_CASE(disk_full_before_anything_is_written_is_refused) {
  const Tmpfs tiny(scratch("disk_full_start") / "tiny", 4096);
  if (!tiny.mounted) return;
  {
    std::ofstream fill(tiny.dir / "filler");  // takes the tmpfs's only page
    fill << std::string(4096, 'x');
  }
  const fs::path out = tiny.dir / "r";
  const Outcome r = cli("run elliptical-drop --t-end 1e-5 --quiet --output " + out.string(), 60.0);
  BOOST_TEST(r.status == 2, r.output);
  BOOST_TEST(r.output.find("cannot write") != std::string::npos, r.output);
  BOOST_TEST(summary_status(out) != "running");
  check_folder(out);
}

// Row 5: SIGTERM while a 300 kB disk is (nearly) full: interrupted, 143, the checkpoint kept or
// its failure named; never exit 2 or a `running` summary.
BOOST_AUTO_TEST_CASE(sigterm_on_a_full_disk_is_interrupted) {
  const Tmpfs tiny(scratch("disk_full_term") / "tiny", 300 * 1024);
  if (!tiny.mounted) return;
  const fs::path out = tiny.dir / "r";
  const pid_t pid = spawn({"run", "elliptical-drop", "--vtk", "off", "--dt", "1e-6", "--quiet", "--output", out.string()});
  // 1.5 s: well into the run (it takes ~6 s at this step), after its first outputs.
  std::this_thread::sleep_for(std::chrono::duration<double>(1.5 * time_scale()));
  kill(pid, SIGTERM);
  const int status = wait_bounded(pid, 60.0);
  BOOST_TEST(status == 143);
  BOOST_TEST(summary_status(out) == "interrupted");
  const std::string summary = read_file(out / "summary.json");
  BOOST_TEST((fs::exists(out / "checkpoint") || summary.find("cannot write") != std::string::npos), summary);
  check_folder(out);
}

BOOST_AUTO_TEST_SUITE_END()
