// The run option table (driver/run_option_table.hpp): every way in (flags, --config files,
// checkpoints) meets the same checks, values are kept in normal form whatever their spelling,
// and the record of a run reads back as the same options.
#include <boost/test/unit_test.hpp>

#include <filesystem>
#include <fstream>
#include <set>
#include <string>
#include <vector>

#include "molsph/core/error.hpp"
#include "molsph/core/parameter_set.hpp"
#include "molsph/driver/run_command_line.hpp"
#include "molsph/driver/run_option_table.hpp"
#include "molsph/driver/run_options.hpp"

using namespace molsph;

namespace {

RunOptions parsed(const std::vector<std::string>& args) { return parse_run_command(args).options; }

std::string message_of(const std::vector<std::string>& args) {
  try {
    parse_run_command(args);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

std::filesystem::path write_toml(const std::string& name, const std::string& text) {
  const auto path = std::filesystem::temp_directory_path() / name;
  std::ofstream(path) << text;
  return path;
}

}  // namespace

BOOST_AUTO_TEST_SUITE(run_option_declarations)

BOOST_AUTO_TEST_CASE(names_are_unique_and_every_option_is_in_the_help) {
  std::set<std::string> names;
  const std::string help = run_options_help();
  for (const auto& o : run_option_table()) {
    BOOST_TEST(names.insert(o.name).second, o.name);
    if (o.use & kOnCommandLine) BOOST_TEST(help.find(std::string("--") + o.name + " ") != std::string::npos, o.name);
    BOOST_TEST((o.kind == RunOption::Kind::config || o.set != nullptr), o.name);
    if (o.use & kRecorded) BOOST_TEST((o.get != nullptr), o.name);
  }
  BOOST_TEST(resume_synopsis() == "[--quiet] [--max-wall-seconds S]");
}

// `--dt 1e-5` and `--dt 0.00001` are one run: the same record, hence the same config.toml.
BOOST_AUTO_TEST_CASE(spellings_are_normalised) {
  const RunOptions a = parsed({"run", "elliptical-drop", "--dt", "1e-5", "--t-end", "2E-3", "--threads", "007"});
  const RunOptions b = parsed({"run", "elliptical-drop", "--dt", "0.00001", "--t-end", "0.002", "--threads", "7"});
  const ParameterSet none;
  const auto ra = resolved_options(a, a.step, 2e-3, 2e-5), rb = resolved_options(b, b.step, 2e-3, 2e-5);
  BOOST_TEST(resolved_config(ra, none) == resolved_config(rb, none));
  BOOST_TEST(resolved_config(ra, none).find("dt = 1e-05\n") != std::string::npos, resolved_config(ra, none));
  BOOST_TEST((a.step.mode == StepControl::Mode::fixed));
}

BOOST_AUTO_TEST_CASE(the_step_mode_follows_the_options_given) {
  BOOST_TEST((parsed({"run", "x"}).step.mode == StepControl::Mode::cfl));
  BOOST_TEST((parsed({"run", "x", "--rtol", "1e-4"}).step.mode == StepControl::Mode::adaptive));
  BOOST_TEST((parsed({"run", "x", "--integrator", "cvode-adams"}).step.mode == StepControl::Mode::adaptive));
  BOOST_TEST(message_of({"run", "x", "--dt", "1e-6", "--rtol", "1e-4"}) == "give at most one of --dt, --cfl and --rtol");
  BOOST_TEST(message_of({"run", "x", "--controller", "fast"}).find("unknown --controller 'fast'") == 0u);
  BOOST_TEST(message_of({"run", "x", "--vtk", "maybe"}) == "--vtk must be on or off, got 'maybe'");
  BOOST_TEST(message_of({"run", "x", "--max-steps", "0"}) == "--max-steps must be at least 1, got 0");
  BOOST_TEST(message_of({"run", "x", "--skin", "3"}) == "--skin must be in [0, 2], got 3");
  BOOST_TEST(message_of({"run", "x", "--t_end", "1"}) == "unknown option '--t_end' (see 'molsph run --help')");
}

// A config file's [run] keys are the table's; flags override them, and a step mode on the
// command line replaces the file's step settings.
BOOST_AUTO_TEST_CASE(config_files_meet_the_flags_checks) {
  const auto good = write_toml("molsph_table_good.toml",
                               "alpha = 0.2\n[run]\nscene = \"elliptical-drop\"\nrtol = 1e-5\natol_v = 1e-3\n"
                               "t_end = 0.001\nvtk = false\n");
  const RunOptions o = parsed({"run", "--config", good.string(), "--dt", "1e-6", "--set", "alpha=0.3"});
  BOOST_TEST(o.scene == "elliptical-drop");
  BOOST_TEST((o.step.mode == StepControl::Mode::fixed));
  BOOST_TEST(!o.atol_velocity.has_value());
  BOOST_TEST(o.t_end.value() == 1e-3);
  BOOST_TEST(!o.vtk);
  BOOST_TEST((o.assignments == std::vector<std::string>{"alpha=0.2", "alpha=0.3"}));
  const auto unknown = write_toml("molsph_table_unknown.toml", "[run]\nwarp = 9\n");
  BOOST_TEST(message_of({"run", "x", "--config", unknown.string()}).find("unknown [run] key 'warp' (valid: scene,") !=
             std::string::npos);
  const auto bad = write_toml("molsph_table_bad.toml", "[run]\ndt = -1\n");
  BOOST_TEST(message_of({"run", "x", "--config", bad.string()}) == "--dt must be positive, got -1");
  const auto no_scene = write_toml("molsph_table_no_scene.toml", "[run]\ndt = 1e-6\n");
  BOOST_TEST(message_of({"run", "--config", no_scene.string()}).find("as [run] scene in the config file") !=
             std::string::npos);
}

// A checkpoint's record decodes to the same resolved options, and a forged value is refused
// as the flag would be.
BOOST_AUTO_TEST_CASE(the_checkpoint_record_reads_back) {
  RunOptions o = parsed({"run", "elliptical-drop", "--rtol", "1e-5", "--controller", "pi", "--checkpoint-every", "1e-4"});
  o.step.atol_velocity = 1e-3;
  o.step.atol_position = 2e-9;
  o.step.atol_density = 0.5;
  o.step.min_dt = 1e-12;
  const RunOptions r = resolved_options(o, o.step, 2e-3, 2e-5);
  ParameterSet params;
  params.declare_real("alpha", 0.1, 0.0, 1.0, "viscosity");
  Checkpoint c;
  c.options = encode_options(r, params);
  const RunOptions back = decode_options(c, "test");
  BOOST_TEST((recorded_options(back) == recorded_options(r)));
  BOOST_TEST((back.assignments == std::vector<std::string>{"alpha=0.1"}));
  for (auto& [k, v] : c.options)
    if (k == "controller") v = "7";
  try {
    decode_options(c, "test");
    BOOST_FAIL("a forged controller must be refused");
  } catch (const InputError& e) {
    BOOST_TEST(std::string(e.what()).find("unknown --controller '7'") != std::string::npos, e.what());
  }
}

// --probe: repeatable, normalised, ordered by name; a duplicate across flags is refused once the
// list is checked (validate_options: as for a run); config.toml writes a [probes] table that
// reads back as the same options, and the checkpoint record decodes to the same list.
BOOST_AUTO_TEST_CASE(probes_are_one_list_in_every_record) {
  const RunOptions o = parsed({"run", "hydrostatic-column", "--probe", "top=0.50,1.9", "--probe", "floor=5e-1,0.05"});
  BOOST_TEST((o.probes == std::vector<std::string>{"floor=0.5,0.05", "top=0.5,1.9"}));
  StepControl step = o.step;
  step.min_dt = 1e-9 * 2.0;  // as the driver resolves it
  const RunOptions r = resolved_options(o, step, 2.0, 0.02);
  const ParameterSet none;
  const std::string config = resolved_config(r, none);
  BOOST_TEST(config.ends_with("\n[probes]\nfloor = [0.5, 0.05]\ntop = [0.5, 1.9]\n"), config);
  BOOST_TEST(config.find("probe =") == std::string::npos, config);
  const auto toml = write_toml("molsph_table_probes.toml", config);
  const RunOptions again = parsed({"run", "--config", toml.string()});
  BOOST_TEST((again.probes == o.probes));
  Checkpoint c;
  c.options = encode_options(r, none);
  BOOST_TEST((decode_options(c, "test").probes == o.probes));
  const RunOptions twice = parsed({"run", "x", "--probe", "a=0,0", "--probe", "a=1,1"});
  try {
    validate_options(twice, 1.0, 0.01);
    BOOST_FAIL("a duplicate probe name must be refused");
  } catch (const InputError& e) {
    BOOST_TEST(std::string(e.what()) == "--probe: duplicate probe name 'a'");
  }
  BOOST_TEST(message_of({"run", "x", "--probe", "a=0,0;b"}) ==
             "--probe 'b' has no '=': give NAME=X,Y (2-D) or NAME=X,Y,Z (3-D)");
}

BOOST_AUTO_TEST_SUITE_END()
