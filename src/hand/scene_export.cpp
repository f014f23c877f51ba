#include "graspmap/hand/scene_export.hpp"

#include <cmath>
#include <numbers>

#include "graspmap/core/error.hpp"
#include "graspmap/mesh/mesh_io.hpp"
#include "link_geometry.hpp"

namespace graspmap {

namespace {

/// Appends triangles to one growing vertex/face list, tagging each face with a part.
class MeshCollector {
 public:
  void add(const std::vector<Eigen::Vector3d>& vertices, const std::vector<Face>& faces,
           const Eigen::Isometry3d& pose, std::uint16_t part) {
    const auto base = static_cast<std::uint32_t>(vertices_.size());
    for (const auto& v : vertices) vertices_.push_back(pose * v);
    for (const Face& f : faces) {
      faces_.push_back({base + f[0], base + f[1], base + f[2]});
      parts_.push_back(part);
    }
  }
  void add(const TriangleMesh& mesh, const Eigen::Isometry3d& pose, std::uint16_t part) {
    add(mesh.vertices(), mesh.faces(), pose, part);
  }
  /// A new part; `group` is the grasp it belongs to (-1 for the object), for colouring.
  std::uint16_t new_part(std::string name, int group) {
    if (names_.size() >= 65535) throw InputError("scene export: too many parts (at most 65535)");
    names_.push_back(std::move(name));
    groups_.push_back(group);
    return static_cast<std::uint16_t>(names_.size() - 1);
  }
  int group(std::uint16_t part) const { return groups_[part]; }
  TriangleMesh build() { return TriangleMesh(vertices_, faces_, parts_, names_); }
  const std::vector<std::uint16_t>& parts() const { return parts_; }

 private:
  std::vector<Eigen::Vector3d> vertices_;
  std::vector<Face> faces_;
  std::vector<std::uint16_t> parts_;
  std::vector<std::string> names_;
  std::vector<int> groups_;
};

struct Tessellation {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<Face> faces;
};

Tessellation box(const Eigen::Vector3d& size) {
  Tessellation t;
  for (int i = 0; i < 8; ++i)
    t.vertices.emplace_back(0.5 * size.x() * ((i & 1) ? 1 : -1),
                            0.5 * size.y() * ((i & 2) ? 1 : -1),
                            0.5 * size.z() * ((i & 4) ? 1 : -1));
  // Two counter-clockwise (seen from outside) triangles per side.
  t.faces = {{0, 2, 3}, {0, 3, 1}, {4, 5, 7}, {4, 7, 6}, {0, 1, 5}, {0, 5, 4},
             {2, 6, 7}, {2, 7, 3}, {0, 4, 6}, {0, 6, 2}, {1, 3, 7}, {1, 7, 5}};
  return t;
}

constexpr int kSegments = 16;

Tessellation cylinder(double radius, double length) {
  Tessellation t;
  const double h = 0.5 * length;
  for (int i = 0; i < kSegments; ++i) {
    const double a = 2.0 * std::numbers::pi * i / kSegments;
    t.vertices.emplace_back(radius * std::cos(a), radius * std::sin(a), -h);
    t.vertices.emplace_back(radius * std::cos(a), radius * std::sin(a), h);
  }
  const auto bottom = static_cast<std::uint32_t>(t.vertices.size());
  t.vertices.emplace_back(0, 0, -h);
  t.vertices.emplace_back(0, 0, h);
  for (std::uint32_t i = 0; i < kSegments; ++i) {
    const std::uint32_t j = (i + 1) % kSegments;
    t.faces.push_back({2 * i, 2 * j, 2 * j + 1});
    t.faces.push_back({2 * i, 2 * j + 1, 2 * i + 1});
    t.faces.push_back({bottom, 2 * j, 2 * i});
    t.faces.push_back({bottom + 1, 2 * i + 1, 2 * j + 1});
  }
  return t;
}

Tessellation sphere(double radius) {
  Tessellation t;
  constexpr int kRings = 8;
  t.vertices.emplace_back(0, 0, -radius);
  for (int r = 1; r < kRings; ++r) {
    const double polar = std::numbers::pi * r / kRings;
    for (int i = 0; i < kSegments; ++i) {
      const double a = 2.0 * std::numbers::pi * i / kSegments;
      t.vertices.emplace_back(radius * std::sin(polar) * std::cos(a),
                              radius * std::sin(polar) * std::sin(a), -radius * std::cos(polar));
    }
  }
  t.vertices.emplace_back(0, 0, radius);
  auto ring = [](int r, int i) {
    return static_cast<std::uint32_t>(1 + (r - 1) * kSegments + (i % kSegments));
  };
  const auto top = static_cast<std::uint32_t>(t.vertices.size() - 1);
  for (int i = 0; i < kSegments; ++i) {
    t.faces.push_back({0, ring(1, i + 1), ring(1, i)});
    for (int r = 1; r + 1 < kRings; ++r) {
      t.faces.push_back({ring(r, i), ring(r, i + 1), ring(r + 1, i + 1)});
      t.faces.push_back({ring(r, i), ring(r + 1, i + 1), ring(r + 1, i)});
    }
    t.faces.push_back({top, ring(kRings - 1, i), ring(kRings - 1, i + 1)});
  }
  return t;
}

/// The shape in its own frame (LinkShape::origin not applied).
Tessellation tessellate(const LinkShape& s) {
  switch (s.kind) {
    case LinkShape::Kind::Box:
      return box(s.box_size);
    case LinkShape::Kind::Cylinder:
      return cylinder(s.radius, s.length);
    case LinkShape::Kind::Sphere:
      return sphere(s.radius);
    case LinkShape::Kind::Mesh:
      break;
  }
  Tessellation t;
  const LoadedMesh loaded = load_mesh(s.mesh_file);
  for (const auto& v : loaded.mesh.vertices()) t.vertices.push_back(v.cwiseProduct(s.mesh_scale));
  t.faces = loaded.mesh.faces();
  return t;
}

void add_hand(MeshCollector& out, const HandModel& hand, const HandConfiguration& configuration,
              const std::string& prefix, int group) {
  Eigen::VectorXd positions;
  configuration.model_positions(hand, positions);
  std::vector<Eigen::Isometry3d> frames;
  hand.model().link_frames(positions, frames);
  const Eigen::Isometry3d palm_inverse = frames[hand.palm_link()].inverse();
  for (std::size_t link = 0; link < hand.model().links().size(); ++link) {
    const auto& shapes = hand_detail::link_shapes(hand, link);
    if (shapes.empty()) continue;
    const std::uint16_t part = out.new_part(prefix + hand.model().links()[link].name, group);
    const Eigen::Isometry3d link_pose = configuration.palm_in_object * palm_inverse * frames[link];
    for (const LinkShape& s : shapes) {
      const Tessellation t = tessellate(s);
      out.add(t.vertices, t.faces, link_pose * s.origin, part);
    }
  }
}

}  // namespace

TriangleMesh link_geometry_mesh(std::span<const LinkShape> shapes) {
  MeshCollector out;
  const std::uint16_t part = out.new_part("link", 0);
  for (const LinkShape& s : shapes) {
    const Tessellation t = tessellate(s);
    out.add(t.vertices, t.faces, s.origin, part);
  }
  return out.build();
}

TriangleMesh hand_mesh(const HandModel& hand, const HandConfiguration& configuration) {
  MeshCollector out;
  add_hand(out, hand, configuration, "", 0);
  return out.build();
}

namespace {
void require_ply(const std::filesystem::path& path) {
  if (path.extension() != ".ply")
    throw InputError("scene export: " + path.string() +
                     " must be a .ply file (it keeps parts and colours)");
}
}  // namespace

TriangleMesh hand_with_pads_mesh(const HandModel& hand, const HandConfiguration& configuration) {
  if (configuration.finger_joints.size() != hand.num_fingers())
    throw InputError("hand export: the configuration has joints for " +
                     std::to_string(configuration.finger_joints.size()) + " fingers, the hand " +
                     std::to_string(hand.num_fingers()));
  MeshCollector out;
  add_hand(out, hand, configuration, "", 0);
  for (std::size_t f = 0; f < hand.num_fingers(); ++f) {
    const Finger& finger = hand.fingers()[f];
    const Eigen::Isometry3d tip =
        configuration.palm_in_object * finger.chain.forward(configuration.finger_joints[f]);
    const Eigen::Vector3d center = tip * finger.tip.center;
    const Eigen::Vector3d push = (tip.linear() * finger.tip.pointing).normalized();
    const std::uint16_t part = out.new_part(kPadPartPrefix + finger.name, 1);
    const double radius = finger.tip.radius;
    if (radius > 0.0) {
      const Tessellation ball = sphere(radius);
      out.add(ball.vertices, ball.faces, Eigen::Isometry3d(Eigen::Translation3d(center)), part);
    }
    const double length = std::max(4.0 * radius, 0.01);
    Eigen::Isometry3d rod = Eigen::Isometry3d::Identity();
    rod.linear() =
        Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), push).toRotationMatrix();
    rod.translation() = center + 0.5 * length * push;
    const Tessellation stick = cylinder(std::max(0.15 * radius, 0.0005), length);
    out.add(stick.vertices, stick.faces, rod, part);
  }
  return out.build();
}

TriangleMesh export_hand(const std::filesystem::path& path, const HandModel& hand,
                         const HandConfiguration& configuration) {
  require_ply(path);
  const TriangleMesh mesh = hand_with_pads_mesh(hand, configuration);
  FaceAttributes attributes;
  attributes.colors.reserve(mesh.num_faces());
  for (std::size_t f = 0; f < mesh.num_faces(); ++f) {
    const bool pad = mesh.part_names()[mesh.face_part(f)].starts_with(kPadPartPrefix);
    attributes.colors.push_back(pad ? std::array<std::uint8_t, 3>{220, 40, 40}
                                    : std::array<std::uint8_t, 3>{170, 170, 170});
  }
  save_mesh(mesh, path, attributes);
  return mesh;
}

void export_scene(const std::filesystem::path& path, const TriangleMesh& object,
                  const HandModel& hand, std::span<const HandConfiguration> grasps) {
  require_ply(path);
  MeshCollector out;
  out.add(object, Eigen::Isometry3d::Identity(), out.new_part("object", -1));
  for (std::size_t g = 0; g < grasps.size(); ++g)
    add_hand(out, hand, grasps[g], "grasp" + std::to_string(g) + "/", static_cast<int>(g));
  // Colour: the object grey, each grasp's hand one hue (golden-angle steps around the wheel).
  const TriangleMesh scene = out.build();
  FaceAttributes attributes;
  attributes.colors.reserve(scene.num_faces());
  for (std::size_t f = 0; f < scene.num_faces(); ++f) {
    const int g = out.group(scene.face_part(f));
    if (g < 0) {
      attributes.colors.push_back({170, 170, 170});
      continue;
    }
    const double hue = std::fmod(0.618033988749895 * g, 1.0) * 6.0;
    const double x = 1.0 - std::abs(std::fmod(hue, 2.0) - 1.0);
    const int sector = static_cast<int>(hue);
    const double rgb[6][3] = {{1, x, 0}, {x, 1, 0}, {0, 1, x}, {0, x, 1}, {x, 0, 1}, {1, 0, x}};
    attributes.colors.push_back({static_cast<std::uint8_t>(40 + 200 * rgb[sector][0]),
                                 static_cast<std::uint8_t>(40 + 200 * rgb[sector][1]),
                                 static_cast<std::uint8_t>(40 + 200 * rgb[sector][2])});
  }
  save_mesh(scene, path, attributes);
}

}  // namespace graspmap
