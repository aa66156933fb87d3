// Pieces of a run's output files that do not depend on the loop: final.csv's text, the
// summary's description of the step control, and the removal of an earlier run's files.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "molsph/core/state_layout.hpp"
#include "molsph/integrator/integrator.hpp"
#include "molsph/physics/sph_model.hpp"
#include "molsph/scene/scene.hpp"

namespace molsph {

/// summary.json's step_control: "fixed dt = ...", "CFL rule, cfl = ..." or "adaptive, rtol = ...".
std::string step_control_text(const StepControl& s);

/// One row per particle in the order of the scene's numbering: row `id` is the particle the
/// scene made as number id, whatever the internal order (ids[k] = id of internal particle k).
std::string final_csv(const ConstStateView<kSceneDim>& y, const SphModel<kSceneDim>& model,
                      const std::vector<long>& ids);

/// A new run in a folder used before removes the files of the earlier run that it might not
/// rewrite (a checkpoint, VTK files when --vtk off or fewer outputs): a folder never mixes two
/// runs. Only molsph's own names are touched; a user's other files stay.
void remove_earlier_run(const std::filesystem::path& dir);

}  // namespace molsph
