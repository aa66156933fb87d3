// Hostile output folders (issue 12, rows 6, 9, 13): two runs in one folder at once, stale
// locks, another process's temporaries, a folder of an earlier run, and odd paths and values.
// One live run owns a folder (DIR/molsph.lock holds its PID); a new run leaves no file of an
// earlier one beside its own; every config.toml reruns and every JSON is valid UTF-8.
#include <boost/test/unit_test.hpp>

#include <fstream>

#include <fmt/format.h>

#include "hostile.hpp"

using namespace molsph_hostile;

namespace {

/// A PID that is certainly not alive: a child that has exited and been reaped.
pid_t dead_pid() {
  const pid_t pid = fork();
  if (pid == 0) _exit(0);
  waitpid(pid, nullptr, 0);
  return pid;
}

/// Runs molsph with these exact arguments (no shell: paths may hold any byte); exit status.
int run_args(const std::vector<std::string>& args, double bound) { return wait_bounded(spawn(args), bound); }

}  // namespace

BOOST_AUTO_TEST_SUITE(hostile_folders)

// Row 6: a second run into a folder in use is refused naming the PID; the first run is unharmed.
BOOST_AUTO_TEST_CASE(a_folder_in_use_is_refused) {
  const fs::path cc = scratch("lock") / "cc";
  // ~2.5 s uninterrupted (~11 s under ASan, long_run_t_end): the second run and the resume come
  // while it is well under way.
  const pid_t first = spawn({"run", "elliptical-drop", "--vtk", "off", "--dt", "1e-6", "--t-end", long_run_t_end(),
                             "--checkpoint-every", "1e-3", "--quiet", "--output", cc.string()});
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  while (!fs::exists(cc / "config.toml") && std::chrono::steady_clock::now() < until)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  Outcome second = cli("run elliptical-drop --set particles=500 --t-end 0.0005 --quiet --output " + cc.string(), 30.0);
  BOOST_TEST(second.status == 2, second.output);
  BOOST_TEST(second.output.find(fmt::format("in use by molsph process {}", first)) != std::string::npos, second.output);
  while (!fs::exists(cc / "checkpoint") && std::chrono::steady_clock::now() < until)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  const Outcome resume = cli("resume " + cc.string(), 30.0);
  BOOST_TEST(resume.status == 2, resume.output);
  BOOST_TEST(resume.output.find("in use by molsph process") != std::string::npos, resume.output);
  BOOST_TEST(wait_bounded(first, 60.0) == 0, "the first run must end ok, its files its own");
  BOOST_TEST(summary_status(cc) == "ok");
  BOOST_TEST(molsph_test::json_value(read_file(cc / "summary.json"), "particles") == "1308");
  BOOST_TEST(!fs::exists(cc / "molsph.lock"), "the lock goes with its run");
  check_folder(cc);
  // Free again: the next run takes it.
  second = cli("run elliptical-drop --set particles=500 --t-end 0.0005 --quiet --vtk off --output " + cc.string(),
                  30.0);
  BOOST_TEST(second.status == 0, second.output);
  check_folder(cc);
}

// Stale locks (the PID of a dead run, a run killed by SIGKILL) are taken over; another live
// process's temporaries are left alone, a dead one's removed.
BOOST_AUTO_TEST_CASE(stale_locks_are_taken_over_and_live_temporaries_kept) {
  const fs::path d = scratch("stale") / "d";
  fs::create_directories(d);
  molsph_test::write_file(d / "molsph.lock", fmt::format("{}\n", dead_pid()));
  const std::string live_tmp = fmt::format("summary.json.tmp{}", getpid());  // this test process: alive
  const std::string dead_tmp = fmt::format("series.csv.tmp{}", dead_pid());
  molsph_test::write_file(d / live_tmp, "a file in the making");
  molsph_test::write_file(d / dead_tmp, "partial");
  const std::string args = "run elliptical-drop --t-end 1e-4 --quiet --vtk off --output " + d.string();
  Outcome r = cli(args, 30.0);  // 1e-4 s of the drop: ~0.2 s
  BOOST_TEST(r.status == 0, r.output);
  BOOST_TEST(fs::exists(d / live_tmp), "a live process's temporary was removed");
  BOOST_TEST(!fs::exists(d / dead_tmp));
  fs::remove(d / live_tmp);
  check_folder(d);
  // A run killed by SIGKILL leaves its lock file; the next run takes it over.
  const pid_t pid = spawn({"run", "elliptical-drop", "--dt", "1e-6", "--t-end", long_run_t_end(), "--quiet", "--vtk", "off",
                           "--output", d.string()});
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  while (!fs::exists(d / "molsph.lock") && std::chrono::steady_clock::now() < until)
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  kill(pid, SIGKILL);
  waitpid(pid, nullptr, 0);
  BOOST_TEST(fs::exists(d / "molsph.lock"));
  r = cli(args, 30.0);
  BOOST_TEST(r.status == 0, r.output);
  check_folder(d);
}

// Three runs started at the same moment into one new folder: one runs, the others are refused.
BOOST_AUTO_TEST_CASE(simultaneous_runs_into_one_folder) {
  const fs::path d = scratch("simultaneous") / "d";
  std::vector<pid_t> pids;
  for (int k = 0; k < 3; ++k)  // ~2.5 s a run: all three reach the lock long before one ends
    pids.push_back(spawn({"run", "elliptical-drop", "--dt", "1e-6", "--t-end", long_run_t_end(), "--vtk", "off", "--quiet",
                          "--output", d.string()}));
  int ok = 0, refused = 0;
  for (const pid_t pid : pids) {
    const int status = wait_bounded(pid, 60.0);
    ok += status == 0;
    refused += status == 2;
  }
  BOOST_TEST(ok == 1);
  BOOST_TEST(refused == 2);
  BOOST_TEST(summary_status(d) == "ok");
  check_folder(d);
}

// A lock file that is a symlink (to a file the run must not touch) is refused, not followed.
BOOST_AUTO_TEST_CASE(a_symlinked_lock_file_is_not_followed) {
  const fs::path d = scratch("symlink_lock");
  molsph_test::write_file(d / "precious", "keep me\n");
  fs::create_directories(d / "r");
  fs::create_symlink(d / "precious", d / "r" / "molsph.lock");
  const Outcome r = cli("run elliptical-drop --t-end 1e-4 --quiet --output " + (d / "r").string(), 30.0);
  BOOST_TEST(r.status == 2, r.output);
  BOOST_TEST(r.output.find("lock file") != std::string::npos, r.output);
  BOOST_TEST(read_file(d / "precious") == "keep me\n");
  BOOST_TEST(!fs::exists(d / "r" / "summary.json"));
}

// Row 13: a new run removes the earlier run's files it does not rewrite.
BOOST_AUTO_TEST_CASE(a_new_run_leaves_no_file_of_an_earlier_one) {
  const fs::path d = scratch("reuse") / "d";
  Outcome r = cli("run elliptical-drop --t-end 2e-4 --checkpoint-every 5e-5 --quiet --output " + d.string(), 30.0);
  BOOST_TEST(r.status == 0, r.output);
  BOOST_TEST(fs::exists(d / "checkpoint"));
  BOOST_TEST(fs::exists(d / "vtk" / "particles_000100.vtp"));
  molsph_test::write_file(d / "notes.txt", "the user's own file");
  r = cli("run elliptical-drop --t-end 1e-4 --vtk off --quiet --output " + d.string(), 30.0);
  BOOST_TEST(r.status == 0, r.output);
  BOOST_TEST(!fs::exists(d / "checkpoint"), "the earlier run's checkpoint stayed");
  BOOST_TEST(!fs::exists(d / "particles.pvd"));
  BOOST_TEST(fs::is_empty(d / "vtk"), "the earlier run's VTK files stayed");
  BOOST_TEST(fs::exists(d / "notes.txt"), "a file that is not molsph's was removed");
  fs::remove(d / "notes.txt");
  check_folder(d);
  r = cli("resume " + d.string(), 30.0);  // nothing to resume: this run wrote no checkpoint
  BOOST_TEST(r.status == 2, r.output);
  BOOST_TEST(r.output.find("no checkpoint") != std::string::npos, r.output);
}

BOOST_AUTO_TEST_SUITE_END()

BOOST_AUTO_TEST_SUITE(hostile_paths)

// Row 9: odd values are normalised and odd paths escaped; config.toml reruns the run and every
// JSON is valid UTF-8.
BOOST_AUTO_TEST_CASE(odd_values_and_paths_give_valid_files) {
  const fs::path d = scratch("odd");
  int n = 0;
  for (const std::string name : {"a\nb", "x\rz", "c\x01", "\xff", "q\"uote's\\back", "sp ace#[run]"}) {
    const fs::path out = d / name;
    const int status = run_args({"run", "elliptical-drop", "--t-end", "1e-4", "--quiet", "--set", "particles=007",
                                 "--set", "alpha=.05", "--set", "beta=5.", "--output", out.string()},
                                30.0);  // ~0.1 s
    BOOST_TEST(status == 0, "output " << n);
    check_folder(out);
    const std::string py = fmt::format(
        "'{}' -c 'import json,sys,tomllib; json.load(open(sys.argv[1], encoding=\"utf-8\")); "
        "c = tomllib.load(open(sys.argv[2], \"rb\")); sys.exit(0 if (c[\"particles\"], c[\"alpha\"], c[\"beta\"]) == "
        "(7, 0.05, 5) else 3)' {} {}",
        MOLSPH_PYTHON, sh_quote((d / fmt::format("s{}", n)).string()), sh_quote((d / fmt::format("c{}", n)).string()));
    fs::copy_file(out / "summary.json", d / fmt::format("s{}", n));
    fs::copy_file(out / "config.toml", d / fmt::format("c{}", n));
    BOOST_TEST(std::system(py.c_str()) == 0, "summary.json or config.toml of output " << n << " is not as written");
    // config.toml reruns the run bit for bit.
    const fs::path again = d / fmt::format("again{}", n);
    BOOST_TEST(run_args({"run", "--config", (out / "config.toml").string(), "--quiet", "--output", again.string()},
                        30.0) == 0);
    BOOST_TEST(read_file(again / "final.csv") == read_file(out / "final.csv"), "output " << n);
    check_folder(again);
    ++n;
  }
}

BOOST_AUTO_TEST_SUITE_END()
