#pragma once

#include <cstdint>
#include <vector>

#include "graspmap/core/random.hpp"
#include "graspmap/grasp_map/grasp_map.hpp"
#include "graspmap/mesh/triangle_mesh.hpp"

namespace graspmap::test {

/// A flat n x n grid of unit squares in the z = 0 plane, two triangles each (2 n^2 faces of
/// area 1/2), so areas and neighbourhoods are known by hand. `lift` moves vertex 0 up, giving a
/// mesh of the same size but other content.
inline TriangleMesh grid_mesh(int n, double lift = 0.0) {
  std::vector<Eigen::Vector3d> vertices;
  for (int y = 0; y <= n; ++y)
    for (int x = 0; x <= n; ++x) vertices.emplace_back(x, y, 0.0);
  vertices[0].z() = lift;
  std::vector<Face> faces;
  const auto at = [n](int x, int y) { return static_cast<std::uint32_t>(y * (n + 1) + x); };
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) {
      faces.push_back({at(x, y), at(x + 1, y), at(x + 1, y + 1)});
      faces.push_back({at(x, y), at(x + 1, y + 1), at(x, y + 1)});
    }
  return TriangleMesh(std::move(vertices), std::move(faces));
}

inline GraspMapParameters test_parameters() {
  GraspMapParameters parameters;
  parameters.hand_name = "test-hand";
  parameters.hand_fingerprint = 0x1234abcdULL;
  return parameters;
}

/// A grasp as the map sees it.
struct TestGrasp {
  std::vector<std::size_t> faces;
  double quality = 0.0;
};

/// `count` random grasps of `fingers` contacts on faces [0, faces), some contacts sharing a face,
/// with qualities that are not dyadic (so rounding order would show).
inline std::vector<TestGrasp> random_grasps(std::size_t count, std::size_t faces, int fingers,
                                            std::uint64_t seed) {
  Rng rng(seed);
  std::vector<TestGrasp> grasps(count);
  for (TestGrasp& grasp : grasps) {
    for (int k = 0; k < fingers; ++k) grasp.faces.push_back(rng.below(faces));
    grasp.quality = 0.1 * rng.uniform() + rng.uniform() / 3.0;
  }
  return grasps;
}

/// A map of `mesh` with grasps and candidates (the grasps plus as many rejected ones) of one run.
inline GraspMap random_map(const TriangleMesh& mesh, std::size_t count, std::uint64_t seed) {
  GraspMap map(mesh, test_parameters());
  map.add_run({seed, 3 * count});
  for (const TestGrasp& grasp : random_grasps(count, mesh.num_faces(), 4, seed)) {
    map.add_grasp(grasp.faces, grasp.quality);
    map.add_candidate(grasp.faces);
  }
  for (const TestGrasp& rejected : random_grasps(count, mesh.num_faces(), 4, seed + 1000))
    map.add_candidate(rejected.faces);
  return map;
}

}  // namespace graspmap::test
