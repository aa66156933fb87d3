// Hostile resource limits (issue 12, rows 2 and 3): a run that runs out of memory, inside an
// OpenMP region (the cell list's parallel build) or anywhere else, ends with `status: error`
// naming it, exit 1, and the outputs it had; never std::terminate, SIGABRT or a `running`
// summary. The limit is an address-space rlimit set in the child (`ulimit -v`).
#include <boost/test/unit_test.hpp>

#include <fmt/format.h>

#include "hostile.hpp"

using namespace molsph_hostile;

BOOST_AUTO_TEST_SUITE(hostile_memory)

BOOST_AUTO_TEST_CASE(out_of_memory_ends_the_run_with_status_error) {
  if (MOLSPH_TEST_ASAN) {
    BOOST_TEST_MESSAGE("skipped under AddressSanitizer: its shadow memory cannot live under RLIMIT_AS");
    return;
  }
  struct Case {
    const char* particles;
    rlim_t limit;
    const char* threads;
  };
  // 1e6 particles under 300 MB: the state fits, the neighbour lists (~16 entries a particle,
  // grown inside the parallel build) do not. 1e7 under 2 GB: the system fits, its rhs does not.
  // 1e7 with 1024 threads: capped to the hardware's (libgomp used to abort creating them).
  for (const Case c : {Case{"1000000", 300'000'000, "2"}, Case{"1000000", 300'000'000, "1"},
                       Case{"10000000", 2'000'000'000, "1"}, Case{"10000000", 2'000'000'000, "1024"}}) {
    const fs::path d = scratch(fmt::format("oom_{}_{}", c.particles, c.threads));
    const auto start = std::chrono::steady_clock::now();
    const pid_t pid = spawn({"run", "elliptical-drop", "--set", fmt::format("particles={}", c.particles), "--t-end",
                             "1e-7", "--threads", c.threads, "--quiet", "--output", (d / "m").string()},
                            c.limit);
    // Setting up 1e7 particles takes ~10 s here before memory runs out; 120 s is the hang bound.
    const int status = wait_bounded(pid, 120.0);
    BOOST_TEST_MESSAGE(fmt::format("{} particles, {} threads, limit {} MB: exit {} after {:.1f} s", c.particles,
                                   c.threads, c.limit / 1000000, status,
                                   std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count()));
    BOOST_TEST(status == 1, c.particles << " particles: exit " << status);
    if (fs::exists(d / "m" / "summary.json")) {
      BOOST_TEST(summary_status(d / "m") == "error");
      BOOST_TEST(read_file(d / "m" / "summary.json").find("out of memory") != std::string::npos);
    }
    check_folder(d / "m");
    fs::remove_all(d);
  }
}

BOOST_AUTO_TEST_SUITE_END()
