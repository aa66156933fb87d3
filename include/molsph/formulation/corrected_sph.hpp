// Corrected SPH, the paper's sec. 5.2 (eq. 30-33): the continuum equations (1)-(2) discretised
// with the mixed kernel-gradient correction of Bonet and Lok (1999) (correction/, eq. 17-21)
// and a physical viscosity mu:
//
//   grad v_i  = sum_j V_j (v_j - v_i) (G_ij)^T                                        (33)
//   D_i = sym(grad v_i),  T_i = -p_i I + 2 mu (D_i - tr(D_i)/3 I)                     (2), (32)
//   drho_i/dt = -rho_i tr(grad v_i) = -rho_i sum_j V_j (v_j - v_i) . G_ij              (31)
//   dx_i/dt   = v_i                                                                    (31)
//   dv_i/dt   = -(1/rho_i) sum_j V_j T_j G_ji             momentum_form = variational  (30)
//          or =  (1/rho_i) sum_j V_j (T_j - T_i) G_ij     momentum_form = collocation
//
// with V_j = m_j / rho_j and G_ij = grad* K0*(x_i, x_j), the corrected gradient at x_i of the
// kernel of particle j, sum_j V_j u_j G_ij ~ grad u(x_i), exact for linear u (eq. 20-21).
//
// Reading of the printed equations (paper/equations.md, "Corrected and standard-corrected SPH"):
// - Eq. (18) prints the moment matrix with (x - r)^T, which makes the printed grad* operator
//   the negative of the gradient; eq. (31) and (33) then carry compensating signs. Here G is
//   the gradient itself and every sign is derived from eq. (1)-(2): dv/dt = (1/rho) div T,
//   drho/dt = -rho div v. Eq. (32) prints +p I, against eq. (2); T = -p I + ... is used.
// - Eq. (30) writes grad_r* K*(x_i, r_j), a derivative with respect to the particle position
//   r_j, and the paper says the corrections are there "to preserve linear momentum and angular
//   momentum" (sec. 5, after Bonet and Lok). That is Bonet and Lok's variational momentum
//   equation, the one whose work balances the stress power sum_j V_j T_j : grad v_j of the
//   discrete velocity gradient (33): it uses G_ji, the gradient of i's kernel at x_j. It
//   conserves linear momentum exactly (sum_i V_i G_ji = 0 for any correction matrix) and angular
//   momentum exactly where sum_i V_i (x_i - x_j) G_ji^T = I, i.e. where the correction has not
//   fallen back; with the continuity equation (31) it conserves energy (for mu = 0). It is not
//   first-order consistent (it carries standard SPH's zeroth-order error), but a uniform stress
//   pushes on the free surface, whose traction-free condition it satisfies weakly. This is the
//   default.
// - Collocation reads eq. (30) as the divergence of T at x_i: first-order consistent (exact
//   for a linear stress) but conserving neither momentum exactly, and, since sum_j V_j G_ij = 0
//   for every particle, a uniform pressure exerts no force anywhere, also at a free surface:
//   nothing resists a uniform compression of the drop, whose pressure drifts up until the run
//   fails (measured: ab - 1 = -10 % at t = 0.0036 s and a blow-up at t = 0.0045 s, 1308
//   particles, every integrator). Kept as an option for that comparison.
// - The sums of (31), (33) and the collocation form are written with differences (v_j - v_i),
//   (T_j - T_i). They equal the printed sums of v_j and T_j because sum_j V_j G_ij = 0
//   identically (the zero-order correction, eq. 19), also where the correction falls back; the
//   differences only keep the round-off of a uniform part out of the result.
// - The deviator uses the printed 1/3 also in 2-D: a plane-strain flow of a 3-D fluid with
//   Stokes' hypothesis (zero bulk viscosity), D_zz = 0.
//
// Density diffusion (density_diffusion_antuono2010.hpp, not in the paper) is a compile-time
// switch: when on, D_i is added to eq. (31), with the renormalised density gradient taken from
// the corrected gradients this formulation computes anyway. This file declares the parameters
// it reads and its registry entry (registry.hpp lists it).
//
// Where the correction matrix is singular or badly conditioned the operator falls back
// smoothly to the Shepard gradient (gradient_correction.hpp, fallback_blend.hpp); the
// number of particles affected is reported through counters() in series.csv.
#pragma once

#include <algorithm>
#include <limits>
#include <memory>
#include <span>
#include <string>
#include <type_traits>
#include <vector>

#include "molsph/core/parameter_set.hpp"
#include "molsph/correction/fallback_blend.hpp"
#include "molsph/correction/gradient_correction.hpp"
#include "molsph/correction/tiled_gradient_correction.hpp"
#include "molsph/formulation/density_diffusion_antuono2010.hpp"
#include "molsph/formulation/formulation.hpp"
#include "molsph/kernel/registry.hpp"
#include "molsph/physics/sph_model.hpp"
#include "molsph/physics/particle_shifting.hpp"
#include "molsph/wall/wall_artificial_viscosity.hpp"

namespace molsph {

/// The momentum equation (30), with G_ij the corrected gradient at x_i of j's kernel:
/// variational = -(1/rho_i) sum_j V_j T_j G_ji (Bonet and Lok 1999), collocation = div T at x_i.
enum class CorrectedMomentum { variational, collocation };

/// The constants of corrected SPH's terms.
struct CorrectedSphParameters {
  double mu = 1.0e-3;  // physical dynamic viscosity, eq. (2), (30)-(33); water's, Pa s
  // Artificial viscosity written as a physical one (not in the paper): mu_alpha = alpha rho0 h c0 /
  // 8 in 2-D, / 10 in 3-D, the shear viscosity Monaghan's Pi_ij (eq. 24) with beta = 0 amounts to
  // in the continuum limit (Monaghan 2005, Rep. Prog. Phys. 68:1703, sec. 4.5), added to mu.
  // 0 by default (the paper's corrected SPH); the dam breaks set standard SPH's alpha = 0.1 for
  // it too: water's mu damps nothing at their scale, and at dx = 0.02 a splash particle is
  // thrown over the tank walls without it (paper/dam_break.md).
  double alpha = 0.0;
  CorrectedMomentum momentum_form = CorrectedMomentum::variational;
  // On by default (not in the paper): without it the corrected formulations do not survive the
  // dam break (issue 11; paper/dam_break.md), and on the drop it keeps or improves the error.
  DensityDiffusionParameters diffusion{.on = true};
  FallbackBlendParameters correction;
  // With dummy walls (read by make_system; wall/wall_artificial_viscosity.hpp): without it the
  // front's foot sinks through the floor of the dam break (paper/dam_break.md).
  WallViscosityParameters wall_viscosity{.alpha = 1.0};
  // With dummy walls (read by make_system; physics/particle_shifting.hpp): without it the bottom
  // rows crowd and sink into the floor at dx = 0.02 (paper/dam_break.md).
  ParticleShiftingParameters shifting{.on = true};

  /// Declares the keys corrected SPH reads, these values as defaults (no artificial viscosity
  /// and no XSPH, eq. 30-33).
  void declare(ParameterSet& p) const {
    p.declare_real("mu", mu, 0.0, 1.0e6, "dynamic viscosity mu in T = -p I + 2 mu dev D, Pa s, eq. 2");
    p.declare_real("alpha", alpha, 0.0, 10.0,
                   "artificial viscosity as a physical one: adds alpha rho0 h c0 / 8 (2-D; / 10 in 3-D) to mu "
                   "(Monaghan 2005)");
    p.declare_choice("momentum_form", momentum_form == CorrectedMomentum::variational ? "variational" : "collocation",
                     {"variational", "collocation"},
                     "eq. 30: Bonet and Lok's conservative form (variational) or div T at x_i (collocation)");
    diffusion.declare(p);
    correction.declare(p);
    wall_viscosity.declare(p);
    shifting.declare(p);
  }
  [[nodiscard]] static CorrectedSphParameters read(const ParameterSet& p) {
    return {p.real("mu"), p.real("alpha"),
            p.choice("momentum_form") == "variational" ? CorrectedMomentum::variational
                                                       : CorrectedMomentum::collocation,
            DensityDiffusionParameters::read(p), FallbackBlendParameters::read(p), WallViscosityParameters::read(p),
            ParticleShiftingParameters::read(p)};
  }
};

/// The counters every corrected formulation reports (series.csv columns).
inline std::vector<std::string> correction_counter_names() {
  return {"correction_blended", "correction_fallbacks", "correction_min_condition"};
}

/// Per-evaluation statistics of the gradient correction, reduced over the particles.
struct CorrectionCounters {
  long blended = 0;    // particles with safe weight s > 0 (partly or fully fallen back)
  long fallbacks = 0;  // particles with s = 1 (Shepard gradient only)
  double min_condition = std::numeric_limits<double>::infinity();  // min_i sigma_min(L_i)

  [[nodiscard]] std::vector<double> values() const {
    return {static_cast<double>(blended), static_cast<double>(fallbacks), min_condition};
  }
  [[nodiscard]] static std::vector<CounterReduction> reductions() {
    return {CounterReduction::sum, CounterReduction::sum, CounterReduction::min};
  }
};

/// The counters of the corrected gradients of particles [begin, end), in particle order (sums
/// and a minimum: the same at any thread count and over any split of the particles).
template <int Dim>
CorrectionCounters count_corrections(const std::vector<CorrectedGradient<Dim>>& gradients, long begin, long end) {
  CorrectionCounters c;
  for (long i = begin; i < end; ++i) {
    const CorrectedGradient<Dim>& g = gradients[static_cast<std::size_t>(i)];
    c.blended += g.safe_weight > 0.0 ? 1 : 0;
    c.fallbacks += g.safe_weight >= 1.0 ? 1 : 0;
    c.min_condition = std::min(c.min_condition, g.condition);
  }
  return c;
}

/// The kernel's own gradient as a CorrectedGradient (A = I, S = 1, no Shepard term): what wall
/// particles inside the sums use (SphModel::moving). Their support is cut off behind the last wall
/// layer, so a correction there would be one-sided - the defect the walls remove at the fluid.
template <int Dim>
CorrectedGradient<Dim> plain_kernel_gradient() {
  CorrectedGradient<Dim> g;
  g.scaled_correction.setIdentity();
  g.shepard_sum = 1.0;
  g.condition = 1.0;
  g.safe_weight = 0.0;
  return g;
}

/// Fills `out[i]` with the corrected gradient of every particle and returns the counters; the
/// pass every corrected formulation starts with. Particles from `moving` on are fixed wall
/// particles: they get plain_kernel_gradient() and are not counted. One tiled sweep
/// (correction/tiled_gradient_correction.hpp); with the density diffusion on (`diffusion` a
/// DensityDiffusionAntuono2010) the same sweep stores its <grad rho>^L_i, and with WithVelocity
/// each particle's velocity gradient of eq. (33) in `velocity_gradients` (the wall particles'
/// rows of it are not computed here: the caller sets them).
template <bool WithVelocity = false, int Dim, class Kernel, class State, int L, class Diffusion>
CorrectionCounters compute_corrected_gradients(const GradientCorrection<Dim, Kernel>& correction, const State& y,
                                               const NeighbourList& nl, const TiledNeighbourList<L>& tiles,
                                               const Eigen::VectorXd& volume, std::vector<CorrectedGradient<Dim>>& out,
                                               long moving, Diffusion& diffusion,
                                               std::vector<Eigen::Matrix<double, Dim, Dim>>* velocity_gradients = nullptr) {
  using Vector = Eigen::Matrix<double, Dim, 1>;
  using Matrix = Eigen::Matrix<double, Dim, Dim>;
  constexpr bool with_diffusion = std::is_same_v<Diffusion, DensityDiffusionAntuono2010<Dim>>;
  const long n = std::min(y.particles(), moving);
  for (long i = n; i < y.particles(); ++i) out[static_cast<std::size_t>(i)] = plain_kernel_gradient<Dim>();
  const auto keep = [&](long i, const CorrectedGradient<Dim>& g, [[maybe_unused]] const Vector& density_gradient) {
    out[static_cast<std::size_t>(i)] = g;
    if constexpr (with_diffusion) diffusion.set_density_gradient(i, density_gradient);
  };
  if constexpr (WithVelocity) {
    tiled_corrected_gradients<with_diffusion, true>(
        correction, y.x.data(), volume.data(), y.rho.data(), nl, tiles, n,
        [&](long i, const CorrectedGradient<Dim>& g, const Vector& density_gradient, const Matrix& grad_v) {
          keep(i, g, density_gradient);
          (*velocity_gradients)[static_cast<std::size_t>(i)] = grad_v;
        },
        y.v.data());
  } else {
    (void)velocity_gradients;
    tiled_corrected_gradients<with_diffusion>(correction, y.x.data(), volume.data(), y.rho.data(), nl, tiles, n, keep);
  }
  return count_corrections(out, 0, n);
}

/// The amplification of the gradient correction at every particle, for the time-step rule
/// (Formulation::signal_amplification). The corrected gradient is A_i applied to the Shepard
/// gradient (gradient_correction.hpp), so every operator built from it - the pressure gradient,
/// the velocity divergence of the continuity equation - is scaled by up to |A_i|, and the
/// frequency of the fastest acoustic mode through particle i by the same factor: the step that
/// is stable for the kernel's own operators must shrink by it. The bound
///   |A_i| <= (1 - s_i) / q_i + s_i,   q_i = sigma_min(L_i),  s_i the fallback weight,
/// is the norm's bound of gradient_correction.hpp: about 1 in the interior (q = 0.9-1.02), 2.1-2.8
/// at free surfaces and corners (q = 0.36-0.47), never above 1 / q_lo where the blend starts.
/// It is clamped to >= 1: where q slightly exceeds 1 the kernel's own estimate is kept, so a
/// corrected run's step never exceeds standard SPH's rule. `volume` is scratch (V_j at y). The
/// moments are summed by the evaluation's tiled sweep (`tiles`, re-tiled only when `nl` changes),
/// in each list's order as GradientCorrection::at summed them: the rule went from 22 % to 14 %
/// of a corrected drop run (perf, 2e4 particles, 2026-12-22). The rule's state is not one the
/// integrator evaluated (modified Euler evaluates at its predicted state, the SUNDIALS tables
/// at their stages), so the evaluation's gradients cannot be reused: a bitwise stamp of the
/// state was tried and matched only for the explicit midpoint rule.
template <int Dim, class Kernel, class State, int L>
void correction_amplification(const GradientCorrection<Dim, Kernel>& correction, const State& y,
                              const NeighbourList& nl, TiledNeighbourList<L>& tiles, const Eigen::VectorXd& mass,
                              Eigen::VectorXd& volume, std::span<double> amplification, long moving) {
  using Vector = Eigen::Matrix<double, Dim, 1>;
  const long n = y.particles();
#pragma omp parallel for schedule(static)
  for (long i = 0; i < n; ++i) volume[i] = mass[i] / y.rho[i];
  // Wall particles (from `moving` on) are not integrated: no step rule applies to them.
  const long moving_n = std::min(n, moving);
  for (long i = moving_n; i < n; ++i) amplification[static_cast<std::size_t>(i)] = 1.0;
  tiles.update(nl, n);
  tiled_corrected_gradients<false>(correction, y.x.data(), volume.data(), nullptr, nl, tiles, moving_n,
                                   [&](long i, const CorrectedGradient<Dim>& g, const Vector&) {
                                     const double bound = g.condition > 0.0
                                                              ? (1.0 - g.safe_weight) / g.condition + g.safe_weight
                                                              : 1.0;
                                     amplification[static_cast<std::size_t>(i)] = std::max(1.0, bound);
                                   });
}

template <int Dim, class Kernel, CorrectedMomentum Form, bool Diffusion = false>
class CorrectedSph final : public Formulation<Dim> {
 public:
  using Vector = Eigen::Matrix<double, Dim, 1>;
  using Matrix = Eigen::Matrix<double, Dim, Dim>;

  CorrectedSph(const SphModel<Dim>& model, const CorrectedSphParameters& p)
      : model_(model), mu_(p.mu + p.alpha * model.eos.rho0 * model.h * model.eos.c0() / (Dim == 2 ? 8.0 : 10.0)),
        kernel_(model.h), correction_(kernel_, p.correction.blend()),
        volume_(model.particles()), pressure_(model.particles()), step_volume_(model.particles()),
        gradient_(static_cast<std::size_t>(model.particles())),
        velocity_gradient_(static_cast<std::size_t>(model.particles()), Matrix::Zero()),
        // The stresses are kept only where the momentum pass reads them (collocation); the
        // variational form reads their weighted products (about 64 B a particle saved over a run,
        // with the energy-rate probe's second formulation).
        stress_(Form == CorrectedMomentum::collocation ? static_cast<std::size_t>(model.particles()) : 0, Matrix::Zero()),
        weighted_stress_(Form == CorrectedMomentum::variational ? gradient_.size() : 0),
        weighted_shepard_(Form == CorrectedMomentum::variational ? gradient_.size() : 0),
        diffusion_(p.diffusion, model) {}

  [[nodiscard]] const char* name() const override { return "corrected"; }

  void evaluate(const ConstStateView<Dim>& y, const NeighbourList& nl, StateView<Dim>& dydt) override {
    const long n = y.particles();
    const auto& m = model_.mass;
    const double mu = mu_;
    const long moving = model_.moving_particles();

#pragma omp parallel for schedule(static)
    for (long i = 0; i < n; ++i) {
      volume_[i] = m[i] / y.rho[i];
      pressure_[i] = model_.eos.pressure(y.rho[i]);
    }

    // The corrections and, in the same sweep, the velocity gradient (33) (and <grad rho>^L_i).
    tiles_.update(nl, n);
    counters_ = compute_corrected_gradients<true>(correction_, y, nl, tiles_, volume_, gradient_, moving, diffusion_,
                                                  &velocity_gradient_);
    // The wall particles' (inside the sums) velocity gradient is not used (below).
    for (long i = std::min(n, moving); i < n; ++i) velocity_gradient_[static_cast<std::size_t>(i)].setZero();

    // Stress (2) and continuity (31) from each particle's velocity gradient.
#pragma omp parallel for schedule(static)
    for (long i = 0; i < n; ++i) {
      const auto si = static_cast<std::size_t>(i);
      const CorrectedGradient<Dim>& g = gradient_[si];
      const Matrix& grad_v = velocity_gradient_[si];
      const double div_v = grad_v.trace();
      const Matrix strain_rate = 0.5 * (grad_v + grad_v.transpose());
      // A wall particle inside the sums (i >= moving) carries its pressure only: its velocity
      // gradient, from the fluid on one side of it and its kernel's plain gradient, is not a
      // consistent one, and as a viscous stress it pulled the fluid at the tip of the dam-break
      // front into the floor (dx = 0.1 and 0.05, t = 0.48 s, with alpha = 0.1's viscosity). The
      // no-slip condition acts through the fluid's own velocity gradients, which see v_w = 0.
      const double viscous = i < moving ? mu : 0.0;
      Matrix stress = 2.0 * viscous * strain_rate;
      stress.diagonal().array() -= pressure_[i] + (2.0 / 3.0) * viscous * div_v;
      dydt.rho[i] = -y.rho[i] * div_v;
      dydt.x.col(i) = y.v.col(i);
      if constexpr (Form == CorrectedMomentum::variational) {
        // V_j T_j A_j / S_j and V_j T_j A_j grad S_j / S_j^2: the two parts of V_j T_j G_ji.
        weighted_stress_[si] = volume_[i] * stress * g.scaled_correction;
        weighted_shepard_[si] = volume_[i] * stress * g.shepard_term;
      } else {
        stress_[si] = stress;
      }
    }

    // Momentum (30), and the density diffusion's D_i added to eq. (31) in the same pass.
    if constexpr (Form == CorrectedMomentum::variational) {
      tiled_variational_momentum(y, nl, dydt);
    } else {
#pragma omp parallel for schedule(static)
      for (long i = 0; i < n; ++i) {
        const auto si = static_cast<std::size_t>(i);
        const auto xi = y.x.col(i);
        Vector force = Vector::Zero();  // rho_i dv_i/dt
        [[maybe_unused]] double diffusion = 0.0;  // sum_j V_j psi_ij . grad_i W_ij
        for (long s = nl.begin(i); s < nl.end(i); ++s) {
          const long j = nl.indices[static_cast<std::size_t>(s)];
          const auto sj = static_cast<std::size_t>(j);
          const Vector dx = xi - y.x.col(j);
          const double r = dx.norm();
          const Vector grad_w = kernel_.gradient_factor(r) * dx;  // grad_{x_i} W(x_i - x_j)
          force.noalias() += volume_[j] * ((stress_[sj] - stress_[si]) * gradient_[si](kernel_.value(r), grad_w));
          if constexpr (Diffusion) diffusion += diffusion_.pair(y, i, j, dx, r * r, grad_w, volume_[j]);
        }
        dydt.v.col(i) = force / y.rho[i];
        if constexpr (Diffusion) dydt.rho[i] += diffusion_.coefficient() * diffusion;
      }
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

  /// grad v_i of eq. (33) from the last evaluation ((grad v)_ab = d v_a / d x_b); zero for wall
  /// particles inside the sums, whose own velocity gradient is not used.
  [[nodiscard]] const std::vector<Matrix>& velocity_gradients() const { return velocity_gradient_; }
  /// The corrected gradient data of every particle from the last evaluation.
  [[nodiscard]] const std::vector<CorrectedGradient<Dim>>& corrected_gradients() const { return gradient_; }

 private:
  /// rho_i dv_i/dt = -sum_j V_j T_j G_ji (eq. 30, variational), from weighted_stress_ and
  /// weighted_shepard_, and with the density diffusion on its D_i added to drho_i/dt, with the
  /// particles of a block in SIMD lanes (neighbour/neighbour_tiles.hpp; issue 13 item 1), as
  /// standard SPH's pass: each lane sums its particle's terms over its list in the list's order,
  /// the terms of the per-particle loop this replaced in the same order (GCC contracts them into
  /// FMAs differently in vector code: the results agree to round-off, paper/performance.md). The
  /// list holds i itself, whose W(0) term counts once; a padding step (which repeats i) is masked
  /// through W, as in the correction sweep (its D_i term is an exact zero: dx = 0).
  void tiled_variational_momentum(const ConstStateView<Dim>& y, const NeighbourList& list, StateView<Dim>& dydt) {
    constexpr int L = kPairLanes;
    static_assert(sizeof(Matrix) == Dim * Dim * sizeof(double) && sizeof(Vector) == Dim * sizeof(double),
                  "the weighted stresses are read as packed arrays");
    const double* const x_all = y.x.data();
    const double* const ws_all = weighted_stress_.front().data();  // column-major: (a, b) at a + Dim b
    const double* const wsh_all = weighted_shepard_.front().data();
    [[maybe_unused]] const double* const volume_all = volume_.data();
    [[maybe_unused]] const double* const rho_all = y.rho.data();
    [[maybe_unused]] const double* const g_all = diffusion_gradients();
    [[maybe_unused]] const long moving = model_.moving_particles();
    [[maybe_unused]] const double eta2 = diffusion_eta2();
    const Kernel kernel_all = kernel_;
    tiles_.for_each(y.particles(), [&](const NeighbourTile<L>& t) {
      const double* __restrict const x = x_all;
      const double* __restrict const ws = ws_all;
      const double* __restrict const wsh = wsh_all;
      [[maybe_unused]] const double* __restrict const volume = volume_all;
      [[maybe_unused]] const double* __restrict const rho = rho_all;
      [[maybe_unused]] const double* __restrict const g = g_all;
      const Kernel kernel = kernel_all;
      double xi[Dim][L], force[Dim][L], count[L];
      [[maybe_unused]] double rhoi[L], gi[Dim][L], diffusion[L];
      load_lanes<Dim>(t, x, xi);
      if constexpr (Diffusion) load_lanes<Dim>(t, g, gi);
      for (int l = 0; l < L; ++l) {
        count[l] = static_cast<double>(list.end(t.i[l]) - list.begin(t.i[l]));
        for (int a = 0; a < Dim; ++a) force[a][l] = 0.0;
        if constexpr (Diffusion) {
          rhoi[l] = rho[t.i[l]];
          diffusion[l] = 0.0;
        }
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
          double grad_w[Dim];
#pragma GCC unroll 3
          for (int k = 0; k < Dim; ++k) grad_w[k] = gf * dx[k];
#pragma GCC unroll 3
          for (int a = 0; a < Dim; ++a) {
            double p = ws[Dim * Dim * j + a] * grad_w[0];
#pragma GCC unroll 3
            for (int b = 1; b < Dim; ++b) p += ws[Dim * Dim * j + a + Dim * b] * grad_w[b];
            force[a][l] += p + w * wsh[Dim * j + a];
          }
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
        for (int a = 0; a < Dim; ++a) dydt.v(a, i) = force[a][l] / y.rho[i];
        if constexpr (Diffusion) dydt.rho[i] += diffusion_.coefficient() * diffusion[l];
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
  double mu_;
  Kernel kernel_;
  GradientCorrection<Dim, Kernel> correction_;
  Eigen::VectorXd volume_, pressure_;
  Eigen::VectorXd step_volume_;  // V_j at the time-step rule's state (signal_amplification)
  std::vector<CorrectedGradient<Dim>> gradient_;
  std::vector<Matrix> velocity_gradient_, stress_;  // stress_: collocation only
  std::vector<Matrix> weighted_stress_;
  std::vector<Vector> weighted_shepard_;
  CorrectionCounters counters_;
  DensityDiffusionTerm<Dim, Diffusion> diffusion_;
  TiledNeighbourList<kPairLanes> tiles_;  // of the last list swept (an evaluation's or the step rule's)
};

/// Corrected SPH's registry entry (registry.hpp).
struct CorrectedSphEntry {
  static constexpr const char* name = "corrected";
  static constexpr const char* equations = "eq. 30-33";
  static constexpr const char* description =
      "div of the full stress with physical viscosity mu, mixed kernel-gradient correction (Bonet and Lok 1999)";

  static void declare_parameters(ParameterSet& p) { CorrectedSphParameters{}.declare(p); }

  template <int Dim>
  static std::unique_ptr<Formulation<Dim>> make(const std::string& kernel, const SphModel<Dim>& model,
                                                const ParameterSet& p) {
    const CorrectedSphParameters q = CorrectedSphParameters::read(p);
    return with_kernel<Dim>(kernel, [&](auto* k) {
      return with_density_diffusion(q.diffusion, [&](auto diffusion) -> std::unique_ptr<Formulation<Dim>> {
        using K = std::remove_pointer_t<decltype(k)>;
        constexpr bool D = decltype(diffusion)::value;
        if (q.momentum_form == CorrectedMomentum::variational)
          return std::make_unique<CorrectedSph<Dim, K, CorrectedMomentum::variational, D>>(model, q);
        return std::make_unique<CorrectedSph<Dim, K, CorrectedMomentum::collocation, D>>(model, q);
      });
    });
  }
};

}  // namespace molsph
