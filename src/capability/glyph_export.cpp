#include "graspmap/capability/glyph_export.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "graspmap/core/error.hpp"

namespace graspmap {

GlyphColouring glyph_colouring_from_name(const std::string& name) {
  if (name == "shapes") return GlyphColouring::shape;
  if (name == "sfe") return GlyphColouring::sfe;
  if (name == "index") return GlyphColouring::index;
  throw InputError("unknown export '" + name + "': use shapes, sfe or index");
}

namespace {

using Colour = std::array<std::uint8_t, 3>;

Colour shape_colour(ShapeKind kind) {
  switch (kind) {
    case ShapeKind::sphere:
      return {40, 170, 60};
    case ShapeKind::cone:
      return {220, 120, 30};
    case ShapeKind::cylinder:
      return {40, 110, 220};
    case ShapeKind::band:
      return {170, 50, 190};
    case ShapeKind::empty:
      break;
  }
  return {128, 128, 128};
}

/// Grey ramp of the paper's Fig. 7: SFE 0 light grey, 100 (and above) dark grey.
Colour sfe_colour(double sfe) {
  const double t = std::clamp(sfe / 100.0, 0.0, 1.0);
  const auto grey = static_cast<std::uint8_t>(std::lround(220.0 - 190.0 * t));
  return {grey, grey, grey};
}

/// Blue (index 0) through green to red (index 100).
Colour index_colour(double index) {
  const double t = std::clamp(index / 100.0, 0.0, 1.0);
  const double r = std::clamp(2.0 * t - 0.5, 0.0, 1.0);
  const double g = 1.0 - std::abs(2.0 * t - 1.0);
  const double b = std::clamp(1.5 - 2.0 * t, 0.0, 1.0);
  return {static_cast<std::uint8_t>(std::lround(255 * r)),
          static_cast<std::uint8_t>(std::lround(255 * g)),
          static_cast<std::uint8_t>(std::lround(255 * b))};
}

class GlyphBuilder {
 public:
  explicit GlyphBuilder(int segments) : segments_(std::max(segments, 3)) {}

  /// A triangle fan from `apex` to the circle of directions at polar angle `polar` from `axis`.
  void cone(const Eigen::Vector3d& apex, const Eigen::Vector3d& axis, double polar, double radius) {
    const auto [u, v] = basis(axis);
    const auto apex_index = add(apex);
    const auto first = static_cast<std::uint32_t>(vertices_.size());
    for (int j = 0; j < segments_; ++j) add(apex + radius * direction(axis, u, v, polar, j));
    for (int j = 0; j < segments_; ++j)
      faces_.push_back({apex_index, first + static_cast<std::uint32_t>(j),
                        first + static_cast<std::uint32_t>((j + 1) % segments_)});
  }

  /// The zone of the sphere of `radius` around `centre` between polar angles `from` and `to`.
  void zone(const Eigen::Vector3d& centre, const Eigen::Vector3d& axis, double from, double to,
            double radius) {
    const auto [u, v] = basis(axis);
    const auto first = static_cast<std::uint32_t>(vertices_.size());
    for (double polar : {from, to})
      for (int j = 0; j < segments_; ++j) add(centre + radius * direction(axis, u, v, polar, j));
    const auto n = static_cast<std::uint32_t>(segments_);
    for (std::uint32_t j = 0; j < n; ++j) {
      const std::uint32_t next = (j + 1) % n;
      faces_.push_back({first + j, first + next, first + n + next});
      faces_.push_back({first + j, first + n + next, first + n + j});
    }
  }

  void octahedron(const Eigen::Vector3d& centre, double radius) {
    const auto first = static_cast<std::uint32_t>(vertices_.size());
    for (int axis = 0; axis < 3; ++axis)
      for (double sign : {1.0, -1.0}) add(centre + sign * radius * Eigen::Vector3d::Unit(axis));
    // Vertices: +x -x +y -y +z -z, faces counter-clockwise seen from outside.
    const std::uint32_t faces[8][3] = {{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4},
                                       {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}};
    for (const auto& f : faces) faces_.push_back({first + f[0], first + f[1], first + f[2]});
  }

  void cube(const Eigen::Vector3d& centre, double half) {
    const auto first = static_cast<std::uint32_t>(vertices_.size());
    for (int k = 0; k < 8; ++k)
      add(centre + half * Eigen::Vector3d(k & 1 ? 1 : -1, k & 2 ? 1 : -1, k & 4 ? 1 : -1));
    const std::uint32_t faces[12][3] = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6},
                                        {0, 1, 4}, {1, 5, 4}, {2, 6, 3}, {3, 6, 7},
                                        {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
    for (const auto& f : faces) faces_.push_back({first + f[0], first + f[1], first + f[2]});
  }

  std::size_t face_count() const { return faces_.size(); }
  TriangleMesh finish() { return TriangleMesh(std::move(vertices_), std::move(faces_)); }

 private:
  static std::pair<Eigen::Vector3d, Eigen::Vector3d> basis(const Eigen::Vector3d& axis) {
    const Eigen::Vector3d helper =
        std::abs(axis.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
    const Eigen::Vector3d u = helper.cross(axis).normalized();
    return {u, axis.cross(u)};
  }
  Eigen::Vector3d direction(const Eigen::Vector3d& axis, const Eigen::Vector3d& u,
                            const Eigen::Vector3d& v, double polar, int j) const {
    const double phi = 2.0 * std::numbers::pi * j / segments_;
    return std::cos(polar) * axis + std::sin(polar) * (std::cos(phi) * u + std::sin(phi) * v);
  }
  std::uint32_t add(const Eigen::Vector3d& p) {
    vertices_.push_back(p);
    return static_cast<std::uint32_t>(vertices_.size() - 1);
  }

  int segments_;
  std::vector<Eigen::Vector3d> vertices_;
  std::vector<Face> faces_;
};

}  // namespace

std::vector<GlyphInstance> capability_glyph_instances(const CapabilityMap& map) {
  std::vector<GlyphInstance> glyphs;
  for (std::size_t v = 0; v < map.size(); ++v) {
    const Shape& shape = map.shape(v);
    if (shape.kind == ShapeKind::empty) continue;
    glyphs.push_back({v, shape.kind, map.grid().center(v), shape.axis, shape.angle});
  }
  return glyphs;
}

Colour glyph_colour(const CapabilityMap& map, std::size_t voxel, GlyphColouring colouring) {
  switch (colouring) {
    case GlyphColouring::shape:
      return shape_colour(map.shape(voxel).kind);
    case GlyphColouring::sfe:
      return sfe_colour(map.sfe(voxel));
    case GlyphColouring::index:
      break;
  }
  return index_colour(map.reachability_index(voxel));
}

TriangleMesh capability_glyphs(const CapabilityMap& map, const GlyphOptions& options,
                               FaceAttributes& attributes) {
  if (!(options.scale > 0.0 && options.scale <= 1.0))
    throw InputError("glyph scale must be within (0, 1]");
  GlyphBuilder builder(options.segments);
  std::vector<double> shape_scalar, sfe_scalar, index_scalar;
  attributes.colors.clear();
  attributes.scalars.clear();
  const double radius = options.scale * map.grid().edge();
  for (const GlyphInstance& glyph : capability_glyph_instances(map)) {
    const Eigen::Vector3d& centre = glyph.centre;
    const std::size_t before = builder.face_count();
    // The sphere points of reachable z-axes lie at centre - radius * z: draw the shape there.
    const Eigen::Vector3d towards_points = -glyph.axis;
    if (options.cubes) {
      builder.cube(centre, radius);
    } else if (glyph.kind == ShapeKind::sphere) {
      builder.octahedron(centre, radius);
    } else if (glyph.kind == ShapeKind::cone) {
      builder.cone(centre, towards_points, glyph.angle, radius);
    } else if (glyph.kind == ShapeKind::cylinder) {
      builder.cone(centre, towards_points, glyph.angle, radius);
      builder.cone(centre, glyph.axis, glyph.angle, radius);
    } else {
      builder.zone(centre, glyph.axis, std::numbers::pi / 2 - glyph.angle,
                   std::numbers::pi / 2 + glyph.angle, radius);
    }
    const Colour colour = glyph_colour(map, glyph.voxel, options.colouring);
    for (std::size_t f = before; f < builder.face_count(); ++f) {
      attributes.colors.push_back(colour);
      shape_scalar.push_back(static_cast<double>(glyph.kind));
      sfe_scalar.push_back(map.sfe(glyph.voxel));
      index_scalar.push_back(map.reachability_index(glyph.voxel));
    }
  }
  if (builder.face_count() == 0)
    throw InputError("the capability map has no reachable voxel to export");
  attributes.scalars = {{"shape", std::move(shape_scalar)},
                        {"sfe", std::move(sfe_scalar)},
                        {"index", std::move(index_scalar)}};
  return builder.finish();
}

}  // namespace graspmap
