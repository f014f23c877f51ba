#pragma once

#include <filesystem>
#include <span>

#include "graspmap/hand/hand_configuration.hpp"
#include "graspmap/hand/hand_model.hpp"
#include "graspmap/mesh/triangle_mesh.hpp"

namespace graspmap {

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

}  // namespace graspmap
