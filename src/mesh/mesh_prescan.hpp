#pragma once

// Internal to the mesh module: a structural check of PLY, OFF, STL and glTF files before
// Assimp reads them (OBJ files have their own reader, obj_reader.cpp, which checks as it reads).
// Assimp 5.2 trusts what a file declares: it loops forever on a PLY header
// without end_header, allocates whatever a binary PLY list count says (gigabytes for a 30-byte
// file), allocates what a GLB chunk length says, leaks on a non-base64 data URI,
// clamps out-of-range OFF indices to the last vertex, reads missing ASCII PLY values as zeros
// and drops an STL facet's fourth vertex, all without an error. The check walks the file as the
// format lays it out and throws FileError at the first thing that cannot be right.

#include <string>

namespace graspmap::detail {

/// `ext` is the lower-case extension with its dot; formats without a check pass.
void prescan_mesh_file(const std::string& path, const std::string& ext);

}  // namespace graspmap::detail
