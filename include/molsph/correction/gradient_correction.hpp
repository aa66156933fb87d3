// The mixed kernel-gradient correction, the paper's sec. 4.2 (eq. 17-21), after Bonet and Lok
// (1999, sec. 3.2): the gradient of the zero-order corrected kernel (eq. 19, shepard_kernel.hpp)
// is corrected by the inverse of a first-order moment matrix so that the gradient of every
// linear field is exact.
//
// Reading of the printed equations (paper/equations.md). With the gradient taken with respect
// to the evaluation point x,
//
//   L(x)            = <grad K0*, (r - x)^T>_1 = sum_j V_j grad K0*(x, r_j) (r_j - x)^T    (18)
//   grad* K0*(x, r_j) = L(x)^-1 grad K0*(x, r_j)                                         (20)
//   grad u(x)       ~ <grad* K0*, u>_1 = sum_j V_j u_j grad* K0*(x, r_j)                 (21)
//
// For u linear, u_j = u(x) + (r_j - x) . g: the sum is L^-1 (sum_j V_j grad K0*_j) u(x)
// + L^-1 L g = g, since sum_j V_j grad K0*_j = 0 (eq. 19). Eq. (18) prints (x - r)^T, which
// is -L: with it, eq. (21) would return -grad u, and eq. (33)'s leading minus sign would be
// needed to undo it. Writing L with (r - x) makes eq. (20)-(21) the gradient itself; the sign is
// proved by the tests (a linear field's gradient comes out exact, not negated).
//
// In the interior of a well-sampled support L = I + O(discretisation error): sum_j V_j
// grad W_j (r_j - x)^T ~ int -W'(r)/r d d^T dd = (1/Dim) int -r W'(r) dd I = I, and the
// Shepard terms vanish with the first moment. So L needs no scaling to be compared with 1.
//
// Condition measure: q = sigma_min(L), the smallest singular value: |L^-1| = 1/q bounds the
// amplification of the correction, q = 1 in the interior, q -> 0 as L becomes singular (no
// neighbour, one neighbour, collinear neighbours in 2-D, or a free-surface configuration where
// the Shepard term cancels the normal direction). The safe operator is A = I, i.e. the
// Shepard-corrected gradient (19) alone, which is still zero-order consistent; with the weight
// s of fallback_blend.hpp the operator is
//   grad* K0*(x, r_j) = A grad K0*(x, r_j),   A = (1 - s) L^-1 + s I,
// continuous in the positions, bounded by |A| <= 1/q_lo + 1, exact for linear fields where s = 0,
// and exact for constant fields everywhere.
#pragma once

#include <Eigen/Core>
#include <Eigen/LU>
#include <span>

#include "molsph/correction/fallback_blend.hpp"
#include "molsph/correction/shepard_kernel.hpp"
#include "molsph/correction/smallest_singular_value.hpp"
#include "molsph/neighbour/neighbour_list.hpp"

namespace molsph {

/// The corrected kernel gradient of one evaluation point x (eq. 20), stored in the form the pair
/// loops use: grad* K0*(x, r_j) = (A / S) grad W_j - W_j (A grad S / S^2).
template <int Dim>
struct CorrectedGradient {
  using Vector = Eigen::Matrix<double, Dim, 1>;
  using Matrix = Eigen::Matrix<double, Dim, Dim>;
  Matrix correction = Matrix::Identity();     // A
  Matrix scaled_correction = Matrix::Zero();  // A / S
  Vector shepard_term = Vector::Zero();       // A grad S / S^2
  double shepard_sum = 0.0;                   // S
  double condition = 0.0;                     // q = sigma_min(L)
  double safe_weight = 1.0;                   // s

  /// grad* K0*(x, r_j) from w = W(|x - r_j|) and grad_w = grad_x W(x - r_j).
  [[nodiscard]] Vector operator()(double w, const Vector& grad_w) const {
    return scaled_correction * grad_w - w * shepard_term;
  }
};

template <int Dim, class Kernel>
class GradientCorrection {
 public:
  using Vector = Eigen::Matrix<double, Dim, 1>;
  using Matrix = Eigen::Matrix<double, Dim, Dim>;
  using Result = CorrectedGradient<Dim>;

  GradientCorrection(const Kernel& kernel, FallbackBlend blend) : kernel_(kernel), blend_(blend) {}

  [[nodiscard]] const Kernel& kernel() const { return kernel_; }
  [[nodiscard]] const FallbackBlend& blend() const { return blend_; }

  /// The correction at x from the particles listed in `neighbours` (positions: Dim x n,
  /// column j is particle j; volumes V_j = m_j / rho_j), in one pass over the list.
  template <class Positions, class Volumes>
  [[nodiscard]] Result at(const Vector& x, std::span<const ParticleIndex> neighbours,
                          const Positions& positions, const Volumes& volumes) const {
    // With d_j = r_j - x, L = P / S - grad S m^T / S^2 where P = sum_j V_j grad W_j d_j^T and
    // m = sum_j V_j W_j d_j (the first moment), by eq. (19) inserted in eq. (18).
    ShepardKernel<Dim> shepard;
    Matrix first_moment_of_gradient = Matrix::Zero();  // P
    Vector first_moment = Vector::Zero();              // m
    for (const ParticleIndex j : neighbours) {
      const Vector d = positions.col(j) - x;
      const double r = d.norm();
      const double vj = volumes[j];
      const double w = kernel_.value(r);
      const Vector grad_w = -kernel_.gradient_factor(r) * d;  // grad_x W(x - r_j), x - r_j = -d
      shepard.add(vj, w, grad_w);
      first_moment_of_gradient.noalias() += (vj * grad_w) * d.transpose();
      first_moment += (vj * w) * d;
    }
    return finish(shepard, first_moment_of_gradient, first_moment);
  }

  /// The correction from the accumulated sums (split out so a caller that already runs the pair
  /// loop can accumulate them itself).
  [[nodiscard]] Result finish(const ShepardKernel<Dim>& shepard, const Matrix& first_moment_of_gradient,
                              const Vector& first_moment) const {
    Result out;
    out.shepard_sum = shepard.sum;
    if (!(shepard.sum > 0.0)) return out;  // no particle in the support: every gradient is 0
    const double inv_s = 1.0 / shepard.sum;
    const Matrix moment = inv_s * first_moment_of_gradient -
                          (inv_s * inv_s) * shepard.sum_gradient * first_moment.transpose();  // L
    out.condition = smallest_singular_value<Dim>(moment);
    out.safe_weight = blend_.safe_weight(out.condition);
    out.correction = out.safe_weight * Matrix::Identity();
    if (out.safe_weight < 1.0) out.correction.noalias() += (1.0 - out.safe_weight) * moment.inverse();
    out.scaled_correction = inv_s * out.correction;
    out.shepard_term = (inv_s * inv_s) * (out.correction * shepard.sum_gradient);
    return out;
  }

 private:
  Kernel kernel_;
  FallbackBlend blend_;
};

}  // namespace molsph
