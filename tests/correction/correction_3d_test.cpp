// The corrections in three dimensions (issue 14, item 1): the 3x3 moment matrices of the kernel
// correction (eq. 13-16, degree 1: a 4x4 system in 3-D) and of the gradient correction (eq. 17-21)
// reproduce constant and linear fields to round-off on seeded irregular 3-D clouds, interior and
// boundary (edges and corners of the cube included), and fall back to finite operators where the
// neighbourhood is singular in 3-D (coplanar neighbours).
#include <boost/mpl/list.hpp>
#include <boost/test/unit_test.hpp>

#include <cmath>
#include <random>
#include <span>
#include <vector>

#include "molsph/correction/gradient_correction.hpp"
#include "molsph/correction/kernel_correction.hpp"
#include "molsph/correction/shepard_kernel.hpp"
#include "molsph/kernel/cubic_spline.hpp"
#include "molsph/kernel/wendland_c2.hpp"
#include "molsph/neighbour/brute_force.hpp"
#include "molsph/neighbour/neighbour_list.hpp"

using namespace molsph;

namespace {

using Kernels = boost::mpl::list<CubicSpline<3>, WendlandC2<3>>;

/// A cubic lattice of spacing dx on [0, 1]^3, each point moved by up to +-jitter dx per axis,
/// volumes dx^3 (1 + u), u uniform in [-0.2, 0.2] (the properties are algebraic: any positive volumes).
struct Cloud3 {
  Eigen::Matrix<double, 3, Eigen::Dynamic> x;
  Eigen::VectorXd volume;
  double dx = 0.0, h = 0.0;
  NeighbourList neighbours;
  [[nodiscard]] std::span<const ParticleIndex> list(long i) const {
    return {neighbours.indices.data() + neighbours.begin(i),
            static_cast<std::size_t>(neighbours.end(i) - neighbours.begin(i))};
  }
  [[nodiscard]] double boundary_distance(long i) const {
    return std::min({x(0, i), x(1, i), x(2, i), 1.0 - x(0, i), 1.0 - x(1, i), 1.0 - x(2, i)});
  }
};

Cloud3 make_cloud(int per_side, double jitter, unsigned seed) {
  Cloud3 c;
  c.dx = 1.0 / per_side;
  c.h = 1.3 * c.dx;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const long n = static_cast<long>(per_side) * per_side * per_side;
  c.x.resize(3, n);
  c.volume.resize(n);
  long i = 0;
  for (int a = 0; a < per_side; ++a)
    for (int b = 0; b < per_side; ++b)
      for (int d = 0; d < per_side; ++d, ++i) {
        c.x.col(i) << (a + 0.5 + jitter * u(rng)) * c.dx, (b + 0.5 + jitter * u(rng)) * c.dx,
            (d + 0.5 + jitter * u(rng)) * c.dx;
        c.volume[i] = c.dx * c.dx * c.dx * (1.0 + 0.2 * u(rng));
      }
  BruteForceSearch<3> search;
  search.build(c.x, 2.0 * c.h, c.neighbours);
  return c;
}

const Eigen::Vector3d kSlope(-1.3, 2.1, 0.6);
double linear_field(const Eigen::Vector3d& x) { return 0.7 + kSlope.dot(x); }

}  // namespace

BOOST_AUTO_TEST_SUITE(correction_3d)

// Degree-1 kernel correction: u^h = sum_j V_j K*_j u_j reproduces 1 and a linear field where the
// correction is complete (safe weight 0). Round-off: ~75 terms whose weights sum to 1, each at
// most cond(M) |u| (~10 at a cube corner), eps * 75 * 10 * max|u| (3.7) ~ 6e-13; 1e-11 bounds it,
// far below the O(h^2) ~ 1e-2 error of an uncorrected kernel.
BOOST_AUTO_TEST_CASE_TEMPLATE(kernel_correction_reproduces_linear_fields_in_3d, K, Kernels) {
  for (unsigned seed : {1u, 2u}) {
    const Cloud3 c = make_cloud(10, 0.3, seed);
    const K kernel(c.h);
    const KernelCorrection<3, 1, K> corr(kernel, FallbackBlend(0.1));
    long interior = 0, near_boundary = 0, blended = 0;
    for (long i = 0; i < c.x.cols(); ++i) {
      const auto k = corr.at(c.x.col(i), c.list(i), c.x, c.volume);
      double one = 0.0, u = 0.0;
      for (const ParticleIndex j : c.list(i)) {
        const double w = c.volume[j] * k.value(c.x.col(j), kernel.value((c.x.col(j) - c.x.col(i)).norm()));
        one += w;
        u += w * linear_field(c.x.col(j));
      }
      BOOST_TEST(std::abs(one - 1.0) < 1e-11);  // constants, whatever the fallback
      if (k.safe_weight != 0.0) {
        ++blended;
        continue;
      }
      BOOST_TEST(std::abs(u - linear_field(c.x.col(i))) < 1e-11);
      if (c.boundary_distance(i) < c.h) ++near_boundary;
      else if (c.boundary_distance(i) > 2.0 * c.h) ++interior;
    }
    BOOST_TEST(interior >= 64);         // the 4^3 lattice sites deeper than 2h = 0.26 (jitter adds some)
    BOOST_TEST(near_boundary > 400);    // about 1000 - 8^3 = 488 lie within h of a face
    BOOST_TEST(blended <= 20);          // measured: a few jittered corner particles at most
  }
}

// Gradient correction: sum_j V_j u_j G_ij is the slope of a linear field and 0 for a constant
// where the correction is complete, and the gradient of x is the 3x3 identity (linear consistency).
// Round-off: ~75 terms of |u| |A| / h ~ 3.7 * 3 / 0.13 ~ 85 that cancel to |g| = 2.5:
// eps * 75 * 85 ~ 1.4e-12; 1e-10 bounds it, nine orders below the O(1) error near a face without
// the correction.
BOOST_AUTO_TEST_CASE_TEMPLATE(gradient_correction_is_exact_for_linear_fields_in_3d, K, Kernels) {
  const Cloud3 c = make_cloud(10, 0.3, 5);
  const K kernel(c.h);
  const GradientCorrection<3, K> corr(kernel, FallbackBlend(0.25));
  long complete = 0;
  double worst_uncorrected = 0.0;
  for (long i = 0; i < c.x.cols(); ++i) {
    const CorrectedGradient<3> g = corr.at(c.x.col(i), c.list(i), c.x, c.volume);
    BOOST_TEST_REQUIRE(g.correction.allFinite());
    Eigen::Vector3d grad = Eigen::Vector3d::Zero(), grad_const = Eigen::Vector3d::Zero(),
                    plain = Eigen::Vector3d::Zero();
    Eigen::Matrix3d grad_x = Eigen::Matrix3d::Zero();
    for (const ParticleIndex j : c.list(i)) {
      const Eigen::Vector3d d = c.x.col(i) - c.x.col(j);
      const double w = kernel.value(d.norm());
      const Eigen::Vector3d gw = kernel.gradient_factor(d.norm()) * d;
      const Eigen::Vector3d gij = g(w, gw);
      grad += c.volume[j] * linear_field(c.x.col(j)) * gij;
      grad_const += c.volume[j] * 4.0 * gij;
      grad_x += c.volume[j] * c.x.col(j) * gij.transpose();
      plain += c.volume[j] * (linear_field(c.x.col(j)) - linear_field(c.x.col(i))) * gw;
    }
    BOOST_TEST(grad_const.norm() < 1e-10);  // the Shepard term removes constants everywhere
    worst_uncorrected = std::max(worst_uncorrected, (plain - kSlope).norm());
    if (g.safe_weight != 0.0) continue;
    ++complete;
    BOOST_TEST((grad - kSlope).norm() < 1e-10);
    BOOST_TEST((grad_x - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() < 1e-10);
  }
  BOOST_TEST(complete > 980);                         // of 1000; measured: all but corner particles
  BOOST_TEST(worst_uncorrected > 0.1 * kSlope.norm());  // the plain SPH gradient is O(1) wrong at a face
}

// Singular 3-D neighbourhoods (none, one neighbour, all neighbours in a plane through the
// particle, all on a line) get finite operators that fall back fully (safe weight 1; the moment
// matrix has rank <= 2, sigma_min = 0 to round-off); a surrounded particle keeps the correction.
BOOST_AUTO_TEST_CASE(singular_neighbourhoods_fall_back_to_finite_operators) {
  const double h = 0.13, dx = 0.1;
  const CubicSpline<3> kernel(h);
  const GradientCorrection<3, CubicSpline<3>> gradient(kernel, FallbackBlend(0.25));
  const KernelCorrection<3, 1, CubicSpline<3>> interpolant(kernel, FallbackBlend(0.1));
  struct Case {
    const char* name;
    std::vector<Eigen::Vector3d> x;  // x[0] is the particle
    bool singular;
  };
  std::vector<Case> cases = {{"alone", {{0, 0, 0}}, true}, {"one neighbour", {{0, 0, 0}, {dx, 0, 0}}, true}};
  Case plane{"coplanar", {{0, 0, 0}}, true}, line{"collinear", {{0, 0, 0}}, true}, full{"surrounded", {}, false};
  for (int a = -2; a <= 2; ++a)
    for (int b = -2; b <= 2; ++b) {
      if (a || b) plane.x.emplace_back(a * dx, b * dx, 0.0);
      for (int d = -2; d <= 2; ++d) full.x.emplace_back(a * dx, b * dx, d * dx);
    }
  for (int a = 1; a <= 2; ++a) line.x.insert(line.x.end(), {{a * dx, 0, 0}, {-a * dx, 0, 0}});
  std::swap(full.x[0], full.x[62]);  // the centre (0, 0, 0) first
  cases.insert(cases.end(), {plane, line, full});
  for (const Case& c : cases) {
    BOOST_TEST_CONTEXT(c.name) {
      Eigen::Matrix<double, 3, Eigen::Dynamic> x(3, static_cast<long>(c.x.size()));
      for (std::size_t k = 0; k < c.x.size(); ++k) x.col(static_cast<long>(k)) = c.x[k];
      const Eigen::VectorXd volume = Eigen::VectorXd::Constant(x.cols(), dx * dx * dx);
      std::vector<ParticleIndex> list(static_cast<std::size_t>(x.cols()));
      for (long k = 0; k < x.cols(); ++k) list[static_cast<std::size_t>(k)] = static_cast<ParticleIndex>(k);
      const CorrectedGradient<3> g = gradient.at(x.col(0), list, x, volume);
      BOOST_TEST(g.correction.allFinite());
      BOOST_TEST(std::isfinite(g.condition));
      const auto k = interpolant.at(x.col(0), list, x, volume);
      BOOST_TEST(k.coefficients.allFinite());
      if (c.singular) {
        BOOST_TEST(g.safe_weight == 1.0);
        BOOST_TEST(g.condition < 1e-12);
        BOOST_TEST(k.safe_weight == 1.0);
      } else {
        BOOST_TEST(g.safe_weight == 0.0);
        Eigen::Vector3d grad = Eigen::Vector3d::Zero();
        for (long j = 0; j < x.cols(); ++j) {
          const Eigen::Vector3d d = x.col(0) - x.col(j);
          grad += volume[j] * linear_field(x.col(j)) * g(kernel.value(d.norm()), kernel.gradient_factor(d.norm()) * d);
        }
        BOOST_TEST((grad - kSlope).norm() < 1e-10);
      }
    }
  }
}

BOOST_AUTO_TEST_SUITE_END()
