// Where the correction matrices break down: a particle with 0, 1 and 2 neighbours, collinear
// neighbours, and a fully surrounded particle all get finite operators that still reproduce
// constants; the singular ones fall back; the operator varies continuously while a neighbourhood
// degenerates into a line (through full correction, blend and full fallback) and while a
// neighbour leaves the support.
#include <boost/test/unit_test.hpp>

#include <cmath>
#include <limits>
#include <numeric>
#include <string>
#include <vector>

#include "molsph/correction/fallback_blend.hpp"
#include "molsph/correction/gradient_correction.hpp"
#include "molsph/correction/kernel_correction.hpp"
#include "molsph/kernel/cubic_spline.hpp"
#include "molsph/physics/sph_model.hpp"

using namespace molsph;

namespace {

constexpr double kH = 0.1;
constexpr double kVolume = 0.01;  // (dx)^2 with dx ~ h / 1.3
const double kDefaultThreshold = FallbackBlendParameters{}.threshold;

struct Neighbourhood {
  std::string name;
  Eigen::Matrix<double, 2, Eigen::Dynamic> x;  // column 0 is the particle itself
};

std::vector<Neighbourhood> extremes() {
  auto make = [](std::string name, std::vector<Eigen::Vector2d> points) {
    Neighbourhood n{std::move(name), Eigen::Matrix<double, 2, Eigen::Dynamic>(2, static_cast<long>(points.size()))};
    for (std::size_t k = 0; k < points.size(); ++k) n.x.col(static_cast<long>(k)) = points[k];
    return n;
  };
  std::vector<Eigen::Vector2d> surrounded, line;
  for (int a = -3; a <= 3; ++a)
    for (int b = -3; b <= 3; ++b)
      if (a != 0 || b != 0) surrounded.emplace_back(0.077 * a, 0.077 * b);
  surrounded.insert(surrounded.begin(), Eigen::Vector2d(0.0, 0.0));
  for (int a = -3; a <= 3; ++a) line.emplace_back(0.07 * a, 0.0);
  std::swap(line[0], line[3]);  // the particle itself first
  return {make("alone", {{0.0, 0.0}}),
          make("one neighbour", {{0.0, 0.0}, {0.08, 0.03}}),
          make("two neighbours at right angles", {{0.0, 0.0}, {0.08, 0.0}, {0.0, 0.08}}),
          make("two collinear neighbours", {{0.0, 0.0}, {0.08, 0.0}, {-0.05, 0.0}}),
          make("six collinear neighbours", line),
          make("fully surrounded", surrounded)};
}

std::vector<ParticleIndex> all_of(const Eigen::Matrix<double, 2, Eigen::Dynamic>& x) {
  std::vector<ParticleIndex> list(static_cast<std::size_t>(x.cols()));
  std::iota(list.begin(), list.end(), 0);
  return list;
}

/// sum_j V_j u_j G_0j for the field u at the first point of x, all points neighbours.
template <class F>
Eigen::Vector2d corrected_gradient(const GradientCorrection<2, CubicSpline<2>>& corr,
                                   const Eigen::Matrix<double, 2, Eigen::Dynamic>& x, F u, double* safe_weight = nullptr) {
  const Eigen::VectorXd volume = Eigen::VectorXd::Constant(x.cols(), kVolume);
  const auto list = all_of(x);
  const CorrectedGradient<2> g = corr.at(x.col(0), list, x, volume);
  if (safe_weight) *safe_weight = g.safe_weight;
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  for (const ParticleIndex j : list) {
    const Eigen::Vector2d d = x.col(0) - x.col(j);
    const double r = d.norm();
    sum += kVolume * u(x.col(j)) * g(corr.kernel().value(r), corr.kernel().gradient_factor(r) * d);
  }
  return sum;
}

double linear(const Eigen::Vector2d& p) { return 1.0 + 2.0 * p[0] - 3.0 * p[1]; }
double quadratic(const Eigen::Vector2d& p) { return 1.0 + 2.0 * p[0] - 3.0 * p[1] + 40.0 * p[0] * p[1]; }

}  // namespace

BOOST_AUTO_TEST_SUITE(correction_fallback)

// s(q) is 1 up to q_lo, 0 from q_hi, monotone, and C^1 in between: the smoothstep's slope is at
// most 1.5 / (q_hi - q_lo), so no step of dq can change s by more than 1.5 dq / (q_hi - q_lo)
// (plus 1e-15 for the rounding of s). NaN falls back fully.
BOOST_AUTO_TEST_CASE(blend_weight_is_continuous_and_monotone) {
  const FallbackBlend blend(0.25);
  BOOST_TEST(blend.safe_weight(0.0) == 1.0);
  BOOST_TEST(blend.safe_weight(0.125) == 1.0);
  BOOST_TEST(blend.safe_weight(0.25) == 0.0);
  BOOST_TEST(blend.safe_weight(1.0) == 0.0);
  BOOST_TEST(blend.safe_weight(std::numeric_limits<double>::quiet_NaN()) == 1.0);
  BOOST_TEST(blend.safe_weight(-1.0) == 1.0);
  const int steps = 100000;
  const double dq = 0.5 / steps;
  double previous = blend.safe_weight(0.0);
  for (int k = 1; k <= steps; ++k) {
    const double s = blend.safe_weight(k * dq);
    BOOST_TEST_REQUIRE(s <= previous);
    BOOST_TEST_REQUIRE(previous - s <= 1.5 * dq / 0.125 + 1e-15);
    previous = s;
  }
}

// Every extreme gets finite matrices and a finite gradient; constants are reproduced (gradient
// 0, interpolant 1) whatever the fallback, to round-off (terms ~ |u| / h = 10, 1e-12 bounds
// eps * 50 * 10); the singular configurations (no neighbour, one, collinear) fall back fully;
// the surrounded particle keeps the full correction and the exact gradient of a linear field
// (round-off as in gradient_correction_test, 1e-10).
BOOST_AUTO_TEST_CASE(extreme_neighbourhoods_give_finite_operators) {
  const CubicSpline<2> kernel(kH);
  const GradientCorrection<2, CubicSpline<2>> gradient(kernel, FallbackBlend(kDefaultThreshold));
  const KernelCorrection<2, 1, CubicSpline<2>> interpolant(kernel, FallbackBlend(0.1));
  for (const Neighbourhood& n : extremes()) {
    BOOST_TEST_CONTEXT(n.name) {
      const Eigen::VectorXd volume = Eigen::VectorXd::Constant(n.x.cols(), kVolume);
      const auto list = all_of(n.x);
      const CorrectedGradient<2> g = gradient.at(n.x.col(0), list, n.x, volume);
      BOOST_TEST(g.correction.allFinite());
      BOOST_TEST(g.scaled_correction.allFinite());
      BOOST_TEST(g.shepard_term.allFinite());
      BOOST_TEST(std::isfinite(g.condition));
      BOOST_TEST(g.safe_weight >= 0.0);
      BOOST_TEST(g.safe_weight <= 1.0);
      BOOST_TEST_MESSAGE(n.name << ": sigma_min(L) = " << g.condition << ", s = " << g.safe_weight);

      double s = -1.0;
      const Eigen::Vector2d grad_linear = corrected_gradient(gradient, n.x, linear, &s);
      BOOST_TEST(grad_linear.allFinite());
      BOOST_TEST(corrected_gradient(gradient, n.x, [](const auto&) { return 5.0; }).norm() < 1e-12);

      const auto k = interpolant.at(n.x.col(0), list, n.x, volume);
      BOOST_TEST(k.coefficients.allFinite());
      double one = 0.0;
      for (const ParticleIndex j : list) one += kVolume * k.value(n.x.col(j), kernel.value((n.x.col(j) - n.x.col(0)).norm()));
      BOOST_TEST(std::abs(one - 1.0) < 1e-12);

      const bool singular = n.name == "alone" || n.name == "one neighbour" || n.name.find("collinear") != std::string::npos;
      if (singular) {
        BOOST_TEST(g.safe_weight == 1.0);
        BOOST_TEST(g.condition < 1e-12);  // rank <= 1: the smallest singular value is 0 to round-off
        BOOST_TEST(k.safe_weight == 1.0);
      }
      if (n.name == "fully surrounded") {
        BOOST_TEST(g.safe_weight == 0.0);
        BOOST_TEST((grad_linear - Eigen::Vector2d(2.0, -3.0)).norm() < 1e-10);
      }
      if (n.name == "alone") BOOST_TEST(grad_linear.norm() == 0.0);  // no neighbour, no gradient
    }
  }
}

// A two-row strip whose second row is lowered onto the first (offset delta from 0.9 dx to 0):
// the neighbourhood of a first-row particle goes from well-conditioned (sigma_min ~ 0.36 > 0.25,
// full correction) through the blend to collinear (sigma_min = 0, full fallback). The gradient
// of a quadratic field, sampled at N and at 2N offsets, must change between neighbouring
// samples by an amount that halves with the sample spacing (a Lipschitz function; a jump would
// keep the largest change fixed). The 0.6 allows for the maximum moving within the interval.
BOOST_AUTO_TEST_CASE(operator_is_continuous_through_the_fallback) {
  const CubicSpline<2> kernel(kH);
  const GradientCorrection<2, CubicSpline<2>> corr(kernel, FallbackBlend(kDefaultThreshold));
  const double dx = kH / 1.3;
  auto strip = [&](double delta) {
    Eigen::Matrix<double, 2, Eigen::Dynamic> x(2, 18);
    for (int a = 0; a < 9; ++a) {
      x.col(2 * a) << (a - 4) * dx, 0.0;                    // first row; a = 4 is the origin
      x.col(2 * a + 1) << (a - 4 + 0.5) * dx, delta;        // second row, staggered
    }
    x.col(8).swap(x.col(0));  // the particle at the origin first
    return x;
  };
  auto largest_change = [&](int samples, bool& saw_full, bool& saw_blend, bool& saw_fallback) {
    double worst = 0.0;
    Eigen::Vector2d previous = Eigen::Vector2d::Zero();
    for (int k = 0; k <= samples; ++k) {
      const double delta = 0.9 * dx * (1.0 - static_cast<double>(k) / samples);
      double s = 0.0;
      const Eigen::Vector2d g = corrected_gradient(corr, strip(delta), quadratic, &s);
      BOOST_TEST_REQUIRE(g.allFinite());
      saw_full |= s == 0.0;
      saw_blend |= s > 0.0 && s < 1.0;
      saw_fallback |= s == 1.0;
      if (k > 0) worst = std::max(worst, (g - previous).norm());
      previous = g;
    }
    return worst;
  };
  bool full = false, blend = false, fallback = false;
  const double coarse = largest_change(2000, full, blend, fallback);
  const double fine = largest_change(4000, full, blend, fallback);
  BOOST_TEST(full);
  BOOST_TEST(blend);
  BOOST_TEST(fallback);
  BOOST_TEST_MESSAGE("largest change between samples: " << coarse << " (2000), " << fine << " (4000)");
  BOOST_TEST(fine < 0.6 * coarse);
}

// A neighbour leaving the support (r from 1.8h to 2.2h) changes the operator continuously: the
// kernel and its gradient vanish at 2h, so the same halving test applies.
BOOST_AUTO_TEST_CASE(operator_is_continuous_as_a_neighbour_leaves_the_support) {
  const CubicSpline<2> kernel(kH);
  const GradientCorrection<2, CubicSpline<2>> corr(kernel, FallbackBlend(kDefaultThreshold));
  Eigen::Matrix<double, 2, Eigen::Dynamic> x(2, 4);
  auto largest_change = [&](int samples) {
    double worst = 0.0;
    Eigen::Vector2d previous = Eigen::Vector2d::Zero();
    for (int k = 0; k <= samples; ++k) {
      const double r = kH * (1.8 + 0.4 * static_cast<double>(k) / samples);
      x << 0.0, 0.07, -0.03, r * 0.6, 0.0, 0.02, 0.07, r * 0.8;
      const Eigen::Vector2d g = corrected_gradient(corr, x, quadratic);
      BOOST_TEST_REQUIRE(g.allFinite());
      if (k > 0) worst = std::max(worst, (g - previous).norm());
      previous = g;
    }
    return worst;
  };
  const double coarse = largest_change(2000), fine = largest_change(4000);
  BOOST_TEST(fine < 0.6 * coarse);
}

BOOST_AUTO_TEST_SUITE_END()
