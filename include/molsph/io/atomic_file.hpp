// Every output file is written whole to a temporary file in the same folder and then renamed
// over the target: a reader (or a killed process) never sees a truncated CSV, JSON or VTK file.
#pragma once

#include <filesystem>
#include <string_view>

namespace molsph {

/// Writes `content` to `path` atomically; throws InputError if the folder is not writable.
void write_file_atomically(const std::filesystem::path& path, std::string_view content);

/// Removes the temporaries (NAME.tmpPID) that a writer killed before its rename left in
/// `folder`: they were never a whole file of the run. Returns how many were removed.
int remove_stale_temporaries(const std::filesystem::path& folder);

}  // namespace molsph
