// Kernel properties for every kernel and dimension: normalisation, compact support, symmetry,
// zero-sum gradient on a lattice, and the gradient factor against a finite difference. The cases
// run over every kernel of the registry (kernel/registry.hpp), so a new kernel needs no edit here.
#include <boost/test/unit_test.hpp>

#include <Eigen/Core>
#include <cmath>
#include <tuple>
#include <utility>

#include "molsph/kernel/registry.hpp"

using namespace molsph;

// The registry's kernels at one dimension, as the type list BOOST_AUTO_TEST_CASE_TEMPLATE takes
// (declared only: used inside decltype).
template <int Dim, template <int> class... K>
std::tuple<K<Dim>...> instantiate(KernelList<K...>);

using Kernels2 = decltype(instantiate<2>(Kernels{}));
using Kernels3 = decltype(instantiate<3>(Kernels{}));
// Both dimensions: the properties below hold for each kernel's 2-D and 3-D normalisation.
using KernelsBoth = decltype(std::tuple_cat(std::declval<Kernels2>(), std::declval<Kernels3>()));

BOOST_AUTO_TEST_SUITE(kernels)

// Midpoint-rule quadrature of W over [-2h, 2h]^2 on a 400^2 grid: W is at least C^1 (cubic
// spline; Wendland C2 and C4 are smoother), so the quadrature error is O(d^2) ~ 1e-5 of the
// integral; 1e-4 bounds it.
BOOST_AUTO_TEST_CASE_TEMPLATE(normalised_in_2d, K, Kernels2) {
  const double h = 0.37;
  const K kernel(h);
  const int m = 400;
  const double d = 4.0 * h / m;
  double sum = 0.0;
  for (int i = 0; i < m; ++i)
    for (int j = 0; j < m; ++j) {
      const double x = -2.0 * h + (i + 0.5) * d, y = -2.0 * h + (j + 0.5) * d;
      sum += kernel.value(std::hypot(x, y)) * d * d;
    }
  BOOST_TEST(sum == 1.0, boost::test_tools::tolerance(1e-4));
}

// Radial quadrature of 4 pi r^2 W(r) with 20000 midpoints: error ~ 1e-8, tolerance 1e-6.
BOOST_AUTO_TEST_CASE_TEMPLATE(normalised_in_3d, K, Kernels3) {
  const double h = 0.8;
  const K kernel(h);
  const int m = 20000;
  const double dr = 2.0 * h / m;
  double sum = 0.0;
  for (int i = 0; i < m; ++i) {
    const double r = (i + 0.5) * dr;
    sum += 4.0 * M_PI * r * r * kernel.value(r) * dr;
  }
  BOOST_TEST(sum == 1.0, boost::test_tools::tolerance(1e-6));
}

BOOST_AUTO_TEST_CASE_TEMPLATE(compact_support_and_positivity, K, KernelsBoth) {
  const double h = 0.5;
  const K kernel(h);
  BOOST_TEST(kernel.support_radius() == 2.0 * h);
  for (double r : {2.0 * h, 2.0 * h + 1e-12, 3.0 * h, 100.0}) {
    BOOST_TEST(kernel.value(r) == 0.0);
    BOOST_TEST(kernel.gradient_factor(r) == 0.0);
  }
  for (int k = 0; k < 200; ++k) {
    const double r = 2.0 * h * k / 200.0;
    BOOST_TEST(kernel.value(r) > 0.0);
    BOOST_TEST(kernel.gradient_factor(r) <= 0.0);  // monotonically decreasing
  }
}

// gradient_factor(r) * r must be dW/dr: compared with a central difference of step 1e-6 h,
// whose truncation error is O(1e-12) relative; round-off ~1e-10 relative dominates -> 1e-7.
BOOST_AUTO_TEST_CASE_TEMPLATE(gradient_matches_finite_difference, K, KernelsBoth) {
  const double h = 0.3;
  const K kernel(h);
  for (double q : {0.1, 0.5, 0.9, 1.1, 1.5, 1.9}) {
    const double r = q * h, e = 1e-6 * h;
    const double fd = (kernel.value(r + e) - kernel.value(r - e)) / (2.0 * e);
    BOOST_TEST(kernel.gradient_factor(r) * r == fd, boost::test_tools::tolerance(1e-7));
  }
}

// Sum over a full lattice neighbourhood of grad W(x_i - x_j): exactly antisymmetric pairs, so
// the sum cancels to round-off (|terms| ~ 1/h^(d+1), up to ~50 terms in 2-D and ~400 in 3-D:
// 1e-12 absolute is generous for the 1/h^3 ~ 500 of 2-D, 1e-10 for the 1/h^4 ~ 3.5e3 of 3-D).
BOOST_AUTO_TEST_CASE_TEMPLATE(gradient_sums_to_zero_on_a_lattice, K, KernelsBoth) {
  constexpr int dim = K::dim;
  const double dx = 0.1, h = 1.3 * dx;
  const K kernel(h);
  Eigen::Matrix<double, dim, 1> g = Eigen::Matrix<double, dim, 1>::Zero();
  const int m = 5, side = 2 * m + 1;
  int sites = 1;
  for (int d = 0; d < dim; ++d) sites *= side;
  for (int s = 0; s < sites; ++s) {
    Eigen::Matrix<double, dim, 1> x;  // x_0 - x_j with x_0 at the origin
    for (int d = 0, rest = s; d < dim; ++d, rest /= side) x[d] = -(rest % side - m) * dx;
    g += kernel.gradient_factor(x.norm()) * x;
  }
  BOOST_TEST(g.cwiseAbs().maxCoeff() < (dim == 2 ? 1e-12 : 1e-10));
}

// W(x - y) depends on |x - y| only, so swapping the pair leaves W unchanged and flips grad W;
// in 3-D also any rotation of the separation (here a permutation of its components).
BOOST_AUTO_TEST_CASE_TEMPLATE(symmetric_pair, K, KernelsBoth) {
  constexpr int dim = K::dim;
  const K kernel(0.2);
  Eigen::Matrix<double, dim, 1> a;
  if constexpr (dim == 2) a << 0.13, -0.07;
  else a << 0.13, -0.07, 0.05;
  const double r = a.norm();
  BOOST_TEST(kernel.value(r) == kernel.value((-a).norm()));
  const Eigen::Matrix<double, dim, 1> ga = kernel.gradient_factor(r) * a, gb = kernel.gradient_factor((-a).norm()) * -a;
  // -a is exact and |-a| = |a| bit for bit, so gb = -ga; the sum is evaluated with the product
  // fused (FMA contraction under -march=native), which leaves one rounding of |ga|: 1e-14 |ga|.
  BOOST_TEST((ga + gb).cwiseAbs().maxCoeff() <= 1e-14 * ga.norm());
  if constexpr (dim == 3) {
    const Eigen::Vector3d b(a[2], a[0], a[1]);
    BOOST_TEST(kernel.value(b.norm()) == kernel.value(r), boost::test_tools::tolerance(1e-15));
  }
}

BOOST_AUTO_TEST_SUITE_END()
