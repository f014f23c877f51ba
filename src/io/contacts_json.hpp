#pragma once

// The contacts file of `graspmap quality`: {"grasps": [{"points": [[x,y,z], ...], "normals":
// [[x,y,z], ...]}, ...]}. Internal (src/io, not installed), beside the other JSON forms.

#include <filesystem>
#include <vector>

#include "graspmap/mesh/triangle_mesh.hpp"
#include "graspmap/wrench/contact.hpp"

namespace graspmap {

/// Every grasp of the file as contacts on `mesh`, its points multiplied by `scale` (the mesh
/// file's units to metres). Reads and checks every grasp before returning any, so bad input never
/// leaves partial output: FileError for a missing file or malformed JSON, InputError naming the
/// grasp and point for a point that is not 3 finite numbers, an empty grasp, normals that do not
/// match the points or a contact surface_contact refuses (off the surface, inward normal).
std::vector<std::vector<Contact>> read_contact_grasps(const std::filesystem::path& path,
                                                      const TriangleMesh& mesh, double scale);

}  // namespace graspmap
