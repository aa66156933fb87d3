// Helpers of the hostile suites (tests/hostile/): the molsph binary run as a careless user or
// script would, under a time bound, and the checks every hostile case makes of what it left.
// Every case asserts (1) the documented exit status, (2) that no summary.json says `running`,
// (3) that every file left parses (tests/driver/check_outputs.py: CSV, JSON, TOML, VTK), and
// (4) that the command ended within its bound (no hang, no run writing without end).
#pragma once

#include <boost/test/unit_test.hpp>

#include <signal.h>
#include <sys/mount.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <fmt/format.h>

#include "../driver/molsph_process.hpp"

// The suite runs under AddressSanitizer too (preset `sanitizers`); ASan reserves terabytes of
// address space for its shadow memory, so an address-space limit (RLIMIT_AS, `ulimit -v`)
// makes the sanitized binary fail at start-up for reasons of its own: those cases skip there.
#if defined(__SANITIZE_ADDRESS__)
#define MOLSPH_TEST_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define MOLSPH_TEST_ASAN 1
#endif
#endif
#ifndef MOLSPH_TEST_ASAN
#define MOLSPH_TEST_ASAN 0
#endif

namespace molsph_hostile {

namespace fs = std::filesystem;
using molsph_test::read_file;

/// The binary under test: MOLSPH_TEST_BINARY if set (to run the suite against another build,
/// e.g. the one before a fix, to see a case fail first), else this build's molsph.
inline const char* binary() {
  const char* other = std::getenv("MOLSPH_TEST_BINARY");
  return other && *other ? other : MOLSPH_BINARY;
}

/// Factor on every time bound and signal delay: MOLSPH_TEST_TIME_SCALE if set, else 10 under
/// AddressSanitizer (its runs are 10-20x slower: a bound or a delay tuned to a release run
/// would kill a healthy run or signal it before its handlers exist), else 1.
inline double time_scale() {
  if (const char* v = std::getenv("MOLSPH_TEST_TIME_SCALE"); v && *v) return std::max(1.0, std::atof(v));
  return MOLSPH_TEST_ASAN ? 10.0 : 1.0;
}

/// --t-end of a drop run at --dt 1e-6 that must last a while (a folder held, a signal mid-run):
/// the scene's 0.008 s in a release build (8000 steps, ~2.5 s), 0.004 s under AddressSanitizer
/// (4000 steps, ~11 s). Measured 2026-12-18, after the vectorised pair loops: a step costs ~2.8 ms
/// under ASan against ~0.3 ms in release; the 1200 steps used before (~12 s at 10 ms a step,
/// 2026-12-17) took 3.4 s and ended before hostile_signals' SIGHUP at 4 s. 8000 steps under ASan
/// would cost ~22 s of CPU a run.
inline std::string long_run_t_end() { return fmt::format("{:g}", 0.008 * std::min(1.0, 5.0 / time_scale())); }

struct Outcome {
  int status = -1;     // the exit status as a shell reports it: 128 + N after signal N
  std::string output;  // stdout and stderr
  double seconds = 0;  // wall time
};

/// Runs `sh -c CMD` (molsph as $M), killed with SIGKILL after `bound` seconds (status 137).
inline Outcome shell(const std::string& cmd, double bound) {
  bound *= time_scale();
  const auto start = std::chrono::steady_clock::now();
  const std::string full = fmt::format("export M='{}'; timeout -s KILL {} sh -c '{}' 2>&1", binary(), bound, cmd);
  Outcome r;
  FILE* p = popen(full.c_str(), "r");
  if (!p) return r;
  char buf[4096];
  while (const auto n = std::fread(buf, 1, sizeof buf, p)) r.output.append(buf, n);
  const int rc = pclose(p);
  r.status = WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

/// `molsph ARGS` under a bound.
inline Outcome cli(const std::string& args, double bound) { return shell("$M " + args, bound); }

/// A fresh, empty scratch folder for one case.
inline fs::path scratch(const std::string& name) {
  const auto d = fs::temp_directory_path() / ("molsph_hostile_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

/// A child molsph with stdout/stderr discarded, optionally under an address-space limit.
inline pid_t spawn(const std::vector<std::string>& args, std::optional<rlim_t> address_space = std::nullopt) {
  const pid_t pid = fork();
  if (pid == 0) {
    if (address_space) {
      const rlimit lim{*address_space, *address_space};
      setrlimit(RLIMIT_AS, &lim);
    }
    std::vector<char*> argv = {const_cast<char*>(binary())};
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    if (FILE* null = std::fopen("/dev/null", "w")) {
      dup2(fileno(null), 1);
      dup2(fileno(null), 2);
    }
    execv(binary(), argv.data());
    _exit(127);
  }
  return pid;
}

/// Waits for `pid` at most `bound` seconds (then SIGKILL); the status as a shell reports it.
inline int wait_bounded(pid_t pid, double bound) {
  bound *= time_scale();
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(bound);
  int status = 0;
  while (waitpid(pid, &status, WNOHANG) == 0) {
    if (std::chrono::steady_clock::now() > until) {
      kill(pid, SIGKILL);
      waitpid(pid, &status, 0);
      BOOST_ERROR("molsph did not end within " << bound << " s");
      return -1;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

/// `s` as one word for sh: in single quotes, each ' written as '\''.
inline std::string sh_quote(const std::string& s) {
  std::string out = "'";
  for (const char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

/// The summary's status, or "" when there is no summary.json.
inline std::string summary_status(const fs::path& dir) {
  if (!fs::exists(dir / "summary.json")) return "";
  const std::string v = molsph_test::json_value(read_file(dir / "summary.json"), "status");
  return v.size() >= 2 ? v.substr(1, v.size() - 2) : v;
}

/// Checks (2) and (3) for a run folder: no `running` summary, every file parses.
inline void check_folder(const fs::path& dir) {
  if (!fs::exists(dir)) return;
  BOOST_TEST(summary_status(dir) != "running", "summary.json left 'running' in " << dir);
  const std::string cmd =
      fmt::format("'{}' '{}/tests/driver/check_outputs.py' {} > /dev/null", MOLSPH_PYTHON, MOLSPH_SOURCE_DIR,
                  sh_quote(dir.string()));
  BOOST_TEST(std::system(cmd.c_str()) == 0, "a file in " << dir << " does not parse (" << cmd << ")");
}

/// A small tmpfs of `bytes` at `dir`, or false (not root, no mount namespace) with the reason.
inline bool mount_tmpfs(const fs::path& dir, long bytes) {
  fs::create_directories(dir);
  const std::string opts = fmt::format("size={}", bytes);
  if (::mount("tmpfs", dir.c_str(), "tmpfs", 0, opts.c_str()) == 0) return true;
  BOOST_TEST_MESSAGE("skipped: cannot mount a tmpfs at " << dir << " (needs root): " << std::strerror(errno));
  return false;
}

struct Tmpfs {
  fs::path dir;
  bool mounted;
  Tmpfs(const fs::path& d, long bytes) : dir(d), mounted(mount_tmpfs(d, bytes)) {}
  ~Tmpfs() {
    if (mounted) ::umount2(dir.c_str(), MNT_DETACH);
  }
};

}  // namespace molsph_hostile
