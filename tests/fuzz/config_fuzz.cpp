// libFuzzer target for the input parsers: TOML configuration files and --set assignments.
// Any input must either parse or raise InputError; anything else (a crash, another exception,
// a sanitizer report) is a defect. Build with the `fuzz` preset (clang), run e.g.
//   build/fuzz/molsph_fuzz_config -max_total_time=60 tests/fuzz/corpus
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "molsph/core/error.hpp"
#include "molsph/io/config_file.hpp"
#include "molsph/core/parameter_set.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  molsph::ParameterSet p;
  p.declare_real("alpha", 0.01, 0.0, 10.0, "real");
  p.declare_integer("particles", 1308, 1, 10'000'000, "integer");
  p.declare_choice("layout", "rings", {"rings", "lattice"}, "choice");
  try {
    const molsph::ConfigFile c = molsph::parse_config(text, "fuzz.toml");
    for (const auto& a : c.assignments) {
      try {
        p.set_assignment(a);
      } catch (const molsph::InputError&) {
      }
    }
  } catch (const molsph::InputError&) {
  }
  try {  // the same bytes as one --set argument
    p.set_assignment(std::string(text));
    (void)p.real("alpha");
    (void)p.integer("particles");
  } catch (const molsph::InputError&) {
  }
  return 0;
}
