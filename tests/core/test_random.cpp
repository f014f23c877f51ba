#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "graspmap/core/random.hpp"

namespace graspmap {
namespace {

TEST(Rng, SameSeedSameSequence) {
  Rng a(42), b(42);
  for (int i = 0; i < 1000; ++i) ASSERT_EQ(a.next(), b.next());
}

TEST(Rng, StreamsDependOnlyOnSeedAndIndex) {
  Rng s1 = Rng::stream(7, 3);
  Rng s2 = Rng::stream(7, 3);
  Rng other = Rng::stream(7, 4);
  int equal = 0;
  for (int i = 0; i < 100; ++i) {
    const auto x = s1.next();
    ASSERT_EQ(x, s2.next());
    equal += x == other.next();
  }
  EXPECT_EQ(equal, 0);
}

TEST(Rng, UniformMomentsMatchTheory) {
  // U(0,1): mean 1/2, variance 1/12. With n = 200000 the standard error of the mean is
  // sqrt(1/12/n) = 6.5e-4; 5 sigma is 3.2e-3.
  Rng rng(1);
  const int n = 200000;
  double sum = 0, sum2 = 0;
  for (int i = 0; i < n; ++i) {
    const double u = rng.uniform();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    sum += u;
    sum2 += u * u;
  }
  const double mean = sum / n;
  EXPECT_NEAR(mean, 0.5, 3.2e-3);
  EXPECT_NEAR(sum2 / n - mean * mean, 1.0 / 12.0, 2e-3);
}

TEST(Rng, BelowIsUniformOverItsRange) {
  // Chi-square over 7 bins with 70000 draws: 6 degrees of freedom, the 99.99 % quantile is 27.9.
  Rng rng(5);
  std::vector<int> counts(7, 0);
  const int n = 70000;
  for (int i = 0; i < n; ++i) ++counts[rng.below(7)];
  double chi2 = 0;
  for (int c : counts) chi2 += (c - n / 7.0) * (c - n / 7.0) / (n / 7.0);
  EXPECT_LT(chi2, 27.9);
}

TEST(Rng, NormalHasUnitVariance) {
  Rng rng(9);
  const int n = 100000;
  double sum = 0, sum2 = 0;
  for (int i = 0; i < n; ++i) {
    const double x = rng.normal();
    sum += x;
    sum2 += x * x;
  }
  // Standard errors: mean 1/sqrt(n) = 3.2e-3, variance sqrt(2/n) = 4.5e-3; 5 sigma bounds.
  EXPECT_NEAR(sum / n, 0.0, 0.016);
  EXPECT_NEAR(sum2 / n, 1.0, 0.023);
}

}  // namespace
}  // namespace graspmap
