#pragma once

#include <filesystem>
#include <span>

#include "graspmap/hand/hand_configuration.hpp"
#include "graspmap/hand/hand_model.hpp"
#include "graspmap/mesh/triangle_mesh.hpp"

namespace graspmap {

/// Triangle mesh of one link's geometry (`shapes`: URDF collision or visual primitives and
/// meshes) in the link's frame, each shape at its origin; boxes, cylinders and spheres
/// tessellated as in hand_mesh. FileError/InputError from load_mesh for a mesh that does not load.
TriangleMesh link_geometry_mesh(std::span<const LinkShape> shapes);

/// Triangle mesh of the hand in one configuration, object frame: every link's geometry (the
/// descriptor's collision or visual source; boxes, cylinders and spheres tessellated), one part
/// per link that has geometry, named after the link.
TriangleMesh hand_mesh(const HandModel& hand, const HandConfiguration& configuration);

/// Object + hand in its planned configuration for the given grasps, as one PLY (written
/// atomically) with a per-face part index: object = 0, then for each grasp one part per link
/// with geometry (grasp-major order). Part names are "object" and "grasp<k>/<link>". The PLY's
/// faces are coloured (object grey, each grasp its own colour) so MeshLab/Blender can show it.
void export_scene(const std::filesystem::path& path, const TriangleMesh& object,
                  const HandModel& hand, std::span<const HandConfiguration> grasps);

/// Part names of the fingertip markers start with this, then the finger's name.
inline constexpr const char* kPadPartPrefix = "pad/";

/// The hand alone in `configuration`, to check a descriptor by eye: one part per link with
/// geometry, named after the link, and per fingertip a marker part "pad/<finger>": the contact
/// sphere, and a rod from its centre along the direction the pad pushes (4 radii long, at least
/// 1 cm). Fingers push where their rods point. InputError when the configuration does not have
/// one joint vector per finger.
TriangleMesh hand_with_pads_mesh(const HandModel& hand, const HandConfiguration& configuration);

/// hand_with_pads_mesh as a PLY (written atomically): links grey, markers red. Returns the mesh
/// written.
TriangleMesh export_hand(const std::filesystem::path& path, const HandModel& hand,
                         const HandConfiguration& configuration);

}  // namespace graspmap
