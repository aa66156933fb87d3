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
        gradient_(static_cast<std::size_t>(model.particles())),
        packed_(static_cast<std::size_t>(kPacked * model.particles())), diffusion_(p.diffusion, model) {}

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

    // Each particle's A_i / S_i and A_i grad S_i / S_i^2, packed for the pair pass's gathers.
#pragma omp parallel for schedule(static)
    for (long i = 0; i < n; ++i) {
      const CorrectedGradient<Dim>& g = gradient_[static_cast<std::size_t>(i)];
      double* const out = packed_.data() + kPacked * i;
      for (int a = 0; a < Dim; ++a) {
        for (int c = 0; c < Dim; ++c) out[Dim * a + c] = g.scaled_correction(a, c);
        out[Dim * Dim + a] = g.shepard_term[a];
      }
    }

    if (viscosity_.pair_constants().smooth)
      tiled_pass<true>(y, nl, dydt);
    else
      tiled_pass<false>(y, nl, dydt);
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
  // A_i / S_i (row-major) then A_i grad S_i / S_i^2, per particle: G_ij = (A_i / S_i) grad_w - W_ij (A_i grad S_i / S_i^2).
  static constexpr int kPacked = Dim * Dim + Dim;

  /// The pair sums of eq. (34), (35) (+ D_i) with the particles of a block in SIMD lanes
  /// (neighbour/neighbour_tiles.hpp; issue 13 item 1), as standard SPH's tiled pass: each lane
  /// sums its particle's pair terms over its list in the list's order, the terms of the
  /// per-particle loop this replaced in the same order (GCC contracts them into FMAs differently
  /// in vector code: the results agree to round-off, paper/performance.md). A padding step
  /// (the lane's particle again) is masked through W_ij, so that G_ij = G_ji = 0 there and every
  /// term is an exact zero; the list's own self pair counts as before.
  template <bool SmoothSwitch>
  void tiled_pass(const ConstStateView<Dim>& y, const NeighbourList& list, StateView<Dim>& dydt) {
    constexpr int L = kPairLanes;
    constexpr int P = kPacked;
    const double* const x_all = y.x.data();
    const double* const v_all = y.v.data();
    const double* const rho_all = y.rho.data();
    const double* const m_all = model_.mass.data();
    const double* const pr_all = pr_.data();
    const double* const volume_all = volume_.data();
    const double* const packed_all = packed_.data();
    [[maybe_unused]] const double* const c_all = viscosity_.sound_speeds();
    [[maybe_unused]] const auto viscosity_constants = viscosity_.pair_constants();
    [[maybe_unused]] const double* const gradient_all = diffusion_gradients();
    [[maybe_unused]] const long moving = model_.moving_particles();
    [[maybe_unused]] const double eta2 = diffusion_eta2();
    const Kernel kernel_all = kernel_;
    tiles_.for_each(y.particles(), [&](const NeighbourTile<L>& t) {
      // Local copies: the vectoriser does not analyse loads through the closure's references.
      const double* __restrict const x = x_all;
      const double* __restrict const v = v_all;
      const double* __restrict const rho = rho_all;
      const double* __restrict const m = m_all;
      const double* __restrict const pr = pr_all;
      const double* __restrict const volume = volume_all;
      const double* __restrict const packed = packed_all;
      [[maybe_unused]] const double* __restrict const c = c_all;
      [[maybe_unused]] const double* __restrict const g = gradient_all;
      [[maybe_unused]] const auto viscosity = viscosity_constants;
      const Kernel kernel = kernel_all;
      double xi[Dim][L], vi[Dim][L], ai[P][L], acc[Dim][L], div[L], pri[L], rhoi[L], count[L];
      [[maybe_unused]] double ci[L], gi[Dim][L], diffusion[L];
      load_lanes<Dim>(t, x, xi);
      load_lanes<Dim>(t, v, vi);
      if constexpr (Diffusion) load_lanes<Dim>(t, g, gi);
      for (int l = 0; l < L; ++l) {
        const long i = t.i[l];
        for (int k = 0; k < P; ++k) ai[k][l] = packed[P * i + k];
        for (int k = 0; k < Dim; ++k) acc[k][l] = 0.0;
        div[l] = 0.0;  // sum_j V_j (v_j - v_i) . G_ij
        pri[l] = pr[i];
        rhoi[l] = rho[i];
        count[l] = static_cast<double>(list.end(i) - list.begin(i));
        if constexpr (Viscosity::enabled) ci[l] = c[i];
        if constexpr (Diffusion) diffusion[l] = 0.0;
      }
      for (int s = 0; s < t.width; ++s) {
        const ParticleIndex* const js = t.j + s * L;
        const double step = static_cast<double>(s);
#pragma omp simd
        for (int l = 0; l < L; ++l) {
          const long j = js[l];
          double dx[Dim];
#pragma GCC unroll 3
          for (int k = 0; k < Dim; ++k) dx[k] = xi[k][l] - x[Dim * j + k];
          double r2 = dx[0] * dx[0];
#pragma GCC unroll 3
          for (int k = 1; k < Dim; ++k) r2 += dx[k] * dx[k];
          const double r = std::sqrt(r2);
          const double w = (step < count[l] ? 1.0 : 0.0) * kernel.value(r);
          const double gf = kernel.gradient_factor(r);
          double grad_w[Dim];  // grad_{x_i} W(x_i - x_j)
#pragma GCC unroll 3
          for (int k = 0; k < Dim; ++k) grad_w[k] = gf * dx[k];
          double gij[Dim];
#pragma GCC unroll 3
          for (int a = 0; a < Dim; ++a) {
            double q = ai[Dim * a][l] * grad_w[0];
#pragma GCC unroll 3
            for (int b = 1; b < Dim; ++b) q += ai[Dim * a + b][l] * grad_w[b];
            gij[a] = q - w * ai[Dim * Dim + a][l];
          }
          double dv[Dim];
#pragma GCC unroll 3
          for (int k = 0; k < Dim; ++k) dv[k] = v[Dim * j + k] - vi[k][l];
          double coeff = pri[l] + pr[j];
          if constexpr (Viscosity::enabled) {  // v_ij . x_ij = -dv . dx in eq. (24)-(26)
            double dvdx = dv[0] * dx[0];
#pragma GCC unroll 3
            for (int k = 1; k < Dim; ++k) dvdx += dv[k] * dx[k];
            coeff += viscosity.template pair_with<SmoothSwitch>(ci[l], c[j], -dvdx, r2, rhoi[l], rho[j]);
          }
          if constexpr (PairGradient == CorrectedPairGradient::collocation) {
            const double mc = m[j] * coeff;
#pragma GCC unroll 3
            for (int a = 0; a < Dim; ++a) acc[a][l] -= mc * gij[a];
          } else {
            // G_ji, the gradient at x_j of i's kernel: grad_{x_j} W(x_j - x_i) = -grad_w.
            double gji[Dim];
#pragma GCC unroll 3
            for (int a = 0; a < Dim; ++a) {
              double q = packed[P * j + Dim * a] * -grad_w[0];
#pragma GCC unroll 3
              for (int b = 1; b < Dim; ++b) q += packed[P * j + Dim * a + b] * -grad_w[b];
              gji[a] = q - w * packed[P * j + Dim * Dim + a];
            }
            if constexpr (PairGradient == CorrectedPairGradient::antisymmetric) {
              const double mc = 0.5 * m[j] * coeff;
#pragma GCC unroll 3
              for (int a = 0; a < Dim; ++a) acc[a][l] -= mc * (gij[a] - gji[a]);
            } else {
              const double mc = m[j] * coeff;
#pragma GCC unroll 3
              for (int a = 0; a < Dim; ++a) acc[a][l] += mc * gji[a];
            }
          }
          double dvg = dv[0] * gij[0];
#pragma GCC unroll 3
          for (int k = 1; k < Dim; ++k) dvg += dv[k] * gij[k];
          div[l] += volume[j] * dvg;
          if constexpr (Diffusion) {
            // A wall particle j takes lane i's gradient (DensityDiffusionAntuono2010::pair() says why).
            const long jg = j < moving ? j : static_cast<long>(t.i[l]);
            double gil[Dim], gjl[Dim];
#pragma GCC unroll 3
            for (int k = 0; k < Dim; ++k) {
              gil[k] = gi[k][l];
              gjl[k] = g[Dim * jg + k];
            }
            diffusion[l] += antuono2010_lane_term<Dim>(dx, r2, grad_w, rhoi[l], rho[j], gil, gjl, volume[j], eta2);
          }
        }
      }
      for (int l = 0; l < t.lanes; ++l) {
        const long i = t.first + l;
        for (int k = 0; k < Dim; ++k) dydt.v(k, i) = acc[k][l];
        dydt.rho[i] = -y.rho[i] * div[l];
        if constexpr (Diffusion) dydt.rho[i] += diffusion_.coefficient() * diffusion[l];
        dydt.x.col(i) = y.v.col(i);
      }
    });
  }

  /// The density diffusion's renormalised gradients (Dim x n, particle-major), or null without it.
  [[nodiscard]] const double* diffusion_gradients() const {
    if constexpr (Diffusion) return diffusion_.density_gradients().data();
    else return nullptr;
  }
  [[nodiscard]] double diffusion_eta2() const {
    if constexpr (Diffusion) return diffusion_.eta2();
    else return 0.0;
  }

  const SphModel<Dim>& model_;
  Kernel kernel_;
  GradientCorrection<Dim, Kernel> correction_;
  Eigen::VectorXd volume_, pr_;
  Eigen::VectorXd step_volume_;  // V_j at the time-step rule's state (signal_amplification)
  Viscosity viscosity_;
  std::vector<CorrectedGradient<Dim>> gradient_;
  std::vector<double> packed_;  // kPacked a particle: A_i / S_i and A_i grad S_i / S_i^2 of gradient_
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
