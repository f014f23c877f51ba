#pragma once

// Internal to the mesh module: the two readers behind load_mesh. OBJ files are read by our own
// streaming reader (obj_reader.cpp); the other formats by Assimp after the pre-scan
// (mesh_prescan.hpp). Both give the mesh as the file holds it, before scaling and cleaning.

#include <cstddef>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "graspmap/mesh/mesh_cleaning.hpp"
#include "graspmap/mesh/triangle_mesh.hpp"

namespace graspmap::detail {

/// Vertices and triangles in the file's units, before cleaning.
struct RawMesh {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<Face> faces;
  std::size_t skipped_primitives = 0;     ///< lines and points, which are not surfaces
  std::size_t unreferenced_vertices = 0;  ///< vertices no face names, left out by the reader
};

/// Throws InputError unless the arrays make a mesh: vertices and faces, finite coordinates, every
/// index naming a vertex (what TriangleMesh's constructor checks; triangle_mesh.cpp).
void check_mesh_arrays(const std::vector<Eigen::Vector3d>& vertices,
                       const std::vector<Face>& faces);

/// clean_mesh for a mesh's arrays as a file holds them (checked by check_mesh_arrays): the same
/// result as cleaning TriangleMesh(vertices, faces), without deriving that raw mesh's normals,
/// areas and topology, which cleaning does not use (0.6 s at 1.3M triangles; mesh_cleaning.cpp).
TriangleMesh clean_mesh_arrays(std::vector<Eigen::Vector3d> vertices, std::vector<Face> faces,
                               RepairReport& report, const CleanOptions& options);

/// Reads an OBJ file in one buffered pass. The result is the mesh Assimp 5.2 gave (with
/// aiProcess_Triangulate) after cleaning: the same float coordinates, vertices in the order the
/// faces first name them, the same triangles of quads (see obj_reader.cpp for polygons of five
/// or more corners). Throws FileError naming the file, the line and the problem.
RawMesh read_obj(const std::string& path);

/// Reads any format Assimp knows (STL, PLY, OFF, glTF/GLB; OBJ only for the tests that compare
/// the two readers). Throws FileError when Assimp cannot read the file.
RawMesh read_with_assimp(const std::string& path);

}  // namespace graspmap::detail
