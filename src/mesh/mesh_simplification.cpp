#include "graspmap/mesh/mesh_simplification.hpp"

#include <meshoptimizer.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <string>
#include <tuple>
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

/// Removes the folds edge collapses can leave on closed surfaces: two faces on the same three
/// vertices in opposite orientations (a zero-volume fin, measured at 179 pairs in 20,478 faces on
/// a 327,680-face icosphere), whose edges are then shared by four faces. Dropping both faces of
/// each pair leaves their neighbours sharing those edges again. Returns the faces dropped.
std::size_t drop_folds(std::vector<unsigned int>& indices) {
  struct Keyed {
    std::array<unsigned int, 3> sorted;
    bool even = false;  ///< orientation: an even permutation of the sorted order
    std::size_t face = 0;
  };
  const std::size_t faces = indices.size() / 3;
  std::vector<Keyed> keyed(faces);
  for (std::size_t f = 0; f < faces; ++f) {
    std::array<unsigned int, 3> v{indices[3 * f], indices[3 * f + 1], indices[3 * f + 2]};
    // Rotate the smallest index first (keeps the orientation); then the order of the other
    // two is the orientation.
    std::rotate(v.begin(), std::min_element(v.begin(), v.end()), v.end());
    const bool even = v[1] < v[2];
    if (!even) std::swap(v[1], v[2]);
    keyed[f] = {v, even, f};
  }
  std::sort(keyed.begin(), keyed.end(), [](const Keyed& a, const Keyed& b) {
    return std::tie(a.sorted, a.even, a.face) < std::tie(b.sorted, b.even, b.face);
  });
  std::vector<char> drop(faces, 0);
  std::size_t dropped = 0;
  for (std::size_t begin = 0; begin < faces;) {
    std::size_t end = begin;
    while (end < faces && keyed[end].sorted == keyed[begin].sorted) ++end;
    // Odd orientations come first in the group; pair them with the even ones.
    std::size_t odd = begin;
    while (odd < end && !keyed[odd].even) ++odd;
    const std::size_t pairs = std::min(odd - begin, end - odd);
    for (std::size_t k = 0; k < pairs; ++k) {
      drop[keyed[begin + k].face] = drop[keyed[odd + k].face] = 1;
      dropped += 2;
    }
    begin = end;
  }
  if (dropped == 0) return 0;
  std::size_t kept = 0;
  for (std::size_t f = 0; f < faces; ++f) {
    if (drop[f]) continue;
    std::copy_n(indices.begin() + static_cast<std::ptrdiff_t>(3 * f), 3,
                indices.begin() + static_cast<std::ptrdiff_t>(3 * kept));
    ++kept;
  }
  indices.resize(3 * kept);
  return dropped;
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
  const std::size_t folds = drop_folds(simplified);
  if (simplified.size() < 3 * 4)
    throw InputError("simplification left " + std::to_string(simplified.size() / 3) +
                     " faces; ask for more faces or a smaller error bound");

  SimplifiedMesh result{compact(mesh, simplified),
                        mesh.num_faces(),
                        mesh.content_hash(),
                        0.0,
                        static_cast<double>(result_error) * scale,
                        folds};
  const bool was_closed = mesh.closed() && mesh.consistently_oriented();
  if (was_closed && !(result.mesh.closed() && result.mesh.consistently_oriented()))
    throw InputError(
        "simplifying the closed mesh to " + std::to_string(result.mesh.num_faces()) +
        " faces left edges shared by more than two faces (meshoptimizer 0.18 folds some "
        "surfaces onto themselves at moderate ratios; fixed in later releases, its issue 699): "
        "try another face count, fewer faces usually work");
  result.max_deviation = max_deviation(mesh, result.mesh);
  return result;
}

}  // namespace graspmap
