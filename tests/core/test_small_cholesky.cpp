#include <gtest/gtest.h>

#include <array>
#include <limits>

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include "graspmap/core/random.hpp"
#include "graspmap/core/small_cholesky.hpp"

namespace graspmap {
namespace {

using Matrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 8, 8>;
using Rhs = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 8, 7>;

Matrix random_spd(int n, Rng& rng) {
  Matrix m(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) m(i, j) = rng.uniform(-1.0, 1.0);
  Matrix spd = m * m.transpose();
  spd.diagonal().array() += 0.1;  // well away from singular
  return spd;
}

template <int Size>
void check_against_eigen(int n, Rng& rng) {
  const Matrix a = random_spd(n, rng);
  Rhs b(n, 7);
  for (int i = 0; i < n; ++i)
    for (int c = 0; c < 7; ++c) b(i, c) = rng.uniform(-1.0, 1.0);
  Matrix factor = a;
  std::array<double, 8> inverse_diagonal{};
  ASSERT_TRUE(small_cholesky_factor<Size>(factor, inverse_diagonal.data()));
  // L L^T reproduces a (lower triangle of the factor), and Eigen's LLT gives the same x.
  const Matrix lower = factor.triangularView<Eigen::Lower>();
  EXPECT_LT((lower * lower.transpose() - a).cwiseAbs().maxCoeff(), 1e-12) << "n " << n;
  for (int j = 0; j < n; ++j) EXPECT_NEAR(inverse_diagonal[j] * factor(j, j), 1.0, 1e-14);
  Rhs x = b;
  small_cholesky_solve<Size>(factor, inverse_diagonal.data(), x);
  const Rhs expected = Eigen::LLT<Matrix>(a).solve(b);
  EXPECT_LT((x - expected).cwiseAbs().maxCoeff(), 1e-10) << "n " << n;
  EXPECT_LT((a * x - b).cwiseAbs().maxCoeff(), 1e-10) << "n " << n;
}

TEST(SmallCholesky, MatchesEigenForEverySize) {
  Rng rng(11);
  for (int trial = 0; trial < 20; ++trial) {
    for (int n = 1; n <= 8; ++n) check_against_eigen<0>(n, rng);
    check_against_eigen<3>(3, rng);
    check_against_eigen<4>(4, rng);
  }
}

TEST(SmallCholesky, HandComputedTwoByTwo) {
  // a = [[4, 2], [2, 3]] = L L^T with L = [[2, 0], [1, sqrt(2)]]; a x = (2, 1) gives x = (0.5, 0).
  Eigen::Matrix2d a;
  a << 4, 2, 2, 3;
  std::array<double, 2> inverse_diagonal{};
  ASSERT_TRUE(small_cholesky_factor(a, inverse_diagonal.data()));
  EXPECT_DOUBLE_EQ(a(0, 0), 2.0);
  EXPECT_DOUBLE_EQ(a(1, 0), 1.0);
  EXPECT_NEAR(a(1, 1), std::sqrt(2.0), 1e-15);
  EXPECT_EQ(a(0, 1), 2.0);  // the upper triangle is left alone
  Eigen::Vector2d b(2.0, 1.0);
  small_cholesky_solve(a, inverse_diagonal.data(), b);
  EXPECT_NEAR(b[0], 0.5, 1e-15);
  EXPECT_NEAR(b[1], 0.0, 1e-15);
}

TEST(SmallCholesky, RejectsIndefiniteSingularAndNaN) {
  std::array<double, 3> inverse_diagonal{};
  Eigen::Matrix2d indefinite;
  indefinite << 1, 2, 2, 1;  // eigenvalues 3 and -1
  EXPECT_FALSE(small_cholesky_factor(indefinite, inverse_diagonal.data()));
  Eigen::Matrix2d singular;
  singular << 1, 1, 1, 1;
  EXPECT_FALSE(small_cholesky_factor(singular, inverse_diagonal.data()));
  Eigen::Matrix3d with_nan = Eigen::Matrix3d::Identity();
  with_nan(2, 2) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(small_cholesky_factor(with_nan, inverse_diagonal.data()));
}

}  // namespace
}  // namespace graspmap
