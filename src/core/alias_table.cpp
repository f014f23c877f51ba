#include "graspmap/core/alias_table.hpp"

#include <cmath>
#include <limits>
#include <string>

#include "graspmap/core/error.hpp"

namespace graspmap {

AliasTable::AliasTable(std::span<const double> weights) {
  const std::size_t n = weights.size();
  if (n == 0) throw InputError("alias table: no weights");
  if (n > std::numeric_limits<std::uint32_t>::max())
    throw InputError("alias table: too many weights");
  double total = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(weights[i]) || weights[i] < 0.0)
      throw InputError("alias table: weight " + std::to_string(i) + " is negative or not finite");
    total += weights[i];
  }
  if (!(total > 0.0) || !std::isfinite(total)) throw InputError("alias table: weights sum to zero");

  normalized_.resize(n);
  probability_.assign(n, 0.0);
  alias_.assign(n, 0);
  std::vector<double> scaled(n);
  std::vector<std::uint32_t> small;
  std::vector<std::uint32_t> large;
  for (std::size_t i = 0; i < n; ++i) {
    normalized_[i] = weights[i] / total;
    scaled[i] = normalized_[i] * static_cast<double>(n);
    (scaled[i] < 1.0 ? small : large).push_back(static_cast<std::uint32_t>(i));
  }
  while (!small.empty() && !large.empty()) {
    const std::uint32_t s = small.back();
    small.pop_back();
    const std::uint32_t l = large.back();
    probability_[s] = scaled[s];
    alias_[s] = l;
    scaled[l] = (scaled[l] + scaled[s]) - 1.0;
    if (scaled[l] < 1.0) {
      large.pop_back();
      small.push_back(l);
    }
  }
  // What is left has probability one up to rounding (Vose's numerically stable ending).
  for (std::uint32_t i : large) probability_[i] = 1.0;
  for (std::uint32_t i : small) probability_[i] = 1.0;
  for (std::size_t i = 0; i < n; ++i)
    if (probability_[i] >= 1.0) alias_[i] = static_cast<std::uint32_t>(i);
}

}  // namespace graspmap
