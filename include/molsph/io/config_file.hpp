// Run configuration files (TOML, read with toml++). Top-level keys are the `--set` keys of the
// scene and formulation; the optional [run] table holds the run options (scene, formulation,
// integrator, step control, times...). This reader only turns the file into text pairs: which
// [run] keys exist and what they accept is the driver's run option table
// (driver/run_option_table.hpp), which checks them as it checks flags. Every run writes its
// complete resolved configuration as DIR/config.toml, so `molsph run --config DIR/config.toml
// --output NEW` repeats it exactly.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace molsph {

struct ConfigFile {
  // [run] key, spelt as the flag without -- ("t_end" becomes "t-end"), -> the value's text as
  // a flag would take it (a boolean as on/off). TOML keys are unique: order is immaterial.
  std::vector<std::pair<std::string, std::string>> run_options;
  std::vector<std::string> assignments;  // top-level KEY=VALUE (TOML keys are unique: order is immaterial)
  // [probes] NAME = [X, Y(, Z)] (or NAME = "X,Y"): NAME -> "X,Y" (TOML keys are unique; the
  // driver orders probes by name); the driver checks names and coordinates as --probe NAME=X,Y.
  std::vector<std::pair<std::string, std::string>> probes;
};

/// Parses TOML text; throws InputError naming the source, line and problem.
ConfigFile parse_config(std::string_view text, const std::string& source);
/// Reads and parses a file; throws InputError if it cannot be read.
ConfigFile read_config_file(const std::filesystem::path& path);

}  // namespace molsph
