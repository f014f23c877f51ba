#include "graspmap/hand/hand_collision.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <optional>
#include <span>
#include <tuple>
#include <utility>

#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/detail/gjk_solver_libccd.h>
#include <fcl/narrowphase/detail/traversal/collision/intersect.h>

#include "collision_shapes.hpp"
#include "graspmap/core/error.hpp"
#include "graspmap/mesh/mesh_io.hpp"
#include "graspmap/mesh/surface_locator.hpp"
#include "link_geometry.hpp"

namespace graspmap {

namespace hand_detail {

namespace {

/// Faces per leaf of a link mesh's hierarchy: a link has a few thousand triangles, each met by
/// many object faces near a fingertip, so small leaves (fewer triangle boxes tested per pair of
/// leaves) pay for their extra nodes.
constexpr std::uint32_t kLinkLeafFaces = 4;

/// The hierarchy of `mesh` scaled by `scale`: the same vertices (the same products) and faces as
/// make_bvh gives FCL, so a pair's triangle test sees what FCL's traversal would.
std::shared_ptr<const FaceHierarchy> make_faces(const TriangleMesh& mesh,
                                                const Eigen::Vector3d& scale) {
  std::vector<Eigen::Vector3d> points;
  points.reserve(mesh.num_vertices());
  for (const auto& v : mesh.vertices()) points.emplace_back(v.cwiseProduct(scale));
  return std::make_shared<const FaceHierarchy>(
      std::make_shared<const TriangleMesh>(std::move(points), mesh.faces()), kLinkLeafFaces);
}

}  // namespace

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

std::size_t cylinder_balls(const Eigen::Isometry3d& pose, double radius, double length,
                           double margin, std::array<Ball, 16>& balls) {
  const auto count = static_cast<std::size_t>(
      std::clamp(std::ceil(2.0 * length / std::max(radius, 1e-12)), 1.0, 16.0));
  const double spacing = length / static_cast<double>(count);
  const double ball_radius = std::hypot(radius, 0.5 * spacing) + margin;
  for (std::size_t k = 0; k < count; ++k) {
    const double z = -0.5 * length + (static_cast<double>(k) + 0.5) * spacing;
    balls[k] = Ball{pose * Eigen::Vector3d(0.0, 0.0, z), ball_radius};
  }
  return count;
}

namespace {

/// A box in the shape's frame that holds the whole shape, as (centre, half extents), and the
/// radius of a ball around the frame's origin that holds it.
void bounds(const LinkShape& shape, const TriangleMesh* mesh, CollisionShape& out) {
  switch (shape.kind) {
    case LinkShape::Kind::Box:
      out.local_half = 0.5 * shape.box_size;
      out.bounding_radius = out.local_half.norm();
      return;
    case LinkShape::Kind::Cylinder:  // FCL's cylinder: axis z, centred on the origin
      out.local_half = Eigen::Vector3d(shape.radius, shape.radius, 0.5 * shape.length);
      out.bounding_radius = std::hypot(shape.radius, 0.5 * shape.length);
      return;
    case LinkShape::Kind::Sphere:
      out.local_half = Eigen::Vector3d::Constant(shape.radius);
      out.bounding_radius = shape.radius;
      return;
    case LinkShape::Kind::Mesh: {
      Eigen::AlignedBox3d box;
      double r = 0.0;
      for (const auto& v : mesh->vertices()) {
        box.extend(v.cwiseProduct(shape.mesh_scale));
        r = std::max(r, v.cwiseProduct(shape.mesh_scale).norm());
      }
      out.local_center = box.center();
      out.local_half = 0.5 * box.sizes();
      out.bounding_radius = r;
      return;
    }
  }
}

}  // namespace

std::vector<CollisionShape> collision_shapes(const HandModel& hand, bool face_hierarchies) {
  std::vector<int> tip_finger(hand.model().links().size(), -1);
  for (std::size_t f = 0; f < hand.num_fingers(); ++f)
    tip_finger[hand.model().link_index(hand.fingers()[f].chain.tip_link())] = static_cast<int>(f);
  std::vector<CollisionShape> shapes;
  std::map<std::pair<std::string, std::array<double, 3>>, CollisionShape> meshes;
  for (std::size_t link = 0; link < hand.model().links().size(); ++link) {
    for (const LinkShape& s : link_shapes(hand, link)) {
      CollisionShape shape;
      switch (s.kind) {
        case LinkShape::Kind::Box:
          shape.geometry = std::make_shared<fcl::Boxd>(s.box_size);
          bounds(s, nullptr, shape);
          break;
        case LinkShape::Kind::Cylinder:
          shape.geometry = std::make_shared<fcl::Cylinderd>(s.radius, s.length);
          bounds(s, nullptr, shape);
          break;
        case LinkShape::Kind::Sphere:
          shape.geometry = std::make_shared<fcl::Sphered>(s.radius);
          bounds(s, nullptr, shape);
          break;
        case LinkShape::Kind::Mesh: {
          // Links share meshes (the Allegro's fingers): load each file and scale once.
          const auto key = std::make_pair(
              s.mesh_file.string(),
              std::array<double, 3>{s.mesh_scale.x(), s.mesh_scale.y(), s.mesh_scale.z()});
          auto found = meshes.find(key);
          if (found == meshes.end()) {
            const LoadedMesh loaded = load_mesh(s.mesh_file);
            CollisionShape loaded_shape;
            loaded_shape.geometry = make_bvh(loaded.mesh, s.mesh_scale);
            if (face_hierarchies) loaded_shape.faces = make_faces(loaded.mesh, s.mesh_scale);
            bounds(s, &loaded.mesh, loaded_shape);
            found = meshes.emplace(key, std::move(loaded_shape)).first;
          }
          shape = found->second;
          break;
        }
      }
      shape.link = link;
      shape.kind = s.kind;
      shape.origin = s.origin;
      shape.finger = tip_finger[link];
      shapes.push_back(std::move(shape));
    }
  }
  return shapes;
}

}  // namespace hand_detail

using hand_detail::Bvh;
using hand_detail::CollisionShape;

namespace {

/// Margin added to a shape's world box before the faces near it are gathered: FCL's
/// narrowphases decide touching within rounding (libccd treats squared distances below machine
/// epsilon, about 1.5e-8 m, as zero), so a face a hair outside the exact box may still be
/// reported intersecting; a micrometre-scale margin keeps every such face among the candidates
/// at the cost of a few more faces tested.
constexpr double kBoxMargin = 1e-5;

/// How far inside a fingertip patch a face must lie for its test to be skipped (sphere shapes).
constexpr double kPatchMargin = 1e-9;

/// The fingertip patch a tip-link shape may touch: the ball of `radius` around `center`.
struct Patch {
  Eigen::Vector3d center;
  double radius = 0.0;
  bool excuses(const Eigen::Vector3d& point) const { return (point - center).norm() <= radius; }
};

/// Whether primitive `shape` at `pose` meets object triangle (a, b, c) (outside `patch`, if
/// any): the very call FCL's mesh-shape traversal makes at a leaf (the object's frame the
/// identity; without contact data when only a yes or no is asked, the contact point otherwise).
template <typename Shape>
bool primitive_meets(const Shape& shape, const Eigen::Isometry3d& pose, const Eigen::Vector3d& a,
                     const Eigen::Vector3d& b, const Eigen::Vector3d& c, const Patch* patch,
                     const fcl::detail::GJKSolver_libccd<double>& solver) {
  const Eigen::Isometry3d identity = Eigen::Isometry3d::Identity();
  if (!patch)
    return solver.shapeTriangleIntersect(shape, pose, a, b, c, identity, nullptr, nullptr, nullptr);
  fcl::Vector3d point, normal;
  double depth = 0.0;
  return solver.shapeTriangleIntersect(shape, pose, a, b, c, identity, &point, &depth, &normal) &&
         !patch->excuses(point);
}

/// Whether hand-link triangle (p1, p2, p3) (in the link's frame) meets object triangle (a, b, c)
/// outside `patch`, if any: the test FCL's mesh-mesh traversal makes at a leaf, with the same
/// relative transform (R, T: the object's frame in the link's) and, for a tip link, every contact
/// point it reports (FCL records them at pose * point).
bool triangles_meet(const Eigen::Vector3d& p1, const Eigen::Vector3d& p2, const Eigen::Vector3d& p3,
                    const Eigen::Isometry3d& pose, const Eigen::Matrix3d& R,
                    const Eigen::Vector3d& T, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                    const Eigen::Vector3d& c, const Patch* patch) {
  if (!patch) return fcl::detail::Intersect<double>::intersect_Triangle(p1, p2, p3, a, b, c, R, T);
  fcl::Vector3d points[2], normal;
  unsigned int count = 0;
  double depth = 0.0;
  if (!fcl::detail::Intersect<double>::intersect_Triangle(p1, p2, p3, a, b, c, R, T, points, &count,
                                                          &depth, &normal))
    return false;
  for (unsigned int k = 0; k < count; ++k)
    if (!patch->excuses(pose * points[k])) return true;
  return false;
}

}  // namespace

struct HandObjectCollision::Impl {
  std::shared_ptr<const TriangleMesh> owned_mesh;  ///< when built from a mesh, the copy it keeps
  std::shared_ptr<const SurfaceLocator> locator;
  std::vector<CollisionShape> shapes;
  CollisionOptions options;
};

struct CollisionScratch::Data {
  Eigen::VectorXd positions;
  std::vector<Eigen::Isometry3d> link_frames;
  fcl::CollisionResultd result;  ///< the finger-finger check's
};

CollisionScratch::CollisionScratch() : data_(std::make_unique<Data>()) {}
CollisionScratch::~CollisionScratch() = default;
CollisionScratch::CollisionScratch(CollisionScratch&&) noexcept = default;
CollisionScratch& CollisionScratch::operator=(CollisionScratch&&) noexcept = default;

HandObjectCollision::HandObjectCollision(std::shared_ptr<const HandModel> hand,
                                         const TriangleMesh& object, CollisionOptions options)
    : HandObjectCollision(std::move(hand), nullptr, options, &object) {}

HandObjectCollision::HandObjectCollision(std::shared_ptr<const HandModel> hand,
                                         std::shared_ptr<const SurfaceLocator> locator,
                                         CollisionOptions options)
    : HandObjectCollision(std::move(hand), std::move(locator), options, nullptr) {}

HandObjectCollision::HandObjectCollision(std::shared_ptr<const HandModel> hand,
                                         std::shared_ptr<const SurfaceLocator> locator,
                                         CollisionOptions options, const TriangleMesh* object)
    : hand_(std::move(hand)) {
  if (!hand_) throw InputError("hand collision: no hand model");
  if (!locator && !object) throw InputError("hand collision: no object surface locator");
  if ((object ? *object : locator->mesh()).num_faces() == 0)
    throw InputError("hand collision: the object mesh is empty");
  if (!(options.patch_radius_factor >= 0.0))
    throw InputError("hand collision: patch_radius_factor must be >= 0");
  auto impl = std::make_unique<Impl>();
  impl->options = options;
  if (object) {
    // The caller's mesh may be a temporary: the model keeps its own copy for the locator.
    impl->owned_mesh = std::make_shared<const TriangleMesh>(*object);
    impl->locator = std::make_shared<const SurfaceLocator>(*impl->owned_mesh);
  } else {
    impl->locator = std::move(locator);
  }
  impl->shapes = hand_detail::collision_shapes(*hand_, true);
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
  const TriangleMesh& mesh = impl_->locator->mesh();

  // The solver fcl::collide would make for a default request (libccd, its GJK tolerance).
  fcl::detail::GJKSolver_libccd<double> solver;
  solver.collision_tolerance = fcl::CollisionRequestd().gjk_tolerance;
  const Eigen::Isometry3d identity = Eigen::Isometry3d::Identity();
  for (const CollisionShape& shape : impl_->shapes) {
    const Eigen::Isometry3d pose = configuration.palm_in_object * palm_in_root_inverse *
                                   s.link_frames[shape.link] * shape.origin;
    // The faces that can meet the shape: those near its own box in its pose (plus the margin);
    // a non-tip shape stops at the first one it meets.
    const OrientedBox box{pose * shape.local_center, pose.linear(),
                          shape.local_half + Eigen::Vector3d::Constant(kBoxMargin)};
    std::optional<Patch> patch;
    if (shape.finger >= 0) {
      const auto f = static_cast<std::size_t>(shape.finger);
      patch = Patch{configuration.fingertip_points[f],
                    impl_->options.patch_radius_factor * hand_->fingers()[f].tip.radius};
    }
    const Patch* tip = patch ? &*patch : nullptr;
    const auto corners = [&](std::uint32_t f) {
      return std::tie(mesh.corner(f, 0), mesh.corner(f, 1), mesh.corner(f, 2));
    };
    const auto primitive = [&](const auto& geometry, std::span<const Ball> near, const Ball* skip) {
      const auto test = [&](std::uint32_t f) {
        const auto [a, b, c] = corners(f);
        return primitive_meets(geometry, pose, a, b, c, tip, solver);
      };
      if (!near.empty()) return impl_->locator->find_face_overlapping(box, near, skip, test);
      return skip ? impl_->locator->find_face_overlapping(box, *skip, test)
                  : impl_->locator->find_face_overlapping(box, test);
    };
    bool meets = false;
    switch (shape.kind) {
      case LinkShape::Kind::Box:
        meets = primitive(static_cast<const fcl::Boxd&>(*shape.geometry), {}, nullptr);
        break;
      case LinkShape::Kind::Cylinder: {
        // A face FCL's test can find meeting the cylinder comes within its rounding (the box's
        // margin) of the cylinder, so within one of the balls that hold it: the faces of the
        // box far from the cylinder (its corners reach into the object beside a pressed pad)
        // are not visited.
        const auto& cylinder = static_cast<const fcl::Cylinderd&>(*shape.geometry);
        std::array<Ball, 16> balls;
        const std::size_t count =
            hand_detail::cylinder_balls(pose, cylinder.radius, cylinder.lz, kBoxMargin, balls);
        meets = primitive(cylinder, std::span<const Ball>(balls.data(), count), nullptr);
        break;
      }
      case LinkShape::Kind::Sphere: {
        // FCL's sphere-triangle contact point lies on the face (the centre's projection onto
        // it, or its nearest edge point): a face with every corner inside the patch cannot give
        // a point outside it, so those faces, most of a pad pressed onto a fine mesh, need no
        // test. The margin covers the rounding of the point and of the distances.
        const Ball inside_patch{tip ? tip->center : Eigen::Vector3d::Zero(),
                                tip ? tip->radius - kPatchMargin : 0.0};
        // The same point lies within the radius (plus machine epsilon) of the sphere's centre:
        // a face whose box is further than the radius and the margin cannot meet the sphere, so
        // the search follows the sphere itself, not its box (whose corners reach into the
        // object for a pad pressed onto it, over thousands of faces on a fine mesh).
        const auto& sphere = static_cast<const fcl::Sphered&>(*shape.geometry);
        const Ball near{pose.translation(), sphere.radius + kBoxMargin};
        meets = primitive(sphere, std::span<const Ball>(&near, 1),
                          inside_patch.radius > 0.0 ? &inside_patch : nullptr);
        break;
      }
      case LinkShape::Kind::Mesh: {
        const TriangleMesh& link = shape.faces->mesh();
        // FCL's relative transform of the object's frame in the link's (fcl::collide's).
        Eigen::Matrix3d R;
        Eigen::Vector3d T;
        fcl::relativeTransform(pose.linear(), pose.translation(), identity.linear(),
                               identity.translation(), R, T);
        // FCL's triangle-pair contact points are corners of the pair's triangles (the deepest
        // corners of one below the other's plane): a pair of faces with every corner inside the
        // patch cannot give a point outside it, so those pairs, most of a pad pressed onto a
        // fine mesh, need no test. The margin covers the rounding of the transforms.
        const Ball inside_patch{tip ? tip->center : Eigen::Vector3d::Zero(),
                                tip ? tip->radius - kPatchMargin : 0.0};
        // Both hierarchies descended at once: the pairs of an object face and a link triangle
        // whose boxes come within the margin, each then given FCL's triangle-pair test.
        meets = impl_->locator->find_face_pair(
            *shape.faces, R, T, kBoxMargin, inside_patch.radius > 0.0 ? &inside_patch : nullptr,
            [&](std::uint32_t f, std::uint32_t g) {
              const auto [a, b, c] = corners(f);
              return triangles_meet(link.corner(g, 0), link.corner(g, 1), link.corner(g, 2), pose,
                                    R, T, a, b, c, tip);
            });
        break;
      }
    }
    if (meets) return true;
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
  for (CollisionShape& shape : hand_detail::collision_shapes(*hand_)) {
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
