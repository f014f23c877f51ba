#include "mesh_builder.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace graspmap::detail {

std::uint32_t MeshBuilder::add_vertex(const Eigen::Vector3d& p) {
  vertices_.push_back(p);
  return static_cast<std::uint32_t>(vertices_.size() - 1);
}

void MeshBuilder::add_face(std::uint32_t a, std::uint32_t b, std::uint32_t c, std::uint16_t part) {
  faces_.push_back({a, b, c});
  parts_.push_back(part);
}

void MeshBuilder::connect_rings(const std::vector<Ring>& rings,
                                const std::vector<std::uint16_t>& band_parts) {
  for (std::size_t i = 0; i + 1 < rings.size(); ++i) {
    const Ring& lower = rings[i];
    const Ring& upper = rings[i + 1];
    const std::uint16_t part = band_parts[i];
    const std::size_t n = std::max(lower.size(), upper.size());
    for (std::size_t j = 0; j < n; ++j) {
      const std::size_t k = (j + 1) % n;
      // Quad corners: A = (i, j), B = (i + 1, j), C = (i + 1, j + 1), D = (i, j + 1).
      if (lower.size() == 1) {
        add_face(lower[0], upper[k], upper[j], part);
      } else if (upper.size() == 1) {
        add_face(lower[j], lower[k], upper[0], part);
      } else {
        add_face(lower[j], lower[k], upper[k], part);
        add_face(lower[j], upper[k], upper[j], part);
      }
    }
  }
}

void MeshBuilder::cap(const Ring& ring, const Eigen::Vector3d& centre, bool reverse,
                      std::uint16_t part) {
  const std::uint32_t c = add_vertex(centre);
  for (std::size_t j = 0; j < ring.size(); ++j) {
    const std::uint32_t a = ring[j];
    const std::uint32_t b = ring[(j + 1) % ring.size()];
    if (reverse)
      add_face(c, a, b, part);
    else
      add_face(c, b, a, part);
  }
}

TriangleMesh MeshBuilder::build() && {
  return TriangleMesh(std::move(vertices_), std::move(faces_), std::move(parts_),
                      std::move(part_names_));
}

namespace {

// Position of vertex j of a profile ring, before scaling by r.
Eigen::Vector2d ring_direction(int j, int segments, bool square) {
  const double phi = 2.0 * std::numbers::pi * j / segments;
  Eigen::Vector2d d(std::cos(phi), std::sin(phi));
  if (square) d /= std::max(std::abs(d.x()), std::abs(d.y()));
  return d;
}

}  // namespace

void revolve(MeshBuilder& builder, const std::vector<ProfilePoint>& profile,
             const std::vector<std::uint16_t>& band_parts, int segments, double max_edge) {
  auto make_ring = [&](const ProfilePoint& a, const ProfilePoint& b, double t) {
    const double za = a.z, zb = b.z;
    const double z = za + t * (zb - za);
    if (a.r == 0.0 && b.r == 0.0) return Ring{builder.add_vertex({0.0, 0.0, z})};
    if ((t == 0.0 && a.r == 0.0) || (t == 1.0 && b.r == 0.0))
      return Ring{builder.add_vertex({0.0, 0.0, z})};
    Ring ring(static_cast<std::size_t>(segments));
    for (int j = 0; j < segments; ++j) {
      const Eigen::Vector2d p = (1.0 - t) * a.r * ring_direction(j, segments, a.square) +
                                t * b.r * ring_direction(j, segments, b.square);
      ring[static_cast<std::size_t>(j)] = builder.add_vertex({p.x(), p.y(), z});
    }
    return ring;
  };

  std::vector<Ring> rings;
  std::vector<std::uint16_t> parts;
  rings.push_back(make_ring(profile[0], profile[0], 0.0));
  for (std::size_t i = 0; i + 1 < profile.size(); ++i) {
    const ProfilePoint& a = profile[i];
    const ProfilePoint& b = profile[i + 1];
    const double length = std::hypot(b.r - a.r, b.z - a.z);
    const int pieces = std::max(1, static_cast<int>(std::ceil(length / max_edge - 1e-9)));
    for (int p = 1; p <= pieces; ++p) {
      rings.push_back(make_ring(a, b, static_cast<double>(p) / pieces));
      parts.push_back(band_parts[i]);
    }
  }
  builder.connect_rings(rings, parts);
}

}  // namespace graspmap::detail
