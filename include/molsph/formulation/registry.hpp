// Formulations by name: `--formulation NAME` and `molsph list` come from here. Each
// formulation declares the parameters it reads; make_formulation composes the pair loop for the
// terms the parameters switch on (e.g. alpha = beta = 0 removes artificial viscosity from it,
// density_diffusion = off removes the delta-SPH term).
#pragma once

#include <memory>
#include <string>
#include <type_traits>
#include <vector>

#include <fmt/format.h>

#include "molsph/core/error.hpp"
#include "molsph/formulation/corrected_sph.hpp"
#include "molsph/formulation/standard_corrected_sph.hpp"
#include "molsph/formulation/standard_sph.hpp"
#include "molsph/core/parameter_set.hpp"
#include "molsph/kernel/registry.hpp"
#include "molsph/physics/sph_model.hpp"

namespace molsph {

struct FormulationInfo {
  std::string name;
  std::string equations;
  std::string description;
};

inline const std::vector<FormulationInfo>& formulations() {
  static const std::vector<FormulationInfo> list = {
      {"standard", "eq. 22-29", "symmetric pressure, Monaghan artificial viscosity, XSPH (Monaghan 1992)"},
      {"corrected", "eq. 30-33",
       "div of the full stress with physical viscosity mu, mixed kernel-gradient correction (Bonet and Lok 1999)"},
      {"standard-corrected", "eq. 34-35",
       "symmetric pressure and artificial viscosity with the corrected kernel gradient"},
  };
  return list;
}

inline void require_formulation(const std::string& name) {
  for (const auto& f : formulations())
    if (f.name == name) return;
  std::string names;
  for (const auto& f : formulations()) names += (names.empty() ? "" : ", ") + f.name;
  throw InputError(fmt::format("unknown formulation '{}' (choose one of: {})", name, names));
}

/// Declares the keys the formulation reads, with the paper's defaults (sec. 5.1, note 4).
/// Each formulation declares only the keys it reads (corrected SPH has no artificial viscosity
/// and no XSPH, eq. 30-33; standard-corrected has no XSPH, eq. 34-35).
inline void declare_formulation_parameters(const std::string& name, ParameterSet& p) {
  require_formulation(name);
  const SphModel<2> defaults;
  if (name == "standard" || name == "standard-corrected") {
    p.declare_real("alpha", 0.01, 0.0, 10.0, "artificial viscosity alpha, eq. 24");
    p.declare_real("beta", 0.0, 0.0, 10.0, "artificial viscosity beta, eq. 24");
  }
  if (name == "standard") p.declare_real("xsph_epsilon", 0.5, 0.0, 1.0, "XSPH smoothing epsilon, eq. 28 (0: off)");
  if (name == "corrected") {
    p.declare_real("mu", defaults.mu, 0.0, 1.0e6, "dynamic viscosity mu in T = -p I + 2 mu dev D, Pa s, eq. 2");
    p.declare_choice("momentum_form", "variational", {"variational", "collocation"},
                     "eq. 30: Bonet and Lok's conservative form (variational) or div T at x_i (collocation)");
  }
  if (name == "standard-corrected")
    p.declare_choice("pair_gradient", "antisymmetric", {"antisymmetric", "collocation", "transpose"},
                     "kernel gradient of eq. 34: (G_ij - G_ji)/2, G_ij or -G_ji (G_ij: corrected, at x_i, of j's kernel)");
  // Every formulation: the delta-SPH density diffusion of Antuono et al. (2010), off by default
  // (the paper's equations; density_diffusion_antuono2010.hpp).
  p.declare_choice("density_diffusion", "off", {"off", "antuono2010"},
                   "density diffusion in the continuity equation: off or delta-SPH (Antuono et al. 2010)");
  p.declare_real("delta", defaults.delta, 0.0, 10.0, "delta-SPH coefficient delta of density_diffusion=antuono2010");
  if (name == "corrected" || name == "standard-corrected")
    p.declare_real("correction_threshold", defaults.correction_threshold, 1.0e-3, 1.0,
                   "gradient correction used in full where sigma_min(L) >= this, Shepard gradient below half of it");
}

/// Reads the declared keys into the model.
template <int Dim>
void apply_formulation_parameters(const ParameterSet& p, SphModel<Dim>& model) {
  if (p.has("alpha")) model.alpha = p.real("alpha");
  if (p.has("beta")) model.beta = p.real("beta");
  // Formulations without XSPH run with epsilon = 0, so that nothing reads a stale default.
  model.xsph_epsilon = p.has("xsph_epsilon") ? p.real("xsph_epsilon") : 0.0;
  if (p.has("mu")) model.mu = p.real("mu");
  if (p.has("momentum_form"))
    model.corrected_momentum =
        p.choice("momentum_form") == "variational" ? CorrectedMomentum::variational : CorrectedMomentum::collocation;
  if (p.has("pair_gradient")) {
    const std::string& g = p.choice("pair_gradient");
    model.corrected_pair_gradient = g == "antisymmetric" ? CorrectedPairGradient::antisymmetric
                                    : g == "collocation" ? CorrectedPairGradient::collocation
                                                         : CorrectedPairGradient::transpose;
  }
  if (p.has("correction_threshold")) model.correction_threshold = p.real("correction_threshold");
  if (p.has("density_diffusion"))
    model.density_diffusion =
        p.choice("density_diffusion") == "antuono2010" ? DensityDiffusion::antuono2010 : DensityDiffusion::off;
  if (p.has("delta")) model.delta = p.real("delta");
}

/// Calls f with std::bool_constant<on> for the density-diffusion switch: each formulation is
/// instantiated with and without the term, and only the chosen one runs.
template <int Dim, class F>
auto with_density_diffusion(const SphModel<Dim>& model, F&& f) {
  if (model.density_diffusion == DensityDiffusion::antuono2010) return f(std::true_type{});
  return f(std::false_type{});
}

template <int Dim>
std::unique_ptr<Formulation<Dim>> make_formulation(const std::string& name, const std::string& kernel,
                                                   const SphModel<Dim>& model) {
  require_formulation(name);
  return with_kernel<Dim>(kernel, [&](auto* tag) -> std::unique_ptr<Formulation<Dim>> {
    using K = std::remove_pointer_t<decltype(tag)>;
    return with_density_diffusion(model, [&](auto diffusion) -> std::unique_ptr<Formulation<Dim>> {
      constexpr bool D = decltype(diffusion)::value;
      const bool viscosity = model.alpha != 0.0 || model.beta != 0.0;
      if (name == "corrected") {
        if (model.corrected_momentum == CorrectedMomentum::variational)
          return std::make_unique<CorrectedSph<Dim, K, CorrectedMomentum::variational, D>>(model);
        return std::make_unique<CorrectedSph<Dim, K, CorrectedMomentum::collocation, D>>(model);
      }
      if (name == "standard-corrected") {
        using G = CorrectedPairGradient;
        switch (model.corrected_pair_gradient) {
          case G::antisymmetric:
            if (viscosity) return std::make_unique<StandardCorrectedSph<Dim, K, G::antisymmetric, true, D>>(model);
            return std::make_unique<StandardCorrectedSph<Dim, K, G::antisymmetric, false, D>>(model);
          case G::collocation:
            if (viscosity) return std::make_unique<StandardCorrectedSph<Dim, K, G::collocation, true, D>>(model);
            return std::make_unique<StandardCorrectedSph<Dim, K, G::collocation, false, D>>(model);
          case G::transpose:
            if (viscosity) return std::make_unique<StandardCorrectedSph<Dim, K, G::transpose, true, D>>(model);
            return std::make_unique<StandardCorrectedSph<Dim, K, G::transpose, false, D>>(model);
        }
      }
      const bool xsph = model.xsph_epsilon != 0.0;
      if (viscosity && xsph) return std::make_unique<StandardSph<Dim, K, true, true, D>>(model);
      if (viscosity) return std::make_unique<StandardSph<Dim, K, true, false, D>>(model);
      if (xsph) return std::make_unique<StandardSph<Dim, K, false, true, D>>(model);
      return std::make_unique<StandardSph<Dim, K, false, false, D>>(model);
    });
  });
}

}  // namespace molsph
