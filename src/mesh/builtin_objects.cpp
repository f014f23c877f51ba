#include "graspmap/mesh/builtin_objects.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>

#include "graspmap/core/error.hpp"
#include "mesh_builder.hpp"

namespace graspmap {

using detail::MeshBuilder;
using detail::ProfilePoint;
using detail::Ring;

namespace {

constexpr int kDefaultResolution = 48;
constexpr double kPi = std::numbers::pi;

// Edge length that keeps triangles of a revolved surface of radius r roughly equilateral.
double target_edge(double radius, int segments) {
  return 2.0 * kPi * radius / segments;
}

TriangleMesh make_sphere(int resolution) {
  constexpr double kRadius = 0.04;
  // Icosphere: subdivide until the edge is about the circumference / resolution.
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  std::vector<Eigen::Vector3d> v = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0},
                                    {0, -1, t}, {0, 1, t}, {0, -1, -t}, {0, 1, -t},
                                    {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  for (auto& p : v) p.normalize();
  std::vector<Face> f = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                         {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                         {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                         {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  const double edge0 = (v[0] - v[11]).norm();
  const int levels =
      std::max(1, static_cast<int>(std::ceil(std::log2(edge0 * resolution / (2.0 * kPi)) - 1e-9)));
  for (int level = 0; level < levels; ++level) {
    std::map<std::pair<std::uint32_t, std::uint32_t>, std::uint32_t> midpoint;
    auto middle = [&](std::uint32_t a, std::uint32_t b) {
      const auto key = std::minmax(a, b);
      const auto it = midpoint.find(key);
      if (it != midpoint.end()) return it->second;
      v.push_back((v[a] + v[b]).normalized());
      const auto index = static_cast<std::uint32_t>(v.size() - 1);
      midpoint.emplace(key, index);
      return index;
    };
    std::vector<Face> next;
    next.reserve(f.size() * 4);
    for (const Face& face : f) {
      const std::uint32_t ab = middle(face[0], face[1]);
      const std::uint32_t bc = middle(face[1], face[2]);
      const std::uint32_t ca = middle(face[2], face[0]);
      next.push_back({face[0], ab, ca});
      next.push_back({face[1], bc, ab});
      next.push_back({face[2], ca, bc});
      next.push_back({ab, bc, ca});
    }
    f = std::move(next);
  }
  for (auto& p : v) p *= kRadius;
  std::vector<std::uint16_t> parts(f.size(), 0);
  return TriangleMesh(std::move(v), std::move(f), std::move(parts), {"surface"});
}

// A closed tube swept along a planar arc in the x-z plane (centre `centre`, radius `radius`,
// angles from `from` to `to` measured from +x towards +z), with an elliptical cross-section of
// half-axes radial_half(u) in the arc's plane and lateral_half(u) along y, u in [0, 1], and flat
// end caps.
template <typename Radial, typename Lateral>
void sweep_arc(MeshBuilder& builder, const Eigen::Vector3d& centre, double radius, double from,
               double to, int around, double max_edge, Radial radial_half, Lateral lateral_half,
               std::uint16_t part) {
  const double length = std::abs(to - from) * radius;
  const int pieces = std::max(2, static_cast<int>(std::ceil(length / max_edge)));
  std::vector<Ring> rings;
  Eigen::Vector3d first_centre, last_centre;
  for (int k = 0; k <= pieces; ++k) {
    const double u = static_cast<double>(k) / pieces;
    const double angle = from + u * (to - from);
    const Eigen::Vector3d radial(std::cos(angle), 0.0, std::sin(angle));
    const Eigen::Vector3d c = centre + radius * radial;
    // Right-handed frame (T, N, B) along the curve: T the tangent, B = +y or -y so that
    // T x N = B with N = radial.
    const double sense = to > from ? 1.0 : -1.0;
    const Eigen::Vector3d tangent = sense * Eigen::Vector3d(-std::sin(angle), 0.0, std::cos(angle));
    const Eigen::Vector3d binormal = tangent.cross(radial);
    Ring ring(static_cast<std::size_t>(around));
    for (int j = 0; j < around; ++j) {
      const double theta = 2.0 * kPi * j / around;
      ring[static_cast<std::size_t>(j)] =
          builder.add_vertex(c + radial_half(u) * std::cos(theta) * radial +
                             lateral_half(u) * std::sin(theta) * binormal);
    }
    rings.push_back(std::move(ring));
    if (k == 0) first_centre = c;
    if (k == pieces) last_centre = c;
  }
  builder.connect_rings(rings, std::vector<std::uint16_t>(rings.size() - 1, part));
  builder.cap(rings.front(), first_centre, false, part);
  builder.cap(rings.back(), last_centre, true, part);
}

TriangleMesh make_banana(int resolution) {
  // A curved, tapered body: an arc of radius 12 cm over 1.7 rad (chord 18 cm, length 20.4 cm),
  // 3.6 cm thick in the middle, tapering to 8 mm stalk and tip.
  MeshBuilder builder({"body"});
  constexpr double kArcRadius = 0.12;
  constexpr double kSpan = 1.7;
  const double max_half = 0.018;
  auto half = [](double u) { return 0.004 + 0.014 * std::pow(std::sin(kPi * u), 0.8); };
  sweep_arc(builder, {0.0, 0.0, -kArcRadius}, kArcRadius, kPi / 2 + kSpan / 2, kPi / 2 - kSpan / 2,
            resolution, target_edge(max_half, resolution), half, half, 0);
  return std::move(builder).build();
}

TriangleMesh make_martini(int resolution) {
  enum : std::uint16_t { kBowlOuter, kBowlInner, kRim, kStem, kFoot };
  MeshBuilder builder({"bowl_outer", "bowl_inner", "rim", "stem", "foot"});
  // Profile counter-clockwise around the glass's cross-section: foot, stem, outer bowl cone up
  // to the rim, the 2.3 mm rim, and the inner cone down to a 3.5 mm flat bottom.
  const std::vector<ProfilePoint> profile = {{0.0, 0.0},      {0.035, 0.0},    {0.035, 0.003},
                                             {0.004, 0.010},  {0.004, 0.085},  {0.055, 0.170},
                                             {0.0527, 0.170}, {0.0035, 0.088}, {0.0, 0.088}};
  const std::vector<std::uint16_t> parts = {kFoot,      kFoot, kFoot,      kStem,
                                            kBowlOuter, kRim,  kBowlInner, kBowlInner};
  detail::revolve(builder, profile, parts, resolution, target_edge(0.03, resolution));
  return std::move(builder).build();
}

TriangleMesh make_mug(int resolution) {
  enum : std::uint16_t { kOuterWall, kInnerWall, kRim, kBottom, kInnerBottom, kHandle };
  MeshBuilder builder({"outer_wall", "inner_wall", "rim", "bottom", "inner_bottom", "handle"});
  constexpr double kRadius = 0.04, kHeight = 0.095, kWall = 0.005, kFloor = 0.006;
  const std::vector<ProfilePoint> profile = {{0.0, 0.0},
                                             {kRadius, 0.0},
                                             {kRadius, kHeight},
                                             {kRadius - kWall, kHeight},
                                             {kRadius - kWall, kFloor},
                                             {0.0, kFloor}};
  const std::vector<std::uint16_t> parts = {kBottom, kOuterWall, kRim, kInnerWall, kInnerBottom};
  const double edge = target_edge(kRadius, resolution);
  detail::revolve(builder, profile, parts, resolution, edge);
  // The handle: a D-shaped tube on a half circle of radius 3.3 cm in the x-z plane whose end caps
  // sit in the middle of the wall (x = 3.75 cm); its two closed surfaces overlap the wall there.
  const double middle_of_wall = kRadius - kWall / 2;
  sweep_arc(
      builder, {middle_of_wall, 0.0, kHeight / 2}, 0.033, -kPi / 2, kPi / 2,
      std::max(8, resolution / 2), edge, [](double) { return 0.005; }, [](double) { return 0.008; },
      kHandle);
  return std::move(builder).build();
}

TriangleMesh make_primitive(int resolution) {
  enum : std::uint16_t { kCube, kCylinder, kCone };
  MeshBuilder builder({"cube", "cylinder", "cone"});
  // Square rings need a vertex on each corner: round the resolution up to a multiple of 8.
  const int segments = (resolution + 7) / 8 * 8;
  constexpr double kHalfSide = 0.03, kSide = 0.06;
  constexpr double kCylinderRadius = 0.02, kCylinderTop = 0.10, kConeRadius = 0.03, kApex = 0.14;
  const std::vector<ProfilePoint> profile = {{0.0, 0.0, true},
                                             {kHalfSide, 0.0, true},
                                             {kHalfSide, kSide, true},
                                             {kCylinderRadius, kSide},
                                             {kCylinderRadius, kCylinderTop},
                                             {kConeRadius, kCylinderTop},
                                             {0.0, kApex}};
  const std::vector<std::uint16_t> parts = {kCube, kCube, kCube, kCylinder, kCone, kCone};
  detail::revolve(builder, profile, parts, segments, target_edge(kCylinderRadius, segments));
  return std::move(builder).build();
}

}  // namespace

const std::vector<std::string>& builtin_object_names() {
  static const std::vector<std::string> names = {"sphere", "banana", "martini", "mug", "primitive"};
  return names;
}

bool is_builtin_object(const std::string& name) {
  const auto& names = builtin_object_names();
  return std::find(names.begin(), names.end(), name) != names.end();
}

TriangleMesh make_builtin_object(const std::string& name, int resolution) {
  if (resolution == 0) resolution = kDefaultResolution;
  if (resolution < 8 || resolution > 512)
    throw InputError("resolution " + std::to_string(resolution) + " is outside [8, 512]");
  if (name == "sphere") return make_sphere(resolution);
  if (name == "banana") return make_banana(resolution);
  if (name == "martini") return make_martini(resolution);
  if (name == "mug") return make_mug(resolution);
  if (name == "primitive") return make_primitive(resolution);
  std::string known;
  for (const auto& n : builtin_object_names()) known += (known.empty() ? "" : ", ") + n;
  throw InputError("unknown built-in object '" + name + "' (known: " + known + ")");
}

}  // namespace graspmap
