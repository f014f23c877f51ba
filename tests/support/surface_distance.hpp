#pragma once

// The distance from a point to a mesh's surface by brute force over every face: the tests'
// check of the SurfaceLocator's grid search and of contacts said to lie on a surface.

#include <algorithm>
#include <limits>

#include "graspmap/mesh/surface_locator.hpp"

namespace graspmap::test {

inline double brute_force_distance(const TriangleMesh& mesh, const Eigen::Vector3d& p) {
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t f = 0; f < mesh.num_faces(); ++f) {
    const Eigen::Vector3d q =
        closest_point_on_triangle(p, mesh.corner(f, 0), mesh.corner(f, 1), mesh.corner(f, 2));
    best = std::min(best, (q - p).norm());
  }
  return best;
}

}  // namespace graspmap::test
