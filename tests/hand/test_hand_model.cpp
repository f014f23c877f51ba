#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "graspmap/core/error.hpp"
#include "graspmap/core/random.hpp"
#include "graspmap/hand/hand_model.hpp"
#include "graspmap/mesh/builtin_objects.hpp"
#include "hand_test_util.hpp"
#include "test_support.hpp"

namespace graspmap {
namespace {

namespace fs = std::filesystem;

/// Fingertip sphere centre of finger f in the palm frame, by the whole-tree FK of the model
/// (KinematicModel::link_frames, a code path independent of KinematicChain).
Eigen::Vector3d tree_fk_center(const HandModel& hand, std::size_t f, const JointVector& q) {
  Eigen::VectorXd positions =
      Eigen::VectorXd::Zero(static_cast<Eigen::Index>(hand.model().joints().size()));
  const auto& variables = hand.fingers()[f].chain.variable_joints();
  for (std::size_t v = 0; v < variables.size(); ++v)
    positions[static_cast<Eigen::Index>(variables[v])] = q[static_cast<Eigen::Index>(v)];
  std::vector<Eigen::Isometry3d> frames;
  hand.model().link_frames(positions, frames);
  const std::size_t tip = hand.model().link_index(hand.fingers()[f].chain.tip_link());
  return frames[hand.palm_link()].inverse() * frames[tip] * hand.fingers()[f].tip.center;
}

TEST(HandModel, DefaultHandStructure) {
  const auto hand = HandModel::load_default();
  EXPECT_EQ(hand->name(), "default");
  ASSERT_EQ(hand->num_fingers(), 4u);
  int thumbs = 0;
  for (const Finger& f : hand->fingers()) {
    thumbs += f.thumb ? 1 : 0;
    // Four joints per finger, the distal one coupled: three variables.
    EXPECT_EQ(f.chain.dof(), 3) << f.name;
    EXPECT_EQ(f.chain.path_links().size(), 5u) << f.name;
    EXPECT_NEAR(f.tip.radius, 0.009, 1e-12);
    EXPECT_NEAR(f.tip.pointing.norm(), 1.0, 1e-12);
  }
  EXPECT_EQ(thumbs, 1);
  EXPECT_TRUE(hand->fingers()[0].thumb);
  EXPECT_EQ(hand->total_finger_dof(), 12);
  EXPECT_EQ(hand->model().joints()[hand->model().joint_index("index_distal_flexion")].mimic->master,
            hand->model().joint_index("index_middle_flexion"));
  EXPECT_TRUE(hand->mount_in_palm().isApprox(Eigen::Isometry3d::Identity()));
  EXPECT_EQ(HandModel::load_named("default")->fingerprint(), hand->fingerprint());
}

TEST(HandModel, DefaultFingertipsWhereTheUrdfSaysThey) {
  const auto hand = HandModel::load_default();
  const std::size_t index = hand->finger_index("index");
  const KinematicChain& chain = hand->fingers()[index].chain;
  // Straight finger: knuckle (-0.012, 0.032, 0.104) + 55 + 30 + 20 mm along the palm's z.
  const Eigen::Vector3d straight = chain.forward(chain.zero()) * hand->fingers()[index].tip.center;
  EXPECT_LT((straight - Eigen::Vector3d(-0.012, 0.032, 0.209)).norm(), 1e-12);
  // Knuckle flexed 90 degrees about +y: the whole 105 mm finger points along the palm's +x.
  JointVector q = chain.zero();
  q[1] = std::numbers::pi / 2;
  const Eigen::Vector3d flexed = chain.forward(q) * hand->fingers()[index].tip.center;
  EXPECT_LT((flexed - Eigen::Vector3d(-0.012 + 0.105, 0.032, 0.104)).norm(), 1e-12);
  // Middle joint at 90 degrees (the distal one follows, another 90): the 30 mm middle phalanx
  // points along +x and the 20 mm distal one back along -z.
  q = chain.zero();
  q[2] = std::numbers::pi / 2;
  const Eigen::Vector3d curled = chain.forward(q) * hand->fingers()[index].tip.center;
  EXPECT_LT((curled - Eigen::Vector3d(-0.012 + 0.030, 0.032, 0.104 + 0.055 - 0.020)).norm(), 1e-12);
  // Random joints: the chain FK agrees with the model's whole-tree FK.
  Rng rng(7);
  for (std::size_t f = 0; f < hand->num_fingers(); ++f)
    for (int k = 0; k < 20; ++k) {
      const JointVector qr = test::random_joints(hand->fingers()[f].chain, rng);
      const Eigen::Vector3d c =
          hand->fingers()[f].chain.forward(qr) * hand->fingers()[f].tip.center;
      EXPECT_LT((c - tree_fk_center(*hand, f, qr)).norm(), 1e-12);
    }
}

TEST(HandModel, PairDistanceBoundsHoldAndMatchTheDerivation) {
  const auto hand = HandModel::load_default();
  const std::size_t index = hand->finger_index("index");
  const std::size_t middle = hand->finger_index("middle");
  // Knuckles 32 mm apart; each contact within 55 + 30 + 20 + 9 = 114 mm of its knuckle.
  EXPECT_NEAR(hand->max_pair_distance(index, middle), 0.032 + 2 * 0.114, 1e-12);
  EXPECT_DOUBLE_EQ(hand->min_pair_distance(index, middle), 0.0);
  // Sampled contact points (any point of the pad's cone) never leave the bounds.
  Rng rng(11);
  const std::size_t samples = test::scaled_count(20000);
  for (std::size_t k = 0; k < samples; ++k) {
    std::vector<Eigen::Vector3d> points;
    for (const Finger& f : hand->fingers()) {
      const Eigen::Isometry3d tip = f.chain.forward(test::random_joints(f.chain, rng));
      const Eigen::Vector3d pad =
          test::tilted(tip.linear() * f.tip.pointing, rng.uniform(0.0, 0.5), rng);
      points.push_back(tip * f.tip.center + f.tip.radius * pad);
    }
    for (std::size_t i = 0; i < points.size(); ++i)
      for (std::size_t j = i + 1; j < points.size(); ++j) {
        const double d = (points[i] - points[j]).norm();
        ASSERT_LE(d, hand->max_pair_distance(i, j));
        ASSERT_GE(d, hand->min_pair_distance(i, j));
      }
  }
}

TEST(HandModel, AllegroLoads) {
  GRASPMAP_REQUIRE_SHARED(
      urdf, "hands/allegro/allegro_hand_description/allegro_hand_description_right.urdf");
  const auto hand = HandModel::load_named("allegro");
  ASSERT_EQ(hand->num_fingers(), 4u);
  EXPECT_EQ(hand->total_finger_dof(), 16);
  EXPECT_EQ(hand->geometry_source(), HandGeometrySource::Visual);
  EXPECT_TRUE(hand->fingers()[0].thumb);
  EXPECT_NE(hand->fingerprint(), HandModel::load_default()->fingerprint());
  // Index finger straight: joint_0.0 sits at (0, 0.0435, -0.001542) rolled by -5 degrees about x,
  // then 16.4 + 54 + 38.4 + 26.7 = 135.5 mm along the rolled z = (0, sin 5deg, cos 5deg).
  const std::size_t index = hand->finger_index("index");
  const KinematicChain& chain = hand->fingers()[index].chain;
  const double roll = 0.08726646255;
  const Eigen::Vector3d expected(0.0, 0.0435 + 0.1355 * std::sin(roll),
                                 -0.001542 + 0.1355 * std::cos(roll));
  EXPECT_LT((chain.forward(chain.zero()).translation() - expected).norm(), 1e-9);
  Rng rng(3);
  for (std::size_t f = 0; f < hand->num_fingers(); ++f) {
    const JointVector q = test::random_joints(hand->fingers()[f].chain, rng);
    EXPECT_LT((hand->fingers()[f].chain.forward(q) * hand->fingers()[f].tip.center -
               tree_fk_center(*hand, f, q))
                  .norm(),
              1e-12);
  }
}

// ---- bad input ----------------------------------------------------------------------------

void write(const fs::path& path, const std::string& text) {
  fs::create_directories(path.parent_path());
  std::ofstream(path) << text;
}

/// The message of the FileError/InputError loading `path` throws (fails the test when none is).
std::string load_error(const fs::path& path) {
  try {
    HandModel::load(path);
  } catch (const InputError& error) {
    return error.what();
  }
  ADD_FAILURE() << "no error for " << path;
  return {};
}

const char* const kUrdf = R"(<robot name="two_fingers">
  <link name="palm"><collision><geometry><box size="0.02 0.06 0.06"/></geometry></collision></link>
  <link name="a1"/><link name="a2"/><link name="b1"/><link name="b2"/>
  <joint name="ja1" type="revolute"><parent link="palm"/><child link="a1"/><origin xyz="0 0.02 0.03"/>
    <axis xyz="0 1 0"/><limit lower="0" upper="1.5" effort="1" velocity="1"/></joint>
  <joint name="ja2" type="revolute"><parent link="a1"/><child link="a2"/><origin xyz="0 0 0.05"/>
    <axis xyz="0 1 0"/><limit lower="0" upper="1.5" effort="1" velocity="1"/></joint>
  <joint name="jb1" type="revolute"><parent link="palm"/><child link="b1"/><origin xyz="0 -0.02 0.03"/>
    <axis xyz="0 1 0"/><limit lower="0" upper="1.5" effort="1" velocity="1"/></joint>
  <joint name="jb2" type="revolute"><parent link="b1"/><child link="b2"/><origin xyz="0 0 0.05"/>
    <axis xyz="0 1 0"/><limit lower="0" upper="1.5" effort="1" velocity="1"/></joint>
</robot>)";

std::string descriptor(const std::string& urdf, const std::string& palm,
                       const std::string& fingers) {
  return R"({"name": "test", "urdf": ")" + urdf + R"(", "palm_link": ")" + palm +
         R"(", "fingers": )" + fingers + "}";
}

const char* const kFingers = R"([
  {"name": "a", "tip_link": "a2", "thumb": true, "tip": {"center": [0, 0, 0.04], "radius": 0.01, "pointing": [1, 0, 0]}},
  {"name": "b", "tip_link": "b2", "tip": {"center": [0, 0, 0.04], "radius": 0.01, "pointing": [1, 0, 0]}}])";

TEST(HandModelErrors, AValidSmallHandLoads) {
  const fs::path dir = test::temp_dir("valid");
  write(dir / "hand.urdf", kUrdf);
  write(dir / "hand.json", descriptor("hand.urdf", "palm", kFingers));
  const auto hand = HandModel::load(dir / "hand.json");
  EXPECT_EQ(hand->num_fingers(), 2u);
  // Knuckles 40 mm apart, each contact within 50 + 40 + 10 mm of its knuckle.
  EXPECT_NEAR(hand->max_pair_distance(0, 1), 0.04 + 0.2, 1e-12);
}

TEST(HandModelErrors, MissingAndMalformedFiles) {
  const fs::path dir = test::temp_dir("files");
  EXPECT_NE(load_error(dir / "none.json").find("does not exist"), std::string::npos);
  write(dir / "truncated.json", R"({"name": "x", "urdf": )");
  EXPECT_NE(load_error(dir / "truncated.json").find("malformed JSON"), std::string::npos);
  write(dir / "array.json", "[1, 2]");
  EXPECT_NE(load_error(dir / "array.json").find("JSON object"), std::string::npos);
  write(dir / "no_urdf.json", descriptor("missing.urdf", "palm", kFingers));
  EXPECT_NE(load_error(dir / "no_urdf.json").find("missing.urdf does not exist"),
            std::string::npos);
  write(dir / "no_urdf_field.json", R"({"palm_link": "palm"})");
  EXPECT_NE(load_error(dir / "no_urdf_field.json").find("missing field \"urdf\""),
            std::string::npos);
  // A URDF whose collision mesh is missing: the kinematics loader names the mesh.
  std::string with_mesh = kUrdf;
  with_mesh.replace(with_mesh.find("<box size=\"0.02 0.06 0.06\"/>"), 28,
                    "<mesh filename=\"meshes/palm.stl\"/>");
  write(dir / "mesh.urdf", with_mesh);
  write(dir / "mesh.json", descriptor("mesh.urdf", "palm", kFingers));
  EXPECT_NE(load_error(dir / "mesh.json").find("palm.stl"), std::string::npos);
  EXPECT_THROW(HandModel::load_named("no_such_hand"), InputError);
}

TEST(HandModelErrors, UnknownLinksNoFingertipsAndLoops) {
  const fs::path dir = test::temp_dir("links");
  write(dir / "hand.urdf", kUrdf);
  write(dir / "palm.json", descriptor("hand.urdf", "wrist", kFingers));
  const std::string palm = load_error(dir / "palm.json");
  EXPECT_NE(palm.find("unknown link \"wrist\""), std::string::npos) << palm;
  EXPECT_NE(palm.find("a2"), std::string::npos) << "the message lists the URDF's links: " << palm;
  std::string fingers = kFingers;
  fingers.replace(fingers.find("\"b2\""), 4, "\"b9\"");
  write(dir / "tip.json", descriptor("hand.urdf", "palm", fingers));
  EXPECT_NE(load_error(dir / "tip.json").find("unknown link \"b9\""), std::string::npos);
  write(dir / "empty.json", descriptor("hand.urdf", "palm", "[]"));
  EXPECT_NE(load_error(dir / "empty.json").find("no fingertips"), std::string::npos);
  write(dir / "nofingers.json", R"({"urdf": "hand.urdf", "palm_link": "palm"})");
  EXPECT_NE(load_error(dir / "nofingers.json").find("no fingertips"), std::string::npos);
  // A tip that is not below the palm (here: the palm is a fingertip's own link).
  write(dir / "above.json", descriptor("hand.urdf", "a2", kFingers));
  EXPECT_FALSE(load_error(dir / "above.json").empty());
  // A loop: link a2 is also the child of a joint from b2.
  std::string loop = kUrdf;
  loop.insert(
      loop.find("</robot>"),
      R"(<joint name="closing" type="fixed"><parent link="b2"/><child link="a1"/></joint>)");
  write(dir / "loop.urdf", loop);
  write(dir / "loop.json", descriptor("loop.urdf", "palm", kFingers));
  EXPECT_FALSE(load_error(dir / "loop.json").empty());
}

TEST(HandModelErrors, BadFingertipGeometryAndCoupling) {
  const fs::path dir = test::temp_dir("geometry");
  write(dir / "hand.urdf", kUrdf);
  std::string fingers = kFingers;
  fingers.replace(fingers.find("\"radius\": 0.01"), 14, "\"radius\": -1");
  write(dir / "radius.json", descriptor("hand.urdf", "palm", fingers));
  EXPECT_NE(load_error(dir / "radius.json").find("radius"), std::string::npos);
  fingers = kFingers;
  fingers.replace(fingers.find("\"pointing\": [1, 0, 0]"), 21, "\"pointing\": [0, 0, 0]");
  write(dir / "pointing.json", descriptor("hand.urdf", "palm", fingers));
  EXPECT_NE(load_error(dir / "pointing.json").find("pointing"), std::string::npos);
  fingers = kFingers;
  fingers.replace(fingers.find("[0, 0, 0.04]"), 12, "[0, 0]");
  write(dir / "center.json", descriptor("hand.urdf", "palm", fingers));
  EXPECT_NE(load_error(dir / "center.json").find("center"), std::string::npos);
  // A coupling the URDF does not have.
  std::string text = descriptor("hand.urdf", "palm", kFingers);
  text.insert(text.size() - 1,
              R"(, "coupled_joints": [{"joint": "ja2", "master": "ja1", "multiplier": 1.0}])");
  write(dir / "coupling.json", text);
  EXPECT_NE(load_error(dir / "coupling.json").find("<mimic>"), std::string::npos);
  // Two fingers on one tip.
  fingers = kFingers;
  fingers.replace(fingers.find("\"b2\""), 4, "\"a2\"");
  write(dir / "shared.json", descriptor("hand.urdf", "palm", fingers));
  EXPECT_NE(load_error(dir / "shared.json").find("share the tip link"), std::string::npos);
}

TEST(HandModelErrors, OneFingerAndFarAwayTipsAreRefusedAtLoad) {
  const fs::path dir = test::temp_dir("one_finger");
  write(dir / "hand.urdf", kUrdf);
  // The configurator refused a one-finger hand later, in a message without the file's name.
  std::string one = kFingers;
  one = one.substr(0, one.find("},\n") + 1) + "]";
  write(dir / "one.json", descriptor("hand.urdf", "palm", one));
  EXPECT_NE(load_error(dir / "one.json").find("at least two fingers"), std::string::npos);
  // A tip centre 1e300 m away loaded and left every contact pair out of reach (exit 4).
  std::string far = kFingers;
  far.replace(far.find("[0, 0, 0.04]"), 12, "[0, 0, 1e300]");
  write(dir / "far.json", descriptor("hand.urdf", "palm", far));
  EXPECT_NE(load_error(dir / "far.json").find("tip.center must be within 1 m"), std::string::npos);
  std::string text = descriptor("hand.urdf", "palm", kFingers);
  text.insert(text.size() - 1,
              R"(, "mount_in_palm": {"position": [1e300, 0, 0], "orientation": [0, 0, 0, 1]})");
  write(dir / "mount.json", text);
  EXPECT_NE(load_error(dir / "mount.json").find("within 10 m of the palm"), std::string::npos);
}

TEST(HandModelErrors, DirectoriesAndBytesThatAreNotUtf8GetAPrintableError) {
  const fs::path dir = test::temp_dir("odd_files");
  fs::create_directories(dir / "folder.json");
  EXPECT_NE(load_error(dir / "folder.json").find("is a directory"), std::string::npos);
  write(dir / "hand.urdf", kUrdf);
  std::string text = descriptor("hand.urdf", "palm", kFingers);
  text.replace(text.find("\"test\""), 6, "\"t\xff\"");
  write(dir / "bytes.json", text);
  const std::string message = load_error(dir / "bytes.json");
  EXPECT_NE(message.find("ill-formed UTF-8"), std::string::npos) << message;
  for (const char c : message) EXPECT_TRUE(c >= 0x20 && c < 0x7F) << message;
}

TEST(HandModel, ObjectsOfAnImpossibleSizeAreNamedAsSuch) {
  // A mesh read in the wrong units made the planner run out of attempts with only "the hand may
  // be unable to grasp this object".
  const auto hand = HandModel::load_default();
  const TriangleMesh sphere = make_builtin_object("sphere");
  const auto scaled = [&](double factor) {
    std::vector<Eigen::Vector3d> vertices = sphere.vertices();
    for (auto& v : vertices) v *= factor;
    return TriangleMesh(std::move(vertices), sphere.faces());
  };
  EXPECT_EQ(object_size_mismatch(*hand, sphere), "");
  const std::string large = object_size_mismatch(*hand, scaled(1000.0));
  EXPECT_NE(large.find("80 m across at its thinnest"), std::string::npos) << large;
  const std::string small = object_size_mismatch(*hand, scaled(0.001));
  EXPECT_NE(small.find("smaller than a fingertip"), std::string::npos) << small;
  for (const std::string& name : builtin_object_names())
    EXPECT_EQ(object_size_mismatch(*hand, make_builtin_object(name)), "") << name;
}

}  // namespace
}  // namespace graspmap
