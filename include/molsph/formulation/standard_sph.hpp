// Standard SPH, the paper's sec. 5.1 (eq. 22-29), after Monaghan (1992, 1994):
//
//   dv_i/dt   = - sum_j m_j (p_i/rho_i^2 + p_j/rho_j^2 + Pi_ij) grad_i W_ij          (22, 27)
//   drho_i/dt =   rho_i sum_j V_j (u_i - u_j) . grad_i W_ij,   V_j = m_j / rho_j      (23, 29)
//   dx_i/dt   =   u_i,   u_i = v*_i = v_i + eps sum_j m_j (v_j - v_i) / rho_ij W_ij   (28, 29)
//
// with grad_i W_ij = W'(r_ij) (x_i - x_j) / r_ij and Monaghan's viscosity (24)-(26)
//   Pi_ij = (-alpha c_ij mu_ij + beta mu_ij^2) / rho_ij  if v_ij . x_ij < 0, else 0,
//   mu_ij = h v_ij . x_ij / (r_ij^2 + 0.01 h^2).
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
// Viscosity, XSPH and density diffusion (density_diffusion_antuono2010.hpp, not in the paper;
// it adds D_i to eq. 23) are compile-time switches chosen at set-up (make_formulation): a scene
// that turns one off never evaluates it in the pair loop.
#pragma once

#include <cmath>
#include <vector>

#include "molsph/formulation/density_diffusion_antuono2010.hpp"
#include "molsph/formulation/formulation.hpp"
#include "molsph/physics/sph_model.hpp"

namespace molsph {

template <int Dim, class Kernel, bool Viscosity, bool Xsph, bool Diffusion = false>
class StandardSph final : public Formulation<Dim> {
 public:
  StandardSph(const SphModel<Dim>& model)  // NOLINT(google-explicit-constructor)
      : model_(model), kernel_(model.h), pr_(model.particles()), c_(model.particles()),
        u_(Dim, model.particles()), diffusion_(model) {}

  [[nodiscard]] const char* name() const override { return "standard"; }

  void evaluate(const ConstStateView<Dim>& y, const NeighbourList& nl,
                StateView<Dim>& dydt) override {
    const long n = y.particles();
    const auto& m = model_.mass;
    const double h = model_.h;
    const double eta2 = model_.eta2_factor * h * h;
    const double alpha = model_.alpha, beta = model_.beta, eps = model_.xsph_epsilon;

    // Per-particle quantities: p_i / rho_i^2 and the sound speed.
#pragma omp parallel for schedule(static)
    for (long i = 0; i < n; ++i) {
      const double rho = y.rho[i];
      pr_[i] = model_.eos.pressure(rho) / (rho * rho);
      if constexpr (Viscosity) c_[i] = model_.eos.sound_speed(rho);
    }

    // The transport velocity u = v* of eq. (28), needed for all j before the main pass.
    if constexpr (Xsph) {
#pragma omp parallel for schedule(static)
      for (long i = 0; i < n; ++i) {
        Eigen::Matrix<double, Dim, 1> sum = Eigen::Matrix<double, Dim, 1>::Zero();
        for (long s = nl.begin(i); s < nl.end(i); ++s) {
          const long j = nl.indices[static_cast<std::size_t>(s)];
          const double r = std::sqrt(squared_distance<Dim>(y.x.col(i), y.x.col(j)));
          const double w = m[j] * kernel_.value(r) / (0.5 * (y.rho[i] + y.rho[j]));
          sum += w * (y.v.col(j) - y.v.col(i));
        }
        u_.col(i) = y.v.col(i) + eps * sum;
      }
    }
    const auto& u = transport_velocity(y);
    if constexpr (Diffusion) diffusion_.prepare(model_, y, nl);

#pragma omp parallel for schedule(static)
    for (long i = 0; i < n; ++i) {
      Eigen::Matrix<double, Dim, 1> acc = Eigen::Matrix<double, Dim, 1>::Zero();
      double div = 0.0;  // sum_j V_j (u_i - u_j) . grad_i W_ij
      [[maybe_unused]] double diffusion = 0.0;  // sum_j V_j psi_ij . grad_i W_ij
      const auto xi = y.x.col(i);
      const auto vi = y.v.col(i);
      for (long s = nl.begin(i); s < nl.end(i); ++s) {
        const long j = nl.indices[static_cast<std::size_t>(s)];
        const Eigen::Matrix<double, Dim, 1> dx = xi - y.x.col(j);
        const double r2 = dx.squaredNorm();
        const Eigen::Matrix<double, Dim, 1> grad = kernel_.gradient_factor(std::sqrt(r2)) * dx;
        double coeff = pr_[i] + pr_[j];
        if constexpr (Viscosity) {
          const double vr = (vi - y.v.col(j)).dot(dx);
          const double mu_ij = h * vr / (r2 + eta2);
          const double pi_ij =
              (-alpha * 0.5 * (c_[i] + c_[j]) * mu_ij + beta * mu_ij * mu_ij) /
              (0.5 * (y.rho[i] + y.rho[j]));
          coeff += vr < 0.0 ? pi_ij : 0.0;
        }
        acc -= (m[j] * coeff) * grad;
        div += m[j] / y.rho[j] * (u.col(i) - u.col(j)).dot(grad);
        if constexpr (Diffusion) diffusion += diffusion_.term().pair(y, i, j, dx, r2, grad, diffusion_.volume()[j]);
      }
      dydt.v.col(i) = acc;
      dydt.rho[i] = y.rho[i] * div;
      if constexpr (Diffusion) dydt.rho[i] += diffusion_.term().coefficient() * diffusion;
      dydt.x.col(i) = u.col(i);
    }
  }

 private:
  // v* when XSPH is on; the velocity block itself otherwise (no copy).
  template <class View>
  auto transport_velocity(const View& y) const {
    if constexpr (Xsph) return Eigen::Ref<const Eigen::Matrix<double, Dim, Eigen::Dynamic>>(u_);
    else return Eigen::Ref<const Eigen::Matrix<double, Dim, Eigen::Dynamic>>(y.v);
  }

  const SphModel<Dim>& model_;
  Kernel kernel_;
  Eigen::VectorXd pr_, c_;
  Eigen::Matrix<double, Dim, Eigen::Dynamic> u_;
  std::conditional_t<Diffusion, DensityDiffusionWithCorrection<Dim, Kernel>, NoDensityDiffusion> diffusion_;
};

}  // namespace molsph
