// The smallest singular value of correction/smallest_singular_value.hpp, the gradient correction's
// condition measure q, against Eigen's JacobiSVD: in 2-D (closed form) on matrices whose singular
// values are known exactly (ratios 1 to 1e-12, the drop's free surfaces and corners being
// 0.3-0.5), on singular, zero and NaN matrices and on random matrices; in 3-D (the eigenvalues of
// M^T M) on known singular values and random matrices.
#include <boost/test/unit_test.hpp>
#include <boost/test/data/test_case.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <Eigen/SVD>

#include "molsph/correction/smallest_singular_value.hpp"

using namespace molsph;
namespace bdata = boost::unit_test::data;

namespace {

using Matrix2 = Eigen::Matrix2d;

Matrix2 rotation(double angle) { return Eigen::Rotation2Dd(angle).toRotationMatrix(); }

double jacobi_smallest(const Matrix2& m) { return Eigen::JacobiSVD<Matrix2>(m).singularValues()[1]; }

// Both the closed form and JacobiSVD are backward stable: each returns the singular values of a
// matrix within a few ulps of m in norm, so they differ by at most a few eps * sigma_max (the
// smallest one is not relatively accurate when sigma_min << sigma_max, for either). 16 eps is
// a margin of about 5 over the largest difference of the random cases (measured: 3.4 eps over 1e5).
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

BOOST_AUTO_TEST_SUITE(smallest_singular_value_3d)

using Matrix3 = Eigen::Matrix3d;

// lambda_min(M^T M) is backward stable to eps |M|^2, so q = sqrt(lambda_min) is off by up to
// about eps sigma_max^2 / (2 q): round-off where q is read (q >= q_lo ~ 0.3 sigma_max), larger
// for a nearly singular M, where the fallback blend has s = 1 and does not use q. The bound
// below is 16 times that first-order error (measured: 3.1 eps sigma_max^2 / q at most).
double tolerance_3d(double largest, double smallest) {
  return kUlps * largest * largest / std::max(smallest, 1e-300);
}

BOOST_DATA_TEST_CASE(known_singular_values, bdata::make({1.0, 0.9, 0.47, 0.3, 1.0e-3}), ratio) {
  for (const double s1 : {1.0, 2.5}) {
    const Eigen::Vector3d sigma(s1, s1 * std::sqrt(ratio), s1 * ratio);  // s1 >= s2 >= s3
    for (const double a : {0.0, 0.4, 2.2}) {
      const Matrix3 u = Eigen::AngleAxisd(a, Eigen::Vector3d(1.0, 2.0, 3.0).normalized()).toRotationMatrix();
      const Matrix3 v = Eigen::AngleAxisd(1.3 * a + 0.2, Eigen::Vector3d(-2.0, 0.5, 1.0).normalized()).toRotationMatrix();
      const Matrix3 m = u * sigma.asDiagonal() * v.transpose();
      const double q = smallest_singular_value<3>(m);
      BOOST_TEST(std::abs(q - sigma[2]) <= tolerance_3d(s1, sigma[2]), "q = " << q << " against " << sigma[2]);
    }
  }
  BOOST_TEST(smallest_singular_value<3>(Matrix3::Identity()) == 1.0);
  BOOST_TEST(smallest_singular_value<3>(Matrix3::Zero()) == 0.0);
  Matrix3 nan = Matrix3::Identity();
  nan(2, 0) = std::numeric_limits<double>::quiet_NaN();
  BOOST_TEST(std::isnan(smallest_singular_value<3>(nan)));
}

BOOST_AUTO_TEST_CASE(random_matrices_agree_with_jacobi_svd) {
  std::mt19937_64 rng(20261223);
  std::uniform_real_distribution<double> entry(-2.0, 2.0);
  double worst = 0.0;  // |q - q_jacobi| in units of eps sigma_max^2 / q_jacobi
  for (int k = 0; k < 20000; ++k) {
    Matrix3 m;
    for (int e = 0; e < 9; ++e) m(e) = entry(rng);
    const Eigen::Vector3d sv = Eigen::JacobiSVD<Matrix3>(m).singularValues();
    const double difference = std::abs(smallest_singular_value<3>(m) - sv[2]);
    worst = std::max(worst, difference / (std::numeric_limits<double>::epsilon() * sv[0] * sv[0] / sv[2]));
    BOOST_TEST_REQUIRE(difference <= tolerance_3d(sv[0], sv[2]), "matrix " << k);
  }
  BOOST_TEST_MESSAGE("3-D: largest |q - q_jacobi| / (eps sigma_max^2 / q) over 2e4 random matrices: " << worst);
}

BOOST_AUTO_TEST_SUITE_END()
