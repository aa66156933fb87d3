// The --set keys of a run: the system's (formulation, scene, particle order:
// system/make_system.hpp) and the driver's own (the runaway guard's), resolved from KEY=VALUE
// assignments in order.
#pragma once

#include <string>
#include <vector>

#include "molsph/core/parameter_set.hpp"
#include "molsph/scene/scene.hpp"

namespace molsph {

/// Throws InputError for an unknown formulation, key or value.
ParameterSet run_parameters(const Scene& scene, const std::string& formulation,
                            const std::vector<std::string>& assignments);

}  // namespace molsph
