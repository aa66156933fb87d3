// Reading the files a user names (--config FILE, DIR/checkpoint, DIR/config.toml) with limits:
// only a regular file (after symlinks) is read, and no more than a documented size, so that a
// device (/dev/zero), a FIFO, a directory or a runaway file is refused in one line (exit 2)
// instead of being read without end or as an empty file.
#pragma once

#include <cstddef>
#include <filesystem>
#include <string>

namespace molsph {

/// The largest config file read: 1 MiB (a resolved config.toml is about 1 kB).
inline constexpr std::size_t kMaxConfigBytes = std::size_t{1} << 20;
/// The largest checkpoint read: 8 GiB (10 million particles with 100 series rows take ~1 GB).
inline constexpr std::size_t kMaxCheckpointBytes = std::size_t{8} << 30;

/// The whole content of `path`; throws InputError naming `what` and `path` when the file is
/// missing, not a regular file, larger than `max_bytes`, or unreadable (an I/O error).
std::string read_input_file(const std::filesystem::path& path, std::size_t max_bytes, const std::string& what);

}  // namespace molsph
