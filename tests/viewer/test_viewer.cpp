// The viewer page writer: base64 against RFC 4648's vectors, the data block decoded by a
// decoder written here, the grasp order, the script-safe escaping and the errors.
#include <gtest/gtest.h>

#include <cstring>
#include <fstream>
#include <numbers>
#include <string>
#include <vector>

#include "base64.hpp"
#include "graspmap/core/atomic_file.hpp"
#include "graspmap/core/error.hpp"
#include "graspmap/core/pose.hpp"
#include "graspmap/hand/scene_export.hpp"
#include "graspmap/kinematics/arm_model.hpp"
#include "graspmap_fixtures.hpp"
#include "test_support.hpp"
#include "viewer_page.hpp"

namespace graspmap {
namespace {

TEST(Base64, MatchesRfc4648Vectors) {
  const std::vector<std::pair<std::string, std::string>> vectors{{"", ""},
                                                                 {"f", "Zg=="},
                                                                 {"fo", "Zm8="},
                                                                 {"foo", "Zm9v"},
                                                                 {"foob", "Zm9vYg=="},
                                                                 {"fooba", "Zm9vYmE="},
                                                                 {"foobar", "Zm9vYmFy"}};
  for (const auto& [plain, encoded] : vectors)
    EXPECT_EQ(base64_encode(plain.data(), plain.size()), encoded) << plain;
  const unsigned char high[] = {0xff, 0xfe, 0xfd};
  EXPECT_EQ(base64_encode(high, 3), "//79");
}

/// An independent decoder (lookup by search in the alphabet), for reading the page's arrays.
std::vector<unsigned char> decode(const std::string& text) {
  const std::string alphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::vector<unsigned char> out;
  unsigned bits = 0;
  int count = 0;
  for (char c : text) {
    if (c == '=') break;
    bits = (bits << 6) | static_cast<unsigned>(alphabet.find(c));
    count += 6;
    if (count >= 8) {
      count -= 8;
      out.push_back(static_cast<unsigned char>((bits >> count) & 0xff));
    }
  }
  return out;
}

template <class T>
std::vector<T> decode_array(const nlohmann::json& value) {
  const std::vector<unsigned char> bytes = decode(value.get<std::string>());
  EXPECT_EQ(bytes.size() % sizeof(T), 0u);
  std::vector<T> out(bytes.size() / sizeof(T));
  std::memcpy(out.data(), bytes.data(), out.size() * sizeof(T));
  return out;
}

ViewerGrasp grasp(std::uint64_t attempt, double quality) {
  ViewerGrasp g;
  g.attempt = attempt;
  g.quality = quality;
  g.robust_quality = quality / 2;
  g.points = {{0.01, 0.02, 0.03}};
  g.normals = {{0, 0, 1}};
  g.fingers = {"thumb"};
  g.hand = test::grid_mesh(1);
  return g;
}

TEST(ViewerData, HoldsTheMeshAttributesAndGraspsByQuality) {
  ViewerContent content;
  content.object = test::grid_mesh(2, 0.25);  // 8 faces, one vertex lifted
  content.attributes.push_back({"frequency", {0, 3, 1, 0, 0, 2, 7, 1}});
  content.attributes.push_back({"mean", {0.5, -1, 0.25, 0, 0, 0, 0, 2}});
  content.attribute = "mean";
  content.grasps = {grasp(7, 0.2), grasp(3, 0.5), grasp(5, 0.2), grasp(1, 0.1)};
  content.mu = 0.4;
  content.stats = {{"funnel", nlohmann::json::array()}};
  const nlohmann::json data = viewer_data(content);

  const std::vector<float> vertices = decode_array<float>(data["object"]["vertices"]);
  ASSERT_EQ(vertices.size(), 3 * content.object->vertices().size());
  for (std::size_t v = 0; v < content.object->vertices().size(); ++v)
    for (int k = 0; k < 3; ++k)
      EXPECT_EQ(vertices[3 * v + static_cast<std::size_t>(k)],
                static_cast<float>(content.object->vertices()[v][k]));
  const std::vector<std::uint32_t> faces = decode_array<std::uint32_t>(data["object"]["faces"]);
  ASSERT_EQ(faces.size(), 24u);
  EXPECT_EQ(faces[3], content.object->faces()[1][0]);
  EXPECT_EQ(faces[23], content.object->faces()[7][2]);

  ASSERT_EQ(data["attributes"].size(), 2u);
  EXPECT_EQ(data["attribute"], 1);  // "mean"
  EXPECT_EQ(data["attributes"][0]["min"], 0.0);
  EXPECT_EQ(data["attributes"][0]["max"], 7.0);
  EXPECT_EQ(data["attributes"][1]["min"], -1.0);
  EXPECT_EQ(data["attributes"][1]["max"], 2.0);
  const std::vector<float> mean = decode_array<float>(data["attributes"][1]["values"]);
  EXPECT_EQ(mean, (std::vector<float>{0.5f, -1, 0.25f, 0, 0, 0, 0, 2}));

  // Highest quality first, equal qualities by attempt.
  std::vector<std::uint64_t> attempts;
  for (const auto& g : data["grasps"]) attempts.push_back(g["attempt"]);
  EXPECT_EQ(attempts, (std::vector<std::uint64_t>{3, 5, 7, 1}));
  EXPECT_EQ(data["grasps"][0]["robust_quality"], 0.25);
  EXPECT_EQ(decode_array<float>(data["grasps"][0]["points"]),
            (std::vector<float>{0.01f, 0.02f, 0.03f}));
  EXPECT_EQ(data["grasps"][0]["hand"]["num_faces"], 2);
  EXPECT_EQ(data["mu"], 0.4);
  EXPECT_TRUE(data["stats"].contains("funnel"));
}

TEST(ViewerData, NonFiniteValuesLeaveTheRangeAlone) {
  ViewerContent content;
  content.object = test::grid_mesh(1);
  content.attributes.push_back({"x", {std::numeric_limits<double>::infinity(), 4.0}});
  const nlohmann::json data = viewer_data(content);
  EXPECT_EQ(data["attributes"][0]["min"], 4.0);
  EXPECT_EQ(data["attributes"][0]["max"], 4.0);
}

TEST(ViewerData, RefusesInconsistentContent) {
  ViewerContent content;
  content.attributes.push_back({"frequency", {1, 2}});
  EXPECT_THROW(viewer_data(content), InputError);  // no object to colour
  content.object = test::grid_mesh(2);
  EXPECT_THROW(viewer_data(content), InputError);  // 2 values for 8 faces
  content.attributes[0].values.assign(8, 1.0);
  content.attribute = "max";
  EXPECT_THROW(viewer_data(content), InputError);  // no such attribute
  content.attribute = "frequency";
  content.mu = -0.1;
  EXPECT_THROW(viewer_data(content), InputError);
  content.mu = 0.5;
  EXPECT_NO_THROW(viewer_data(content));
}

TEST(ViewerPage, IsOneFileWithThreeJsAndNothingClosesItsScriptsEarly) {
  GRASPMAP_REQUIRE_VIEWER();
  ViewerContent content;
  content.title = "mug </script><b>";
  content.object = test::grid_mesh(1);
  content.grasps = {grasp(1, 0.1)};
  content.grasps[0].fingers = {"</script>"};
  const std::string page = viewer_html(content);
  EXPECT_EQ(page.rfind("<!DOCTYPE html>", 0), 0u);
  EXPECT_NE(page.find("REVISION=\"111\""), std::string::npos);  // three.js inlined
  EXPECT_NE(page.find("OrbitControls"), std::string::npos);
  EXPECT_NE(page.find("<title>mug &lt;/script&gt;&lt;b&gt;</title>"), std::string::npos);
  // Exactly the page's four script blocks end: the data and three scripts.
  std::size_t closes = 0;
  for (std::size_t at = page.find("</script"); at != std::string::npos;
       at = page.find("</script", at + 1))
    ++closes;
  EXPECT_EQ(closes, 4u);
  // No address the page would fetch.
  EXPECT_EQ(page.find("src=\"http"), std::string::npos);
  // The data block parses back to viewer_data.
  const std::string open = "<script type=\"application/json\" id=\"graspmap-data\">";
  const std::size_t begin = page.find(open) + open.size();
  const std::size_t end = page.find("</script>", begin);
  EXPECT_EQ(nlohmann::json::parse(page.substr(begin, end - begin)), viewer_data(content));

  const auto path = test::temp_dir("viewer") / "page.html";
  write_viewer_page(path, content);
  EXPECT_EQ(read_file(path), page);
}

TEST(ViewerData, PlacesTheObjectAndCarriesTheGlyphColourings) {
  ViewerContent content;
  content.object = test::grid_mesh(1);
  content.object_in_base = Eigen::Translation3d(0.5, -0.25, 0.125) *
                           Eigen::AngleAxisd(0.5 * std::numbers::pi, Eigen::Vector3d::UnitZ());
  ViewerCapability capability;
  capability.glyphs = {{4, ShapeKind::cone, {0.25, 0.5, 0.75}, {0, 0, 1}, 0.5},
                       {7, ShapeKind::band, {-0.25, 0.0, 1.0}, {0, 1, 0}, 0.25}};
  capability.radius = 0.045;
  capability.colourings.push_back({"index", {{255, 0, 1}, {2, 3, 250}}});
  content.capability = capability;
  const nlohmann::json data = viewer_data(content);
  // Column-major: the translation is entries 12-14; a quarter turn about z maps x to y.
  const std::vector<double> m = data["object_in_base"];
  ASSERT_EQ(m.size(), 16u);
  EXPECT_EQ(m[12], 0.5);
  EXPECT_EQ(m[13], -0.25);
  EXPECT_EQ(m[14], 0.125);
  EXPECT_NEAR(m[1], 1.0, 1e-15);  // column 0 (the image of x) is +y
  EXPECT_EQ(m[15], 1.0);
  EXPECT_EQ(data["capability"]["colourings"][0]["name"], "index");
  EXPECT_EQ(decode_array<unsigned char>(data["capability"]["colourings"][0]["colours"]),
            (std::vector<unsigned char>{255, 0, 1, 2, 3, 250}));
  // Per glyph: its kind, centre, axis and opening angle as typed arrays.
  const nlohmann::json& glyphs = data["capability"];
  EXPECT_EQ(glyphs["count"], 2);
  EXPECT_EQ(glyphs["radius"], 0.045);
  EXPECT_EQ(glyphs["segments"], 8);
  EXPECT_EQ(decode_array<unsigned char>(glyphs["kinds"]), (std::vector<unsigned char>{2, 4}));
  EXPECT_EQ(decode_array<float>(glyphs["centres"]),
            (std::vector<float>{0.25f, 0.5f, 0.75f, -0.25f, 0.0f, 1.0f}));
  EXPECT_EQ(decode_array<float>(glyphs["axes"]), (std::vector<float>{0, 0, 1, 0, 1, 0}));
  EXPECT_EQ(decode_array<float>(glyphs["angles"]), (std::vector<float>{0.5f, 0.25f}));
  content.capability->colourings[0].second.pop_back();
  EXPECT_THROW(viewer_data(content), InputError);  // not one colour per glyph
  content.capability->colourings.clear();
  content.capability->radius = 0.0;
  EXPECT_THROW(viewer_data(content), InputError);
  content.capability->radius = 0.045;
  content.capability->glyphs[1].kind = ShapeKind::empty;
  EXPECT_THROW(viewer_data(content), InputError);
}

TEST(ViewerGrasps, TheArmPostureIsItsForwardKinematics) {
  const auto hand = HandModel::load_default();
  const ArmModel arm = ArmModel::default_arm();
  const KinematicChain& chain = arm.chain();
  JointVector q(chain.dof());
  for (int i = 0; i < chain.dof(); ++i) q[i] = 0.1 * (i + 1);
  GraspRecord record;
  record.palm_pose = {0, 0, 0, 0, 0, 0, 1};
  record.joints = named_posture(*hand, "middle").named_joints(*hand);
  record.arm_joints.emplace();
  const std::vector<std::string> names = chain.variable_names();
  for (int i = chain.dof() - 1; i >= 0; --i)  // order must not matter: looked up by name
    record.arm_joints->emplace_back(names[static_cast<std::size_t>(i)], q[i]);
  const ViewerGrasp shown = viewer_grasp(record, *hand, &chain);
  ASSERT_EQ(shown.arm_frames.size(), chain.path_links().size());
  EXPECT_TRUE(shown.arm_frames.front().isApprox(Eigen::Isometry3d::Identity(), 1e-12));  // base
  EXPECT_TRUE(shown.arm_frames.back().isApprox(chain.forward(q), 1e-12));
  EXPECT_TRUE(viewer_grasp(record, *hand).arm_frames.empty());  // no arm given
  record.arm_joints->pop_back();
  EXPECT_THROW(viewer_grasp(record, *hand, &chain), InputError);
}

TEST(ViewerArm, EveryPathLinkWithGeometryIsMeshedInItsOwnFrame) {
  // The shipped iiwa: a cylinder per link from base_link to link_7, none on the flange.
  const ArmModel arm = ArmModel::default_arm();
  const KinematicChain& chain = arm.chain();
  const ViewerArm shown = viewer_arm(chain);
  EXPECT_TRUE(shown.warnings.empty());
  ASSERT_EQ(shown.links.size(), 8u);
  for (const ViewerArmLink& link : shown.links) {
    ASSERT_LT(link.path_index, chain.path_links().size());
    EXPECT_EQ(link.name, chain.path_links()[link.path_index]);
    const Link& urdf = arm.model().links()[arm.model().link_index(link.name)];
    // The shipped URDF has collision geometry only: drawn from it, with no warning.
    ASSERT_TRUE(urdf.visual.empty());
    ASSERT_EQ(urdf.collision.size(), 1u);
    const LinkShape& cylinder = urdf.collision[0];
    ASSERT_EQ(cylinder.kind, LinkShape::Kind::Cylinder);
    // Every vertex on the cylinder's surface (its axis: the shape origin's z), in the link frame.
    EXPECT_EQ(link.mesh.num_faces(), 64u);
    for (const Eigen::Vector3d& v : link.mesh.vertices()) {
      const Eigen::Vector3d local = cylinder.origin.inverse() * v;
      EXPECT_LE(std::abs(local.z()), 0.5 * cylinder.length + 1e-12);
      const double radial = local.head<2>().norm();
      EXPECT_TRUE(std::abs(radial - cylinder.radius) < 1e-12 || radial < 1e-12) << radial;
    }
  }
  EXPECT_EQ(shown.links.back().name, "link_7");
  // In the page, once per arm; each grasp carries the frames.
  ViewerContent content;
  content.arm = shown;
  const nlohmann::json data = viewer_data(content);
  ASSERT_EQ(data["arm_links"].size(), 8u);
  EXPECT_EQ(data["arm_links"][7]["path_index"], shown.links[7].path_index);
  EXPECT_EQ(data["arm_links"][7]["mesh"]["num_faces"], 64);
}

TEST(ViewerArm, LinksWhoseVisualMeshesAreMissingAreDrawnFromTheirCollisionGeometry) {
  const std::filesystem::path dir = test::temp_dir("viewer_arm");
  {
    std::ofstream mesh(dir / "link_b.stl");
    mesh << "solid t\n facet normal 0 0 1\n  outer loop\n   vertex 0 0 0\n   vertex 0.1 0 0\n"
            "   vertex 0 0.1 0\n  endloop\n endfacet\nendsolid t\n";
  }
  const std::string urdf = R"(<robot name="r">
  <link name="a"><visual><geometry><mesh filename="missing_a.stl"/></geometry></visual>
    <collision><geometry><box size="0.1 0.2 0.3"/></geometry></collision></link>
  <link name="b"><visual><geometry><mesh filename="link_b.stl"/></geometry></visual></link>
  <link name="c"><visual><geometry><mesh filename="missing_c.stl"/></geometry></visual></link>
  <link name="d"/>
  <joint name="j1" type="revolute"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="j2" type="revolute"><parent link="b"/><child link="c"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="j3" type="fixed"><parent link="c"/><child link="d"/></joint>
</robot>)";
  UrdfOptions options;
  options.require_meshes = false;
  options.resolve_meshes = true;
  const auto model = std::make_shared<const KinematicModel>(
      KinematicModel::from_urdf_string(urdf, "r.urdf", dir, options));
  const ViewerArm shown = viewer_arm(KinematicChain(model, "a", "d"));
  ASSERT_EQ(shown.links.size(), 2u);
  EXPECT_EQ(shown.links[0].name, "a");  // its box
  EXPECT_EQ(shown.links[0].mesh.num_faces(), 12u);
  EXPECT_EQ(shown.links[1].name, "b");  // its own visual mesh
  EXPECT_EQ(shown.links[1].mesh.num_faces(), 1u);
  ASSERT_EQ(shown.warnings.size(), 2u);
  EXPECT_NE(shown.warnings[0].find("arm link a did not load"), std::string::npos)
      << shown.warnings[0];
  EXPECT_NE(shown.warnings[0].find("drawn from the collision geometry"), std::string::npos);
  EXPECT_NE(shown.warnings[1].find("arm link c is not drawn"), std::string::npos)
      << shown.warnings[1];
  EXPECT_NE(shown.warnings[1].find("missing_c.stl"), std::string::npos);
}

TEST(ViewerArm, AnArmWithoutLinkGeometryIsDrawnThroughItsFramesOrigins) {
  // No link with geometry: the page has no link meshes and draws the grasp's arm as a stick
  // figure through the origins of its link frames (viewer.js armFigure: each frame's
  // translation column), the one array per grasp for both drawings.
  const std::string urdf = R"(<robot name="r">
  <link name="a"/><link name="b"/><link name="c"/>
  <joint name="j1" type="revolute"><parent link="a"/><child link="b"/><origin xyz="0 0 0.3"/>
    <axis xyz="0 1 0"/><limit lower="-2" upper="2" effort="1" velocity="1"/></joint>
  <joint name="j2" type="revolute"><parent link="b"/><child link="c"/><origin xyz="0.2 0 0.1"/>
    <axis xyz="0 0 1"/><limit lower="-2" upper="2" effort="1" velocity="1"/></joint>
</robot>)";
  const auto model = std::make_shared<const KinematicModel>(
      KinematicModel::from_urdf_string(urdf, "r.urdf", std::filesystem::path(".")));
  const KinematicChain chain(model, "a", "c");
  ViewerContent content;
  content.arm = viewer_arm(chain);
  EXPECT_TRUE(content.arm->links.empty());
  const auto hand = HandModel::load_default();
  GraspRecord record;
  record.palm_pose = {0, 0, 0, 0, 0, 0, 1};
  record.joints = named_posture(*hand, "middle").named_joints(*hand);
  record.arm_joints.emplace();
  record.arm_joints->emplace_back("j1", 0.4);
  record.arm_joints->emplace_back("j2", -0.3);
  content.grasps.push_back(viewer_grasp(record, *hand, &chain));
  record.arm_joints.reset();
  content.grasps.push_back(viewer_grasp(record, *hand, &chain));  // not planned for an arm
  content.grasps.back().attempt = 1;
  const nlohmann::json data = viewer_data(content);
  EXPECT_TRUE(data["arm_links"].empty());
  const nlohmann::json& grasp = data["grasps"][0];
  EXPECT_FALSE(grasp.contains("arm"));
  JointVector q(2);
  q << 0.4, -0.3;
  std::vector<Eigen::Isometry3d> expected;
  chain.forward_links(q, expected);
  ASSERT_EQ(expected.size(), 3u);
  const std::vector<float> frames = decode_array<float>(grasp["arm_frames"]);
  ASSERT_EQ(frames.size(), 16 * expected.size());
  for (std::size_t i = 0; i < expected.size(); ++i)
    for (int r = 0; r < 3; ++r)
      EXPECT_EQ(frames[16 * i + 12 + r], static_cast<float>(expected[i].translation()[r]))
          << i << " " << r;
  // Three distinct origins: a figure of two rods.
  EXPECT_GT((expected[1].translation() - expected[0].translation()).norm(), 0.1);
  EXPECT_GT((expected[2].translation() - expected[1].translation()).norm(), 0.1);
  EXPECT_TRUE(data["grasps"][1]["arm_frames"].is_null());  // no arm drawn
}

TEST(ViewerGrasps, ARecordPosesTheHandAsItsConfigurationDoes) {
  const auto hand = HandModel::load_default();
  HandConfiguration configuration = named_posture(*hand, "middle");
  configuration.palm_in_object = Eigen::Translation3d(0.01, -0.02, 0.05) *
                                 Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized());
  GraspRecord record;
  record.attempt = 9;
  record.palm_pose = pose_to_xyz_quat(configuration.palm_in_object);
  record.joints = configuration.named_joints(*hand);
  record.quality = 0.3;
  const HandConfiguration back = configuration_from_record(record, *hand);
  ASSERT_EQ(back.finger_joints.size(), configuration.finger_joints.size());
  for (std::size_t f = 0; f < back.finger_joints.size(); ++f)
    EXPECT_TRUE(back.finger_joints[f].isApprox(configuration.finger_joints[f], 1e-12)) << f;
  EXPECT_TRUE(back.palm_in_object.isApprox(configuration.palm_in_object, 1e-12));
  const ViewerGrasp shown = viewer_grasp(record, *hand);
  const TriangleMesh expected = hand_mesh(*hand, configuration);
  ASSERT_EQ(shown.hand.num_faces(), expected.num_faces());
  for (std::size_t v = 0; v < expected.vertices().size(); ++v)
    EXPECT_TRUE(shown.hand.vertices()[v].isApprox(expected.vertices()[v], 1e-9)) << v;

  // A finger joint missing: planned with another hand.
  const std::string first = hand->fingers()[0].chain.variable_names()[0];
  std::erase_if(record.joints, [&](const auto& joint) { return joint.first == first; });
  EXPECT_THROW(configuration_from_record(record, *hand), InputError);
}

}  // namespace
}  // namespace graspmap
