#pragma once

#include <array>
#include <span>
#include <vector>

#include "graspmap/wrench/wrench_set.hpp"

namespace graspmap::detail {

/// Seven wrenches chosen greedily to span as much of wrench space as possible: v0 farthest from
/// the centroid, then each next one farthest from the affine hull of those before it.
///
/// `flatness` is the distance of the seventh from the 5-flat through the first six. Greedy choice
/// means every wrench lies within `flatness` of that flat, so the GWS fits in a slab of width
/// 2 * flatness and epsilon <= flatness: a set with flatness <= kInteriorTolerance cannot be force
/// closure. Both backends use this one test for rank-deficient wrench sets.
struct AffineSimplex {
  std::array<int, 7> indices{};
  double flatness = 0.0;
};

/// `residuals` is scratch memory (one per point), reused across calls.
AffineSimplex greedy_affine_simplex(std::span<const Wrench> points, std::vector<Wrench>& residuals);

}  // namespace graspmap::detail
