// Density diffusion in the continuity equation: the delta-SPH term of Antuono, Colagrossi,
// Marrone and Molteni (2010, "Free-surface flows solved by means of SPH schemes with numerical
// diffusive terms", Comput. Phys. Commun. 181:532-549, eq. 12-13 there), a composable term that
// every formulation adds to its drho_i/dt when `density_diffusion = antuono2010`:
//
//   drho_i/dt += D_i,   D_i = delta h c0 sum_j V_j psi_ij . grad_i W_ij,   V_j = m_j / rho_j
//   psi_ij = 2 (rho_j - rho_i) (x_j - x_i) / (r_ij^2 + eta^2) - (<grad rho>^L_i + <grad rho>^L_j)
//   <grad rho>^L_i = sum_j V_j (rho_j - rho_i) G_ij                  (renormalised gradient)
//
// with delta = 0.1 (Antuono et al.'s value), eta^2 = 0.01 h^2 and c0 the EOS's reference sound
// speed. Why each piece:
// - The first part of psi_ij is a Laplacian of rho (Morris-type second difference along the
//   pair): on its own it diffuses the hydrostatic density gradient, so a column at rest would
//   not stay at rest. Subtracting the mean of the two particles' first-order gradients removes
//   the linear part of rho from the pair difference: for a linear field rho = rho_i + g.(x - x_i),
//   where the gradient is exact (<grad rho>^L = g), the pair term is
//     V_j [2 (g.d) d / (r^2 + eta^2) - 2 g] . grad_i W_ij,   d = x_j - x_i,
//   and with grad_i W_ij = -W'(r) d / r the sum over j is 2 sum_j V_j W'(r) (g.d) eta^2 / (r (r^2 + eta^2)):
//   exactly zero for eta = 0 on any particle arrangement, O(eta^2 / r^2) ~ 1 % of each pair's
//   part otherwise, and zero to round-off on a lattice where the support is symmetric. So the
//   term acts on the non-linear, noisy part of rho (what destabilises the runs) and leaves a
//   hydrostatic column alone.
// - eta^2 keeps the pair term finite for two particles at the same place (the issue's
//   diagnosis met a NaN without it), as in the artificial viscosity's mu_ij (eq. 25).
// - psi_ij is symmetric in i, j and grad_i W_ij antisymmetric, so the pair contributions to
//   V_i D_i and V_j D_j cancel: sum_i V_i D_i = 0 to round-off (the volume-weighted density
//   "content" is conserved; the mass m_i is constant anyway).
// - The gradient: Antuono et al. renormalise with L_i = [sum_j V_j (x_j - x_i) (x) grad_i W_ij]^-1.
//   Here G_ij is the code's mixed kernel-gradient correction (correction/gradient_correction.hpp,
//   Bonet and Lok 1999), which is exact for linear fields in the same way and carries the
//   correction's fallback to the Shepard gradient where the matrix degenerates (free surface
//   filaments, isolated particles); the corrected formulations have G_ij already, standard SPH
//   computes it only when the term is on. Where the correction falls back the gradient is only
//   zero-order consistent and the term no longer vanishes on a linear field there; that is
//   where Antuono et al.'s own L_i is ill-conditioned as well.
// - h is the smoothing length (the kernel support is 2h), as in Antuono et al.
//
// The term is compiled into a formulation's pair loop only when switched on (a template flag),
// so a formulation without it evaluates nothing extra and its results are unchanged.
#pragma once

#include <span>
#include <type_traits>
#include <vector>

#include <Eigen/Core>
#include <algorithm>

#include "molsph/core/parameter_set.hpp"
#include "molsph/correction/fallback_blend.hpp"
#include "molsph/correction/gradient_correction.hpp"
#include "molsph/correction/tiled_gradient_correction.hpp"
#include "molsph/neighbour/neighbour_list.hpp"
#include "molsph/neighbour/neighbour_tiles.hpp"
#include "molsph/physics/sph_model.hpp"

namespace molsph {

/// `density_diffusion` and `delta`: every formulation declares them, with its own default (off
/// for standard SPH, the paper's equations; on for the corrected formulations, which need it).
struct DensityDiffusionParameters {
  bool on = false;
  double delta = 0.1;         // Antuono et al.'s value
  double eta2_factor = 0.01;  // eta^2 = 0.01 h^2 in psi_ij, as in eq. (25); not a run parameter

  void declare(ParameterSet& p) const {
    p.declare_choice("density_diffusion", on ? "antuono2010" : "off", {"off", "antuono2010"},
                     "density diffusion in the continuity equation: off or delta-SPH (Antuono et al. 2010)");
    p.declare_real("delta", delta, 0.0, 10.0, "delta-SPH coefficient delta of density_diffusion=antuono2010");
  }
  [[nodiscard]] static DensityDiffusionParameters read(const ParameterSet& p) {
    DensityDiffusionParameters d;
    d.on = p.choice("density_diffusion") == "antuono2010";
    d.delta = p.real("delta");
    return d;
  }
};

template <int Dim>
class DensityDiffusionAntuono2010 {
 public:
  using Vector = Eigen::Matrix<double, Dim, 1>;

  DensityDiffusionAntuono2010(const DensityDiffusionParameters& p, const SphModel<Dim>& model)
      : coefficient_(p.delta * model.h * model.eos.c0()), eta2_(p.eta2_factor * model.h * model.h),
        moving_(model.moving_particles()),
        // Zero, not uninitialised: the walls' columns are never computed but a tiled loop's
        // wall lanes (whose results are discarded) read them.
        gradient_(Eigen::Matrix<double, Dim, Eigen::Dynamic>::Zero(Dim, model.particles())) {}

  /// delta h c0, the factor of D_i.
  [[nodiscard]] double coefficient() const { return coefficient_; }
  /// eta^2 of psi_ij.
  [[nodiscard]] double eta2() const { return eta2_; }

  /// <grad rho>^L_i = sum_j V_j (rho_j - rho_i) G_ij for every particle, from the corrected
  /// gradients of the last pass (`corrected[i](W_ij, grad_i W_ij)` = G_ij), pair by pair. Must run
  /// before the pair loop, which reads the gradient of both particles of a pair. The formulations
  /// compute the same sums in the tiled correction sweep (tiled_gradient_correction.hpp) and store
  /// them with set_density_gradient(); this is the plain statement of the sum, the reference the
  /// tests hold that sweep to.
  template <class Kernel, class State>
  void prepare(const Kernel& kernel, const State& y, const NeighbourList& nl, const Eigen::VectorXd& volume,
               const std::vector<CorrectedGradient<Dim>>& corrected) {
    const long n = std::min(y.particles(), moving_);  // walls' gradients are not used (pair())
#pragma omp parallel for schedule(static)
    for (long i = 0; i < n; ++i) {
      const CorrectedGradient<Dim>& g = corrected[static_cast<std::size_t>(i)];
      const auto xi = y.x.col(i);
      Vector sum = Vector::Zero();
      for (long s = nl.begin(i); s < nl.end(i); ++s) {
        const long j = nl.indices[static_cast<std::size_t>(s)];
        const Vector dx = xi - y.x.col(j);
        const double r = dx.norm();
        sum += (volume[j] * (y.rho[j] - y.rho[i])) * g(kernel.value(r), kernel.gradient_factor(r) * dx);
      }
      gradient_.col(i) = sum;
    }
  }

  /// V_j psi_ij . grad_i W_ij, the pair's part of D_i / (delta h c0); dx = x_i - x_j, r2 = |dx|^2,
  /// grad_w = grad_i W_ij. Symmetric psi_ij times antisymmetric grad_i W_ij: conservative.
  /// For a wall particle j inside the sums (j >= SphModel::moving) psi_ij takes <grad rho>^L_i for
  /// both ends: a wall particle's own gradient comes from a support cut off behind the last wall
  /// layer and would not cancel the hydrostatic density difference (measured on the hydrostatic
  /// column: a steady inflow of mass at the floor, +1.1 % of the potential energy in 2 s); the
  /// wall's extrapolated density continues the fluid's hydrostatic field, whose gradient is i's.
  template <class State>
  [[nodiscard]] double pair(const State& y, long i, long j, const Vector& dx, double r2, const Vector& grad_w,
                            double volume_j) const {
    // x_j - x_i = -dx.
    const auto gradient_j = gradient_.col(j < moving_ ? j : i);
    const Vector psi = (-2.0 * (y.rho[j] - y.rho[i]) / (r2 + eta2_)) * dx - (gradient_.col(i) + gradient_j);
    return volume_j * psi.dot(grad_w);
  }

  /// The renormalised density gradients of the last prepare().
  [[nodiscard]] const Eigen::Matrix<double, Dim, Eigen::Dynamic>& density_gradients() const { return gradient_; }
  /// For a caller that computes <grad rho>^L_i itself (DensityDiffusionWithCorrection's tiled pass).
  void set_density_gradient(long i, const Vector& g) { gradient_.col(i) = g; }

 private:
  double coefficient_, eta2_;
  long moving_;  // particles from here on are fixed wall particles (SphModel::moving)
  Eigen::Matrix<double, Dim, Eigen::Dynamic> gradient_;
};

/// DensityDiffusionAntuono2010::pair() for one SIMD lane of a tiled pair pass
/// (neighbour/neighbour_tiles.hpp), with the same operations in the same order: dx = x_i - x_j,
/// r2 = |dx|^2 and grad_w = grad_i W_ij of the lane's pair, g_i the lane's <grad rho>^L_i, g_j the
/// gradient pair() takes for j (j's own for a fluid particle, the lane's for a wall particle
/// inside the sums). Arrays, not a strided pointer into the lane registers: with the arrays the
/// tiled passes compile to the vector code of the inline sums they replaced (the same counts of
/// ymm instructions and divisions); the pointer version measured 1.3-1.4x slower in runs on a
/// loaded machine.
template <int Dim>
[[nodiscard]] inline double antuono2010_lane_term(const double (&dx)[Dim], double r2, const double (&grad_w)[Dim],
                                                  double rho_i, double rho_j, const double (&g_i)[Dim],
                                                  const double (&g_j)[Dim], double volume_j, double eta2) {
  const double a = -2.0 * (rho_j - rho_i) / (r2 + eta2);  // psi_ij = a dx - (g_i + g_j), x_j - x_i = -dx
  double pd = (a * dx[0] - (g_i[0] + g_j[0])) * grad_w[0];
#pragma GCC unroll 3
  for (int k = 1; k < Dim; ++k) pd += (a * dx[k] - (g_i[k] + g_j[k])) * grad_w[k];
  return volume_j * pd;
}

/// The empty stand-in a formulation holds when the term is off (nothing stored, nothing run).
struct NoDensityDiffusion {
  template <class... Args>
  explicit NoDensityDiffusion(const Args&... /*args*/) {}
};

/// The term with its own gradient correction, for a formulation that has no corrected gradient
/// of its own (standard SPH): the correction pass runs only when the term is on, as one tiled
/// sweep that computes each particle's correction and <grad rho>^L_i together
/// (correction/tiled_gradient_correction.hpp; the same values as prepare() above, to round-off).
template <int Dim, class Kernel>
class DensityDiffusionWithCorrection {
 public:
  using Vector = Eigen::Matrix<double, Dim, 1>;

  DensityDiffusionWithCorrection(const DensityDiffusionParameters& p, const FallbackBlendParameters& blend,
                                 const SphModel<Dim>& model)
      : term_(p, model), correction_(Kernel(model.h), blend.blend()), volume_(model.particles()) {}

  template <class State, int L>
  void prepare(const SphModel<Dim>& model, const State& y, const NeighbourList& nl,
               const TiledNeighbourList<L>& tiles) {
    const long n = y.particles();
#pragma omp parallel for schedule(static)
    for (long i = 0; i < n; ++i) volume_[i] = model.mass[i] / y.rho[i];
    const long moving = std::min(n, model.moving_particles());  // the walls' gradients are not used
    tiled_corrected_gradients<true>(correction_, y.x.data(), volume_.data(), y.rho.data(), nl, tiles, moving,
                                    [&](long i, const CorrectedGradient<Dim>&, const Vector& density_gradient) {
                                      term_.set_density_gradient(i, density_gradient);
                                    });
  }

  [[nodiscard]] const DensityDiffusionAntuono2010<Dim>& term() const { return term_; }

 private:
  DensityDiffusionAntuono2010<Dim> term_;
  GradientCorrection<Dim, Kernel> correction_;
  Eigen::VectorXd volume_;
};

template <int Dim, bool On>
using DensityDiffusionTerm = std::conditional_t<On, DensityDiffusionAntuono2010<Dim>, NoDensityDiffusion>;

/// Calls f with std::bool_constant<on> for the switch: each formulation is instantiated with
/// and without the term, and only the chosen one runs.
template <class F>
auto with_density_diffusion(const DensityDiffusionParameters& p, F&& f) {
  if (p.on) return f(std::true_type{});
  return f(std::false_type{});
}

}  // namespace molsph
