// Helpers of the dam-break suites (dam_break_test.cpp, dam_break_runs_test.cpp).
#pragma once

#include <boost/test/unit_test.hpp>

#include <string>
#include <vector>

#include "molsph/core/error.hpp"
#include "molsph/formulation/registry.hpp"
#include "molsph/scene/dam_break.hpp"

namespace molsph_test {

using namespace molsph;

/// Resolved parameters of a scene with the given assignments (standard formulation).
inline ParameterSet params_for(const Scene& scene, const std::vector<std::string>& assignments) {
  ParameterSet p;
  declare_formulation_parameters("standard", p);
  scene.declare_parameters(p);
  for (const auto& a : assignments) p.set_assignment(a);
  return p;
}

/// True when building the scene throws InputError whose message contains `needle`.
inline bool refused(bool slope, const std::vector<std::string>& assignments, const std::string& needle) {
  const DamBreakScene scene(slope);
  try {
    const ParameterSet p = params_for(scene, assignments);
    (void)scene.build(p);
  } catch (const InputError& e) {
    const bool ok = std::string(e.what()).find(needle) != std::string::npos;
    if (!ok) BOOST_TEST_MESSAGE("message was: " << e.what());
    return ok;
  }
  return false;
}

inline long column_index(const std::vector<std::string>& header, const std::string& name) {
  for (std::size_t k = 0; k < header.size(); ++k)
    if (header[k] == name) return static_cast<long>(k);
  BOOST_FAIL("series.csv lacks column " << name);
  return -1;
}

}  // namespace molsph_test
