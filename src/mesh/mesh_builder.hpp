#pragma once

// Internal to the mesh module: building blocks for the built-in objects.

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "graspmap/mesh/triangle_mesh.hpp"

namespace graspmap::detail {

/// A ring of vertex indices around an axis; a ring of one vertex is a pole.
using Ring = std::vector<std::uint32_t>;

/// Accumulates vertices and labelled faces of a closed surface built from rings.
class MeshBuilder {
 public:
  explicit MeshBuilder(std::vector<std::string> part_names) : part_names_(std::move(part_names)) {}

  std::uint32_t add_vertex(const Eigen::Vector3d& p);
  void add_face(std::uint32_t a, std::uint32_t b, std::uint32_t c, std::uint16_t part);

  /// Connects consecutive rings with triangles. Rings run "along" the surface and each ring's
  /// vertices run "around" it; with s the direction from ring to ring and t the direction around,
  /// the surface normal is t x s. Poles (one-vertex rings) close the ends.
  void connect_rings(const std::vector<Ring>& rings, const std::vector<std::uint16_t>& band_parts);

  /// A flat fan from a new centre vertex to the ring; `reverse` flips its orientation.
  void cap(const Ring& ring, const Eigen::Vector3d& centre, bool reverse, std::uint16_t part);

  TriangleMesh build() &&;

 private:
  std::vector<Eigen::Vector3d> vertices_;
  std::vector<Face> faces_;
  std::vector<std::uint16_t> parts_;
  std::vector<std::string> part_names_;
};

/// A point of a surface-of-revolution profile: radius r at height z. `square` rings lie on a
/// square of half-side r instead of a circle (used by the primitive object's cube).
struct ProfilePoint {
  double r;
  double z;
  bool square = false;
};

/// Revolves a profile about the z-axis with `segments` vertices per ring. The profile runs
/// counter-clockwise around the material's cross-section in the (r, z) half-plane (so normals
/// point outward); segment i (from point i to i+1) gets part band_parts[i] and is split into
/// pieces no longer than `max_edge`. Points with r = 0 become poles.
void revolve(MeshBuilder& builder, const std::vector<ProfilePoint>& profile,
             const std::vector<std::uint16_t>& band_parts, int segments, double max_edge);

}  // namespace graspmap::detail
