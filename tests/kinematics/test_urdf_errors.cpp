#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "graspmap/core/error.hpp"
#include "graspmap/kinematics/kinematic_chain.hpp"
#include "graspmap/kinematics/kinematic_model.hpp"
#include "test_support.hpp"

namespace graspmap {
namespace {

namespace fs = std::filesystem;

void write(const fs::path& path, const std::string& text) {
  fs::create_directories(path.parent_path());
  std::ofstream(path) << text;
}

/// The message of the FileError that loading `path` throws (fails the test if none is thrown).
std::string load_error(const fs::path& path) {
  try {
    KinematicModel::load(path);
  } catch (const FileError& error) {
    EXPECT_EQ(error.path(), path.string());
    return error.what();
  }
  ADD_FAILURE() << "no FileError for " << path;
  return {};
}

const char* const kTwoLinks = R"(<robot name="r">
  <link name="a"/>
  <link name="b"><collision><geometry>MESH</geometry></collision></link>
  <joint name="j" type="revolute"><parent link="a"/><child link="b"/>
    <axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
</robot>)";

std::string with_mesh(const std::string& mesh) {
  std::string text = kTwoLinks;
  text.replace(text.find("MESH"), 4,
               "<mesh filename=\"" + mesh + "\" scale=\"0.001 0.001 0.001\"/>");
  return text;
}

TEST(UrdfErrors, MissingFile) {
  const fs::path path = test::temp_dir("urdf_missing") / "nothing.urdf";
  EXPECT_NE(load_error(path).find("file not found"), std::string::npos);
}

TEST(UrdfErrors, EmptyAndMalformedXml) {
  const fs::path dir = test::temp_dir("urdf_malformed");
  write(dir / "empty.urdf", "");
  EXPECT_NE(load_error(dir / "empty.urdf").find("empty"), std::string::npos);
  write(dir / "truncated.urdf", "<robot name=\"r\">\n<link name=\"a\"><visual>");
  const std::string truncated = load_error(dir / "truncated.urdf");
  EXPECT_NE(truncated.find("malformed XML at line"), std::string::npos) << truncated;
  write(dir / "not_xml.urdf", "this is not xml at all {");
  EXPECT_NE(load_error(dir / "not_xml.urdf").find("malformed XML"), std::string::npos);
  write(dir / "not_urdf.urdf", "<scene><link name=\"a\"/></scene>");
  EXPECT_NE(load_error(dir / "not_urdf.urdf").find("not a URDF"), std::string::npos);
  // Well-formed XML that urdfdom itself refuses: a limit that is not a number.
  write(dir / "bad_limit.urdf", R"(<robot name="r"><link name="a"/><link name="b"/>
    <joint name="j" type="revolute"><parent link="a"/><child link="b"/>
    <limit lower="abc" upper="1" effort="1" velocity="1"/></joint></robot>)");
  const std::string bad_limit = load_error(dir / "bad_limit.urdf");
  EXPECT_NE(bad_limit.find("invalid URDF"), std::string::npos) << bad_limit;
}

// Found by fuzzing (tests/fuzz/regressions/urdf): a file ending inside a UTF-8 sequence made
// TinyXML read past the text's end; bytes that are not UTF-8 are refused before it parses.
TEST(UrdfErrors, TextThatIsNotUtf8IsRefused) {
  const fs::path dir = test::temp_dir("urdf_utf8");
  write(dir / "cut.urdf", "<robot name=\"r\"><link name=\"a\"/></robot>\n<!-- DLR Hand\xe0");
  const std::string cut = load_error(dir / "cut.urdf");
  EXPECT_NE(cut.find("not UTF-8 text: byte 54 starts no valid UTF-8 character"), std::string::npos)
      << cut;
  write(dir / "latin1.urdf", "<robot name=\"r\xe9\"><link name=\"a\"/></robot>");
  EXPECT_NE(load_error(dir / "latin1.urdf").find("not UTF-8 text: byte 14"), std::string::npos);
  // UTF-8 in names and comments is fine.
  write(dir / "utf8.urdf",
        "<robot name=\"r\xc3\xa9\"><!-- \xe2\x9c\x93 --><link name=\"a\"/></robot>");
  EXPECT_NO_THROW(KinematicModel::load(dir / "utf8.urdf"));
}

// Found by fuzzing (regressions/urdf): urdfdom printed a message holding the box's size as a
// printf format, and "%0n" made it write through a null pointer (SEGV).
TEST(UrdfErrors, APercentSignInAnAttributeIsRefusedBeforeUrdfdomReadsIt) {
  const fs::path dir = test::temp_dir("urdf_percent");
  write(dir / "percent.urdf",
        "<robot name=\"r\">\n  <link name=\"palm\">\n    <collision><geometry>"
        "<box size=\"0.030 0.095%0n104\"/></geometry></collision>\n  </link>\n</robot>\n");
  const std::string message = load_error(dir / "percent.urdf");
  EXPECT_NE(message.find("<box> (line 3): attribute 'size' holds a '%'"), std::string::npos)
      << message;
  // In a comment it is harmless.
  write(dir / "comment.urdf", "<robot name=\"r\"><!-- 100 % --><link name=\"a\"/></robot>");
  EXPECT_NO_THROW(KinematicModel::load(dir / "comment.urdf"));
}

std::string with_geometry(const std::string& geometry) {
  std::string text = kTwoLinks;
  text.replace(text.find("MESH"), 4, geometry);
  return text;
}

TEST(UrdfErrors, DeeplyNestedXmlIsRefusedNotACrash) {
  // TinyXML recursed once per level and overflowed the stack (SIGSEGV).
  const fs::path dir = test::temp_dir("urdf_deep");
  std::string deep = "<robot name=\"r\"><link name=\"a\">";
  for (int i = 0; i < 100000; ++i) deep += "<x>";
  for (int i = 0; i < 100000; ++i) deep += "</x>";
  write(dir / "deep.urdf", deep + "</link></robot>");
  const std::string message = load_error(dir / "deep.urdf");
  EXPECT_NE(message.find("nested more than 100 deep"), std::string::npos) << message;
  // Comments, self-closing tags and '>' inside attribute values do not count as levels.
  std::string flat = "<robot name=\"r\"><!-- <a><b><c> -->";
  for (int i = 0; i < 200; ++i) flat += "<link name=\"l" + std::to_string(i) + "\" x=\"a>b\"/>";
  write(dir / "flat.urdf", flat + "</robot>");
  EXPECT_NE(load_error(dir / "flat.urdf").find("200 root links"), std::string::npos);
}

TEST(UrdfErrors, GeometryUrdfdomCannotParseIsRefusedNotDropped) {
  // urdfdom logged these, dropped the <collision> and returned the model: a link without geometry.
  const fs::path dir = test::temp_dir("urdf_geometry");
  for (const std::string geometry :
       {"<sphere radius=\"nan\"/>", "<cylinder radius=\"inf\" length=\"1\"/>",
        "<box size=\"1 nan 1\"/>"}) {
    SCOPED_TRACE(geometry);
    write(dir / "shape.urdf", with_geometry(geometry));
    const std::string message = load_error(dir / "shape.urdf");
    EXPECT_NE(message.find("invalid URDF"), std::string::npos) << message;
    EXPECT_NE(message.find("Could not parse collision element for Link [b]"), std::string::npos)
        << message;
  }
}

TEST(UrdfErrors, ZeroMeshScaleIsRefused) {
  const fs::path dir = test::temp_dir("urdf_scale");
  write(dir / "part.stl", "solid s\nendsolid s\n");
  write(dir / "zero.urdf", with_geometry("<mesh filename=\"part.stl\" scale=\"1 0 1\"/>"));
  const std::string zero = load_error(dir / "zero.urdf");
  EXPECT_NE(zero.find("mesh scale must be finite and non-zero"), std::string::npos) << zero;
  write(dir / "nan.urdf", with_geometry("<mesh filename=\"part.stl\" scale=\"nan 1 1\"/>"));
  EXPECT_NE(load_error(dir / "nan.urdf").find("Mesh scale"), std::string::npos);
  // A mirrored mesh is legitimate.
  write(dir / "mirrored.urdf", with_geometry("<mesh filename=\"part.stl\" scale=\"-1 1 1\"/>"));
  EXPECT_NO_THROW(KinematicModel::load(dir / "mirrored.urdf"));
}

// Finite but absurd values were accepted: a 1e300 m box, 1e300 rad limits. Each is refused
// with the element named; values at the edge of the ranges still load.
TEST(UrdfErrors, ValuesOutsidePhysicalRangesAreRefusedWithTheElementNamed) {
  const fs::path dir = test::temp_dir("urdf_ranges");
  struct Case {
    std::string name, text, message;
  };
  auto with_joint = [](const std::string& from, const std::string& to) {
    std::string text = with_geometry("<sphere radius=\"0.01\"/>");
    text.replace(text.find(from), from.size(), to);
    return text;
  };
  const std::vector<Case> cases = {
      {"box", with_geometry("<box size=\"1e300 1 1\"/>"), "link 'b': box larger than 100 m"},
      {"cylinder", with_geometry("<cylinder radius=\"0.1\" length=\"1e9\"/>"),
       "link 'b': cylinder larger than 100 m"},
      {"sphere", with_geometry("<sphere radius=\"1e300\"/>"), "link 'b': sphere larger than"},
      {"scale", with_geometry("<mesh filename=\"part.stl\" scale=\"1e9 1 1\"/>"),
       "link 'b': collision mesh scale beyond 1000"},
      {"limit", with_joint("lower=\"-1\"", "lower=\"-1e300\""),
       "joint 'j': limit -1e+300 rad is beyond 100 rad"},
      {"prismatic", with_joint("type=\"revolute\"", "type=\"prismatic\""), ""},
      {"origin", with_joint("<axis", "<origin xyz=\"0 0 1e200\"/><axis"),
       "joint 'j': origin more than 100 m from its parent"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    write(dir / (c.name + ".urdf"), c.text);
    if (c.message.empty()) {  // within the ranges: loads
      EXPECT_NO_THROW(KinematicModel::load(dir / (c.name + ".urdf")));
      continue;
    }
    const std::string message = load_error(dir / (c.name + ".urdf"));
    EXPECT_NE(message.find(c.message), std::string::npos) << message;
  }
  std::string prismatic = with_joint("type=\"revolute\"", "type=\"prismatic\"");
  prismatic.replace(prismatic.find("upper=\"1\""), 9, "upper=\"5e3\"");
  write(dir / "far_prismatic.urdf", prismatic);
  const std::string far = load_error(dir / "far_prismatic.urdf");
  EXPECT_NE(far.find("joint 'j': limit 5000 m is beyond 100 m"), std::string::npos) << far;
  // The edges: a 100 rad limit and a 100 m box load.
  write(dir / "edge.urdf", with_joint("lower=\"-1\"", "lower=\"-100\""));
  EXPECT_NO_THROW(KinematicModel::load(dir / "edge.urdf"));
  write(dir / "edge_box.urdf", with_geometry("<box size=\"100 1 1\"/>"));
  EXPECT_NO_THROW(KinematicModel::load(dir / "edge_box.urdf"));
}

TEST(UrdfErrors, NamesThatAreNotUtf8AreRefused) {
  // They reached JSON output (arm info), where nlohmann threw: an internal error, exit 3. Now
  // the whole text is checked before TinyXML reads it.
  const fs::path dir = test::temp_dir("urdf_utf8");
  std::string text = kTwoLinks;
  text.replace(text.find("MESH"), 4, "<sphere radius=\"0.1\"/>");
  text.replace(text.find("name=\"b\""), 8, "name=\"b\xff\"");
  text.replace(text.find("link=\"b\""), 8, "link=\"b\xff\"");
  write(dir / "bytes.urdf", text);
  const std::string message = load_error(dir / "bytes.urdf");
  EXPECT_NE(message.find("not UTF-8 text: byte 51 starts no valid UTF-8 character"),
            std::string::npos)
      << message;
}

TEST(UrdfErrors, LoopAndUnknownLinks) {
  const fs::path dir = test::temp_dir("urdf_tree");
  // a -> b -> a: no link is without a parent, so there is no root.
  write(dir / "loop.urdf", R"(<robot name="r"><link name="a"/><link name="b"/>
    <joint name="j1" type="fixed"><parent link="a"/><child link="b"/></joint>
    <joint name="j2" type="fixed"><parent link="b"/><child link="a"/></joint></robot>)");
  const std::string loop = load_error(dir / "loop.urdf");
  EXPECT_NE(loop.find("loop"), std::string::npos) << loop;

  write(dir / "unknown.urdf", R"(<robot name="r"><link name="a"/>
    <joint name="j1" type="fixed"><parent link="a"/><child link="ghost"/></joint></robot>)");
  const std::string unknown = load_error(dir / "unknown.urdf");
  EXPECT_NE(unknown.find("unknown child link 'ghost'"), std::string::npos) << unknown;

  write(dir / "two_parents.urdf", R"(<robot name="r"><link name="a"/><link name="b"/>
    <link name="c"/>
    <joint name="j1" type="fixed"><parent link="a"/><child link="c"/></joint>
    <joint name="j2" type="fixed"><parent link="b"/><child link="c"/></joint></robot>)");
  const std::string two = load_error(dir / "two_parents.urdf");
  EXPECT_NE(two.find("link 'c' has two parents"), std::string::npos) << two;

  write(dir / "two_roots.urdf", R"(<robot name="r"><link name="a"/><link name="b"/></robot>)");
  EXPECT_NE(load_error(dir / "two_roots.urdf").find("2 root links"), std::string::npos);

  write(dir / "no_limits.urdf", R"(<robot name="r"><link name="a"/><link name="b"/>
    <joint name="j" type="revolute"><parent link="a"/><child link="b"/></joint></robot>)");
  EXPECT_NE(load_error(dir / "no_limits.urdf").find("j"), std::string::npos);
}

TEST(UrdfErrors, MissingMeshFileAndUnknownPackage) {
  const fs::path dir = test::temp_dir("urdf_meshes");
  write(dir / "pkg" / "package.xml", "<package format=\"2\"><name>my_robot</name></package>");
  write(dir / "pkg" / "urdf" / "robot.urdf", with_mesh("package://my_robot/meshes/b.stl"));
  const std::string missing = load_error(dir / "pkg" / "urdf" / "robot.urdf");
  EXPECT_NE(missing.find("collision mesh file not found"), std::string::npos) << missing;
  EXPECT_NE(missing.find((dir / "pkg" / "meshes" / "b.stl").string()), std::string::npos)
      << missing;

  // Visual meshes are checked too (the Allegro hand's meshes are visual only).
  std::string visual = with_mesh("package://my_robot/meshes/b.stl");
  visual.replace(visual.find("<collision>"), 11, "<visual>");
  visual.replace(visual.find("</collision>"), 12, "</visual>");
  write(dir / "pkg" / "urdf" / "visual.urdf", visual);
  const std::string missing_visual = load_error(dir / "pkg" / "urdf" / "visual.urdf");
  EXPECT_NE(missing_visual.find("visual mesh file not found"), std::string::npos) << missing_visual;

  write(dir / "pkg" / "urdf" / "other.urdf", with_mesh("package://no_such_package/b.stl"));
  const std::string unknown = load_error(dir / "pkg" / "urdf" / "other.urdf");
  EXPECT_NE(unknown.find("no_such_package"), std::string::npos) << unknown;

  write(dir / "pkg" / "urdf" / "relative.urdf", with_mesh("../meshes/missing.stl"));
  EXPECT_NE(load_error(dir / "pkg" / "urdf" / "relative.urdf").find("missing.stl"),
            std::string::npos);
}

TEST(UrdfMeshes, PackagePathsResolveByPackageXmlManifestOrSibling) {
  const fs::path dir = test::temp_dir("urdf_packages");
  // package.xml declares the name; the folder is named differently.
  write(dir / "checkout" / "package.xml", "<package><name>\n  arm_pkg </name></package>");
  write(dir / "checkout" / "meshes" / "b.stl", "solid b\nendsolid b\n");
  write(dir / "checkout" / "urdf" / "arm.urdf", with_mesh("package://arm_pkg/meshes/b.stl"));
  const KinematicModel arm = KinematicModel::load(dir / "checkout" / "urdf" / "arm.urdf");
  const LinkShape& shape = arm.links()[arm.link_index("b")].collision.at(0);
  EXPECT_EQ(shape.kind, LinkShape::Kind::Mesh);
  EXPECT_EQ(shape.mesh_file, (dir / "checkout" / "meshes" / "b.stl").lexically_normal());
  EXPECT_EQ(shape.mesh_scale, Eigen::Vector3d(0.001, 0.001, 0.001));
  EXPECT_TRUE(arm.warnings().empty());  // a declared package is no guess

  // rosbuild manifest.xml: the folder name is the package name (as the Allegro hand's).
  write(dir / "hand_description" / "manifest.xml", "<package></package>");
  write(dir / "hand_description" / "meshes" / "b.stl", "solid b\nendsolid b\n");
  write(dir / "hand_description" / "hand.urdf",
        with_mesh("package://hand_description/meshes/b.stl"));
  const KinematicModel hand = KinematicModel::load(dir / "hand_description" / "hand.urdf");
  EXPECT_TRUE(fs::is_regular_file(hand.links()[1].collision.at(0).mesh_file));

  // A URDF outside the package finds it as a sibling folder of one of its ancestors.
  write(dir / "robots" / "combined.urdf", with_mesh("package://hand_description/meshes/b.stl"));
  write(dir / "robots" / "../hand_description/meshes/b.stl", "solid b\nendsolid b\n");
  const KinematicModel combined = KinematicModel::load(dir / "robots" / "combined.urdf");
  EXPECT_EQ(combined.links()[1].collision.at(0).mesh_file,
            (dir / "hand_description" / "meshes" / "b.stl").lexically_normal());
}

// URDFs exported by simulators: package://meshes/... and no package.xml anywhere. The path is
// guessed relative to the URDF's folder, then its parents, and the guess is named in a warning.
TEST(UrdfMeshes, UndeclaredPackageIsGuessedBesideTheUrdfWithAWarning) {
  const fs::path dir = test::temp_dir("urdf_package_guess");
  write(dir / "sim" / "meshes" / "b.stl", "solid b\nendsolid b\n");
  std::string two_meshes = with_mesh("package://meshes/b.stl");
  two_meshes.replace(two_meshes.find("</collision>"), 12,
                     "</collision><visual><geometry><mesh filename=\"package://meshes/b.stl\"/>"
                     "</geometry></visual>");
  write(dir / "sim" / "robot.urdf", two_meshes);
  const KinematicModel beside = KinematicModel::load(dir / "sim" / "robot.urdf");
  const fs::path expected = (dir / "sim" / "meshes" / "b.stl").lexically_normal();
  EXPECT_EQ(beside.links()[1].collision.at(0).mesh_file, expected);
  EXPECT_EQ(beside.links()[1].visual.at(0).mesh_file, expected);
  // One warning for the package, not one per mesh; it names the package and the guess.
  ASSERT_EQ(beside.warnings().size(), 1u);
  EXPECT_NE(beside.warnings()[0].find("package 'meshes'"), std::string::npos);
  EXPECT_NE(beside.warnings()[0].find(expected.string()), std::string::npos)
      << beside.warnings()[0];

  // The URDF in urdf/, the meshes in its parent's assets/: found one level up.
  write(dir / "robot" / "assets" / "b.stl", "solid b\nendsolid b\n");
  write(dir / "robot" / "urdf" / "robot.urdf", with_mesh("package://assets/b.stl"));
  const KinematicModel above = KinematicModel::load(dir / "robot" / "urdf" / "robot.urdf");
  EXPECT_EQ(above.links()[1].collision.at(0).mesh_file,
            (dir / "robot" / "assets" / "b.stl").lexically_normal());
  ASSERT_EQ(above.warnings().size(), 1u);

  // Nothing to guess: the error says where it looked for the package and the file.
  write(dir / "robot" / "urdf" / "lost.urdf", with_mesh("package://nowhere/b.stl"));
  const std::string lost = load_error(dir / "robot" / "urdf" / "lost.urdf");
  EXPECT_NE(lost.find("no package.xml or manifest.xml of package 'nowhere'"), std::string::npos)
      << lost;
  EXPECT_NE(lost.find("no nowhere/b.stl in or above"), std::string::npos) << lost;
}

TEST(UrdfErrors, MeshesNotRequiredWhenAskedSo) {
  const fs::path dir = test::temp_dir("urdf_no_meshes");
  write(dir / "robot.urdf", with_mesh("meshes/absent.stl"));
  UrdfOptions options;
  options.require_meshes = false;
  const KinematicModel model = KinematicModel::load(dir / "robot.urdf", options);
  EXPECT_EQ(model.joints().size(), 1u);
  // Not even resolved: a package that exists nowhere loads too, the URI kept as written.
  write(dir / "lost.urdf", with_mesh("package://nowhere/b.stl"));
  EXPECT_THROW(KinematicModel::load(dir / "lost.urdf"), FileError);
  const KinematicModel lost = KinematicModel::load(dir / "lost.urdf", options);
  EXPECT_EQ(lost.links()[1].collision.at(0).mesh_file, fs::path("package://nowhere/b.stl"));
  EXPECT_TRUE(lost.warnings().empty());
}

TEST(ChainErrors, UnknownLinksAndWrongDirection) {
  const fs::path dir = test::temp_dir("chain_errors");
  write(dir / "meshes" / "b.stl", "solid b\nendsolid b\n");
  write(dir / "robot.urdf", with_mesh("meshes/b.stl"));
  auto model = std::make_shared<const KinematicModel>(KinematicModel::load(dir / "robot.urdf"));
  try {
    KinematicChain(model, "a", "nope");
    ADD_FAILURE() << "no error for an unknown tip link";
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("unknown link 'nope'"), std::string::npos);
    EXPECT_NE(std::string(error.what()).find("links: a, b"), std::string::npos) << error.what();
  }
  EXPECT_THROW(KinematicChain(model, "b", "a"), InputError);
  const KinematicChain chain(model, "a", "b");
  EXPECT_EQ(chain.dof(), 1);
  EXPECT_EQ(chain.variable_names(), std::vector<std::string>{"j"});
}

}  // namespace
}  // namespace graspmap
