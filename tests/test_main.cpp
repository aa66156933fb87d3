#define BOOST_TEST_MODULE molsph
#include <boost/test/unit_test.hpp>

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <string>
#include <system_error>

namespace {

// Every suite writes below std::filesystem::temp_directory_path() under fixed names. CTest runs
// the suites as separate processes, and two checkouts' test runs may share a machine: one
// private TMPDIR a runner process (inherited by the molsph processes it starts) keeps them
// from writing into each other's folders (measured: two concurrent hostile_input runs took
// each other's output locks). Removed when the runner ends.
struct PrivateTemporaryDirectory {
  std::filesystem::path dir;
  PrivateTemporaryDirectory() {
    dir = std::filesystem::temp_directory_path() / ("molsph_tests_" + std::to_string(::getpid()));
    std::error_code ec;
    std::filesystem::remove_all(dir, ec);
    std::filesystem::create_directories(dir, ec);
    if (!ec) ::setenv("TMPDIR", dir.c_str(), 1);
  }
  ~PrivateTemporaryDirectory() {
    std::error_code ec;
    std::filesystem::remove_all(dir, ec);
  }
};

}  // namespace

BOOST_TEST_GLOBAL_FIXTURE(PrivateTemporaryDirectory);
