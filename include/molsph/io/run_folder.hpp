// A run's output folder: the files molsph writes there, and the clean start of a new run in a
// folder used before.
#pragma once

#include <filesystem>

namespace molsph {

/// A new run in a folder used before removes the files of the earlier run that it might not
/// rewrite (a checkpoint, VTK files when --vtk off or fewer outputs): a folder never mixes two
/// runs. Only molsph's own names are touched; a user's other files stay.
void remove_earlier_run(const std::filesystem::path& dir);

}  // namespace molsph
