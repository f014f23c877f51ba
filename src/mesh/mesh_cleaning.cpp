#include "graspmap/mesh/mesh_cleaning.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>
#include <set>
#include <unordered_map>

#include "graspmap/core/error.hpp"

namespace graspmap {

namespace {

// Grid cell of a point for tolerance-based merging.
struct CellKey {
  std::int64_t x, y, z;
  bool operator==(const CellKey&) const = default;
};
struct CellHash {
  std::size_t operator()(const CellKey& k) const {
    return std::hash<std::int64_t>()(k.x * 73856093LL ^ k.y * 19349663LL ^ k.z * 83492791LL);
  }
};

// Maps every vertex to the first earlier vertex within `tolerance` (or itself).
std::vector<std::uint32_t> merge_map(const std::vector<Eigen::Vector3d>& vertices,
                                     double tolerance) {
  std::vector<std::uint32_t> representative(vertices.size());
  const double cell = tolerance > 0.0 ? 2.0 * tolerance : 1.0;
  std::unordered_map<CellKey, std::vector<std::uint32_t>, CellHash> grid;
  grid.reserve(vertices.size());
  auto cell_of = [cell](const Eigen::Vector3d& p) {
    return CellKey{static_cast<std::int64_t>(std::floor(p.x() / cell)),
                   static_cast<std::int64_t>(std::floor(p.y() / cell)),
                   static_cast<std::int64_t>(std::floor(p.z() / cell))};
  };
  for (std::uint32_t i = 0; i < vertices.size(); ++i) {
    const CellKey home = cell_of(vertices[i]);
    std::uint32_t found = i;
    for (std::int64_t dx = -1; dx <= 1 && found == i; ++dx)
      for (std::int64_t dy = -1; dy <= 1 && found == i; ++dy)
        for (std::int64_t dz = -1; dz <= 1 && found == i; ++dz) {
          const auto it = grid.find({home.x + dx, home.y + dy, home.z + dz});
          if (it == grid.end()) continue;
          for (std::uint32_t j : it->second)
            if ((vertices[j] - vertices[i]).norm() <= tolerance) {
              found = j;
              break;
            }
        }
    representative[i] = found;
    if (found == i) grid[home].push_back(i);
  }
  return representative;
}

}  // namespace

TriangleMesh clean_mesh(const TriangleMesh& mesh, RepairReport& report,
                        const CleanOptions& options) {
  report = RepairReport{};
  const auto& vertices = mesh.vertices();
  const double diagonal = mesh.bounds().diagonal().norm();
  const std::vector<std::uint32_t> representative =
      merge_map(vertices, options.merge_tolerance * diagonal);
  for (std::uint32_t i = 0; i < representative.size(); ++i)
    if (representative[i] != i) ++report.merged_vertices;

  const double min_area = options.degenerate_area * diagonal * diagonal;
  std::vector<Face> faces;
  std::vector<std::uint16_t> parts;
  faces.reserve(mesh.num_faces());
  std::set<std::array<std::uint32_t, 3>> seen_exact;
  for (std::size_t f = 0; f < mesh.num_faces(); ++f) {
    Face face = mesh.face(f);
    for (auto& index : face) index = representative[index];
    const bool repeated = face[0] == face[1] || face[1] == face[2] || face[0] == face[2];
    const double area =
        0.5 *
        (vertices[face[1]] - vertices[face[0]]).cross(vertices[face[2]] - vertices[face[0]]).norm();
    if (repeated || !(area > min_area)) {
      ++report.degenerate_faces;
      continue;
    }
    std::array<std::uint32_t, 3> sorted = face;
    std::sort(sorted.begin(), sorted.end());
    if (!seen_exact.insert(sorted).second) {
      ++report.duplicate_faces;
      continue;
    }
    faces.push_back(face);
    if (!mesh.face_parts().empty()) parts.push_back(mesh.face_part(f));
  }
  if (faces.empty()) throw InputError("all faces are degenerate (zero area)");

  // Compact the vertices that faces still use, in their original order.
  std::vector<std::uint32_t> new_index(vertices.size(), UINT32_MAX);
  for (const Face& face : faces)
    for (std::uint32_t index : face) new_index[index] = 0;
  std::vector<Eigen::Vector3d> kept;
  kept.reserve(vertices.size());
  for (std::uint32_t i = 0; i < vertices.size(); ++i) {
    if (new_index[i] == UINT32_MAX) {
      if (representative[i] == i) ++report.unreferenced_vertices;
      continue;
    }
    new_index[i] = static_cast<std::uint32_t>(kept.size());
    kept.push_back(vertices[i]);
  }
  for (Face& face : faces)
    for (auto& index : face) index = new_index[index];
  return TriangleMesh(std::move(kept), std::move(faces), std::move(parts), mesh.part_names());
}

}  // namespace graspmap
