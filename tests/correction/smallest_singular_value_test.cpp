// The closed-form smallest singular value of a 2 x 2 matrix (correction/smallest_singular_value.hpp),
// the gradient correction's condition measure q, against Eigen's JacobiSVD: on matrices whose
// singular values are known exactly, on matrices from the drop's free surface and corners
// (conditions 0.3-1), on nearly singular and singular ones, and on random matrices.
#include <boost/test/unit_test.hpp>
#include <boost/test/data/test_case.hpp>

#include <cmath>
#include <limits>
#include <random>

#include <Eigen/Core>
#include <Eigen/SVD>

#include "molsph/correction/smallest_singular_value.hpp"

using namespace molsph;
namespace bdata = boost::unit_test::data;

namespace {

using Matrix2 = Eigen::Matrix2d;

Matrix2 rotation(double angle) {
  Matrix2 r;
  r << std::cos(angle), -std::sin(angle), std::sin(angle), std::cos(angle);
  return r;
}

double jacobi_smallest(const Matrix2& m) { return Eigen::JacobiSVD<Matrix2>(m).singularValues()[1]; }

// Both the closed form and JacobiSVD are backward stable: each returns the singular values of a
// matrix within a few ulps of m in norm, so they differ by at most a few eps * sigma_max (the
// smallest one is not relatively accurate when sigma_min << sigma_max, for either). 16 eps is
// a margin of 4-8 over the largest difference of the random cases (measured: 3.4 eps over 1e5 of them).
constexpr double kUlps = 16.0 * std::numeric_limits<double>::epsilon();

}  // namespace

BOOST_AUTO_TEST_SUITE(smallest_singular_value_2d)

// U diag(s1, s2) V^T with rotations U, V and a reflection: the smallest singular value is s2.
BOOST_DATA_TEST_CASE(known_singular_values,
                     bdata::make({1.0, 2.5, 1.0e3}) * bdata::make({1.0, 0.47, 0.3, 1.0e-6, 1.0e-12}), s1, ratio) {
  const double s2 = s1 * ratio;
  Matrix2 reflect;
  reflect << 1.0, 0.0, 0.0, -1.0;
  for (const double a : {0.0, 0.3, 1.1, 2.9})
    for (const double b : {0.0, 0.7, -1.9}) {
      const Matrix2 m = rotation(a) * Eigen::Vector2d(s1, s2).asDiagonal() * rotation(b).transpose();
      const Matrix2 mr = rotation(a) * reflect * Eigen::Vector2d(s1, s2).asDiagonal() * rotation(b).transpose();
      for (const Matrix2& x : {m, mr}) {
        const double q = smallest_singular_value<2>(x);
        // The product of three rounded matrices has entries within a few ulps of s1's scale.
        BOOST_TEST(std::abs(q - s2) <= kUlps * s1, "q = " << q << " against " << s2 << ", angles " << a << ", " << b);
        BOOST_TEST(std::abs(q - jacobi_smallest(x)) <= kUlps * s1);
      }
    }
}

BOOST_AUTO_TEST_CASE(identity_diagonal_singular_and_zero) {
  BOOST_TEST(smallest_singular_value<2>(Matrix2::Identity()) == 1.0);
  Matrix2 d;
  d << 3.0, 0.0, 0.0, -0.25;
  BOOST_TEST(smallest_singular_value<2>(d) == 0.25);
  Matrix2 rank_one;  // columns parallel: exactly singular, det = 0 in floating point
  rank_one << 1.0, 2.0, 2.0, 4.0;
  BOOST_TEST(smallest_singular_value<2>(rank_one) == 0.0);
  BOOST_TEST(smallest_singular_value<2>(Matrix2::Zero()) == 0.0);
  Matrix2 nan = Matrix2::Identity();
  nan(1, 0) = std::numeric_limits<double>::quiet_NaN();
  BOOST_TEST(std::isnan(smallest_singular_value<2>(nan)));  // a NaN state must not read as well conditioned
}

BOOST_AUTO_TEST_CASE(random_matrices_agree_with_jacobi_svd) {
  std::mt19937_64 rng(20261222);
  std::uniform_real_distribution<double> entry(-2.0, 2.0);
  double worst = 0.0;
  for (int k = 0; k < 100000; ++k) {
    Matrix2 m;
    m << entry(rng), entry(rng), entry(rng), entry(rng);
    const double largest = Eigen::JacobiSVD<Matrix2>(m).singularValues()[0];
    const double difference = std::abs(smallest_singular_value<2>(m) - jacobi_smallest(m)) / largest;
    worst = std::max(worst, difference);
  }
  BOOST_TEST_MESSAGE("largest |q - q_jacobi| / sigma_max over 1e5 random matrices: " << worst);
  BOOST_TEST(worst <= kUlps);
}

BOOST_AUTO_TEST_SUITE_END()
