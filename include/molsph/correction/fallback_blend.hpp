// Smooth fallback from a correction to a safe operator where the correction's matrix is
// singular or badly conditioned (free surface, splash, 0/1/2 or collinear neighbours).
//
// Every correction in this folder measures its own matrix with a condition measure q that is
// scaled so that q = 1 in the interior of a well-sampled kernel support and q -> 0 as the matrix
// becomes singular (see kernel_correction.hpp and gradient_correction.hpp for the two measures).
// Both measures bound the amplification of the inverse: |M^-1| = 1 / q in the 2-norm.
//
// From q the blend takes the weight s of the safe operator,
//   s = 1                        for q <= q_lo          (full fallback),
//   s = 1 - smoothstep(q)        for q_lo < q < q_hi    (blend),
//   s = 0                        for q >= q_hi          (full correction),
// with the C^1 smoothstep 3t^2 - 2t^3, t = (q - q_lo) / (q_hi - q_lo). The operator used is
// (1 - s) * corrected + s * safe, so it is a continuous function of the particle positions (q
// is continuous in them, the corrected operator is continuous wherever q > q_lo > 0), and the
// corrected part is never evaluated with an amplification larger than 1 / q_lo. A NaN q (it
// cannot arise from finite positions, but nothing downstream may see it) falls back fully.
//
// One threshold parameter: q_hi = threshold, q_lo = threshold / 2.
#pragma once

#include "molsph/core/parameter_set.hpp"

namespace molsph {

class FallbackBlend {
 public:
  /// Full correction above `threshold`, full fallback below threshold / 2. A threshold of 0
  /// never falls back (only for tests of the raw correction on well-conditioned clouds).
  explicit FallbackBlend(double threshold) : hi_(threshold), lo_(0.5 * threshold) {}

  [[nodiscard]] double full_correction_above() const { return hi_; }
  [[nodiscard]] double full_fallback_below() const { return lo_; }

  /// The weight s in [0, 1] of the safe operator for condition measure q.
  [[nodiscard]] double safe_weight(double q) const {
    if (q >= hi_) return 0.0;
    if (!(q > lo_)) return 1.0;  // also catches NaN
    const double t = (q - lo_) / (hi_ - lo_);
    return 1.0 - t * t * (3.0 - 2.0 * t);
  }

 private:
  double hi_, lo_;
};

/// The threshold of the corrected formulations' mixed kernel-gradient correction (eq. 17-21,
/// gradient_correction.hpp), a run parameter of the formulations that correct: the full
/// correction where the condition measure sigma_min(L) >= threshold, a smooth blend towards the
/// Shepard gradient below it, the Shepard gradient alone below threshold / 2.
/// Measured sigma_min(L) (cubic spline, h = 1.3 dx): 0.9-1.02 in the interior, about 0.45 at a
/// free surface or a right-angled corner, 0.36 in a filament two particles thick, 0 for
/// collinear neighbours or fewer than two. 0.25 corrects all of these but the degenerate ones.
struct FallbackBlendParameters {
  double threshold = 0.25;

  void declare(ParameterSet& p) const {
    p.declare_real("correction_threshold", threshold, 1.0e-3, 1.0,
                   "gradient correction used in full where sigma_min(L) >= this, Shepard gradient below half of it");
  }
  [[nodiscard]] static FallbackBlendParameters read(const ParameterSet& p) {
    return {p.real("correction_threshold")};
  }
  [[nodiscard]] FallbackBlend blend() const { return FallbackBlend(threshold); }
};

}  // namespace molsph
