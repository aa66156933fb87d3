// Runs on several MPI ranks (issue 15, first stage: system/distributed_rhs.hpp). What is
// promised, and tested here through `mpirun -n N molsph run ...` (CTest label `mpi`):
// - a run on N ranks writes the same final.csv and series.csv, byte for byte, as the same
//   command line on one process: for the fixed-step integrators (modified Euler, rk4 at a CFL
//   step, Verlet), for an adaptive one (its norms are rank 0's over the whole state), for every
//   formulation (the corrected ones' step rule and counters, series.csv), for both wall models
//   (the dam break's energy-rate column), in 2-D and 3-D, and on 3 ranks (oversubscribed) as on 2;
// - a run stopped on 2 ranks (wall-time limit, SIGTERM to mpirun) resumes on 2 ranks or on one
//   to the uninterrupted run's bytes;
// - a failing run (the runaway guard, the state check) ends on 2 ranks with the one-process
//   run's exit status, message, failure time and particle, and series.csv;
// - summary.json says how many ranks ran;
// - what is not distributed yet is refused on every rank with exit 2 and nothing written;
// - a build without MPI refuses a launcher's world of several ranks instead of running N
//   copies of one serial run into the same folder.
#include <boost/test/data/monomorphic.hpp>
#include <boost/test/data/test_case.hpp>
#include <boost/test/unit_test.hpp>

#include <string>
#include <vector>

#include "molsph_process.hpp"

using namespace molsph_test;
namespace bdata = boost::unit_test::data;
namespace fs = std::filesystem;

#ifdef MOLSPH_TEST_MPIEXEC
namespace {
/// `mpirun -n RANKS molsph ARGS`. Root may run it (CI runs as root), and more ranks than cores
/// are allowed (correctness runs, not timings).
std::string fmt_command(int ranks, const std::string& args) {
  return "OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1 " +
         std::string(MOLSPH_TEST_MPIEXEC) + " -n " + std::to_string(ranks) + " " + MOLSPH_BINARY + " " + args;
}

struct RankCase {
  const char* name;
  int ranks;
  const char* args;  // the run, without --output
};
std::ostream& operator<<(std::ostream& os, const RankCase& c) { return os << c.name << " on " << c.ranks; }

// The cases (drop of 20000 particles with modified Euler and rk4; the flat dam break at
// dx 0.04 to 0.5 s) and one of each other path: an adaptive method, Verlet, dummy walls (walls in
// the sums: three supports of halo), 3-D, three ranks.
const std::vector<RankCase> kRankCases = {
    {"drop_20000_modified_euler", 2, "elliptical-drop --set particles=20000 --t-end 0.0005"},
    {"drop_20000_rk4", 2, "elliptical-drop --set particles=20000 --t-end 0.0005 --integrator rk4 --cfl 0.3"},
    {"dam_break_dx_0.04", 2, "dam-break --set dx=0.04 --t-end 0.5"},
    {"drop_dormand_prince", 2, "elliptical-drop --integrator dormand-prince --rtol 1e-6 --t-end 0.004"},
    {"drop_verlet", 2, "elliptical-drop --integrator verlet --t-end 0.004"},
    {"dam_break_dummy_walls", 2, "dam-break --set dx=0.04 --set walls=dummy --t-end 0.2"},
    {"ellipsoidal_drop_3d", 2, "ellipsoidal-drop --set particles=4000 --t-end 0.001"},
    {"drop_three_ranks", 3, "elliptical-drop --t-end 0.004"},
    // The corrected formulations: their step rule's amplification and their correction
    // counters (series.csv) come from every rank's own particles.
    {"drop_corrected", 2, "elliptical-drop --formulation corrected --t-end 0.002"},
    {"drop_standard_corrected_three_ranks", 3, "elliptical-drop --formulation standard-corrected --t-end 0.002"},
    {"dam_break_corrected_dummy_walls", 2,
     "dam-break --formulation corrected --set dx=0.04 --set walls=dummy --t-end 0.1"},
    {"dam_break_standard_corrected", 2, "dam-break --formulation standard-corrected --set dx=0.04 --t-end 0.1"},
    {"ellipsoidal_drop_corrected_3d", 2, "ellipsoidal-drop --formulation corrected --set particles=4000 --t-end 0.0005"},
};
}  // namespace
#endif

#ifdef MOLSPH_TEST_MPIEXEC
BOOST_AUTO_TEST_SUITE(ranks)

BOOST_DATA_TEST_CASE(ranks_write_the_serial_run_byte_for_byte, bdata::make(kRankCases), c) {
  const fs::path serial = fresh_dir(std::string("ranks_serial_") + c.name);
  const fs::path parallel = fresh_dir(std::string("ranks_parallel_") + c.name);
  const ProcessResult one = run_molsph(std::string("run ") + c.args + " --quiet --threads 1 --output " + serial.string());
  BOOST_REQUIRE_MESSAGE(one.status == 0, one.output);
  const ProcessResult many = run_shell(fmt_command(c.ranks, std::string("run ") + c.args +
                                                                " --quiet --threads 1 --output " + parallel.string()));
  BOOST_REQUIRE_MESSAGE(many.status == 0, many.output);
  BOOST_TEST(read_file(parallel / "final.csv") == read_file(serial / "final.csv"));
  BOOST_TEST(read_file(parallel / "series.csv") == read_file(serial / "series.csv"));
  BOOST_TEST(json_value(read_file(parallel / "summary.json"), "ranks") == std::to_string(c.ranks));
  BOOST_TEST(json_value(read_file(serial / "summary.json"), "ranks") == "1");
  // One status line, from rank 0.
  std::size_t lines = 0;
  for (std::size_t at = many.output.find("ok: "); at != std::string::npos; at = many.output.find("ok: ", at + 1))
    ++lines;
  BOOST_TEST(lines == 1u, many.output);
  fs::remove_all(serial);
  fs::remove_all(parallel);
}

// A run that fails ends on 2 ranks as on one process: the same exit status (1, unstable), the
// same message, summary status, failure time and particle, the same series.csv up to the
// failure, and every rank ends (the command returns: no rank is left waiting). Two ways to fail:
// the runaway guard stops a blown-up drop (standard-corrected SPH beyond its stability limit, as
// in runaway_guard_test), and the state check after a step too long for the drop finds a
// particle with a non-positive density.
const std::vector<RankCase> kFailingCases = {
    {"runaway_energy", 2, "elliptical-drop --formulation standard-corrected --cfl 1.3 --set density_diffusion=off"},
    {"non_positive_density", 2, "elliptical-drop --dt 1e-3 --set runaway_guard=off --t-end 0.01"},
};

BOOST_DATA_TEST_CASE(a_failing_run_ends_on_ranks_as_on_one_process, bdata::make(kFailingCases), c) {
  const fs::path serial = fresh_dir(std::string("ranks_fail_serial_") + c.name);
  const fs::path parallel = fresh_dir(std::string("ranks_fail_parallel_") + c.name);
  const std::string run = std::string("run ") + c.args + " --vtk off --quiet --threads 1 --output ";
  const ProcessResult one = run_molsph(run + serial.string());
  BOOST_REQUIRE_MESSAGE(one.status == 1, one.output);  // the case must fail for the test to mean anything
  const ProcessResult many = run_shell(fmt_command(c.ranks, run + parallel.string()));
  BOOST_TEST(many.status == one.status, many.output);
  const std::string s1 = read_file(serial / "summary.json"), s2 = read_file(parallel / "summary.json");
  for (const char* key : {"status", "message", "t_failed", "failed_particle", "steps"})
    BOOST_TEST(json_value(s2, key) == json_value(s1, key), key);
  BOOST_TEST(read_file(parallel / "series.csv") == read_file(serial / "series.csv"));
  // The message line the user reads, once, from rank 0.
  const std::string line = "molsph: " + json_value(s1, "message").substr(1, 40);
  BOOST_TEST(many.output.find(line) != std::string::npos, many.output);
  fs::remove_all(serial);
  fs::remove_all(parallel);
}

BOOST_AUTO_TEST_SUITE_END()

// Separate, so that CTest runs it beside the cases above.
BOOST_AUTO_TEST_SUITE(ranks_resume)

// A run on 2 ranks stopped by its wall-time limit (exit 3, a checkpoint) resumes on 2 ranks, and
// on one process, to the uninterrupted one-process run's bytes; SIGTERM sent to mpirun (which
// forwards it to every rank) ends the run interrupted with a checkpoint that resumes the same way.
BOOST_AUTO_TEST_CASE(a_run_on_ranks_resumes_bit_for_bit) {
  const std::string args = "run elliptical-drop --set particles=20000 --t-end 0.002 --vtk off --quiet --threads 1";
  const fs::path reference = fresh_dir("ranks_resume_reference");
  const ProcessResult whole = run_molsph(args + " --output " + reference.string());
  BOOST_REQUIRE_MESSAGE(whole.status == 0, whole.output);
  const std::string expected = read_file(reference / "final.csv");
  for (const int resumed_on : {2, 1}) {
    const fs::path out = fresh_dir("ranks_resume_" + std::to_string(resumed_on));
    const ProcessResult stopped = run_shell(fmt_command(2, args + " --max-wall-seconds 1 --output " + out.string()));
    BOOST_REQUIRE_MESSAGE(stopped.status == 3, stopped.output);
    BOOST_TEST(json_value(read_file(out / "summary.json"), "status") == "\"interrupted\"");
    BOOST_REQUIRE(fs::exists(out / "checkpoint"));
    const std::string resume = "resume " + out.string() + " --quiet";
    const ProcessResult done =
        resumed_on == 1 ? run_molsph(resume) : run_shell(fmt_command(2, resume));
    BOOST_REQUIRE_MESSAGE(done.status == 0, done.output);
    BOOST_TEST(read_file(out / "final.csv") == expected, "resumed on " << resumed_on);
    fs::remove_all(out);
  }
  // SIGTERM to mpirun, 2 s into the run (the whole run takes longer on 2 ranks, measured ~3 s).
  const fs::path out = fresh_dir("ranks_resume_sigterm");
  const ProcessResult killed = run_shell("(" + fmt_command(2, args + " --output " + out.string()) +
                                         " & p=$!; sleep 2; kill -TERM $p; wait $p)");
  BOOST_TEST_MESSAGE("mpirun after SIGTERM: exit " << killed.status);  // Open MPI's own status
  BOOST_TEST(json_value(read_file(out / "summary.json"), "status") == "\"interrupted\"", killed.output);
  BOOST_REQUIRE(fs::exists(out / "checkpoint"));
  const ProcessResult done = run_shell(fmt_command(2, "resume " + out.string() + " --quiet"));
  BOOST_REQUIRE_MESSAGE(done.status == 0, done.output);
  BOOST_TEST(read_file(out / "final.csv") == expected);
  fs::remove_all(out);
  fs::remove_all(reference);
}

BOOST_AUTO_TEST_CASE(what_is_not_distributed_is_refused_on_every_rank) {
  const fs::path out = fresh_dir("ranks_refused");
  for (const char* args : {"elliptical-drop --set resort_every=2", "dam-break --set resort_every=1"}) {
    const ProcessResult r = run_shell(fmt_command(2, std::string("run ") + args + " --quiet --output " + out.string()));
    BOOST_TEST(r.status == 2, args << ": " << r.output);
    BOOST_TEST(r.output.find("does not run on 2 ranks") != std::string::npos, r.output);
    BOOST_TEST(!fs::exists(out), args);
  }
}

BOOST_AUTO_TEST_SUITE_END()

#else  // a build without MPI (ranks_resume is disabled in CTest there: tests/CMakeLists.txt)

BOOST_AUTO_TEST_SUITE(ranks)

BOOST_AUTO_TEST_CASE(a_build_without_mpi_refuses_several_ranks) {
  const fs::path out = fresh_dir("ranks_without_mpi");
  // What mpirun -n 2 sets for each process it starts: two serial copies would share the folder.
  const ProcessResult r = run_shell("OMPI_COMM_WORLD_SIZE=2 " + std::string(MOLSPH_BINARY) +
                                    " run elliptical-drop --quiet --output " + out.string());
  BOOST_TEST(r.status == 2, r.output);
  BOOST_TEST(r.output.find("built without MPI") != std::string::npos, r.output);
  BOOST_TEST(!fs::exists(out));
  // One rank (or no launcher) runs as always.
  const ProcessResult one = run_shell("OMPI_COMM_WORLD_SIZE=1 " + std::string(MOLSPH_BINARY) +
                                      " run elliptical-drop --t-end 0.0004 --quiet --output " + out.string());
  BOOST_TEST(one.status == 0, one.output);
  fs::remove_all(out);
}

BOOST_AUTO_TEST_SUITE_END()

#endif
