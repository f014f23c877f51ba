#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <fstream>
#include <set>
#include <sstream>
#include <thread>

#include "graspmap/core/error.hpp"
#include "graspmap/hand/clearance_proxies.hpp"
#include "graspmap/hand/hand_collision.hpp"
#include "graspmap/hand/hand_configurator.hpp"
#include "graspmap/hand/scene_export.hpp"
#include "graspmap/mesh/builtin_objects.hpp"
#include "graspmap/mesh/mesh_io.hpp"
#include "hand_test_util.hpp"
#include "test_support.hpp"

namespace graspmap {
namespace {

/// An axis-aligned cube of half-size `half` around `center`, faces counter-clockwise from outside.
TriangleMesh cube(const Eigen::Vector3d& center, double half) {
  std::vector<Eigen::Vector3d> v;
  for (int i = 0; i < 8; ++i)
    v.push_back(center +
                half * Eigen::Vector3d((i & 1) ? 1 : -1, (i & 2) ? 1 : -1, (i & 4) ? 1 : -1));
  std::vector<Face> f = {{0, 2, 3}, {0, 3, 1}, {4, 5, 7}, {4, 7, 6}, {0, 1, 5}, {0, 5, 4},
                         {2, 6, 7}, {2, 7, 3}, {0, 4, 6}, {0, 6, 2}, {1, 3, 7}, {1, 7, 5}};
  return TriangleMesh(v, f);
}

/// The cube of cube(), each face split into n x n squares of two triangles (12 n^2 faces;
/// the faces' vertices are not shared between the cube's faces: FCL needs no closed mesh).
TriangleMesh fine_cube(const Eigen::Vector3d& center, double half, int n) {
  std::vector<Eigen::Vector3d> v;
  std::vector<Face> f;
  for (int axis = 0; axis < 3; ++axis)
    for (const double side : {-1.0, 1.0}) {
      // (u, w) span the face so that u x w points out of the cube.
      const int u = (axis + 1) % 3, w = (axis + 2) % 3;
      const auto first = static_cast<std::uint32_t>(v.size());
      for (int i = 0; i <= n; ++i)
        for (int j = 0; j <= n; ++j) {
          Eigen::Vector3d p = center;
          p[axis] += side * half;
          p[u] += half * (2.0 * i / n - 1.0);
          p[w] += half * (2.0 * j / n - 1.0);
          v.push_back(p);
        }
      const auto at = [&](int i, int j) {
        return first + static_cast<std::uint32_t>(i * (n + 1) + j);
      };
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {
          if (side > 0) {
            f.push_back({at(i, j), at(i + 1, j), at(i + 1, j + 1)});
            f.push_back({at(i, j), at(i + 1, j + 1), at(i, j + 1)});
          } else {
            f.push_back({at(i, j), at(i + 1, j + 1), at(i + 1, j)});
            f.push_back({at(i, j), at(i, j + 1), at(i + 1, j + 1)});
          }
        }
    }
  return TriangleMesh(v, f);
}

/// The hand with straight fingers (all joints 0) and the palm at `palm`; fingertip points on
/// the pads (sphere centre + radius * pad direction).
HandConfiguration straight_hand(const HandModel& hand, const Eigen::Isometry3d& palm) {
  HandConfiguration c;
  c.palm_in_object = palm;
  for (const Finger& f : hand.fingers()) {
    c.finger_joints.push_back(f.chain.zero());
    const Eigen::Isometry3d tip = palm * f.chain.forward(f.chain.zero());
    c.fingertip_points.push_back(tip * f.tip.center +
                                 f.tip.radius * (tip.linear() * f.tip.pointing));
  }
  return c;
}

Eigen::Isometry3d translation(double x, double y, double z) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translation() = Eigen::Vector3d(x, y, z);
  return t;
}

TEST(HandCollision, PalmInsideTheObjectCollidesAndAFarHandDoesNot) {
  const auto hand = HandModel::load_default();
  const TriangleMesh sphere = make_builtin_object("sphere");  // radius 4 cm at the origin
  const HandObjectCollision collision(hand, sphere);
  CollisionScratch scratch;
  EXPECT_EQ(collision.num_shapes(), 1u + 4u * 5u);  // palm box; knuckle, 2 phalanges, distal x2
  // The palm box spans z in [0, 0.104] at the origin: it cuts through the sphere.
  EXPECT_TRUE(collision.in_collision(straight_hand(*hand, Eigen::Isometry3d::Identity()), scratch));
  EXPECT_FALSE(collision.in_collision(straight_hand(*hand, translation(1.0, 0, 0)), scratch));
  // The palm's back face (x = -0.03 in the palm frame) 1 mm off the sphere's surface: free
  // (the fingers and thumb are all on the far side). 1 mm into it: a collision. Facing the
  // sphere instead, the straight thumb (mounted in front of the palm) would reach into it.
  EXPECT_FALSE(collision.in_collision(straight_hand(*hand, translation(0.071, 0, -0.05)), scratch));
  EXPECT_TRUE(collision.in_collision(straight_hand(*hand, translation(0.069, 0, -0.05)), scratch));
  EXPECT_TRUE(collision.in_collision(straight_hand(*hand, translation(-0.041, 0, -0.05)), scratch));
}

TEST(HandSelfCollision, StraightFingersAreFreeAndFingersAbductedIntoEachOtherCollide) {
  const auto hand = HandModel::load_default();
  const HandSelfCollision self(hand);
  CollisionScratch scratch;
  // 4 fingers of 5 shapes (knuckle, 2 phalanges, distal x2): 20 choose 2 minus 4 x (5 choose 2)
  // pairs on different fingers; the knuckles are 32 mm apart (radius 10 mm): none excused.
  EXPECT_EQ(self.num_pairs(), 190u - 40u);
  EXPECT_EQ(self.excused_pairs(), 0u);
  HandConfiguration c = straight_hand(*hand, Eigen::Isometry3d::Identity());
  EXPECT_FALSE(self.in_collision(c, scratch));
  // Abduction turns about +x: +0.524 swings the index (y = +32 mm) towards -y, the middle's
  // -0.524 towards +y; 11 cm long, they meet well before their tips (sin 0.524 * 11 cm = 5.5 cm
  // against 32 mm). Turned the other way they spread apart, the ring turned as far as the
  // middle (parallel, 32 mm * cos 0.524 = 28 mm apart). Fingers: thumb, index, middle, ring.
  c.finger_joints[1][0] = 0.524;
  c.finger_joints[2][0] = -0.524;
  EXPECT_TRUE(self.in_collision(c, scratch));
  c.finger_joints[1][0] = -0.524;
  c.finger_joints[2][0] = 0.524;
  c.finger_joints[3][0] = 0.524;
  EXPECT_FALSE(self.in_collision(c, scratch));
  c.finger_joints[3][0] = 0.0;
  // The palm pose plays no part.
  c.palm_in_object = translation(0.0, 0.0, 0.04);
  c.finger_joints[1][0] = 0.524;
  c.finger_joints[2][0] = -0.524;
  EXPECT_TRUE(self.in_collision(c, scratch));
}

TEST(HandCollision, FingertipPatchIsExcusedAndNothingElse) {
  const auto hand = HandModel::load_default();
  const std::size_t index = hand->finger_index("index");
  const HandConfiguration c = straight_hand(*hand, Eigen::Isometry3d::Identity());
  const Finger& finger = hand->fingers()[index];
  const Eigen::Isometry3d tip = finger.chain.forward(finger.chain.zero());
  const Eigen::Vector3d center = tip * finger.tip.center;
  const Eigen::Vector3d pad = tip.linear() * finger.tip.pointing;
  CollisionScratch scratch;
  // A 4 mm cube pressed 1 mm into the fingertip sphere at its pad: inside the patch (radius =
  // the 9 mm sphere radius around the fingertip point), so excused.
  const TriangleMesh at_pad = cube(center + (finger.tip.radius + 0.001) * pad, 0.002);
  EXPECT_FALSE(HandObjectCollision(hand, at_pad).in_collision(c, scratch));
  // The same touch when the fingertip point is on the other side of the sphere (18 mm away): the
  // intersection is outside the patch, a collision.
  HandConfiguration elsewhere = c;
  elsewhere.fingertip_points[index] = center - finger.tip.radius * pad;
  EXPECT_TRUE(HandObjectCollision(hand, at_pad).in_collision(elsewhere, scratch));
  // A fine scan: pressed as far onto a cube of 43,200 triangles, the fingertip meets thousands
  // of them, all inside its patch. FCL's first 256 intersection points used to be the limit,
  // and reaching it made every such touch a collision.
  const TriangleMesh fine = fine_cube(center + (finger.tip.radius + 0.001) * pad, 0.002, 60);
  ASSERT_EQ(fine.num_faces(), 43'200u);
  EXPECT_FALSE(HandObjectCollision(hand, fine).in_collision(c, scratch));
  EXPECT_TRUE(HandObjectCollision(hand, fine).in_collision(elsewhere, scratch));
  // With a zero patch nothing is excused.
  EXPECT_TRUE(HandObjectCollision(hand, at_pad, CollisionOptions{0.0}).in_collision(c, scratch));
  // A cube touching the middle phalanx (8.5 mm radius cylinder, 15 mm along it) is never excused,
  // even with the fingertip point right there.
  const Eigen::Isometry3d middle = tip * translation(0, 0, -0.020 - 0.015);
  const Eigen::Vector3d side = middle * Eigen::Vector3d(0.0085 + 0.001, 0, 0);
  HandConfiguration near_middle = c;
  near_middle.fingertip_points[index] = side;
  EXPECT_TRUE(HandObjectCollision(hand, cube(side, 0.002)).in_collision(near_middle, scratch));
  // The cube moved 3 mm off the phalanx surface: free.
  const Eigen::Vector3d off = middle * Eigen::Vector3d(0.0085 + 0.005, 0, 0);
  EXPECT_FALSE(HandObjectCollision(hand, cube(off, 0.002)).in_collision(c, scratch));
}

TEST(HandCollision, AllegroMeshLinksCollide) {
  GRASPMAP_REQUIRE_SHARED(
      urdf, "hands/allegro/allegro_hand_description/allegro_hand_description_right.urdf");
  const auto hand = HandModel::load_named("allegro");
  const TriangleMesh sphere = make_builtin_object("sphere");
  const HandObjectCollision collision(hand, sphere);
  CollisionScratch scratch;
  EXPECT_GE(collision.num_shapes(), 21u);  // palm + 4 x (4 links + tip), visual STL meshes
  // The palm mesh around the origin cuts the sphere; 1 m away nothing does.
  EXPECT_TRUE(collision.in_collision(straight_hand(*hand, Eigen::Isometry3d::Identity()), scratch));
  EXPECT_FALSE(collision.in_collision(straight_hand(*hand, translation(1.0, 0, 0)), scratch));
}

TEST(HandCollision, SharedModelsGiveTheSameAnswersFromTwoThreads) {
  // One configurator and one collision model shared read-only, one scratch per thread: the
  // answers match a single-threaded pass exactly.
  const auto hand = HandModel::load_default();
  const HandConfigurator configurator(hand);
  const HandObjectCollision collision(hand, make_builtin_object("mug"));
  Rng rng(12);
  std::vector<std::vector<Contact>> sets;
  for (int k = 0; k < 40; ++k) sets.push_back(test::synthetic_grasp(*hand, rng, 0.3).contacts);
  auto run = [&](std::size_t begin, std::size_t step, std::vector<int>& out) {
    ConfiguratorScratch scratch;
    CollisionScratch collision_scratch;
    for (std::size_t k = begin; k < sets.size(); k += step) {
      Rng stream = Rng::stream(3, k);
      const auto c = configurator.configure(sets[k], scratch, stream);
      out[k] = !c ? -1 : collision.in_collision(*c, collision_scratch) ? 1 : 0;
    }
  };
  std::vector<int> single(sets.size()), threaded(sets.size());
  run(0, 1, single);
  std::thread first([&] { run(0, 2, threaded); });
  std::thread second([&] { run(1, 2, threaded); });
  first.join();
  second.join();
  EXPECT_EQ(single, threaded);
  EXPECT_GT(
      std::count(single.begin(), single.end(), 0) + std::count(single.begin(), single.end(), 1),
      30);
}

/// Part indices of a PLY written by save_mesh (binary: double x/y/z, uchar 3 + 3 int32,
/// 3 uchar colour, ushort part) and the number of "comment part" lines.
std::set<std::uint16_t> ply_parts(const std::filesystem::path& path, std::size_t& named_parts) {
  std::ifstream in(path, std::ios::binary);
  std::string line;
  std::size_t vertices = 0, faces = 0;
  named_parts = 0;
  while (std::getline(in, line) && line != "end_header") {
    if (line.rfind("comment part ", 0) == 0) ++named_parts;
    if (line.rfind("element vertex ", 0) == 0) vertices = std::stoul(line.substr(15));
    if (line.rfind("element face ", 0) == 0) faces = std::stoul(line.substr(13));
  }
  in.seekg(static_cast<std::streamoff>(vertices * 24), std::ios::cur);
  std::set<std::uint16_t> parts;
  char record[18];
  for (std::size_t f = 0; f < faces && in.read(record, sizeof record); ++f) {
    std::uint16_t part = 0;
    std::memcpy(&part, record + 16, sizeof part);
    parts.insert(part);
  }
  return parts;
}

TEST(SceneExport, LoadsBackWithOnePartPerLinkPerGrasp) {
  const auto hand = HandModel::load_default();
  const TriangleMesh sphere = make_builtin_object("sphere");
  std::vector<HandConfiguration> grasps = {straight_hand(*hand, translation(-0.06, 0, -0.05)),
                                           straight_hand(*hand, translation(0.06, 0, -0.05))};
  const TriangleMesh one_hand = hand_mesh(*hand, grasps[0]);
  EXPECT_EQ(one_hand.part_names().size(), 17u);  // palm + 4 fingers x 4 links
  // Every fingertip point lies within 1 mm of the tessellated hand's bounding box.
  for (const auto& p : grasps[0].fingertip_points)
    EXPECT_LT(one_hand.bounds().exteriorDistance(p), 1e-3);

  const auto path = test::temp_dir("scene") / "scene.ply";
  export_scene(path, sphere, *hand, grasps);
  const LoadedMesh loaded = load_mesh(path);
  EXPECT_EQ(loaded.mesh.num_faces(), sphere.num_faces() + 2 * one_hand.num_faces());
  std::size_t named = 0;
  const auto parts = ply_parts(path, named);
  EXPECT_EQ(named, 1u + 2u * 17u);
  EXPECT_EQ(parts.size(), 1u + 2u * 17u);
  EXPECT_EQ(*parts.begin(), 0);
  EXPECT_EQ(*parts.rbegin(), 2 * 17);
  EXPECT_THROW(export_scene(path.parent_path() / "scene.obj", sphere, *hand, grasps), InputError);
}

}  // namespace
}  // namespace graspmap

namespace graspmap {
namespace {

// The default hand's proxies: sizes of its links, none reaching into a fingertip's contact
// patch, some on the palm and on every finger link (proximal, middle, distal).
TEST(ClearanceProxies, CoverTheLinksButNotTheContactPatches) {
  const auto hand = HandModel::load_default();
  const std::vector<ClearanceProxy> proxies = clearance_proxies(*hand);
  ASSERT_FALSE(proxies.empty());
  std::vector<int> per_finger(hand->num_fingers(), 0);
  int palm = 0;
  for (const ClearanceProxy& proxy : proxies) {
    EXPECT_GT(proxy.radius, 0.0);
    EXPECT_LE(proxy.radius, 0.02);  // the default hand's thickest part is the 3 cm palm
    if (proxy.finger < 0) {
      ++palm;
      continue;
    }
    const Finger& finger = hand->fingers()[static_cast<std::size_t>(proxy.finger)];
    ++per_finger[static_cast<std::size_t>(proxy.finger)];
    ASSERT_LT(proxy.path_link, finger.chain.path_links().size());
    if (proxy.path_link + 1 == finger.chain.path_links().size()) {
      EXPECT_GE((proxy.center - finger.tip.center).norm(), finger.tip.radius + proxy.radius);
    }
  }
  EXPECT_GT(palm, 0);
  // Proximal, middle and distal links of every finger carry proxies: at least 3 per finger.
  for (int count : per_finger) EXPECT_GE(count, 3);
}

}  // namespace
}  // namespace graspmap
