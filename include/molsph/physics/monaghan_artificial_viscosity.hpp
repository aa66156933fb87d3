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
// The switch (not in the paper; issue 13 item 3). Eq. (24)'s "if v_ij . x_ij < 0" makes Pi_ij a
// continuous function of mu_ij with a jump of its derivative at mu_ij = 0 (-alpha c_ij / rho_ij),
// so every right-hand side with this term has a kink where a pair's approach rate crosses zero
// and Runge-Kutta methods of order >= 3 fall towards order 2 (paper/convergence.md).
// `--set av_switch=smooth` multiplies the unswitched Pi_ij by a C^4 weight of mu_ij instead:
//
//   Pi_ij = (-alpha c_ij mu_ij + beta mu_ij^2) / rho_ij * S(z),   z = -mu_ij / w,
//   S(z) = 0 (z <= 0),  126 z^5 - 420 z^6 + 540 z^7 - 315 z^8 + 70 z^9 (0 < z < 1),  1 (z >= 1)
//
// (the degree-9 smoothstep), whose first four derivatives vanish at both ends: Pi_ij is C^4 in
// mu_ij. `--set av_switch=smooth-c2` takes the quintic smoothstep 10 z^3 - 15 z^4 + 6 z^5 instead,
// C^2: the first smooth switch (called `smooth` until 2026-12-18), with which RK4 and
// Dormand-Prince reach their orders on the drop but the order-6 Verner method only 4.2-4.9,
// because a step across the jump of the ramp's third derivative makes a local error O(dt^4);
// with the C^4 ramp Verner measures 5.6-6.5 (paper/convergence.md). Separating pairs
// (mu_ij >= 0) get no viscosity, as with the sharp switch, and
// pairs approaching faster than w get eq. (24) unchanged. The width is w = av_switch_width * c0,
// a fraction of the reference sound speed c0 = sqrt(gamma B / rho0) (a constant over the run, so
// S depends on mu_ij alone); its default and why are at MonaghanViscosityParameters. `sharp`
// (the default) is eq. (24) as printed, evaluated exactly as before (the golden outputs).
//
// A part of the pair loop: a formulation holds MonaghanArtificialViscosity or NoViscosity as a
// template argument and adds pair() only `if constexpr (Viscosity::enabled)`, so a run with
// alpha = beta = 0 evaluates nothing of it.
#pragma once

#include <Eigen/Core>
#include <array>
#include <string>

#include <fmt/format.h>

#include "molsph/core/parameter_set.hpp"
#include "molsph/physics/tait_eos.hpp"

namespace molsph {

/// The coefficients a_0..a_6 of a smoothstep S(z) = z^3 (a_0 + a_1 z + ... + a_6 z^6).
using SmoothstepCoefficients = std::array<double, 7>;
/// The quintic smoothstep 10 z^3 - 15 z^4 + 6 z^5: its first two derivatives zero at both ends (C^2).
inline constexpr SmoothstepCoefficients kQuinticSmoothstep = {10.0, -15.0, 6.0, 0.0, 0.0, 0.0, 0.0};
/// The degree-9 smoothstep 126 z^5 - 420 z^6 + 540 z^7 - 315 z^8 + 70 z^9: its first four
/// derivatives zero at both ends (C^4).
inline constexpr SmoothstepCoefficients kNonicSmoothstep = {0.0, 0.0, 126.0, -420.0, 540.0, -315.0, 70.0};

/// The smoothstep S(z) with coefficients a, clamped: 0 for z <= 0, 1 for z >= 1, Horner form
/// between. With the quintic's zeros a_3..a_6 the inner terms are exact zeros (a + z 0 = a), so
/// the quintic's value is 10 + z (-15 + 6 z) times z^3, bit for bit as before the C^4 ramp came.
[[nodiscard]] inline double av_switch_smoothstep(double z, const SmoothstepCoefficients& a) {
  if (z <= 0.0) return 0.0;
  if (z >= 1.0) return 1.0;
  return z * z * z * (a[0] + z * (a[1] + z * (a[2] + z * (a[3] + z * (a[4] + z * (a[5] + z * a[6]))))));
}

/// The weight of the smooth switch as a function of mu_ij (eq. 25) and the width w > 0:
/// 0 for mu >= 0 (separating pairs), 1 for mu <= -w, C^4 (nonic, `smooth`) or C^2 (quintic,
/// `smooth-c2`) in mu.
[[nodiscard]] inline double av_switch_weight(double mu, double width, const SmoothstepCoefficients& a) {
  return av_switch_smoothstep(-mu / width, a);
}

/// The constants of eq. (24)-(25), with the paper's "typical" values (sec. 5.1), and the switch.
struct MonaghanViscosityParameters {
  enum class Switch { sharp, smooth, smooth_c2 };

  double alpha = 0.01;
  double beta = 0.0;
  double eta2_factor = 0.01;  // eta^2 = 0.01 h^2 in mu_ij, eq. (25); not a run parameter
  Switch av_switch = Switch::sharp;  // sharp: eq. (24) as printed
  // w / c0 of the smooth switch. 1e-3: 1.4 m/s on the drop (c0 = 1414 m/s), 0.063 m/s on the
  // dam break (c0 = 62.6 m/s). Measured on the drop with the C^2 ramp (paper/convergence.md,
  // 2026-12-17; 1308 particles; the C^4 ramp keeps the width, measured 2026-12-18): at 1e-3
  // Dormand-Prince measures order 5.0 from dt = 1e-5 s on, at 1e-4 only 3.2-3.6
  // over dt = 1e-5 to 2.5e-6 s (a step then does not resolve the ramp: the pairs' mu_ij change by
  // about 2 h A^2 dt ~ 0.01 m/s a step in the mean flow, more in its acoustic noise); the largest
  // error of a over the paper's run moves from 0.8153 % (sharp) to 0.8150 % at 1e-3, 0.8111 % at
  // 3e-3 and 0.779 % at 1e-2, so 1e-3 leaves the viscosity's effect on the drop unchanged to 0.04 %
  // while |mu_ij| ranges over h A = 6.4 m/s (4.5e-3 c0).
  double av_switch_width = 1.0e-3;

  [[nodiscard]] static const char* switch_name(Switch s) {
    return s == Switch::smooth ? "smooth" : s == Switch::smooth_c2 ? "smooth-c2" : "sharp";
  }

  /// alpha = beta = 0 removes the term from the pair loop.
  [[nodiscard]] bool enabled() const { return alpha != 0.0 || beta != 0.0; }

  /// Declares the keys alpha, beta, av_switch and av_switch_width with these values as defaults.
  void declare(ParameterSet& p) const {
    p.declare_real("alpha", alpha, 0.0, 10.0, "artificial viscosity alpha, eq. 24");
    p.declare_real("beta", beta, 0.0, 10.0, "artificial viscosity beta, eq. 24");
    p.declare_choice("av_switch", switch_name(av_switch), {"sharp", "smooth", "smooth-c2"},
                     "artificial viscosity switch: sharp (eq. 24, only for v_ij . x_ij < 0), smooth "
                     "(Pi_ij times a C^4 ramp of mu_ij from 0 at mu_ij = 0 to 1 at mu_ij = -w; not in the paper) "
                     "or smooth-c2 (the same with the C^2 quintic ramp, the smooth switch before 2026-12-18)");
    p.declare_real("av_switch_width", av_switch_width, 0.0, 1.0,
                   "width w of the smooth switch's ramp as a fraction of the sound speed c0 (w = "
                   "av_switch_width * c0); used only with av_switch=smooth or smooth-c2",
                   ParameterSet::Bounds::open_min);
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
    const std::string name = p.choice("av_switch");  // one of switch_name's (declare_choice checked)
    for (const Switch s : {Switch::sharp, Switch::smooth, Switch::smooth_c2})
      if (name == switch_name(s)) v.av_switch = s;
    v.av_switch_width = p.real("av_switch_width");
    return v;
  }
};

class MonaghanArtificialViscosity {
 public:
  static constexpr bool enabled = true;
  using Parameters = MonaghanViscosityParameters;

  /// eos gives c0 for the smooth switch's width.
  MonaghanArtificialViscosity(const Parameters& p, double h, long particles, const TaitEos& eos)
      : constants_{p.alpha, p.beta, h, p.eta2_factor * h * h, p.av_switch != Parameters::Switch::sharp,
                   p.av_switch_width * eos.c0(),
                   p.av_switch == Parameters::Switch::smooth_c2 ? kQuinticSmoothstep : kNonicSmoothstep},
        c_(particles) {}

  /// Per-particle pass, before the pair loop: the sound speed c_i for c_ij of eq. (26).
  void particle(long i, double rho, const TaitEos& eos) { c_[i] = eos.sound_speed(rho); }

  /// Pi_ij of eq. (24) for the pair, vr = v_ij . x_ij, r2 = |x_ij|^2 (0 for separating pairs).
  /// The operation order is the one the golden outputs were made with (tests/golden); the sharp
  /// switch is that code unchanged, the smooth one a branch on a constant of the run.
  [[nodiscard]] double pair(long i, long j, double vr, double r2, double rho_i, double rho_j) const {
    return constants_.pair(c_[i], c_[j], vr, r2, rho_i, rho_j);
  }

  /// The constants of Pi_ij by value: what the vectorised pair loops copy into the loop (their
  /// sound speeds they gather through sound_speeds()).
  struct PairConstants {
    double alpha, beta, h, eta2;
    bool smooth;
    double width;  // w = av_switch_width * c0, m/s
    SmoothstepCoefficients ramp;  // the smooth switch's S (nonic, or quintic for smooth-c2)

    /// Pi_ij from the sound speeds c_i, c_j (eq. 24-26) with the switch a compile-time choice:
    /// the vector loops take it out of the loop (GCC 12 does not vectorise a select on a
    /// loop-invariant bool).
    template <bool Smooth>
    [[nodiscard]] double pair_with(double c_i, double c_j, double vr, double r2, double rho_i, double rho_j) const {
      const double mu_ij = h * vr / (r2 + eta2);
      const double pi_ij = (-alpha * 0.5 * (c_i + c_j) * mu_ij + beta * mu_ij * mu_ij) / (0.5 * (rho_i + rho_j));
      if constexpr (Smooth) return pi_ij * av_switch_weight(mu_ij, width, ramp);
      else return vr < 0.0 ? pi_ij : 0.0;
    }
    [[nodiscard]] double pair(double c_i, double c_j, double vr, double r2, double rho_i, double rho_j) const {
      return smooth ? pair_with<true>(c_i, c_j, vr, r2, rho_i, rho_j) : pair_with<false>(c_i, c_j, vr, r2, rho_i, rho_j);
    }
  };
  [[nodiscard]] const PairConstants& pair_constants() const { return constants_; }
  /// c_i of the last particle() pass.
  [[nodiscard]] const double* sound_speeds() const { return c_.data(); }

 private:
  PairConstants constants_;
  Eigen::VectorXd c_;
};

/// The stand-in when alpha = beta = 0: nothing stored, nothing evaluated.
struct NoViscosity {
  static constexpr bool enabled = false;
  NoViscosity(const MonaghanViscosityParameters& /*p*/, double /*h*/, long /*particles*/, const TaitEos& /*eos*/) {}
  void particle(long /*i*/, double /*rho*/, const TaitEos& /*eos*/) {}
  struct PairConstants {
    bool smooth = false;
  };
  [[nodiscard]] PairConstants pair_constants() const { return {}; }
  [[nodiscard]] const double* sound_speeds() const { return nullptr; }
};

/// Calls f with a pointer tag (nullptr) of the part the parameters switch on.
template <class F>
auto with_viscosity(const MonaghanViscosityParameters& p, F&& f) {
  if (p.enabled()) return f(static_cast<MonaghanArtificialViscosity*>(nullptr));
  return f(static_cast<NoViscosity*>(nullptr));
}

}  // namespace molsph
