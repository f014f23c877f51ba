#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "graspmap/core/alias_table.hpp"
#include "graspmap/core/error.hpp"

namespace graspmap {
namespace {

TEST(AliasTable, EmpiricalFrequenciesMatchProbabilities) {
  const std::vector<double> weights = {1, 0, 3, 6, 0.5, 9.5};  // sum 20
  const AliasTable table(weights);
  ASSERT_EQ(table.size(), weights.size());
  for (std::size_t i = 0; i < weights.size(); ++i)
    EXPECT_DOUBLE_EQ(table.probability(i), weights[i] / 20.0);
  Rng rng(3);
  const int n = 200000;
  std::vector<int> counts(weights.size(), 0);
  for (int i = 0; i < n; ++i) ++counts[table.sample(rng)];
  EXPECT_EQ(counts[1], 0) << "a zero weight is never drawn";
  // Chi-square over the 5 non-zero bins, 4 degrees of freedom: the 99.99 % quantile is 23.5.
  double chi2 = 0;
  for (std::size_t i = 0; i < weights.size(); ++i) {
    if (weights[i] == 0) continue;
    const double expected = n * weights[i] / 20.0;
    chi2 += (counts[i] - expected) * (counts[i] - expected) / expected;
  }
  EXPECT_LT(chi2, 23.5);
}

TEST(AliasTable, SingleWeightAlwaysDrawn) {
  const std::vector<double> weights = {2.5};
  const AliasTable table(weights);
  Rng rng(1);
  for (int i = 0; i < 100; ++i) EXPECT_EQ(table.sample(rng), 0u);
}

TEST(AliasTable, RejectsBadWeights) {
  EXPECT_THROW(AliasTable(std::vector<double>{}), InputError);
  EXPECT_THROW(AliasTable(std::vector<double>{0, 0}), InputError);
  EXPECT_THROW(AliasTable(std::vector<double>{1, -1}), InputError);
  EXPECT_THROW(AliasTable(std::vector<double>{1, std::nan("")}), InputError);
}

}  // namespace
}  // namespace graspmap
