// The smallest singular value sigma_min of a Dim x Dim matrix: the condition measure q of the
// gradient correction (gradient_correction.hpp), computed once per particle per evaluation and
// once more per step by the corrected formulations' step rule.
//
// 2-D in closed form. For M = [[a, b], [c, d]] write M = [[e + f, h - g], [h + g, e - f]] with
// e = (a + d) / 2, f = (a - d) / 2, g = (c - b) / 2, h = (c + b) / 2: a rotation by the angle
// of (e, g) scaled by Q = |(e, g)| plus a reflection scaled by R = |(f, h)|, whose singular
// values are Q + R and |Q - R| (Blinn 1996, "Consider the lowly 2x2 matrix", IEEE CG&A 16(2)).
// The larger one, Q + R, is a sum of non-negative terms and accurate to a few ulps; the smaller
// is taken as |det M| / (Q + R) rather than |Q - R|, which would cancel where the matrix is
// nearly singular (q -> 0 at a free surface's sparse rim, where the fallback blend reads it).
// Eigen's JacobiSVD gave the same values to round-off but was 25 % of a corrected run's time
// (perf, drop 2e4 particles, 2026-12-22).
//
// 3-D from the smallest eigenvalue of M^T M (below): 12 % of a corrected 3-D drop run against
// JacobiSVD's 18.5 % (perf, 4032 particles). A closed form through the characteristic cubic was
// not used: its roots are ill-conditioned where M ~ I (a near-triple root), the interior.
#pragma once

#include <cmath>

#include <Eigen/Core>
#include <Eigen/Eigenvalues>

namespace molsph {

template <int Dim>
[[nodiscard]] inline double smallest_singular_value(const Eigen::Matrix<double, Dim, Dim>& m) {
  if constexpr (Dim == 2) {
    const double e = 0.5 * (m(0, 0) + m(1, 1)), f = 0.5 * (m(0, 0) - m(1, 1));
    const double g = 0.5 * (m(1, 0) - m(0, 1)), h = 0.5 * (m(1, 0) + m(0, 1));
    const double largest = std::sqrt(e * e + g * g) + std::sqrt(f * f + h * h);
    if (!(largest > 0.0)) return largest;  // the zero matrix (0), or a NaN entry (NaN)
    return std::abs(m(0, 0) * m(1, 1) - m(0, 1) * m(1, 0)) / largest;
  } else {
    // sigma_min^2 = lambda_min(M^T M) by Eigen's tridiagonal QL solver (eigenvalues only), backward
    // stable: lambda_min to eps |M|^2, so sigma_min to eps |M|^2 / (2 sigma_min), round-off
    // wherever the fallback blend and the step rule read q (q >= q_lo; below it s = 1).
    const Eigen::Matrix<double, Dim, Dim> gram = m.transpose() * m;
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, Dim, Dim>> eigen(gram, Eigen::EigenvaluesOnly);
    const double smallest = eigen.eigenvalues()[0];  // ascending order
    return smallest > 0.0 ? std::sqrt(smallest) : (std::isnan(smallest) ? smallest : 0.0);
  }
}

}  // namespace molsph
