#include "molsph/driver/run_parameters.hpp"

#include <fmt/format.h>

#include "molsph/driver/run.hpp"
#include "molsph/driver/runaway_guard.hpp"
#include "molsph/formulation/registry.hpp"
#include "molsph/scene/particle_order.hpp"

namespace molsph {

ParameterSet resolve_parameters(const Scene& scene, const std::string& formulation,
                                const std::vector<std::string>& assignments) {
  ParameterSet params;
  declare_formulation_parameters(formulation, params);
  scene.declare_parameters(params);
  declare_particle_order(params);
  declare_runaway_parameters(params);
  for (const auto& a : assignments) params.set_assignment(a);
  return params;
}

std::string scene_help(const std::string& scene_name, const std::string& formulation) {
  const Scene& scene = find_scene(scene_name);
  const ParameterSet params = resolve_parameters(scene, formulation, {});
  return fmt::format("{}: {}\ndefault --t-end {} s\n\nkeys for --set KEY=VALUE (formulation '{}'):\n{}",
                     scene.name(), scene.description(), scene.default_t_end(), formulation, params.help());
}

}  // namespace molsph
