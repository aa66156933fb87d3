// The ParaView output: base64 against RFC 4648's test vectors, the file layout, and - the real
// proof - every file of two short runs read back through VTK's own XML reader (python3-vtk9 from
// /usr/bin/python3, tests/io/check_vtk.py), counts and values checked against final.csv.
#include <boost/test/unit_test.hpp>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <fmt/format.h>

#include "molsph/driver/run.hpp"
#include "molsph/io/vtk_writer.hpp"

using namespace molsph;
namespace fs = std::filesystem;

namespace {

std::string b64(const std::string& s) {
  return base64_encode(reinterpret_cast<const unsigned char*>(s.data()), s.size());
}

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("molsph_test_vtk_" + name);
  fs::remove_all(d);
  return d;
}

/// Runs check_vtk.py on a run folder; the script's own message explains any failure.
int check_with_vtk(const fs::path& run, int outputs) {
  const std::string cmd = fmt::format("'{}' '{}/tests/io/check_vtk.py' '{}' {}", MOLSPH_PYTHON, MOLSPH_SOURCE_DIR,
                                      run.string(), outputs);
  return std::system(cmd.c_str());
}

}  // namespace

BOOST_AUTO_TEST_SUITE(vtk_writer)

BOOST_AUTO_TEST_CASE(base64_matches_rfc_4648) {
  BOOST_TEST(b64("") == "");
  BOOST_TEST(b64("f") == "Zg==");
  BOOST_TEST(b64("fo") == "Zm8=");
  BOOST_TEST(b64("foo") == "Zm9v");
  BOOST_TEST(b64("foob") == "Zm9vYg==");
  BOOST_TEST(b64("fooba") == "Zm9vYmE=");
  BOOST_TEST(b64("foobar") == "Zm9vYmFy");
  const unsigned char high[] = {0xff, 0xfe, 0x00};
  BOOST_TEST(base64_encode(high, 3) == "//4A");
}

// VTK needs /usr/bin/python3 with python3-vtk9 (.ci/install-deps.sh); without it the readback
// cannot be done, which is a failure, not a pass.
BOOST_AUTO_TEST_CASE(vtk_can_be_imported) {
  const std::string cmd = fmt::format("'{}' -c 'import vtk'", MOLSPH_PYTHON);
  BOOST_TEST(std::system(cmd.c_str()) == 0, "python3-vtk9 missing for " << MOLSPH_PYTHON);
}

// A dam break (fluid + boundary particles) and the drop (fluid only), 6 outputs each, all read
// back by VTK, and the same in 3-D (the ellipsoidal drop; SPHERIC test 2 with its tank and
// obstacle): three components each; a run with --vtk off writes no ParaView file at all.
BOOST_AUTO_TEST_CASE(files_read_back_through_vtk) {
  for (const std::string scene : {"dam-break", "dam-break-slope", "elliptical-drop", "ellipsoidal-drop", "dam-break-3d"}) {
    const bool drop = scene.ends_with("-drop");
    RunOptions o;
    o.scene = scene;
    if (!drop) o.assignments = {"dx=0.1"};
    else o.assignments = {"particles=200"};
    o.t_end = drop ? 0.001 : 0.1;
    o.output_every = *o.t_end / 5.0;
    o.quiet = true;
    o.output = fresh_dir(scene);
    const RunResult r = run_simulation(o);
    BOOST_TEST(r.status == "ok", r.message);
    BOOST_TEST(fs::exists(o.output / "particles.pvd"));
    BOOST_TEST(check_with_vtk(o.output, 6) == 0, scene);
  }
  RunOptions off;
  off.scene = "dam-break";
  off.assignments = {"dx=0.1"};
  off.t_end = 0.01;
  off.vtk = false;
  off.quiet = true;
  off.output = fresh_dir("off");
  BOOST_TEST(run_simulation(off).status == "ok");
  BOOST_TEST(!fs::exists(off.output / "particles.pvd"));
  BOOST_TEST(!fs::exists(off.output / "vtk"));
}

// A second run into the same folder leaves no file of the first one behind.
BOOST_AUTO_TEST_CASE(stale_files_are_removed) {
  RunOptions o;
  o.scene = "dam-break";
  o.assignments = {"dx=0.1"};
  o.t_end = 0.02;
  o.output_every = 0.002;  // 11 files
  o.quiet = true;
  o.output = fresh_dir("stale");
  BOOST_TEST(run_simulation(o).status == "ok");
  o.output_every = 0.01;  // 3 files
  BOOST_TEST(run_simulation(o).status == "ok");
  long files = 0;
  for (const auto& e : fs::directory_iterator(o.output / "vtk")) files += e.path().extension() == ".vtp";
  BOOST_TEST(files == 3);
  BOOST_TEST(check_with_vtk(o.output, 3) == 0);
}

BOOST_AUTO_TEST_SUITE_END()
