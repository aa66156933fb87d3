// Standard-corrected SPH, the paper's sec. 5.3 (eq. 34-35): the symmetric pressure form and the
// artificial viscosity of standard SPH (eq. 22, 24-26), with the kernel gradient replaced by
// the mixed kernel-gradient correction of Bonet and Lok (1999) (correction/, eq. 17-21):
//
//   dv_i/dt   = - sum_j m_j (p_i/rho_i^2 + p_j/rho_j^2 + Pi_ij) X_ij                   (34)
//   drho_i/dt = - rho_i sum_j V_j (v_j - v_i) . G_ij,   V_j = m_j / rho_j               (35)
//   dx_i/dt   =   v_i                                                                  (35)
//
// with G_ij = grad* K0*(x_i, x_j), the corrected gradient at x_i of the kernel of particle j
// (exact for linear fields: sum_j V_j u_j G_ij = grad u(x_i)), Pi_ij of eq. (24)-(26), and the
// pair gradient X_ij chosen by `pair_gradient`:
//   antisymmetric (default)  X_ij = (G_ij - G_ji) / 2
//   collocation              X_ij = G_ij
//   transpose                X_ij = -G_ji
// All three reduce to standard SPH's grad_i W_ij when the correction is the identity.
//
// Reading of the printed equations (paper/equations.md, "Corrected and standard-corrected SPH"):
// - Eq. (34) prints grad_1* K0*(r_j, x_i) with a plus sign, and sums over i where j is meant
//   (note 3). Read with the first argument as the point where the gradient is taken (as in
//   eq. 33), it is G_ji: that is `transpose`, with the sign that makes pressure repel (derived
//   from eq. 1). Read as standard SPH's grad_i W_ij with the corrected gradient, it is G_ij:
//   `collocation`. Neither runs the drop to the paper's end time. Collocation is first-order
//   consistent, but sum_j V_j G_ij = 0 makes a uniform pressure exert no force, also at the
//   free surface, so the drop's pressure drifts up unresisted (measured: blow-up at
//   t = 0.0041 s, 1308 particles, every integrator). Transpose carries the zeroth-order error
//   p_i sum_j m_j G_ji / rho_i^2 in the interior and blew up at t = 0.0034 s under the old
//   step rule (CFL 0.3 without the correction's amplification); at the current rule it reaches t_end.
// - The default antisymmetrises the two readings (not in the paper): the pair forces are then
//   equal and opposite, so linear momentum is conserved exactly; they are not central, so
//   angular momentum is not. A uniform
//   pressure pushes on the free surface (sum_j V_j X_ij = -sum_j V_j G_ji / 2 != 0 there), and
//   the drop runs to t_end. The tests measure all of this.
// - Eq. (35) prints +rho sum_j V_j v_j . grad*, the sign of the paper's grad* operator being
//   the negative of the gradient (its eq. 18 uses (x - r)^T); here drho/dt = -rho div v with
//   the difference form, equal to the printed sum because sum_j V_j G_ij = 0.
// - No XSPH: eq. (35) moves the particles with v.
//
// The viscosity is standard SPH's part (physics/monaghan_artificial_viscosity.hpp; alpha = beta
// = 0 removes it from the pair loop), and density diffusion a compile-time switch
// (density_diffusion_antuono2010.hpp, not in the paper: D_i added to eq. 35, the renormalised
// density gradient from the corrected gradients computed anyway). This file declares the
// parameters it reads and its registry entry (registry.hpp lists it).
#pragma once

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "molsph/core/parameter_set.hpp"
#include "molsph/correction/fallback_blend.hpp"
#include "molsph/formulation/corrected_sph.hpp"
#include "molsph/formulation/density_diffusion_antuono2010.hpp"
#include "molsph/formulation/formulation.hpp"
#include "molsph/kernel/registry.hpp"
#include "molsph/physics/monaghan_artificial_viscosity.hpp"
#include "molsph/physics/sph_model.hpp"
#include "molsph/physics/particle_shifting.hpp"
#include "molsph/wall/wall_artificial_viscosity.hpp"

namespace molsph {

/// The kernel gradient in the pair term (34): (G_ij - G_ji)/2, G_ij or -G_ji.
enum class CorrectedPairGradient { antisymmetric, collocation, transpose };

/// The constants of standard-corrected SPH's terms.
struct StandardCorrectedSphParameters {
  MonaghanViscosityParameters viscosity;
  CorrectedPairGradient pair_gradient = CorrectedPairGradient::antisymmetric;
  // On by default (not in the paper): without it the corrected formulations do not survive the
  // dam break (issue 11; paper/dam_break.md), and on the drop it keeps or improves the error.
  DensityDiffusionParameters diffusion{.on = true};
  FallbackBlendParameters correction;
  // With dummy walls (read by make_system; wall/wall_artificial_viscosity.hpp), beside alpha on
  // every pair: without it a particle is pressed through the far wall at the dam break's impact.
  WallViscosityParameters wall_viscosity{.alpha = 1.0};
  ParticleShiftingParameters shifting;

  /// Declares the keys standard-corrected SPH reads, these values as defaults (no XSPH, eq. 35).
  void declare(ParameterSet& p) const {
    viscosity.declare(p);
    p.declare_choice("pair_gradient", pair_gradient_name(pair_gradient), {"antisymmetric", "collocation", "transpose"},
                     "kernel gradient of eq. 34: (G_ij - G_ji)/2, G_ij or -G_ji (G_ij: corrected, at x_i, of j's kernel)");
    diffusion.declare(p);
    correction.declare(p);
    wall_viscosity.declare(p);
    shifting.declare(p);
  }
  [[nodiscard]] static StandardCorrectedSphParameters read(const ParameterSet& p) {
    const std::string& g = p.choice("pair_gradient");
    return {MonaghanViscosityParameters::read(p),
            g == "antisymmetric" ? CorrectedPairGradient::antisymmetric
            : g == "collocation" ? CorrectedPairGradient::collocation
                                 : CorrectedPairGradient::transpose,
            DensityDiffusionParameters::read(p), FallbackBlendParameters::read(p), WallViscosityParameters::read(p),
            ParticleShiftingParameters::read(p)};
  }
  [[nodiscard]] static const char* pair_gradient_name(CorrectedPairGradient g) {
    return g == CorrectedPairGradient::antisymmetric ? "antisymmetric"
           : g == CorrectedPairGradient::collocation ? "collocation"
                                                     : "transpose";
  }
};

/// Viscosity: MonaghanArtificialViscosity or NoViscosity; Diffusion: the density-diffusion term
/// on or off.
template <int Dim, class Kernel, CorrectedPairGradient PairGradient, class Viscosity, bool Diffusion = false>
class StandardCorrectedSph final : public Formulation<Dim> {
 public:
  using Vector = Eigen::Matrix<double, Dim, 1>;

  StandardCorrectedSph(const SphModel<Dim>& model, const StandardCorrectedSphParameters& p)
      : model_(model), kernel_(model.h), correction_(kernel_, p.correction.blend()),
        volume_(model.particles()), pr_(model.particles()), step_volume_(model.particles()), viscosity_(p.viscosity, model.h, model.particles(), model.eos),
        gradient_(static_cast<std::size_t>(model.particles())), diffusion_(p.diffusion, model) {}

  [[nodiscard]] const char* name() const override { return "standard-corrected"; }

  void evaluate(const ConstStateView<Dim>& y, const NeighbourList& nl, StateView<Dim>& dydt) override {
    const long n = y.particles();
    const auto& m = model_.mass;

    // Per-particle quantities: V_i, p_i / rho_i^2 (and the viscosity's sound speed).
#pragma omp parallel for schedule(static)
    for (long i = 0; i < n; ++i) {
      const double rho = y.rho[i];
      volume_[i] = m[i] / rho;
      pr_[i] = model_.eos.pressure(rho) / (rho * rho);
      viscosity_.particle(i, rho, model_.eos);
    }

    tiles_.update(nl, n);
    counters_ =
        compute_corrected_gradients(correction_, y, nl, tiles_, volume_, gradient_, model_.moving_particles(), diffusion_);

#pragma omp parallel for schedule(static)
    for (long i = 0; i < n; ++i) {
      const CorrectedGradient<Dim>& gi = gradient_[static_cast<std::size_t>(i)];
      Vector acc = Vector::Zero();
      double div = 0.0;  // sum_j V_j (v_j - v_i) . G_ij
      [[maybe_unused]] double diffusion = 0.0;  // sum_j V_j psi_ij . grad_i W_ij
      const auto xi = y.x.col(i);
      const auto vi = y.v.col(i);
      for (long s = nl.begin(i); s < nl.end(i); ++s) {
        const long j = nl.indices[static_cast<std::size_t>(s)];
        const Vector dx = xi - y.x.col(j);
        const double r2 = dx.squaredNorm();
        const double r = std::sqrt(r2);
        const double w = kernel_.value(r);
        const Vector grad_w = kernel_.gradient_factor(r) * dx;  // grad_{x_i} W(x_i - x_j)
        const Vector gij = gi(w, grad_w);
        const Vector dv = y.v.col(j) - vi;
        double coeff = pr_[i] + pr_[j];
        if constexpr (Viscosity::enabled)  // v_ij . x_ij = -dv . dx in eq. (24)-(26)
          coeff += viscosity_.pair(i, j, -dv.dot(dx), r2, y.rho[i], y.rho[j]);
        if constexpr (PairGradient == CorrectedPairGradient::collocation) {
          acc -= (m[j] * coeff) * gij;
        } else {
          // G_ji, the gradient at x_j of i's kernel: grad_{x_j} W(x_j - x_i) = -grad_w.
          const CorrectedGradient<Dim>& gj = gradient_[static_cast<std::size_t>(j)];
          const Vector gji = gj(w, -grad_w);
          if constexpr (PairGradient == CorrectedPairGradient::antisymmetric) acc -= (0.5 * m[j] * coeff) * (gij - gji);
          else acc += (m[j] * coeff) * gji;
        }
        div += volume_[j] * dv.dot(gij);
        if constexpr (Diffusion) diffusion += diffusion_.pair(y, i, j, dx, r2, grad_w, volume_[j]);
      }
      dydt.v.col(i) = acc;
      dydt.rho[i] = -y.rho[i] * div;
      if constexpr (Diffusion) dydt.rho[i] += diffusion_.coefficient() * diffusion;
      dydt.x.col(i) = vi;
    }
  }

  [[nodiscard]] std::vector<std::string> counter_names() const override { return correction_counter_names(); }
  [[nodiscard]] std::vector<double> counters() const override { return counters_.values(); }
  [[nodiscard]] std::vector<double> counters_of_range(long begin, long end) const override {
    return count_corrections(gradient_, begin, std::min(end, model_.moving_particles())).values();
  }
  [[nodiscard]] std::vector<CounterReduction> counter_reductions() const override {
    return CorrectionCounters::reductions();
  }
  [[nodiscard]] bool amplifies_signals() const override { return true; }

  bool signal_amplification(const ConstStateView<Dim>& y, const NeighbourList& nl,
                            std::span<double> amplification) override {
    correction_amplification(correction_, y, nl, tiles_, model_.mass, step_volume_, amplification,
                             model_.moving_particles());
    return true;
  }

  /// The corrected gradient data of every particle from the last evaluation.
  [[nodiscard]] const std::vector<CorrectedGradient<Dim>>& corrected_gradients() const { return gradient_; }

 private:
  const SphModel<Dim>& model_;
  Kernel kernel_;
  GradientCorrection<Dim, Kernel> correction_;
  Eigen::VectorXd volume_, pr_;
  Eigen::VectorXd step_volume_;  // V_j at the time-step rule's state (signal_amplification)
  Viscosity viscosity_;
  std::vector<CorrectedGradient<Dim>> gradient_;
  CorrectionCounters counters_;
  DensityDiffusionTerm<Dim, Diffusion> diffusion_;
  TiledNeighbourList<kPairLanes> tiles_;  // of the last list swept (an evaluation's or the step rule's)
};

/// Standard-corrected SPH's registry entry (registry.hpp).
struct StandardCorrectedSphEntry {
  static constexpr const char* name = "standard-corrected";
  static constexpr const char* equations = "eq. 34-35";
  static constexpr const char* description =
      "symmetric pressure and artificial viscosity with the corrected kernel gradient";

  static void declare_parameters(ParameterSet& p) { StandardCorrectedSphParameters{}.declare(p); }

  template <int Dim>
  static std::unique_ptr<Formulation<Dim>> make(const std::string& kernel, const SphModel<Dim>& model,
                                                const ParameterSet& p) {
    const StandardCorrectedSphParameters q = StandardCorrectedSphParameters::read(p);
    return with_kernel<Dim>(kernel, [&](auto* k) {
      return with_viscosity(q.viscosity, [&](auto* v) {
        return with_density_diffusion(q.diffusion, [&](auto diffusion) -> std::unique_ptr<Formulation<Dim>> {
          using K = std::remove_pointer_t<decltype(k)>;
          using V = std::remove_pointer_t<decltype(v)>;
          constexpr bool D = decltype(diffusion)::value;
          using G = CorrectedPairGradient;
          switch (q.pair_gradient) {
            case G::antisymmetric: return std::make_unique<StandardCorrectedSph<Dim, K, G::antisymmetric, V, D>>(model, q);
            case G::collocation: return std::make_unique<StandardCorrectedSph<Dim, K, G::collocation, V, D>>(model, q);
            case G::transpose: break;
          }
          return std::make_unique<StandardCorrectedSph<Dim, K, G::transpose, V, D>>(model, q);
        });
      });
    });
  }
};

}  // namespace molsph
