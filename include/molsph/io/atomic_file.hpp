// Every output file is written whole to a temporary file in the same folder and then renamed
// over the target: a reader (or a killed process) never sees a truncated CSV, JSON or VTK file.
#pragma once

#include <filesystem>
#include <string_view>

namespace molsph {

/// Writes `content` to `path` atomically; throws OutputError naming the file and the reason
/// (no such folder, permission, disk full) when it cannot.
void write_file_atomically(const std::filesystem::path& path, std::string_view content);

/// Rewrites `path` in place (truncate, write, fsync): not atomic, but it reuses the blocks the
/// old file frees, so the driver's last summary.json still lands on a full disk where a
/// temporary beside the old file cannot. Throws OutputError when it cannot.
void overwrite_file(const std::filesystem::path& path, std::string_view content);

/// Removes the temporaries (NAME.tmpPID) that a writer killed before its rename left in
/// `folder`: they were never a whole file of the run. Those of a live process PID are left
/// alone. Returns how many were removed.
int remove_stale_temporaries(const std::filesystem::path& folder);

}  // namespace molsph
