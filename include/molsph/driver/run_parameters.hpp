// The parameter set of a run: the formulation's keys, the scene's, the particle order's and the
// runaway guard's, with the run's --set assignments applied in order.
#pragma once

#include <string>
#include <vector>

#include "molsph/core/parameter_set.hpp"
#include "molsph/scene/scene.hpp"

namespace molsph {

ParameterSet resolve_parameters(const Scene& scene, const std::string& formulation,
                                const std::vector<std::string>& assignments);

}  // namespace molsph
