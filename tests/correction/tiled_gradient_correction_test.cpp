// The tiled correction sweep (correction/tiled_gradient_correction.hpp) against the per-particle
// GradientCorrection::at and the pair-by-pair renormalised gradient of a field, in 2-D and 3-D,
// on jittered lattices with irregular volumes whose faces, edges and corners make the correction
// blend towards its fallback. Both sum the same terms in the list's order; the sweep applies the
// correction once to the sums instead of to every pair and is contracted into FMAs differently,
// so the results agree to round-off: 1e-12 of each quantity's largest magnitude (sums of ~20-90
// terms of O(1) relative size, ~1e-15 each).
//
// With the velocity (corrected SPH's eq. 33 in the same sweep) also: grad v_i against the pair-by-pair
// sum_j V_j (v_j - v_i) G_ij^T to the same round-off, and, for a linear velocity field v = B x + c, grad v_i
// = B where the correction has not blended (first-order consistency, eq. 20-21): to 1e-12 of |B|, the
// round-off of sums whose terms are O(|B|) (the corrections' own round-off, ~1e-15 of them, enters once).
#include <boost/test/unit_test.hpp>

#include <cmath>
#include <random>
#include <span>
#include <vector>

#include "molsph/correction/gradient_correction.hpp"
#include "molsph/correction/tiled_gradient_correction.hpp"
#include "molsph/kernel/cubic_spline.hpp"
#include "molsph/neighbour/brute_force.hpp"
#include "molsph/neighbour/neighbour_tiles.hpp"

using namespace molsph;

namespace {

template <int Dim, bool WithVelocity>
void check_sweep(int per_side, unsigned seed) {
  using Vector = Eigen::Matrix<double, Dim, 1>;
  using Matrix = Eigen::Matrix<double, Dim, Dim>;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const double dx = 1.0 / per_side, h = 1.3 * dx;
  long n = 1;
  for (int d = 0; d < Dim; ++d) n *= per_side;
  Eigen::Matrix<double, Dim, Eigen::Dynamic> x(Dim, n);
  Eigen::VectorXd volume(n), field(n);
  Eigen::Matrix<double, Dim, Eigen::Dynamic> velocity(Dim, n), linear(Dim, n);
  Matrix b_linear;
  for (int a = 0; a < Dim; ++a)
    for (int c = 0; c < Dim; ++c) b_linear(a, c) = 0.5 + a - 0.7 * c;
  for (long i = 0; i < n; ++i) {
    long rest = i;
    for (int d = 0; d < Dim; ++d, rest /= per_side)
      x(d, i) = (static_cast<double>(rest % per_side) + 0.5 + 0.3 * u(rng)) * dx;
    volume[i] = std::pow(dx, Dim) * (1.0 + 0.2 * u(rng));
    field[i] = std::sin(3.0 * x(0, i)) + x(1, i) * x(1, i);  // not linear: the gradient is not exact
    for (int a = 0; a < Dim; ++a) velocity(a, i) = std::cos(2.0 * x(a, i) + x((a + 1) % Dim, i)) + a;
    linear.col(i) = b_linear * x.col(i) + Vector::Constant(0.3);
  }
  NeighbourList nl;
  BruteForceSearch<Dim>().build(x, 2.0 * h, nl);
  const GradientCorrection<Dim, CubicSpline<Dim>> correction(CubicSpline<Dim>(h), FallbackBlend(0.5));
  TiledNeighbourList<kPairLanes> tiles;
  tiles.update(nl, n);
  std::vector<CorrectedGradient<Dim>> tiled(static_cast<std::size_t>(n));
  Eigen::Matrix<double, Dim, Eigen::Dynamic> tiled_gradient(Dim, n);
  std::vector<Matrix> tiled_grad_v(static_cast<std::size_t>(n)), tiled_grad_linear(static_cast<std::size_t>(n));
  if constexpr (WithVelocity) {
    tiled_corrected_gradients<true, true>(
        correction, x.data(), volume.data(), field.data(), nl, tiles, n,
        [&](long i, const CorrectedGradient<Dim>& g, const Vector& fg, const Matrix& gv) {
          tiled[static_cast<std::size_t>(i)] = g;
          tiled_gradient.col(i) = fg;
          tiled_grad_v[static_cast<std::size_t>(i)] = gv;
        },
        velocity.data());
    tiled_corrected_gradients<false, true>(
        correction, x.data(), volume.data(), nullptr, nl, tiles, n,
        [&](long i, const CorrectedGradient<Dim>&, const Vector&, const Matrix& gv) {
          tiled_grad_linear[static_cast<std::size_t>(i)] = gv;
        },
        linear.data());
  } else {
    tiled_corrected_gradients<true>(correction, x.data(), volume.data(), field.data(), nl, tiles, n,
                                    [&](long i, const CorrectedGradient<Dim>& g, const Vector& fg) {
                                      tiled[static_cast<std::size_t>(i)] = g;
                                      tiled_gradient.col(i) = fg;
                                    });
  }
  double scale_v = 0.0, diff_v = 0.0, diff_linear = 0.0;
  long exact_rows = 0;
  double scale_a = 0.0, scale_s = 0.0, scale_g = 0.0, diff_a = 0.0, diff_s = 0.0, diff_g = 0.0, diff_q = 0.0,
         diff_w = 0.0;
  long blended = 0;
  for (long i = 0; i < n; ++i) {
    const std::span<const ParticleIndex> list(nl.indices.data() + nl.begin(i),
                                              static_cast<std::size_t>(nl.end(i) - nl.begin(i)));
    const CorrectedGradient<Dim> g = correction.at(x.col(i), list, x, volume);
    Vector reference = Vector::Zero();
    Matrix reference_v = Matrix::Zero();
    for (const ParticleIndex j : list) {
      const Vector d = x.col(i) - x.col(j);
      const double r = d.norm();
      const Vector gij = g(correction.kernel().value(r), correction.kernel().gradient_factor(r) * d);
      reference += (volume[j] * (field[j] - field[i])) * gij;
      reference_v += (volume[j] * (velocity.col(j) - velocity.col(i))) * gij.transpose();
    }
    if constexpr (WithVelocity) {
      scale_v = std::max(scale_v, reference_v.cwiseAbs().maxCoeff());
      diff_v = std::max(diff_v, (reference_v - tiled_grad_v[static_cast<std::size_t>(i)]).cwiseAbs().maxCoeff());
      if (g.safe_weight == 0.0) {
        ++exact_rows;
        diff_linear =
            std::max(diff_linear, (tiled_grad_linear[static_cast<std::size_t>(i)] - b_linear).cwiseAbs().maxCoeff());
      }
    }
    const CorrectedGradient<Dim>& t = tiled[static_cast<std::size_t>(i)];
    blended += g.safe_weight > 0.0 ? 1 : 0;
    scale_a = std::max(scale_a, g.scaled_correction.cwiseAbs().maxCoeff());
    scale_s = std::max(scale_s, g.shepard_term.cwiseAbs().maxCoeff());
    scale_g = std::max(scale_g, reference.cwiseAbs().maxCoeff());
    diff_a = std::max(diff_a, (g.scaled_correction - t.scaled_correction).cwiseAbs().maxCoeff());
    diff_s = std::max(diff_s, (g.shepard_term - t.shepard_term).cwiseAbs().maxCoeff());
    diff_g = std::max(diff_g, (reference - tiled_gradient.col(i)).cwiseAbs().maxCoeff());
    diff_q = std::max(diff_q, std::abs(g.condition - t.condition));
    diff_w = std::max(diff_w, std::abs(g.safe_weight - t.safe_weight));
  }
  BOOST_TEST_MESSAGE(Dim << "-D: " << n << " particles, " << blended << " blended; differences " << diff_a << " (A/S), "
                         << diff_s << " (Shepard term), " << diff_g << " (field gradient)");
  BOOST_TEST(blended > 0, "the lattice's faces must exercise the fallback blend");
  BOOST_TEST(diff_a <= 1e-12 * scale_a);
  BOOST_TEST(diff_s <= 1e-12 * scale_s);
  BOOST_TEST(diff_g <= 1e-12 * scale_g);
  BOOST_TEST(diff_q <= 1e-12);  // sigma_min(L), O(1)
  BOOST_TEST(diff_w <= 1e-9);   // the blend weight: a smooth function of q with slope O(1 / q_band)
  if constexpr (WithVelocity) {
    BOOST_TEST_MESSAGE("  velocity gradient: difference " << diff_v << " of " << scale_v << "; linear field, "
                                                          << exact_rows << " unblended particles: " << diff_linear);
    BOOST_TEST(exact_rows > n / 2, "most of the lattice must be unblended");
    BOOST_TEST(diff_v <= 1e-12 * scale_v);
    BOOST_TEST(diff_linear <= 1e-12 * b_linear.cwiseAbs().maxCoeff());
  }
}

}  // namespace

BOOST_AUTO_TEST_SUITE(tiled_gradient_correction)

BOOST_AUTO_TEST_CASE(sweep_equals_the_per_particle_correction_in_2d) { check_sweep<2, false>(24, 7); }
BOOST_AUTO_TEST_CASE(sweep_equals_the_per_particle_correction_in_3d) { check_sweep<3, false>(9, 8); }
BOOST_AUTO_TEST_CASE(sweep_with_the_velocity_gradient_in_2d) { check_sweep<2, true>(24, 7); }
BOOST_AUTO_TEST_CASE(sweep_with_the_velocity_gradient_in_3d) { check_sweep<3, true>(9, 8); }

BOOST_AUTO_TEST_SUITE_END()
