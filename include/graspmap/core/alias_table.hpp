#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "graspmap/core/random.hpp"

namespace graspmap {

/// Walker's alias method (Vose's construction): O(n) to build, O(1) per draw.
class AliasTable {
 public:
  AliasTable() = default;
  /// Weights must be finite and non-negative with a positive sum (else InputError).
  explicit AliasTable(std::span<const double> weights);

  std::size_t size() const { return probability_.size(); }
  bool empty() const { return probability_.empty(); }

  /// Index drawn with probability weight[i] / sum(weights).
  std::size_t sample(Rng& rng) const {
    const std::size_t column = rng.below(probability_.size());
    return rng.uniform() < probability_[column] ? column : alias_[column];
  }

  /// The normalised probability of index i (for tests and export).
  double probability(std::size_t i) const { return normalized_[i]; }

 private:
  std::vector<double> probability_;
  std::vector<std::uint32_t> alias_;
  std::vector<double> normalized_;
};

}  // namespace graspmap
