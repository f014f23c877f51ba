#pragma once

#include <memory>

#include "graspmap/hand/hand_configuration.hpp"
#include "graspmap/hand/hand_model.hpp"
#include "graspmap/mesh/triangle_mesh.hpp"

namespace graspmap {

class SurfaceLocator;

/// Per-thread working memory of HandObjectCollision and HandSelfCollision (joint positions, link
/// frames, FCL's result buffer).
class CollisionScratch {
 public:
  CollisionScratch();
  ~CollisionScratch();
  CollisionScratch(CollisionScratch&&) noexcept;
  CollisionScratch& operator=(CollisionScratch&&) noexcept;

  struct Data;
  Data& data() { return *data_; }

 private:
  std::unique_ptr<Data> data_;
};

struct CollisionOptions {
  /// Radius of each finger's excused contact patch around its contact point, as a multiple of
  /// the fingertip sphere radius (see HandObjectCollision).
  double patch_radius_factor = 1.0;
};

/// Hand-object collision: every hand link's geometry (the descriptor picks URDF collision or
/// visual geometry) as FCL primitives or triangle meshes, tested against the object faces near
/// each shape only, found in the object's face hierarchy (SurfaceLocator's, shared with the
/// planner: no hierarchy of FCL's is built for the object). A primitive takes the faces whose
/// bounding boxes meet its own box in its pose (a sphere: and come within its radius of its
/// centre; a cylinder: within one of the balls along its axis that hold it; each with the box's
/// 10 um margin), each tested with the call FCL's mesh-shape traversal makes at a leaf. A
/// hand-link mesh has a face hierarchy of its own (in the link's
/// frame), descended together with the object's (SurfaceLocator::find_face_pair), and each pair
/// of an object face and a link triangle left gets the triangle-pair test FCL's mesh-mesh
/// traversal makes at a leaf. So the answers are FCL's against the whole object
/// (tests/hand/test_collision_reference.cpp). Immutable and shared between threads.
///
/// Fingertip exclusion rule: a shape of a finger's tip link may touch the object only inside
/// that finger's contact patch, the ball of radius patch_radius_factor * fingertip radius around
/// the configuration's fingertip point; the contact sphere itself is part of the tip link. An
/// intersection of a tip-link shape is a collision as soon as one of its intersection points
/// (one per intersecting face; for a mesh shape, every point FCL's triangle-pair tests report)
/// lies outside the patch. Every point is looked at: there is no cap on their number (FCL's
/// whole-object query needed one, 256 and then 65,536 points, reaching it counted as a
/// collision); only a sphere's faces lying wholly inside the patch are not tested, as FCL's
/// sphere-triangle point lies on its face and so inside the patch too, and for a mesh the pairs
/// of a face and a link triangle both wholly inside the patch, as FCL's triangle-pair points are
/// corners of the pair's triangles. Shapes of every other link
/// (palm, proximal and middle links) are a collision whenever they intersect the object: the first
/// intersecting face ends the test.
class HandObjectCollision {
 public:
  /// The object from a mesh (copied: the model builds its own locator of the copy).
  HandObjectCollision(std::shared_ptr<const HandModel> hand, const TriangleMesh& object,
                      CollisionOptions options = {});
  /// The object as the locator's mesh, whose face hierarchy the model shares; the locator's
  /// mesh must outlive the model.
  HandObjectCollision(std::shared_ptr<const HandModel> hand,
                      std::shared_ptr<const SurfaceLocator> locator, CollisionOptions options = {});
  ~HandObjectCollision();
  HandObjectCollision(HandObjectCollision&&) noexcept;
  HandObjectCollision& operator=(HandObjectCollision&&) noexcept;

  /// True if any hand link (palm and finger links, collision geometry) intersects the object,
  /// except each finger's fingertip contact patch near its contact (rule above).
  bool in_collision(const HandConfiguration& configuration, CollisionScratch& scratch) const;

  /// Number of hand shapes checked per call.
  std::size_t num_shapes() const;

  struct Impl;

 private:
  HandObjectCollision(std::shared_ptr<const HandModel> hand,
                      std::shared_ptr<const SurfaceLocator> locator, CollisionOptions options,
                      const TriangleMesh* object);

  std::shared_ptr<const HandModel> hand_;
  std::unique_ptr<const Impl> impl_;
};

/// Collision between the links of different fingers with FCL (the same geometry as
/// HandObjectCollision): two fingertips in one place, or a finger through another, make no
/// grasp a real hand can take. Links rigid with the palm are not checked against the fingers,
/// and pairs of shapes that already intersect with every joint at zero (knuckles built side by
/// side) are excused. Immutable and shared between threads.
class HandSelfCollision {
 public:
  explicit HandSelfCollision(std::shared_ptr<const HandModel> hand);
  ~HandSelfCollision();
  HandSelfCollision(HandSelfCollision&&) noexcept;
  HandSelfCollision& operator=(HandSelfCollision&&) noexcept;

  /// True if a link of one finger intersects a link of another (the palm pose plays no part).
  bool in_collision(const HandConfiguration& configuration, CollisionScratch& scratch) const;
  /// Shape pairs checked per call, and those excused because they touch at the zero posture.
  std::size_t num_pairs() const;
  std::size_t excused_pairs() const { return excused_; }

  struct Impl;

 private:
  std::shared_ptr<const HandModel> hand_;
  std::unique_ptr<Impl> impl_;
  std::size_t excused_ = 0;
};

}  // namespace graspmap
