#pragma once

// Simplification of a mesh for planning (meshoptimizer's edge-collapse simplifier): big scans
// plan on a copy with fewer faces, and the planner re-verifies its grasps on the original
// (planner/original_surface_check.hpp).

#include <cstddef>
#include <cstdint>

#include "graspmap/mesh/triangle_mesh.hpp"

namespace graspmap {

struct SimplifyOptions {
  /// Faces wanted (at least 4, fewer than the mesh has); 0 = no face target, only max_error.
  std::size_t target_faces = 0;
  /// Largest geometric error the simplifier may introduce (m, > 0); 0 = no bound, only
  /// target_faces. With both, simplification stops at whichever is reached first.
  double max_error = 0.0;
};

/// A simplified copy and how far it is from the mesh it was made from.
struct SimplifiedMesh {
  TriangleMesh mesh;
  std::size_t original_faces = 0;
  std::uint64_t original_hash = 0;  ///< TriangleMesh::content_hash() of the original
  /// The largest distance (m) from an original vertex or face centroid to the simplified
  /// surface, measured with exact closest-point queries (a one-sided Hausdorff distance sampled
  /// at those points; every simplified vertex is an original vertex, so the other side is 0 at
  /// the vertices).
  double max_deviation = 0.0;
  /// meshoptimizer's own error estimate (m), which bounds what it collapsed by its quadrics.
  double estimated_error = 0.0;
  /// Faces dropped after the collapses: pairs of faces on the same three vertices in opposite
  /// orientations (zero-volume folds the simplifier can leave, which would make the copy
  /// non-manifold). The copy can have that many faces fewer than asked for.
  std::size_t folded_faces = 0;
};

/// Collapses edges of `mesh` (cleaned: welded vertices) until options.target_faces faces remain
/// or the next collapse would exceed options.max_error, then drops the folds it left (above).
/// Vertices keep their exact coordinates
/// (a collapse moves one vertex onto another), borders of open meshes stay in place, part labels
/// are dropped (faces are new). InputError for bad options (neither bound, target_faces < 4 or
/// not below the mesh's faces, max_error not finite and positive) and when a closed,
/// consistently oriented mesh would not stay so: meshoptimizer 0.18 (Debian 12's) can leave
/// edges shared by four faces beyond the folds dropped here (a 327,680-face icosphere: none at
/// 2,000 or 5,000 faces, 2 to 38 such edges from 10,000 to 80,000), a defect fixed upstream
/// later; the caller is told to try another count.
SimplifiedMesh simplify_mesh(const TriangleMesh& mesh, const SimplifyOptions& options);

}  // namespace graspmap
