#pragma once

#include <cstddef>
#include <string>

#include "graspmap/mesh/triangle_mesh.hpp"

namespace graspmap {

/// What cleaning changed; reported to the user after loading.
struct RepairReport {
  std::size_t merged_vertices = 0;        ///< vertices equal to an earlier one, merged
  std::size_t degenerate_faces = 0;       ///< zero-area faces or faces with a repeated index
  std::size_t duplicate_faces = 0;        ///< faces with the same three vertices as an earlier one
  std::size_t unreferenced_vertices = 0;  ///< vertices used by no face, dropped
  bool any() const {
    return merged_vertices + degenerate_faces + duplicate_faces + unreferenced_vertices > 0;
  }
};

struct CleanOptions {
  /// Vertices closer than this fraction of the bounding-box diagonal are merged. Exact duplicates
  /// (as in STL files, where every triangle repeats its corners) always are.
  double merge_tolerance = 1e-9;
  /// Faces with area below this fraction of the squared bounding-box diagonal are degenerate.
  double degenerate_area = 1e-14;
};

/// Merges duplicate vertices, drops degenerate and duplicate faces and unreferenced vertices.
/// Part labels follow their faces. Throws InputError when no face survives ("all faces
/// degenerate").
TriangleMesh clean_mesh(const TriangleMesh& mesh, RepairReport& report,
                        const CleanOptions& options = {});

}  // namespace graspmap
