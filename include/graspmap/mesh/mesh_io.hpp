#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "graspmap/mesh/mesh_cleaning.hpp"
#include "graspmap/mesh/triangle_mesh.hpp"

namespace graspmap {

struct LoadOptions {
  /// Factor from the file's units to metres (0.01 for a mesh in centimetres).
  double scale = 1.0;
  CleanOptions clean;
};

/// Factor to metres for a unit name: "m", "cm", "mm" (InputError otherwise).
double unit_scale(const std::string& unit);

struct LoadedMesh {
  TriangleMesh mesh;
  RepairReport repairs;
  std::string source;  ///< file path or "builtin:NAME"
};

/// Loads OBJ, STL (ASCII and binary), PLY, OFF or glTF through Assimp, scales it to metres and
/// cleans it. Throws FileError (naming the file and the problem) on a missing, unreadable,
/// truncated or malformed file, NaN/Inf coordinates, out-of-range indices, an empty mesh or a mesh
/// whose faces are all degenerate.
LoadedMesh load_mesh(const std::filesystem::path& path, const LoadOptions& options = {});

/// A built-in object name (see builtin_object_names()) or a mesh file. A name that is both a
/// built-in and an existing file is read as the file. Built-in objects ignore options.scale.
LoadedMesh load_object(const std::string& name_or_path, const LoadOptions& options = {},
                       int resolution = 0);

/// Per-face data written to PLY files so MeshLab and Blender can show it.
struct FaceAttributes {
  std::vector<std::array<std::uint8_t, 3>> colors;                   ///< empty or one per face
  std::vector<std::pair<std::string, std::vector<double>>> scalars;  ///< name, one per face
};

/// Writes OBJ, STL (binary) or PLY (binary little-endian; with face colours and scalar properties
/// when given) chosen by the extension, atomically. PLY also stores the part label per face.
void save_mesh(const TriangleMesh& mesh, const std::filesystem::path& path,
               const FaceAttributes& attributes = {});

}  // namespace graspmap
