#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "graspmap/capability/capability_map.hpp"
#include "graspmap/mesh/mesh_io.hpp"
#include "graspmap/mesh/triangle_mesh.hpp"

namespace graspmap {

/// What the export colours by: the shape type, the shape fit error (grey: light = 0, dark = 100,
/// as the paper's Fig. 7) or the reachability index (blue = 0 to red = 100).
enum class GlyphColouring { shape, sfe, index };

/// InputError unless `name` is "shapes", "sfe" or "index".
GlyphColouring glyph_colouring_from_name(const std::string& name);

struct GlyphOptions {
  GlyphColouring colouring = GlyphColouring::shape;
  bool cubes = false;   ///< a cube per voxel instead of its shape (the paper's Fig. 7)
  int segments = 12;    ///< around each cone, cylinder and band
  double scale = 0.45;  ///< glyph radius as a fraction of the voxel edge
};

/// The paper's Fig. 5 and 7 as a mesh: one glyph per non-empty voxel, at its centre. A cone of
/// TCP z-axes within angle a of axis d is drawn as the cone of those directions seen from the
/// centre, opening towards -d (where the hand comes from); a cylinder as two such cones; a band
/// as the spherical zone between the angles pi/2 -+ a from d; a sphere as a small octahedron.
/// Face colours and the per-face scalars "shape", "sfe" and "index" go to `attributes`.
TriangleMesh capability_glyphs(const CapabilityMap& map, const GlyphOptions& options,
                               FaceAttributes& attributes);

/// A glyph of capability_glyphs without its mesh: a non-empty voxel's shape at its centre (what
/// the viewer page draws as an instance of a unit shape).
struct GlyphInstance {
  std::size_t voxel = 0;
  ShapeKind kind = ShapeKind::empty;
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();  ///< the shape's axis (unit)
  double angle = 0.0;                               ///< its opening angle, radians
};

/// The glyphs capability_glyphs draws, in its order (the map's non-empty voxels by index).
std::vector<GlyphInstance> capability_glyph_instances(const CapabilityMap& map);

/// The colour capability_glyphs gives the faces of voxel `voxel`'s glyph.
std::array<std::uint8_t, 3> glyph_colour(const CapabilityMap& map, std::size_t voxel,
                                         GlyphColouring colouring);

}  // namespace graspmap
