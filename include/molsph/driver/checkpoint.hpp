// DIR/checkpoint: everything a run needs to continue (`molsph resume DIR`), written between two
// steps by `--checkpoint-every DT` and when SIGINT / SIGTERM end a run. Written atomically
// (io/atomic_file.hpp): a killed process leaves the previous checkpoint or the new one, whole.
//
// Binary layout (native byte order; a reader of the other order refuses it by the marker):
//
//   offset 0       8 bytes   magic "MOLSPHCK"
//   offset 8       u32       format version (kCheckpointFormat)
//   offset 12      u32       byte-order marker 0x01020304
//   offset 16      u64       payload length L
//   offset 24      L bytes   payload
//   offset 24 + L  u64       FNV-1a 64 of bytes [0, 24 + L): header and payload
//
// The payload is a sequence of fields in a fixed order, each a u64 or i64 (8 bytes), an f64
// (IEEE 754, 8 bytes, bit for bit), a string (u64 length, bytes), a vector of f64 (u64 count,
// values) or a list of those (u64 count, items):
//
//   strings  molsph_version, git_commit, scene, formulation, integrator
//   i64      particles
//   f64      t (the time the state is at), t_end
//   i64      next_output: series.csv holds the rows of outputs 0 .. next_output - 1
//   i64      rhs_evaluations (the system's counter)
//   i64      neighbour_builds (the Verlet list's counter; format 2)
//   i64 x3, f64  the integrator's statistics: steps, rhs_evaluations, rejected_steps, last_dt
//   list of f64 vectors   the integrator's carried vectors (integrator.hpp, IntegratorState)
//   f64 vector            the state N_Vector (v, x, rho blocks, core/state_layout.hpp)
//   f64 vector            the scene diagnostics' running state (maxima, last measures)
//   f64 vector            the runaway guard's running state (driver/runaway_guard.hpp)
//   list of (f64, string) the VTK files written so far (time, path relative to DIR)
//   string   series.csv so far;  string  config.toml (the resolved configuration)
//   list of (string, string)  the recorded run options, TOML key -> text (driver/run_options.hpp)
//   f64      integration_seconds spent so far
//   list of i64  ids: the scene's number of each particle slot of the state, in slot order
//                (format 5; the numbering changes during a run with resort_every)
//   i64      resort_builds: neighbour_builds at the last re-numbering (format 5)
//   f64 vector neighbour_reference: the Verlet list's positions at its last build, Dim x n or
//                empty (format 5; a resumed run rebuilds the list there, VerletList::restore)
//   i64      resorts: re-numberings so far (format 5)
//
// A file that is too short, has another magic, byte order or format version, or fails its
// checksum is refused with one line naming the problem; so is one of another molsph version or
// commit (by the driver, which also checks the scene against DIR/config.toml).
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "molsph/integrator/integrator.hpp"

namespace molsph {

// 2: the runaway guard's state, neighbour_builds; 3: the options record generated from the run
// option table (TOML keys, every recorded option, no step mode field); 4: the dam break's
// energy_rate column in the series and its max_energy_rate in the diagnostics' running state;
// 5: the particles' ids and the re-numbering counters (resort_every)
inline constexpr std::uint32_t kCheckpointFormat = 5;
inline constexpr std::string_view kCheckpointMagic = "MOLSPHCK";
inline constexpr std::size_t kCheckpointHeaderBytes = 24;  // magic, version, marker, length

struct Checkpoint {
  std::string molsph_version, git_commit, scene, formulation, integrator;
  long particles = 0;
  double t = 0.0, t_end = 0.0;
  long next_output = 0;
  long rhs_evaluations = 0;
  long neighbour_builds = 0;
  IntegratorState integrator_state;
  std::vector<double> state;
  std::vector<double> diagnostics;
  std::vector<double> runaway_guard;
  std::vector<std::pair<double, std::string>> vtk_files;
  std::string series;
  std::string config;
  std::vector<std::pair<std::string, std::string>> options;
  double integration_seconds = 0.0;
  std::vector<long> ids;   // ids[k]: the scene's number of state slot k
  long resort_builds = 0;  // neighbour_builds at the last re-numbering
  std::vector<double> neighbour_reference;  // the Verlet list's positions at its last build
  long resorts = 0;        // re-numberings so far
};

/// FNV-1a, 64 bit, of a byte string (the checkpoint's checksum).
std::uint64_t fnv1a64(std::string_view bytes);

/// The checkpoint's bytes, as laid out above.
std::string encode_checkpoint(const Checkpoint& c);
/// Parses bytes; throws InputError naming `source` and what is wrong (not a checkpoint,
/// truncated, corrupt, other byte order or format version).
Checkpoint decode_checkpoint(std::string_view bytes, const std::string& source);

/// Writes DIR/checkpoint atomically.
void write_checkpoint(const std::filesystem::path& path, const Checkpoint& c);
/// Reads and decodes; throws InputError when the file is missing, unreadable or refused.
Checkpoint read_checkpoint(const std::filesystem::path& path);

}  // namespace molsph
