#include "graspmap/hand/hand_collision.hpp"

#include <map>
#include <utility>

#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/collision.h>

#include "graspmap/core/error.hpp"
#include "graspmap/mesh/mesh_io.hpp"
#include "link_geometry.hpp"

namespace graspmap {

namespace {

/// Intersection points inspected per fingertip shape: first this many, and when FCL reports as
/// many, again with kMaxTipContactsFine (a fingertip pressed onto a fine scan meets a thousand
/// triangles of a 600k-triangle mug, so the first cap alone made every such touch a
/// collision). Reaching the second cap counts as a collision, so the patch rule never excuses
/// points it did not see.
constexpr std::size_t kMaxTipContacts = 256;
constexpr std::size_t kMaxTipContactsFine = 65536;

using Bvh = fcl::BVHModel<fcl::OBBRSSd>;

std::shared_ptr<Bvh> make_bvh(const TriangleMesh& mesh, const Eigen::Vector3d& scale) {
  auto bvh = std::make_shared<Bvh>();
  std::vector<fcl::Vector3d> points;
  points.reserve(mesh.num_vertices());
  for (const auto& v : mesh.vertices()) points.emplace_back(v.cwiseProduct(scale));
  std::vector<fcl::Triangle> triangles;
  triangles.reserve(mesh.num_faces());
  for (const Face& f : mesh.faces()) triangles.emplace_back(f[0], f[1], f[2]);
  bvh->beginModel(static_cast<int>(triangles.size()), static_cast<int>(points.size()));
  bvh->addSubModel(points, triangles);
  bvh->endModel();
  bvh->computeLocalAABB();
  return bvh;
}

/// Radius of a ball around the shape frame's origin that holds the whole shape.
double bounding_radius(const LinkShape& shape, const TriangleMesh* mesh) {
  switch (shape.kind) {
    case LinkShape::Kind::Box:
      return 0.5 * shape.box_size.norm();
    case LinkShape::Kind::Cylinder:
      return std::hypot(shape.radius, 0.5 * shape.length);
    case LinkShape::Kind::Sphere:
      return shape.radius;
    case LinkShape::Kind::Mesh: {
      double r = 0.0;
      for (const auto& v : mesh->vertices())
        r = std::max(r, v.cwiseProduct(shape.mesh_scale).norm());
      return r;
    }
  }
  return 0.0;
}

/// One FCL shape of a hand link.
struct CollisionShape {
  std::size_t link = 0;
  Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();  ///< shape in link frame
  std::shared_ptr<fcl::CollisionGeometryd> geometry;
  double bounding_radius = 0.0;
  int finger = -1;  ///< the finger whose tip link carries this shape, or -1
};

/// Every link's geometry (the descriptor's source) as FCL shapes, meshes loaded once.
std::vector<CollisionShape> collision_shapes(const HandModel& hand) {
  std::vector<int> tip_finger(hand.model().links().size(), -1);
  for (std::size_t f = 0; f < hand.num_fingers(); ++f)
    tip_finger[hand.model().link_index(hand.fingers()[f].chain.tip_link())] = static_cast<int>(f);
  std::vector<CollisionShape> shapes;
  std::map<std::pair<std::string, std::array<double, 3>>, std::pair<std::shared_ptr<Bvh>, double>>
      meshes;
  for (std::size_t link = 0; link < hand.model().links().size(); ++link) {
    for (const LinkShape& s : hand_detail::link_shapes(hand, link)) {
      CollisionShape shape;
      shape.link = link;
      shape.origin = s.origin;
      shape.finger = tip_finger[link];
      switch (s.kind) {
        case LinkShape::Kind::Box:
          shape.geometry = std::make_shared<fcl::Boxd>(s.box_size);
          shape.bounding_radius = bounding_radius(s, nullptr);
          break;
        case LinkShape::Kind::Cylinder:
          shape.geometry = std::make_shared<fcl::Cylinderd>(s.radius, s.length);
          shape.bounding_radius = bounding_radius(s, nullptr);
          break;
        case LinkShape::Kind::Sphere:
          shape.geometry = std::make_shared<fcl::Sphered>(s.radius);
          shape.bounding_radius = s.radius;
          break;
        case LinkShape::Kind::Mesh: {
          // Links share meshes (the Allegro's fingers): load each file and scale once.
          const auto key = std::make_pair(
              s.mesh_file.string(),
              std::array<double, 3>{s.mesh_scale.x(), s.mesh_scale.y(), s.mesh_scale.z()});
          auto found = meshes.find(key);
          if (found == meshes.end()) {
            const LoadedMesh loaded = load_mesh(s.mesh_file);
            found = meshes
                        .emplace(key, std::make_pair(make_bvh(loaded.mesh, s.mesh_scale),
                                                     bounding_radius(s, &loaded.mesh)))
                        .first;
          }
          shape.geometry = found->second.first;
          shape.bounding_radius = found->second.second;
          break;
        }
      }
      shapes.push_back(std::move(shape));
    }
  }
  return shapes;
}

}  // namespace

struct HandObjectCollision::Impl {
  std::shared_ptr<Bvh> object;
  Eigen::AlignedBox3d object_bounds;
  std::vector<CollisionShape> shapes;
  CollisionOptions options;
};

struct CollisionScratch::Data {
  Eigen::VectorXd positions;
  std::vector<Eigen::Isometry3d> link_frames;
  fcl::CollisionResultd result;
};

CollisionScratch::CollisionScratch() : data_(std::make_unique<Data>()) {}
CollisionScratch::~CollisionScratch() = default;
CollisionScratch::CollisionScratch(CollisionScratch&&) noexcept = default;
CollisionScratch& CollisionScratch::operator=(CollisionScratch&&) noexcept = default;

HandObjectCollision::HandObjectCollision(std::shared_ptr<const HandModel> hand,
                                         const TriangleMesh& object, CollisionOptions options)
    : hand_(std::move(hand)) {
  if (!hand_) throw InputError("hand collision: no hand model");
  if (object.num_faces() == 0) throw InputError("hand collision: the object mesh is empty");
  if (!(options.patch_radius_factor >= 0.0))
    throw InputError("hand collision: patch_radius_factor must be >= 0");
  auto impl = std::make_unique<Impl>();
  impl->options = options;
  impl->object = make_bvh(object, Eigen::Vector3d::Ones());
  impl->object_bounds = object.bounds();

  impl->shapes = collision_shapes(*hand_);
  impl_ = std::move(impl);
}

HandObjectCollision::~HandObjectCollision() = default;
HandObjectCollision::HandObjectCollision(HandObjectCollision&&) noexcept = default;
HandObjectCollision& HandObjectCollision::operator=(HandObjectCollision&&) noexcept = default;

std::size_t HandObjectCollision::num_shapes() const {
  return impl_->shapes.size();
}

bool HandObjectCollision::in_collision(const HandConfiguration& configuration,
                                       CollisionScratch& scratch) const {
  CollisionScratch::Data& s = scratch.data();
  if (configuration.finger_joints.size() != hand_->num_fingers() ||
      configuration.fingertip_points.size() != hand_->num_fingers())
    throw InputError("hand collision: the configuration does not match the hand's fingers");
  configuration.model_positions(*hand_, s.positions);
  hand_->model().link_frames(s.positions, s.link_frames);
  const Eigen::Isometry3d palm_in_root_inverse = s.link_frames[hand_->palm_link()].inverse();

  const fcl::CollisionRequestd any_contact(1, false);
  const fcl::CollisionRequestd tip_contacts(kMaxTipContacts, true);
  const fcl::CollisionRequestd fine_tip_contacts(kMaxTipContactsFine, true);
  for (const CollisionShape& shape : impl_->shapes) {
    const Eigen::Isometry3d pose = configuration.palm_in_object * palm_in_root_inverse *
                                   s.link_frames[shape.link] * shape.origin;
    // Cheap reject: the shape's bounding ball misses the object's bounding box.
    if (impl_->object_bounds.exteriorDistance(pose.translation()) > shape.bounding_radius) continue;
    s.result.clear();
    if (shape.finger < 0) {
      fcl::collide(shape.geometry.get(), pose, impl_->object.get(), Eigen::Isometry3d::Identity(),
                   any_contact, s.result);
      if (s.result.isCollision()) return true;
      continue;
    }
    fcl::collide(shape.geometry.get(), pose, impl_->object.get(), Eigen::Isometry3d::Identity(),
                 tip_contacts, s.result);
    if (!s.result.isCollision()) continue;
    if (s.result.numContacts() >= kMaxTipContacts) {
      s.result.clear();
      fcl::collide(shape.geometry.get(), pose, impl_->object.get(), Eigen::Isometry3d::Identity(),
                   fine_tip_contacts, s.result);
      if (s.result.numContacts() >= kMaxTipContactsFine) return true;
    }
    const auto f = static_cast<std::size_t>(shape.finger);
    const Eigen::Vector3d& patch_center = configuration.fingertip_points[f];
    const double patch_radius = impl_->options.patch_radius_factor * hand_->fingers()[f].tip.radius;
    for (std::size_t c = 0; c < s.result.numContacts(); ++c)
      if ((s.result.getContact(c).pos - patch_center).norm() > patch_radius) return true;
  }
  return false;
}

}  // namespace graspmap

namespace graspmap {

struct HandSelfCollision::Impl {
  std::vector<CollisionShape> shapes;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> pairs;  ///< shapes of different fingers
  std::size_t excused = 0;
};

HandSelfCollision::HandSelfCollision(std::shared_ptr<const HandModel> hand)
    : hand_(std::move(hand)) {
  if (!hand_) throw InputError("hand self-collision: no hand model");
  auto impl = std::make_unique<Impl>();
  // A link belongs to the finger whose chain moves it (its path below the chain's base).
  std::vector<int> owner(hand_->model().links().size(), -1);
  for (std::size_t f = 0; f < hand_->num_fingers(); ++f) {
    const std::vector<std::string>& path = hand_->fingers()[f].chain.path_links();
    for (std::size_t i = 1; i < path.size(); ++i)
      owner[hand_->model().link_index(path[i])] = static_cast<int>(f);
  }
  for (CollisionShape& shape : collision_shapes(*hand_)) {
    shape.finger = owner[shape.link];
    if (shape.finger >= 0) impl->shapes.push_back(std::move(shape));
  }
  std::vector<std::pair<std::uint32_t, std::uint32_t>> pairs;
  for (std::size_t i = 0; i < impl->shapes.size(); ++i)
    for (std::size_t j = i + 1; j < impl->shapes.size(); ++j)
      if (impl->shapes[i].finger != impl->shapes[j].finger)
        pairs.emplace_back(static_cast<std::uint32_t>(i), static_cast<std::uint32_t>(j));
  impl_ = std::move(impl);
  // Pairs that already touch with every joint at zero are part of the hand's build (knuckles
  // side by side), not a grasp's fault: they are excused, as an SRDF would disable them.
  CollisionScratch scratch;
  const HandConfiguration zero = named_posture(*hand_, "zero");
  std::vector<std::pair<std::uint32_t, std::uint32_t>> kept;
  for (const auto& pair : pairs) {
    impl_->pairs = {pair};
    if (in_collision(zero, scratch))
      ++excused_;
    else
      kept.push_back(pair);
  }
  impl_->pairs = std::move(kept);
}

HandSelfCollision::~HandSelfCollision() = default;
HandSelfCollision::HandSelfCollision(HandSelfCollision&&) noexcept = default;
HandSelfCollision& HandSelfCollision::operator=(HandSelfCollision&&) noexcept = default;

std::size_t HandSelfCollision::num_pairs() const {
  return impl_->pairs.size();
}

bool HandSelfCollision::in_collision(const HandConfiguration& configuration,
                                     CollisionScratch& scratch) const {
  CollisionScratch::Data& s = scratch.data();
  if (configuration.finger_joints.size() != hand_->num_fingers())
    throw InputError("hand self-collision: the configuration does not match the hand's fingers");
  configuration.model_positions(*hand_, s.positions);
  hand_->model().link_frames(s.positions, s.link_frames);
  const fcl::CollisionRequestd any_contact(1, false);
  for (const auto& [i, j] : impl_->pairs) {
    const CollisionShape& a = impl_->shapes[i];
    const CollisionShape& b = impl_->shapes[j];
    const Eigen::Isometry3d pose_a = s.link_frames[a.link] * a.origin;
    const Eigen::Isometry3d pose_b = s.link_frames[b.link] * b.origin;
    if ((pose_a.translation() - pose_b.translation()).norm() >
        a.bounding_radius + b.bounding_radius)
      continue;
    s.result.clear();
    fcl::collide(a.geometry.get(), pose_a, b.geometry.get(), pose_b, any_contact, s.result);
    if (s.result.isCollision()) return true;
  }
  return false;
}

}  // namespace graspmap
