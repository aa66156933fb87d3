// Monaghan's artificial viscosity (Monaghan 1992, "Smoothed particle hydrodynamics", Annu. Rev.
// Astron. Astrophys. 30:543-574), the paper's eq. (24)-(26): a pair term added to the pressure
// term p_i/rho_i^2 + p_j/rho_j^2 of a symmetric momentum equation (standard SPH, eq. 22, and
// standard-corrected SPH, eq. 34):
//
//   Pi_ij = (-alpha c_ij mu_ij + beta mu_ij^2) / rho_ij   if v_ij . x_ij < 0, else 0      (24)
//   mu_ij = h v_ij . x_ij / (r_ij^2 + eta^2),   eta^2 = 0.01 h^2                           (25)
//   c_ij = (c_i + c_j) / 2,   rho_ij = (rho_i + rho_j) / 2                                 (26)
//
// Only approaching pairs are damped (v_ij . x_ij < 0), so the term is dissipative and, being
// symmetric in i and j, keeps the pair force antisymmetric and central: momentum is conserved.
// eta^2 keeps mu_ij finite for two particles at the same place.
//
// A part of the pair loop: a formulation holds MonaghanArtificialViscosity or NoViscosity as a
// template argument and adds pair() only `if constexpr (Viscosity::enabled)`, so a run with
// alpha = beta = 0 evaluates nothing of it.
#pragma once

#include <Eigen/Core>
#include <string>

#include <fmt/format.h>

#include "molsph/core/parameter_set.hpp"
#include "molsph/physics/tait_eos.hpp"

namespace molsph {

/// The constants of eq. (24)-(25), with the paper's "typical" values (sec. 5.1).
struct MonaghanViscosityParameters {
  double alpha = 0.01;
  double beta = 0.0;
  double eta2_factor = 0.01;  // eta^2 = 0.01 h^2 in mu_ij, eq. (25); not a run parameter

  /// alpha = beta = 0 removes the term from the pair loop.
  [[nodiscard]] bool enabled() const { return alpha != 0.0 || beta != 0.0; }

  /// Declares the keys alpha and beta with these values as defaults.
  void declare(ParameterSet& p) const {
    p.declare_real("alpha", alpha, 0.0, 10.0, "artificial viscosity alpha, eq. 24");
    p.declare_real("beta", beta, 0.0, 10.0, "artificial viscosity beta, eq. 24");
  }
  /// A scene's own defaults for a formulation that declared the keys (nothing otherwise).
  void set_defaults(ParameterSet& p) const {
    if (p.has("alpha")) p.set_default("alpha", fmt::format("{}", alpha));
    if (p.has("beta")) p.set_default("beta", fmt::format("{}", beta));
  }
  [[nodiscard]] static MonaghanViscosityParameters read(const ParameterSet& p) {
    MonaghanViscosityParameters v;
    v.alpha = p.real("alpha");
    v.beta = p.real("beta");
    return v;
  }
};

class MonaghanArtificialViscosity {
 public:
  static constexpr bool enabled = true;
  using Parameters = MonaghanViscosityParameters;

  MonaghanArtificialViscosity(const Parameters& p, double h, long particles)
      : alpha_(p.alpha), beta_(p.beta), h_(h), eta2_(p.eta2_factor * h * h), c_(particles) {}

  /// Per-particle pass, before the pair loop: the sound speed c_i for c_ij of eq. (26).
  void particle(long i, double rho, const TaitEos& eos) { c_[i] = eos.sound_speed(rho); }

  /// Pi_ij of eq. (24) for the pair, vr = v_ij . x_ij, r2 = |x_ij|^2 (0 for separating pairs).
  /// The operation order is the one the golden outputs were made with (tests/golden).
  [[nodiscard]] double pair(long i, long j, double vr, double r2, double rho_i, double rho_j) const {
    const double mu_ij = h_ * vr / (r2 + eta2_);
    const double pi_ij =
        (-alpha_ * 0.5 * (c_[i] + c_[j]) * mu_ij + beta_ * mu_ij * mu_ij) / (0.5 * (rho_i + rho_j));
    return vr < 0.0 ? pi_ij : 0.0;
  }

 private:
  double alpha_, beta_, h_, eta2_;
  Eigen::VectorXd c_;
};

/// The stand-in when alpha = beta = 0: nothing stored, nothing evaluated.
struct NoViscosity {
  static constexpr bool enabled = false;
  NoViscosity(const MonaghanViscosityParameters& /*p*/, double /*h*/, long /*particles*/) {}
  void particle(long /*i*/, double /*rho*/, const TaitEos& /*eos*/) {}
};

/// Calls f with a pointer tag (nullptr) of the part the parameters switch on.
template <class F>
auto with_viscosity(const MonaghanViscosityParameters& p, F&& f) {
  if (p.enabled()) return f(static_cast<MonaghanArtificialViscosity*>(nullptr));
  return f(static_cast<NoViscosity*>(nullptr));
}

}  // namespace molsph
