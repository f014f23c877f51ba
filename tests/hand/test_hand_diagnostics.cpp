// Hand diagnostics (the pinch test), postures and the hand's PLY export, on a two-finger
// gripper whose figures follow from its URDF, on the shipped hands, and through the CLI.
#include "graspmap/hand/hand_diagnostics.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "graspmap/core/error.hpp"
#include "graspmap/hand/hand_configuration.hpp"
#include "graspmap/hand/scene_export.hpp"
#include "graspmap/mesh/mesh_io.hpp"
#include "test_support.hpp"

namespace graspmap {
namespace {

namespace fs = std::filesystem;

// Two fingertips on prismatic jaws along y: jaw a's tip link at y = 0.03 - s, jaw b's at
// y = -0.03 + s, s in [0, 0.02], both at z = 0.04 above the palm. With 5 mm fingertip spheres
// whose pads face each other, the pinchable thickness is (0.06 - 2 s) - 0.01 in [0.01, 0.05].
const char* const kGripperUrdf = R"(<robot name="gripper">
  <link name="palm"><collision><geometry><box size="0.02 0.08 0.02"/></geometry></collision></link>
  <link name="a"><collision><geometry><box size="0.01 0.01 0.03"/></geometry></collision></link>
  <link name="b"><collision><geometry><box size="0.01 0.01 0.03"/></geometry></collision></link>
  <joint name="ja" type="prismatic"><parent link="palm"/><child link="a"/><origin xyz="0 0.03 0.04"/>
    <axis xyz="0 -1 0"/><limit lower="0" upper="0.02" effort="1" velocity="1"/></joint>
  <joint name="jb" type="prismatic"><parent link="palm"/><child link="b"/><origin xyz="0 -0.03 0.04"/>
    <axis xyz="0 1 0"/><limit lower="0" upper="0.02" effort="1" velocity="1"/></joint>
</robot>)";

fs::path write_gripper(const std::string& name, const std::string& pad_a,
                       const std::string& pad_b) {
  const fs::path dir = test::temp_dir(name);
  std::ofstream(dir / "gripper.urdf") << kGripperUrdf;
  std::ofstream(dir / "gripper.json")
      << R"({"name": "gripper", "urdf": "gripper.urdf", "palm_link": "palm", "fingers": [
  {"name": "a", "tip_link": "a", "thumb": true, "tip": {"center": [0, 0, 0], "radius": 0.005, "pointing": )"
      << pad_a << R"(}},
  {"name": "b", "tip_link": "b", "tip": {"center": [0, 0, 0], "radius": 0.005, "pointing": )"
      << pad_b << "}}]}";
  return dir / "gripper.json";
}

TEST(HandDiagnostics, GripperPinchWidthsFollowFromItsJaws) {
  const auto hand = HandModel::load(write_gripper("pinch", "[0, -1, 0]", "[0, 1, 0]"));
  const HandDiagnostics diagnostics = diagnose_hand(*hand);
  ASSERT_EQ(diagnostics.oppositions.size(), 1u);  // b against the thumb a
  const FingerOpposition& o = diagnostics.oppositions[0];
  EXPECT_EQ(o.finger, 1u);
  EXPECT_EQ(o.partner, 0u);
  EXPECT_TRUE(o.opposes);
  EXPECT_NEAR(o.best_angle, 0.0, 1e-6);  // the pads face each other along the line exactly
  EXPECT_GE(o.min_width, 0.01 - 1e-12);
  EXPECT_LE(o.min_width, 0.0115);  // 512 x 512 sampled jaw pairs come close to the bounds
  EXPECT_LE(o.max_width, 0.05 + 1e-12);
  EXPECT_GE(o.max_width, 0.0485);
  EXPECT_TRUE(diagnostics.warnings.empty());
}

TEST(HandDiagnostics, PadsFacingAwayAreReported) {
  const auto hand = HandModel::load(write_gripper("away", "[0, 1, 0]", "[0, -1, 0]"));
  const HandDiagnostics diagnostics = diagnose_hand(*hand);
  ASSERT_EQ(diagnostics.oppositions.size(), 1u);
  EXPECT_FALSE(diagnostics.oppositions[0].opposes);
  EXPECT_NEAR(diagnostics.oppositions[0].best_angle, std::numbers::pi, 1e-6);
  ASSERT_EQ(diagnostics.warnings.size(), 1u);
  EXPECT_NE(diagnostics.warnings[0].find("finger 'b'"), std::string::npos);
  EXPECT_NE(diagnostics.warnings[0].find("pointing"), std::string::npos);

  HandDiagnosticsOptions bad;
  bad.postures_per_finger = 0;
  EXPECT_THROW(diagnose_hand(*hand, bad), InputError);
  bad = {};
  bad.mu = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(diagnose_hand(*hand, bad), InputError);
}

TEST(HandDiagnostics, ShippedHandsPinchWithEveryFinger) {
  for (const char* name : {"default", "allegro"}) {
    SCOPED_TRACE(name);
    const auto hand = HandModel::load_named(name);
    const HandDiagnostics diagnostics = diagnose_hand(*hand);
    EXPECT_EQ(diagnostics.oppositions.size(), hand->num_fingers() - 1);  // one thumb
    for (const FingerOpposition& o : diagnostics.oppositions) {
      EXPECT_TRUE(o.opposes) << hand->fingers()[o.finger].name;
      EXPECT_LT(o.min_width, o.max_width);
      EXPECT_LE(o.max_width, hand->max_pair_distance(o.finger, o.partner));
    }
    EXPECT_TRUE(diagnostics.warnings.empty());
  }
}

TEST(HandPosture, NamedPosturesSitOnTheLimits) {
  const auto hand = HandModel::load(write_gripper("posture", "[0, -1, 0]", "[0, 1, 0]"));
  EXPECT_DOUBLE_EQ(named_posture(*hand, "lower").finger_joints[0][0], 0.0);
  EXPECT_DOUBLE_EQ(named_posture(*hand, "upper").finger_joints[1][0], 0.02);
  EXPECT_DOUBLE_EQ(named_posture(*hand, "middle").finger_joints[0][0], 0.01);
  EXPECT_DOUBLE_EQ(named_posture(*hand, "zero").finger_joints[1][0], 0.0);
  EXPECT_THROW(named_posture(*hand, "open"), InputError);
}

TEST(HandExport, PadMarkersPointWhereThePadsPush) {
  const auto hand = HandModel::load(write_gripper("export", "[0, -1, 0]", "[0, 1, 0]"));
  const TriangleMesh mesh = hand_with_pads_mesh(*hand, named_posture(*hand, "middle"));
  // Links palm, a, b, then one marker per fingertip.
  EXPECT_EQ(mesh.part_names(), (std::vector<std::string>{"palm", "a", "b", "pad/a", "pad/b"}));
  // Jaw a's sphere centre is at (0, 0.02, 0.04) in the middle posture and its pad pushes along
  // -y: the marker's farthest point from the centre lies 4 radii (2 cm) toward -y, within the
  // rod's radius.
  const int pad_a = mesh.part_index("pad/a");
  const Eigen::Vector3d centre(0.0, 0.02, 0.04);
  Eigen::Vector3d far = centre;
  for (std::size_t f = 0; f < mesh.num_faces(); ++f) {
    if (mesh.face_part(f) != pad_a) continue;
    for (int c = 0; c < 3; ++c)
      if ((mesh.corner(f, c) - centre).norm() > (far - centre).norm()) far = mesh.corner(f, c);
  }
  EXPECT_NEAR(far.y(), 0.02 - 0.02, 1e-9);
  EXPECT_LE(std::hypot(far.x(), far.z() - 0.04), 0.0010);
  // The file has the same faces, and names the same parts in its header.
  const fs::path out = test::temp_dir("export_out") / "gripper.ply";
  export_hand(out, *hand, named_posture(*hand, "middle"));
  std::ifstream ply(out);
  std::size_t named_parts = 0, faces = 0;
  for (std::string line; std::getline(ply, line) && line != "end_header";) {
    named_parts += line.rfind("comment part ", 0) == 0;
    if (line.rfind("element face ", 0) == 0) faces = std::stoul(line.substr(13));
  }
  EXPECT_EQ(named_parts, 5u);
  EXPECT_EQ(faces, mesh.num_faces());
  EXPECT_GT(load_mesh(out).mesh.num_faces(), 0u);  // and it loads back
  EXPECT_THROW(export_hand(test::temp_dir("export_out") / "gripper.obj", *hand,
                           named_posture(*hand, "middle")),
               InputError);
  EXPECT_THROW(hand_with_pads_mesh(*hand, HandConfiguration{}), InputError);
}

TEST(HandCli, InfoAndExport) {
  const auto info = test::run_cli({"hand", "info", "--hand", "allegro"});
  ASSERT_EQ(info.exit_code, 0) << info.err;
  const auto json = nlohmann::json::parse(info.out);
  EXPECT_EQ(json["fingers"].size(), 4u);
  EXPECT_EQ(json["dof"].get<int>(), 16);
  EXPECT_EQ(json["oppositions"].size(), 3u);
  EXPECT_TRUE(json["warnings"].empty());

  const fs::path away = write_gripper("cli_away", "[0, 1, 0]", "[0, -1, 0]");
  const auto warned = test::run_cli({"hand", "info", "--hand", away.string()});
  ASSERT_EQ(warned.exit_code, 0) << warned.err;
  EXPECT_NE(warned.err.find("warning: finger 'b'"), std::string::npos) << warned.err;

  const fs::path out = test::temp_dir("cli_export") / "hand.ply";
  const auto exported = test::run_cli({"hand", "export", "--out", out.string()});
  ASSERT_EQ(exported.exit_code, 0) << exported.err;
  const auto written = nlohmann::json::parse(exported.out);
  EXPECT_EQ(written["faces"].get<std::size_t>(),
            hand_with_pads_mesh(*HandModel::load_default(),
                                named_posture(*HandModel::load_default(), "middle"))
                .num_faces());
  EXPECT_EQ(written["parts"].size(), 17u + 4u);  // palm + 4 x 4 finger links, 4 markers
  const auto wrong = test::run_cli(
      {"hand", "export", "--out", (test::temp_dir("cli_export") / "hand.stl").string()});
  EXPECT_EQ(wrong.exit_code, 1);
  EXPECT_NE(wrong.err.find("must be a .ply file"), std::string::npos) << wrong.err;
  EXPECT_NE(test::run_cli({"hand", "export", "--posture", "open", "--out", out.string()}).exit_code,
            0);
  EXPECT_EQ(test::run_cli({"hand", "info", "--hand", "/no/such/hand.json"}).exit_code, 1);
}

}  // namespace
}  // namespace graspmap
