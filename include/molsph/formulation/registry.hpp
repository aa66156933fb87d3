// Formulations by name: `--formulation NAME` and `molsph list` come from here. Each formulation's
// file declares the parameters it reads and composes its pair loop from the parts they switch
// on (e.g. alpha = beta = 0 removes the artificial viscosity from it, density_diffusion = off
// the delta-SPH term), in one entry struct with
//   name, equations, description                  (molsph list)
//   declare_parameters(ParameterSet&)             (the keys it reads, with their defaults)
//   make<Dim>(kernel, model, parameters)          (the formulation the parameters describe)
// A new formulation is one more type in Registered below.
#pragma once

#include <memory>
#include <string>
#include <tuple>
#include <vector>

#include <fmt/format.h>

#include "molsph/core/error.hpp"
#include "molsph/core/parameter_set.hpp"
#include "molsph/formulation/corrected_sph.hpp"
#include "molsph/formulation/formulation.hpp"
#include "molsph/formulation/standard_corrected_sph.hpp"
#include "molsph/formulation/standard_sph.hpp"
#include "molsph/physics/sph_model.hpp"

namespace molsph {

namespace formulation_registry {
using Registered = std::tuple<StandardSphEntry, CorrectedSphEntry, StandardCorrectedSphEntry>;

/// Calls f(entry) for the entry named `name` and returns true, or returns false.
template <class F>
bool visit(const std::string& name, F&& f) {
  return std::apply([&](auto... entry) { return ((name == decltype(entry)::name ? (f(entry), true) : false) || ...); },
                    Registered{});
}
}  // namespace formulation_registry

struct FormulationInfo {
  std::string name;
  std::string equations;
  std::string description;
};

inline const std::vector<FormulationInfo>& formulations() {
  static const std::vector<FormulationInfo> list = std::apply(
      [](auto... entry) {
        return std::vector<FormulationInfo>{
            {decltype(entry)::name, decltype(entry)::equations, decltype(entry)::description}...};
      },
      formulation_registry::Registered{});
  return list;
}

inline void require_formulation(const std::string& name) {
  for (const auto& f : formulations())
    if (f.name == name) return;
  std::string names;
  for (const auto& f : formulations()) names += (names.empty() ? "" : ", ") + f.name;
  throw InputError(fmt::format("unknown formulation '{}' (choose one of: {})", name, names));
}

/// Declares the keys the formulation reads, with the paper's defaults (sec. 5.1, note 4); a
/// scene may change a default after (e.g. MonaghanViscosityParameters::set_defaults).
inline void declare_formulation_parameters(const std::string& name, ParameterSet& p) {
  require_formulation(name);
  formulation_registry::visit(name, [&](auto entry) { decltype(entry)::declare_parameters(p); });
}

/// A parameter set holding only the formulation's keys at their defaults.
inline ParameterSet formulation_defaults(const std::string& name) {
  ParameterSet p;
  declare_formulation_parameters(name, p);
  return p;
}

/// The formulation `name` with the kernel `kernel`, its terms' constants read from `p` (in
/// which declare_formulation_parameters declared them).
template <int Dim>
std::unique_ptr<Formulation<Dim>> make_formulation(const std::string& name, const std::string& kernel,
                                                   const SphModel<Dim>& model, const ParameterSet& p) {
  require_formulation(name);
  std::unique_ptr<Formulation<Dim>> f;
  formulation_registry::visit(name, [&](auto entry) { f = decltype(entry)::template make<Dim>(kernel, model, p); });
  return f;
}

// Every formulation with every kernel and term combination is one large instantiation: it is
// made once, in src/system/make_system.cpp, instead of in every file that calls make_formulation
// (five test files did, each recompiling all pair loops).
extern template std::unique_ptr<Formulation<2>> make_formulation<2>(const std::string&, const std::string&,
                                                                    const SphModel<2>&, const ParameterSet&);
extern template std::unique_ptr<Formulation<3>> make_formulation<3>(const std::string&, const std::string&,
                                                                    const SphModel<3>&, const ParameterSet&);

}  // namespace molsph
