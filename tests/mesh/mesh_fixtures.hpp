#pragma once

#include <vector>

#include "graspmap/mesh/triangle_mesh.hpp"

namespace graspmap::test {

/// The unit cube [0,1]^3 as 12 outward-oriented triangles: area 6, volume 1, centroid 0.5.
inline TriangleMesh unit_cube() {
  std::vector<Eigen::Vector3d> v = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0},
                                    {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
  std::vector<Face> f = {{0, 2, 1}, {0, 3, 2}, {4, 5, 6}, {4, 6, 7}, {0, 1, 5}, {0, 5, 4},
                         {1, 2, 6}, {1, 6, 5}, {2, 3, 7}, {2, 7, 6}, {3, 0, 4}, {3, 4, 7}};
  return TriangleMesh(std::move(v), std::move(f));
}

}  // namespace graspmap::test
