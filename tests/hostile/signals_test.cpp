// Hostile signals and terminals (issue 12, rows 8, 15, 16): SIGTERM / SIGINT / SIGHUP at random
// moments, from the first milliseconds (before the output folder exists) to the end; a closed
// terminal (SIGHUP); a reader that has gone (closed pipe) or a closed stdout. An early signal
// leaves nothing or an `interrupted` run with a checkpoint that resumes; a signal never leaves
// `running`, a temporary-only folder or a default death after the folder exists.
#include <boost/test/unit_test.hpp>

#include <random>

#include <fmt/format.h>

#include "hostile.hpp"

using namespace molsph_hostile;

namespace {

/// Sends `sig` after `delay` seconds; returns the raw wait status (bounded by 60 s: the runs
/// below take ~1 s uninterrupted).
int signal_after(const std::vector<std::string>& args, int sig, double delay) {
  const pid_t pid = spawn(args);
  std::this_thread::sleep_for(std::chrono::duration<double>(delay));
  kill(pid, sig);
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(60.0 * time_scale());
  int status = 0;
  while (waitpid(pid, &status, WNOHANG) == 0) {
    if (std::chrono::steady_clock::now() > until) {
      kill(pid, SIGKILL);
      waitpid(pid, &status, 0);
      BOOST_ERROR("molsph did not end within 60 s of the signal");
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  return status;
}

/// What a signalled run may leave: nothing (a default death before the handlers, which come
/// before the folder), a finished run, or an interrupted one with its checkpoint.
void check_signalled(const fs::path& out, int status, int sig, const std::string& when) {
  if (WIFSIGNALED(status)) {
    BOOST_TEST(WTERMSIG(status) == sig, when);
    BOOST_TEST(!fs::exists(out), when << ": killed by the default action after the folder was made");
    return;
  }
  BOOST_REQUIRE_MESSAGE(WIFEXITED(status), when);
  const int rc = WEXITSTATUS(status);
  BOOST_TEST((rc == 128 + sig || rc == 0), when << ": exit " << rc);
  BOOST_TEST(summary_status(out) == (rc == 0 ? "ok" : "interrupted"), when);
  if (rc != 0) BOOST_TEST(fs::exists(out / "checkpoint"), when);
  check_folder(out);
}

}  // namespace

BOOST_AUTO_TEST_SUITE(hostile_signals)

// Row 8: the first 60 ms, where the handlers, the folder and the first outputs are made.
BOOST_AUTO_TEST_CASE(early_signals_leave_nothing_or_an_interrupted_run) {
  std::mt19937 rng(12);  // seeded: the same moments on every run of the test
  std::uniform_real_distribution<double> delay(0.0, 0.06);
  const int sigs[] = {SIGTERM, SIGINT, SIGHUP};
  int interrupted = 0;
  for (int k = 0; k < 24; ++k) {
    const fs::path out = scratch(fmt::format("early_{}", k)) / "w";
    const int sig = sigs[k % 3];
    const double when = delay(rng);
    const int status = signal_after({"run", "elliptical-drop", "--quiet", "--output", out.string()}, sig, when);
    check_signalled(out, status, sig, fmt::format("signal {} at {:.1f} ms", sig, 1e3 * when));
    if (WIFEXITED(status) && WEXITSTATUS(status) == 128 + sig) {
      ++interrupted;
      if (interrupted % 4 == 1) {  // some are resumed (all would double the time)
        const Outcome r = cli("resume --quiet " + out.string(), 60.0);
        BOOST_TEST(r.status == 0, r.output);
        BOOST_TEST(summary_status(out) == "ok");
        check_folder(out);
      }
    }
    fs::remove_all(out.parent_path());
  }
  BOOST_TEST_MESSAGE(interrupted << " of 24 early signals ended in an interrupted run");
}

// Row 15: SIGHUP (a closed terminal) is handled like SIGTERM: 129, interrupted, resumable.
BOOST_AUTO_TEST_CASE(sighup_is_handled_like_sigterm) {
  const fs::path out = scratch("hup") / "w";
  // 0.4 s: past the start-up, before the end (the run takes ~2.5 s at --dt 1e-6; 4 s of ~11 s
  // under ASan, long_run_t_end).
  const int status = signal_after({"run", "elliptical-drop", "--dt", "1e-6", "--t-end", long_run_t_end(), "--vtk",
                                   "off", "--quiet", "--output", out.string()},
                                  SIGHUP, 0.4 * time_scale());
  BOOST_REQUIRE(WIFEXITED(status));
  BOOST_TEST(WEXITSTATUS(status) == 129);
  BOOST_TEST(summary_status(out) == "interrupted");
  BOOST_TEST(fs::exists(out / "checkpoint"));
  check_folder(out);
  const Outcome r = cli("resume --quiet " + out.string(), 60.0);
  BOOST_TEST(r.status == 0, r.output);
  check_folder(out);
}

BOOST_AUTO_TEST_SUITE_END()

// The later moments: ~35 s of runs, a suite of their own so that CTest runs the two in parallel.
BOOST_AUTO_TEST_SUITE(hostile_signals_late)

// Row 16: a reader that has gone, or a closed stdout, does not change the run's outcome.
BOOST_AUTO_TEST_CASE(a_closed_stdout_does_not_change_the_outcome) {
  const fs::path d = scratch("pipe");
  const std::string run = "$M run elliptical-drop --t-end 1e-4 --quiet --vtk off --output " + d.string();
  // The reader exits at once; molsph's status line then meets EPIPE (SIGPIPE by default).
  Outcome r = shell("(" + run + "/a; echo $? > " + d.string() + "/a.rc) | (exec 0<&-; true)", 60.0);
  BOOST_TEST(read_file(d / "a.rc") == "0\n", r.output);
  BOOST_TEST(summary_status(d / "a") == "ok");
  check_folder(d / "a");
  r = shell(run + "/b >&-; echo rc=$?", 60.0);  // stdout closed outright
  BOOST_TEST(r.output.find("rc=0") != std::string::npos, r.output);
  BOOST_TEST(summary_status(d / "b") == "ok");
  check_folder(d / "b");
  r = shell(run + "/c >&- 2>&- <&-; echo rc=$?", 60.0);  // every standard stream closed
  BOOST_TEST(r.output.find("rc=0") != std::string::npos, r.output);
  BOOST_TEST(summary_status(d / "c") == "ok");
  check_folder(d / "c");
  // A run that fails keeps its own status with the reader gone: 1, not 141.
  r = shell("(" + run + "/e --max-steps 3; echo $? > " + d.string() + "/e.rc) | (exec 0<&-; true)", 60.0);
  BOOST_TEST(read_file(d / "e.rc") == "1\n", r.output);
  check_folder(d / "e");
  // A refusal whose one line meets a closed stderr (and stdout): still exit 2, no abort.
  r = shell("($M run elliptical-drop --bogus; echo $? > " + d.string() + "/f.rc) 2>&1 | (exec 0<&-; true)", 60.0);
  BOOST_TEST(read_file(d / "f.rc") == "2\n", r.output);
  // The capped-threads note on a closed stderr does not end the run.
  r = shell("($M run elliptical-drop --t-end 1e-4 --vtk off --threads 1024 --output " + d.string() + "/g; echo $? > " +
                d.string() + "/g.rc) 2>&1 | (exec 0<&-; true)",
            60.0);
  BOOST_TEST(read_file(d / "g.rc") == "0\n", r.output);
  check_folder(d / "g");
}

// Signals at random moments through a whole run, each resumed to the end.
BOOST_AUTO_TEST_CASE(signals_at_random_moments_resume_to_the_end) {
  std::mt19937 rng(1212);
  std::uniform_real_distribution<double> delay(0.05, 1.0);  // the run below takes ~1 s
  const int sigs[] = {SIGINT, SIGTERM, SIGHUP};
  for (int k = 0; k < 6; ++k) {
    const fs::path out = scratch(fmt::format("random_{}", k)) / "w";
    const int sig = sigs[k % 3];
    const double when = delay(rng);
    const int status = signal_after({"run", "elliptical-drop", "--checkpoint-every", "2e-4", "--quiet", "--output",
                                     out.string()},
                                    sig, when);
    check_signalled(out, status, sig, fmt::format("signal {} at {:.3f} s", sig, when));
    if (WIFEXITED(status) && WEXITSTATUS(status) == 128 + sig) {
      const Outcome r = cli("resume --quiet " + out.string(), 60.0);
      BOOST_TEST(r.status == 0, r.output);
      BOOST_TEST(summary_status(out) == "ok");
      check_folder(out);
    }
    fs::remove_all(out.parent_path());
  }
}

BOOST_AUTO_TEST_SUITE_END()
