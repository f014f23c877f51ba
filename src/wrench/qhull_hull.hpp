#pragma once

#include <span>
#include <vector>

#include "graspmap/wrench/wrench_set.hpp"

namespace graspmap::detail {

/// A supporting hyperplane of a hull: normal . x + offset <= 0 inside, |normal| = 1.
struct HullFacet {
  Wrench normal;
  double offset;
};

struct HullRequest {
  bool facets = true;
  bool vertices = false;
  bool volume = false;
};

struct Hull {
  std::vector<HullFacet> facets;
  std::vector<int> vertices;  ///< indices into the input points
  double volume = 0.0;
};

/// The 6-D convex hull of `points` by Qhull's reentrant C API, without joggle (Qhull's default
/// merging of coplanar facets). Each call has its own qhT, so calls on different
/// threads are independent. Qhull's longjmp error exits are caught inside this function and its
/// messages captured; a failure throws graspmap::Error with Qhull's message. The points must
/// span 6-D (check with greedy_affine_simplex first).
Hull qhull_hull(std::span<const Wrench> points, const HullRequest& request);

}  // namespace graspmap::detail
