// Standard SPH, the paper's sec. 5.1 (eq. 22-29), after Monaghan (1992, 1994):
//
//   dv_i/dt   = - sum_j m_j (p_i/rho_i^2 + p_j/rho_j^2 + Pi_ij) grad_i W_ij          (22, 27)
//   drho_i/dt =   rho_i sum_j V_j (u_i - u_j) . grad_i W_ij,   V_j = m_j / rho_j      (23, 29)
//   dx_i/dt   =   u_i,   u_i = v*_i = v_i + eps sum_j m_j (v_j - v_i) / rho_ij W_ij   (28, 29)
//
// with grad_i W_ij = W'(r_ij) (x_i - x_j) / r_ij and Monaghan's viscosity (24)-(26)
//   Pi_ij = (-alpha c_ij mu_ij + beta mu_ij^2) / rho_ij  if v_ij . x_ij < 0, else 0,
//   mu_ij = h v_ij . x_ij / (r_ij^2 + 0.01 h^2).
// (`--set av_switch=smooth` replaces the "if" by a C^4 ramp of mu_ij, not in the paper; see
// physics/monaghan_artificial_viscosity.hpp.)
//
// Reading of the printed equations (see paper/equations.md): the printed eq. (22) has a plus
// sign in front of the sum; with grad_i W pointing from i towards j (W' < 0) only the minus sign
// makes pressure push particles apart, which a test proves. Eq. (28) prints v_ij = v_i - v_j,
// which would push a particle's velocity away from its neighbours' mean; XSPH (Monaghan 1989)
// smooths with v_j - v_i. Eq. (29) sums over i where j is meant (note 3). With eps = 0 the
// continuity equation uses v (eq. 23), with eps > 0 the smoothed velocity (eq. 29).
//
// The pair terms are pairwise antisymmetric and central, so linear and angular momentum are
// conserved to round-off; masses are constant, so mass is conserved exactly.
//
// Its pair terms are parts chosen at set-up (StandardSphEntry::make): the artificial viscosity
// (physics/monaghan_artificial_viscosity.hpp), XSPH (physics/xsph_monaghan1989.hpp) and density
// diffusion (density_diffusion_antuono2010.hpp, not in the paper; it adds D_i to eq. 23). A run
// that turns one off never evaluates it in the pair loop. This file declares the parameters it
// reads and its registry entry (registry.hpp lists it).
#pragma once

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "molsph/core/parameter_set.hpp"
#include "molsph/correction/fallback_blend.hpp"
#include "molsph/formulation/density_diffusion_antuono2010.hpp"
#include "molsph/formulation/formulation.hpp"
#include "molsph/kernel/registry.hpp"
#include "molsph/neighbour/neighbour_tiles.hpp"
#include "molsph/physics/monaghan_artificial_viscosity.hpp"
#include "molsph/physics/sph_model.hpp"
#include "molsph/physics/xsph_monaghan1989.hpp"
#include "molsph/physics/particle_shifting.hpp"
#include "molsph/wall/wall_artificial_viscosity.hpp"

namespace molsph {

/// The constants of standard SPH's terms, with the paper's defaults (sec. 5.1, note 4).
struct StandardSphParameters {
  MonaghanViscosityParameters viscosity;
  XsphParameters xsph;
  DensityDiffusionParameters diffusion;
  // Only for the density-diffusion term's own gradient correction; not a run parameter here.
  FallbackBlendParameters correction;
  // Off: the pair viscosity and XSPH act on the fluid-wall pairs already (read by make_system).
  WallViscosityParameters wall_viscosity;
  ParticleShiftingParameters shifting;

  /// Declares the keys standard SPH reads, these values as defaults (the order is help's).
  void declare(ParameterSet& p) const {
    viscosity.declare(p);
    xsph.declare(p);
    diffusion.declare(p);
    wall_viscosity.declare(p);
    shifting.declare(p);
  }
  [[nodiscard]] static StandardSphParameters read(const ParameterSet& p) {
    return {MonaghanViscosityParameters::read(p), XsphParameters::read(p), DensityDiffusionParameters::read(p), {},
            WallViscosityParameters::read(p),
            ParticleShiftingParameters::read(p)};
  }
};

/// Viscosity: MonaghanArtificialViscosity or NoViscosity; Transport: XsphMonaghan1989<Dim> or
/// NoXsph<Dim>; Diffusion: the density-diffusion term on or off.
template <int Dim, class Kernel, class Viscosity, class Transport, bool Diffusion = false>
class StandardSph final : public Formulation<Dim> {
 public:
  StandardSph(const SphModel<Dim>& model, const StandardSphParameters& p)
      : model_(model), kernel_(model.h), pr_(model.particles()), volume_(model.particles()), viscosity_(p.viscosity, model.h, model.particles(), model.eos),
        transport_(p.xsph, model.particles(), model.moving_particles()), diffusion_(p.diffusion, p.correction, model) {}

  [[nodiscard]] const char* name() const override { return "standard"; }

  void evaluate(const ConstStateView<Dim>& y, const NeighbourList& nl,
                StateView<Dim>& dydt) override {
    const long n = y.particles();
    const auto& m = model_.mass;

    // Per-particle quantities: p_i / rho_i^2, V_i (and the viscosity's sound speed).
#pragma omp parallel for schedule(static)
    for (long i = 0; i < n; ++i) {
      const double rho = y.rho[i];
      pr_[i] = model_.eos.pressure(rho) / (rho * rho);
      volume_[i] = m[i] / rho;  // V_j of eq. (23): once per particle, not once per pair
      viscosity_.particle(i, rho, model_.eos);
    }

    // The lane-major tiles of the lists, rebuilt only when the list changed (neighbour_tiles.hpp).
    tiles_.update(nl, n);
    // The transport velocity u = v* of eq. (28), needed for all j before the main pass.
    if constexpr (Transport::enabled) transport_.prepare(kernel_, m, y, tiles_);
    const auto u = transport_.velocity(y);
    if constexpr (Diffusion) diffusion_.prepare(model_, y, nl, tiles_);

    if (viscosity_.pair_constants().smooth)
      tiled_pass<true>(y, u, dydt);
    else
      tiled_pass<false>(y, u, dydt);
  }

 private:
  using Velocities = Eigen::Matrix<double, Dim, Eigen::Dynamic>;

  /// The pair sums of eq. (22), (23)/(29) and (28) with the particles of a block in SIMD lanes
  /// (neighbour/neighbour_tiles.hpp; issue 13 item 1). Each lane computes its particle's sums
  /// over its neighbours in the list's order, with the operations of the per-particle sums in
  /// the order of eq. (22), (23) (GCC contracts them into FMAs differently in vector code than
  /// in the scalar loop this replaced: the results agree to round-off, tests/golden), and the
  /// padding adds exact zeros; the kernel and the viscosity's
  /// switch are selects, not branches, so the lanes never diverge. With density diffusion the
  /// lanes also sum D_i's pair terms (density_diffusion_antuono2010.hpp, pair()), the wall
  /// particle's gradient replaced by the lane's own as a select.
  template <bool SmoothSwitch>
  void tiled_pass(const ConstStateView<Dim>& y, const Eigen::Ref<const Velocities>& u, StateView<Dim>& dydt) {
    constexpr int L = kPairLanes;
    const long n = y.particles();
    const double* const x_all = y.x.data();
    const double* const v_all = y.v.data();
    const double* const rho_all = y.rho.data();
    const double* const u_all = u.data();
    const double* const m_all = model_.mass.data();
    const double* const pr_all = pr_.data();
    const double* const volume_all = volume_.data();
    const double* const c_all = viscosity_.sound_speeds();
    const auto viscosity_constants = viscosity_.pair_constants();
    [[maybe_unused]] const double* const gradient_all = diffusion_gradients();
    [[maybe_unused]] const long moving = model_.moving_particles();
    [[maybe_unused]] const double eta2 = diffusion_eta2();
    tiles_.for_each(n, [&](const NeighbourTile<L>& t) {
      // Local copies: the vectoriser does not analyse loads through the closure's references.
      const double* __restrict const x = x_all;
      const double* __restrict const v = v_all;
      const double* __restrict const rho = rho_all;
      const double* __restrict const ut = u_all;
      const double* __restrict const m = m_all;
      const double* __restrict const pr = pr_all;
      const double* __restrict const volume = volume_all;
      [[maybe_unused]] const double* __restrict const c = c_all;
      [[maybe_unused]] const double* __restrict const g = gradient_all;
      [[maybe_unused]] const auto viscosity = viscosity_constants;
      // Lane-major registers: the loop over the lanes is the vector loop, one neighbour step a
      // pass (GCC vectorises only innermost loops here).
      double xi[Dim][L], vi[Dim][L], ui[Dim][L], acc[Dim][L], div[L], pri[L], rhoi[L];
      [[maybe_unused]] double ci[L];
      [[maybe_unused]] double gi[Dim][L], diffusion[L];  // <grad rho>^L_i; sum_j V_j psi_ij . grad_i W_ij
      load_lanes<Dim>(t, x, xi);
      if constexpr (Diffusion) load_lanes<Dim>(t, g, gi);
      load_lanes<Dim>(t, v, vi);
      load_lanes<Dim>(t, ut, ui);
#pragma omp simd
      for (int l = 0; l < L; ++l) {
        const long i = t.i[l];
#pragma GCC unroll 3
        for (int k = 0; k < Dim; ++k) acc[k][l] = 0.0;
        div[l] = 0.0;  // sum_j V_j (u_i - u_j) . grad_i W_ij
        pri[l] = pr[i];
        rhoi[l] = rho[i];
        if constexpr (Viscosity::enabled) ci[l] = c[i];
        if constexpr (Diffusion) diffusion[l] = 0.0;
      }
      for (int s = 0; s < t.width; ++s) {
        const ParticleIndex* const js = t.j + s * L;
#pragma omp simd
        for (int l = 0; l < L; ++l) {
          const long j = js[l];
          double dx[Dim];
#pragma GCC unroll 3
          for (int k = 0; k < Dim; ++k) dx[k] = xi[k][l] - x[Dim * j + k];
          double r2 = dx[0] * dx[0];
#pragma GCC unroll 3
          for (int k = 1; k < Dim; ++k) r2 += dx[k] * dx[k];
          const double gf = kernel_.gradient_factor(std::sqrt(r2));
          double grad[Dim];
#pragma GCC unroll 3
          for (int k = 0; k < Dim; ++k) grad[k] = gf * dx[k];
          double coeff = pri[l] + pr[j];
          if constexpr (Viscosity::enabled) {
            double vr = (vi[0][l] - v[Dim * j]) * dx[0];
#pragma GCC unroll 3
            for (int k = 1; k < Dim; ++k) vr += (vi[k][l] - v[Dim * j + k]) * dx[k];
            coeff += viscosity.template pair_with<SmoothSwitch>(ci[l], c[j], vr, r2, rhoi[l], rho[j]);
          }
          const double mc = m[j] * coeff;
#pragma GCC unroll 3
          for (int k = 0; k < Dim; ++k) acc[k][l] -= mc * grad[k];
          double ug = (ui[0][l] - ut[Dim * j]) * grad[0];
#pragma GCC unroll 3
          for (int k = 1; k < Dim; ++k) ug += (ui[k][l] - ut[Dim * j + k]) * grad[k];
          div[l] += volume[j] * ug;
          if constexpr (Diffusion) {
            // A wall particle j takes lane i's gradient (DensityDiffusionAntuono2010::pair() says why).
            const long jg = j < moving ? j : static_cast<long>(t.i[l]);
            double gil[Dim], gjl[Dim];
#pragma GCC unroll 3
            for (int k = 0; k < Dim; ++k) {
              gil[k] = gi[k][l];
              gjl[k] = g[Dim * jg + k];
            }
            diffusion[l] += antuono2010_lane_term<Dim>(dx, r2, grad, rhoi[l], rho[j], gil, gjl, volume[j], eta2);
          }
        }
      }
      for (int l = 0; l < t.lanes; ++l) {
        const long i = t.first + l;
        for (int k = 0; k < Dim; ++k) dydt.v(k, i) = acc[k][l];
        dydt.rho[i] = y.rho[i] * div[l];
        if constexpr (Diffusion) dydt.rho[i] += diffusion_.term().coefficient() * diffusion[l];
        dydt.x.col(i) = u.col(i);
      }
    });
  }

  /// The density diffusion's renormalised gradients (Dim x n, particle-major), or null without it.
  [[nodiscard]] const double* diffusion_gradients() const {
    if constexpr (Diffusion) return diffusion_.term().density_gradients().data();
    else return nullptr;
  }
  [[nodiscard]] double diffusion_eta2() const {
    if constexpr (Diffusion) return diffusion_.term().eta2();
    else return 0.0;
  }

  const SphModel<Dim>& model_;
  Kernel kernel_;
  Eigen::VectorXd pr_, volume_;
  Viscosity viscosity_;
  Transport transport_;
  std::conditional_t<Diffusion, DensityDiffusionWithCorrection<Dim, Kernel>, NoDensityDiffusion> diffusion_;
  TiledNeighbourList<kPairLanes> tiles_;  // of the last evaluation's list
};

/// Standard SPH's registry entry (registry.hpp): its name, parameters and the composition of
/// its parts from them.
struct StandardSphEntry {
  static constexpr const char* name = "standard";
  static constexpr const char* equations = "eq. 22-29";
  static constexpr const char* description =
      "symmetric pressure, Monaghan artificial viscosity, XSPH (Monaghan 1992)";

  static void declare_parameters(ParameterSet& p) { StandardSphParameters{}.declare(p); }

  template <int Dim>
  static std::unique_ptr<Formulation<Dim>> make(const std::string& kernel, const SphModel<Dim>& model,
                                                const ParameterSet& p) {
    const StandardSphParameters q = StandardSphParameters::read(p);
    return with_kernel<Dim>(kernel, [&](auto* k) {
      return with_viscosity(q.viscosity, [&](auto* v) {
        return with_xsph<Dim>(q.xsph, [&](auto* t) {
          return with_density_diffusion(q.diffusion, [&](auto diffusion) -> std::unique_ptr<Formulation<Dim>> {
            using K = std::remove_pointer_t<decltype(k)>;
            using V = std::remove_pointer_t<decltype(v)>;
            using T = std::remove_pointer_t<decltype(t)>;
            return std::make_unique<StandardSph<Dim, K, V, T, decltype(diffusion)::value>>(model, q);
          });
        });
      });
    });
  }
};

}  // namespace molsph
