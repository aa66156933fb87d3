// `molsph run` and `molsph resume` from their arguments, generated from the run option table
// (driver/run_option_table.hpp). A --config file's [run] options come first and the flags
// override them (a step mode given on the command line replaces the file's step settings);
// every value meets the same checks as a flag, so a file is refused exactly as its flags would be.
#pragma once

#include <string>
#include <vector>

#include "molsph/driver/run.hpp"

namespace molsph {

struct RunCommand {
  RunOptions options;
  bool help = false;  // --help: the usage, or the scene's keys when a scene is named
};

/// `run [SCENE] [options]` (args[0] == "run"). Throws InputError for anything refused.
RunCommand parse_run_command(const std::vector<std::string>& args);
/// `resume DIR [options]` (args[0] == "resume"): DIR in options.output.
RunCommand parse_resume_command(const std::vector<std::string>& args);

}  // namespace molsph
