#include "graspmap/mesh/mesh_simplification.hpp"

#include <meshoptimizer.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "graspmap/core/error.hpp"
#include "graspmap/mesh/surface_locator.hpp"

namespace graspmap {

namespace {

void validate(const TriangleMesh& mesh, const SimplifyOptions& options) {
  if (options.target_faces == 0 && options.max_error == 0.0)
    throw InputError("simplification needs a face count or an error bound");
  if (options.target_faces != 0 && options.target_faces < 4)
    throw InputError("a simplified mesh needs at least 4 faces (asked for " +
                     std::to_string(options.target_faces) + ")");
  if (options.target_faces >= mesh.num_faces())
    throw InputError("cannot simplify to " + std::to_string(options.target_faces) +
                     " faces: the mesh has " + std::to_string(mesh.num_faces()) +
                     " (plan on it as it is)");
  if (!std::isfinite(options.max_error) || options.max_error < 0.0)
    throw InputError("the simplification error bound must be a positive length in metres");
}

/// The faces' vertices renumbered in order of first use, so the copy holds only the vertices it
/// references (the simplifier keeps the original vertex buffer).
TriangleMesh compact(const TriangleMesh& mesh, const std::vector<unsigned int>& indices) {
  constexpr std::uint32_t kUnused = std::numeric_limits<std::uint32_t>::max();
  std::vector<std::uint32_t> renumbered(mesh.num_vertices(), kUnused);
  std::vector<Eigen::Vector3d> vertices;
  std::vector<Face> faces(indices.size() / 3);
  for (std::size_t i = 0; i < indices.size(); ++i) {
    std::uint32_t& slot = renumbered[indices[i]];
    if (slot == kUnused) {
      slot = static_cast<std::uint32_t>(vertices.size());
      vertices.push_back(mesh.vertices()[indices[i]]);
    }
    faces[i / 3][i % 3] = slot;
  }
  return TriangleMesh(std::move(vertices), std::move(faces));
}

double max_deviation(const TriangleMesh& original, const TriangleMesh& simplified) {
  const SurfaceLocator locator(simplified);
  double worst = 0.0;
  for (const Eigen::Vector3d& v : original.vertices())
    worst = std::max(worst, locator.closest(v).distance);
  for (std::size_t f = 0; f < original.num_faces(); ++f)
    worst = std::max(worst, locator.closest(original.face_centroid(f)).distance);
  return worst;
}

}  // namespace

SimplifiedMesh simplify_mesh(const TriangleMesh& mesh, const SimplifyOptions& options) {
  validate(mesh, options);
  std::vector<float> positions;
  positions.reserve(3 * mesh.num_vertices());
  for (const Eigen::Vector3d& v : mesh.vertices())
    for (int k = 0; k < 3; ++k) positions.push_back(static_cast<float>(v[k]));
  std::vector<unsigned int> indices;
  indices.reserve(3 * mesh.num_faces());
  for (const Face& face : mesh.faces()) indices.insert(indices.end(), face.begin(), face.end());

  // meshoptimizer's errors are relative to the mesh's extent (meshopt_simplifyScale).
  const float scale =
      meshopt_simplifyScale(positions.data(), mesh.num_vertices(), 3 * sizeof(float));
  const float target_error = options.max_error > 0.0 ? static_cast<float>(options.max_error / scale)
                                                     : std::numeric_limits<float>::max();
  std::vector<unsigned int> simplified(indices.size());
  float result_error = 0.0f;
  // Borders of open meshes (holes of a scan) stay where they are: collapsing them would move the
  // outline the planner's contacts must stay within.
  const std::size_t kept =
      meshopt_simplify(simplified.data(), indices.data(), indices.size(), positions.data(),
                       mesh.num_vertices(), 3 * sizeof(float), 3 * options.target_faces,
                       target_error, meshopt_SimplifyLockBorder, &result_error);
  simplified.resize(kept);
  if (kept < 3 * 4)
    throw InputError("simplification left " + std::to_string(kept / 3) +
                     " faces; ask for more faces or a smaller error bound");

  SimplifiedMesh result{compact(mesh, simplified), mesh.num_faces(), mesh.content_hash(), 0.0,
                        static_cast<double>(result_error) * scale};
  const bool was_closed = mesh.closed() && mesh.consistently_oriented();
  if (was_closed && !(result.mesh.closed() && result.mesh.consistently_oriented()))
    throw InputError("simplifying the closed mesh to " + std::to_string(result.mesh.num_faces()) +
                     " faces made it open or inconsistently oriented; ask for more faces");
  result.max_deviation = max_deviation(mesh, result.mesh);
  return result;
}

}  // namespace graspmap
