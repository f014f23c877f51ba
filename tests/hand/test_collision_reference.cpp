// HandObjectCollision against FCL's own answer on the whole object (issue 23): the model tests
// each hand shape against the object faces near it only, with FCL's narrowphase; the reference
// below is the check as it was before, FCL's collide() against an OBBRSS hierarchy of the whole
// object, kept here only to compare.

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <limits>
#include <numbers>
#include <utility>

#include <fcl/narrowphase/collision.h>

#include "collision_shapes.hpp"
#include "graspmap/core/random.hpp"
#include "graspmap/hand/hand_collision.hpp"
#include "graspmap/mesh/builtin_objects.hpp"
#include "graspmap/mesh/mesh_io.hpp"
#include "graspmap/mesh/surface_locator.hpp"
#include "test_support.hpp"

namespace graspmap {
namespace {

/// The hand-object check before issue 23: FCL against the whole object's hierarchy, up to 256
/// and then 65,536 intersection points per fingertip shape (reaching that cap a collision).
class FclReference {
 public:
  FclReference(std::shared_ptr<const HandModel> hand, const TriangleMesh& object)
      : hand_(std::move(hand)),
        object_(hand_detail::make_bvh(object, Eigen::Vector3d::Ones())),
        bounds_(object.bounds()),
        shapes_(hand_detail::collision_shapes(*hand_)) {}

  bool in_collision(const HandConfiguration& configuration) const {
    constexpr std::size_t kFirst = 256, kFine = 65536;
    Eigen::VectorXd positions;
    std::vector<Eigen::Isometry3d> frames;
    configuration.model_positions(*hand_, positions);
    hand_->model().link_frames(positions, frames);
    const Eigen::Isometry3d palm_inverse = frames[hand_->palm_link()].inverse();
    const Eigen::Isometry3d identity = Eigen::Isometry3d::Identity();
    for (const hand_detail::CollisionShape& shape : shapes_) {
      const Eigen::Isometry3d pose =
          configuration.palm_in_object * palm_inverse * frames[shape.link] * shape.origin;
      if (bounds_.exteriorDistance(pose.translation()) > shape.bounding_radius) continue;
      fcl::CollisionResultd result;
      if (shape.finger < 0) {
        fcl::collide(shape.geometry.get(), pose, object_.get(), identity,
                     fcl::CollisionRequestd(1, false), result);
        if (result.isCollision()) return true;
        continue;
      }
      fcl::collide(shape.geometry.get(), pose, object_.get(), identity,
                   fcl::CollisionRequestd(kFirst, true), result);
      if (!result.isCollision()) continue;
      if (result.numContacts() >= kFirst) {
        result.clear();
        fcl::collide(shape.geometry.get(), pose, object_.get(), identity,
                     fcl::CollisionRequestd(kFine, true), result);
        if (result.numContacts() >= kFine) return true;
      }
      const auto f = static_cast<std::size_t>(shape.finger);
      const double patch = hand_->fingers()[f].tip.radius;  // patch_radius_factor 1
      for (std::size_t c = 0; c < result.numContacts(); ++c)
        if ((result.getContact(c).pos - configuration.fingertip_points[f]).norm() > patch)
          return true;
      ++excused;
    }
    return false;
  }

  /// Tip-link shapes found touching the object inside their patch only (excused), so far.
  mutable std::size_t excused = 0;

 private:
  std::shared_ptr<const HandModel> hand_;
  std::shared_ptr<hand_detail::Bvh> object_;
  Eigen::AlignedBox3d bounds_;
  std::vector<hand_detail::CollisionShape> shapes_;
};

Eigen::Matrix3d random_rotation(Rng& rng) {
  Eigen::Quaterniond q(rng.normal(), rng.normal(), rng.normal(), rng.normal());
  return q.normalized().toRotationMatrix();
}

/// Random joints in their sampling ranges, the palm at `palm`, each fingertip point on its pad.
HandConfiguration random_hand(const HandModel& hand, const Eigen::Isometry3d& palm, Rng& rng) {
  HandConfiguration c;
  c.palm_in_object = palm;
  for (const Finger& f : hand.fingers()) {
    JointVector q = f.chain.zero();
    for (int v = 0; v < f.chain.dof(); ++v) {
      const auto [lo, hi] = sampling_range(f.chain, v);
      q[v] = rng.uniform(lo, hi);
    }
    c.finger_joints.push_back(q);
    const Eigen::Isometry3d tip = palm * f.chain.forward(q);
    c.fingertip_points.push_back(tip * f.tip.center +
                                 f.tip.radius * (tip.linear() * f.tip.pointing));
  }
  return c;
}

/// Configurations of three kinds, a third each: anywhere near the object (the palm in its box
/// grown by 8 cm, any orientation); one finger's pad pressed onto a random surface point, the
/// pad facing the surface (a random turn about that direction), from 3 mm into the object to
/// 2 mm off it; and the same with that finger's fingertip point 5 mm off the surface point, so
/// its patch no longer covers the touch.
std::vector<HandConfiguration> configurations(const HandModel& hand, const TriangleMesh& mesh,
                                              std::size_t count, std::uint64_t seed) {
  Rng rng(seed);
  const Eigen::AlignedBox3d box = mesh.bounds();
  std::vector<HandConfiguration> out;
  for (std::size_t i = 0; i < count; ++i) {
    if (i % 3 == 0) {
      Eigen::Isometry3d palm = Eigen::Isometry3d::Identity();
      palm.linear() = random_rotation(rng);
      for (int a = 0; a < 3; ++a)
        palm.translation()[a] = rng.uniform(box.min()[a] - 0.08, box.max()[a] + 0.08);
      out.push_back(random_hand(hand, palm, rng));
      continue;
    }
    // The hand in the palm's frame first, then the palm placed to put the pad on the surface.
    HandConfiguration c = random_hand(hand, Eigen::Isometry3d::Identity(), rng);
    const std::size_t finger = rng.below(hand.num_fingers());
    const Finger& f = hand.fingers()[finger];
    const Eigen::Vector3d pointing =
        f.chain.forward(c.finger_joints[finger]).linear() * f.tip.pointing;
    const std::size_t face = rng.below(mesh.num_faces());
    const Eigen::Vector3d target = mesh.sample_point(face, rng);
    const Eigen::Vector3d pad = target + rng.uniform(-0.003, 0.002) * mesh.normal(face);
    Eigen::Isometry3d palm = Eigen::Isometry3d::Identity();
    palm.linear() =
        Eigen::Quaterniond::FromTwoVectors(pointing, -mesh.normal(face)).toRotationMatrix() *
        Eigen::AngleAxisd(rng.uniform(-M_PI, M_PI), pointing.normalized());
    palm.translation() = pad - palm.linear() * c.fingertip_points[finger];
    c.palm_in_object = palm;
    for (Eigen::Vector3d& p : c.fingertip_points) p = palm * p;
    if (i % 3 == 2) c.fingertip_points[finger] = target + 0.005 * mesh.normal(face);
    out.push_back(std::move(c));
  }
  return out;
}

struct Tally {
  std::size_t compared = 0, collisions = 0, differ = 0, excused = 0;
  double reference_seconds = 0.0, seconds = 0.0;
};

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

Tally compare(const std::shared_ptr<const HandModel>& hand,
              std::shared_ptr<const TriangleMesh> mesh, std::size_t count, std::uint64_t seed) {
  const FclReference reference(hand, *mesh);
  const auto locator = std::make_shared<const SurfaceLocator>(*mesh);
  const HandObjectCollision collision(hand, locator);
  CollisionScratch scratch;
  Tally tally;
  for (const HandConfiguration& c : configurations(*hand, *mesh, count, seed)) {
    auto start = std::chrono::steady_clock::now();
    const bool expected = reference.in_collision(c);
    tally.reference_seconds += seconds_since(start);
    start = std::chrono::steady_clock::now();
    const bool found = collision.in_collision(c, scratch);
    tally.seconds += seconds_since(start);
    ++tally.compared;
    tally.collisions += expected;
    if (found != expected) {
      ++tally.differ;
      ADD_FAILURE() << "configuration " << tally.compared - 1 << ": FCL on the whole object says "
                    << expected << ", the face-hierarchy check " << found;
    }
  }
  tally.excused = reference.excused;
  return tally;
}

void expect_same_answers(const std::shared_ptr<const HandModel>& hand,
                         const std::shared_ptr<const TriangleMesh>& mesh, std::size_t count,
                         std::uint64_t seed) {
  const Tally tally = compare(hand, mesh, count, seed);
  EXPECT_EQ(tally.differ, 0u);
  // Both answers are well represented, or the comparison would say little.
  EXPECT_GT(tally.collisions, tally.compared / 10) << tally.collisions << " of " << tally.compared;
  EXPECT_LT(tally.collisions, tally.compared - tally.compared / 10)
      << tally.collisions << " of " << tally.compared;
  // And the fingertip patch rule is at work: touches it excuses.
  EXPECT_GT(tally.excused, tally.compared / 20);
  const auto checks = static_cast<double>(tally.compared);
  std::printf(
      "[ compared ] %zu configurations, %zu collisions, %zu differ, %zu excused fingertip touches "
      "(%zu faces; %.1f us per check, FCL on the whole object %.1f us)\n",
      tally.compared, tally.collisions, tally.differ, tally.excused, mesh->num_faces(),
      1e6 * tally.seconds / checks, 1e6 * tally.reference_seconds / checks);
}

std::shared_ptr<const TriangleMesh> builtin(const std::string& name, int resolution = 0) {
  return std::make_shared<const TriangleMesh>(make_builtin_object(name, resolution));
}

std::shared_ptr<const TriangleMesh> banana_in_cm(const std::filesystem::path& path) {
  LoadOptions options;
  options.scale = 0.01;
  return std::make_shared<const TriangleMesh>(load_mesh(path, options).mesh);
}

/// The Allegro hand with its URDF found where the tests find the shared data (the descriptor's
/// relative path assumes the repository next to the shared folder, which a worktree is not).
std::shared_ptr<const HandModel> allegro(const std::filesystem::path& urdf) {
  std::ifstream in(test::project_dir() / "data/hands/allegro.json");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string relative =
      "../../../shared/data/hands/allegro/allegro_hand_description/"
      "allegro_hand_description_right.urdf";
  const std::size_t at = text.find(relative);
  if (at == std::string::npos) return HandModel::load_named("allegro");
  text.replace(at, relative.size(), urdf.string());
  const std::filesystem::path descriptor = test::temp_dir("collision_reference") / "allegro.json";
  test::write_bytes(descriptor, text);
  return HandModel::load_named(descriptor.string());
}

const std::size_t kCount = test::scaled_count(3000, 20);

TEST(CollisionReference, DefaultHandMatchesFclOnTheWholeObject) {
  const auto hand = HandModel::load_default();
  expect_same_answers(hand, builtin("mug"), kCount, 1);
  expect_same_answers(hand, builtin("sphere"), kCount, 2);
  expect_same_answers(hand, builtin("mug", 192), kCount, 3);
  GRASPMAP_REQUIRE_SHARED(scan, "objects/ycb_011_banana/textured.obj");
  expect_same_answers(hand, banana_in_cm(scan), kCount, 4);
}

TEST(CollisionReference, AllegroMeshLinksMatchFclOnTheWholeObject) {
  GRASPMAP_REQUIRE_SHARED(
      urdf, "hands/allegro/allegro_hand_description/allegro_hand_description_right.urdf");
  const auto hand = allegro(urdf);
  const std::size_t count = test::scaled_count(1000, 20);
  expect_same_answers(hand, builtin("mug"), count, 5);
  expect_same_answers(hand, builtin("sphere"), count, 6);
  expect_same_answers(hand, builtin("mug", 192), count, 7);
  GRASPMAP_REQUIRE_SHARED(scan, "objects/ycb_011_banana/textured.obj");
  expect_same_answers(hand, banana_in_cm(scan), count, 8);
}

}  // namespace
}  // namespace graspmap

namespace graspmap {
namespace {

// The balls the hand-object check bounds a cylinder's faces by hold the whole cylinder (points
// on its side, its end discs and inside, for long, short and thin cylinders in any pose), and
// reach at most 3 % of the radius beyond it (plus the margin): they leave out the faces of the
// cylinder's box that the cylinder cannot meet.
TEST(CollisionReference, CylinderBallsHoldTheCylinderAndLittleMore) {
  Rng rng(61);
  constexpr double kMargin = 1e-5;
  for (const auto& [radius, length] : std::initializer_list<std::pair<double, double>>{
           {0.008, 0.020}, {0.009, 0.055}, {0.01, 0.001}, {0.001, 0.2}, {0.02, 0.0}}) {
    const Eigen::Isometry3d pose =
        Eigen::Translation3d(rng.normal(), rng.normal(), rng.normal()) *
        Eigen::Quaterniond(rng.normal(), rng.normal(), rng.normal(), rng.normal()).normalized();
    std::array<Ball, 16> balls;
    const std::size_t count = hand_detail::cylinder_balls(pose, radius, length, kMargin, balls);
    ASSERT_GE(count, 1u);
    ASSERT_LE(count, 16u);
    for (int i = 0; i < 20000; ++i) {
      // Points of the cylinder, half of them on its boundary (side or an end disc).
      const double angle = rng.uniform(0.0, 2.0 * std::numbers::pi);
      double r = radius * std::sqrt(rng.uniform());
      double z = rng.uniform(-0.5, 0.5) * length;
      if (i % 4 == 1) r = radius;
      if (i % 4 == 2) z = (i % 8 < 4 ? -0.5 : 0.5) * length;
      const Eigen::Vector3d p = pose * Eigen::Vector3d(r * std::cos(angle), r * std::sin(angle), z);
      bool held = false;
      for (std::size_t k = 0; k < count && !held; ++k)
        held = (p - balls[k].center).norm() <= balls[k].radius - 0.5 * kMargin;
      ASSERT_TRUE(held) << radius << " " << length << " point " << i;
    }
    for (std::size_t k = 0; k < count; ++k) {
      const Eigen::Vector3d local = pose.inverse() * balls[k].center;
      EXPECT_NEAR(local.head<2>().norm(), 0.0, 1e-12);
      EXPECT_LE(std::abs(local.z()), 0.5 * length + 1e-12);
      if (2.0 * length / radius <= 16.0) {
        EXPECT_LE(balls[k].radius, 1.031 * radius + kMargin) << radius << " " << length;
      }
    }
  }
}

}  // namespace
}  // namespace graspmap
