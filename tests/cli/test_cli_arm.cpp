#include <gtest/gtest.h>

#include <filesystem>
#include <regex>

#include <nlohmann/json.hpp>

#include "graspmap/kinematics/arm_model.hpp"
#include "test_support.hpp"

namespace graspmap {
namespace {

TEST(ArmCli, InfoFkIk) {
  const auto info = test::run_cli({"arm", "info"});
  ASSERT_EQ(info.exit_code, 0) << info.err;
  const auto json = nlohmann::json::parse(info.out);
  EXPECT_EQ(json["dof"], 7);
  EXPECT_EQ(json["solver"], "srs-analytic");
  EXPECT_NEAR(json["srs"]["upper_arm"].get<double>(), 0.42, 1e-12);

  // Elbow at 90 deg: flange at (0.526, 0, 0.78), see DefaultArmHasTheIiwaParameters.
  const auto fk =
      test::run_cli({"arm", "fk", "--joints", "0", "0", "0", "1.5707963267948966", "0", "0", "0"});
  ASSERT_EQ(fk.exit_code, 0) << fk.err;
  const auto pose = nlohmann::json::parse(fk.out);
  EXPECT_NEAR(pose["position"][0].get<double>(), 0.526, 1e-9);
  EXPECT_NEAR(pose["position"][2].get<double>(), 0.78, 1e-9);

  // IK of that pose: a solution whose FK (checked here through the library) is the pose.
  std::vector<std::string> args{"arm", "ik", "--pose"};
  for (const auto& v : pose["position"]) args.push_back(std::to_string(v.get<double>()));
  for (const auto& v : pose["quaternion_xyzw"]) args.push_back(std::to_string(v.get<double>()));
  const auto ik = test::run_cli(args);
  ASSERT_EQ(ik.exit_code, 0) << ik.err;
  const auto solution = nlohmann::json::parse(ik.out);
  ASSERT_TRUE(solution["reachable"].get<bool>());
  const ArmModel arm = ArmModel::default_arm();
  JointVector q(7);
  for (int i = 0; i < 7; ++i) {
    q[i] = solution["joints"][arm.chain().variable_names()[static_cast<std::size_t>(i)]];
  }
  EXPECT_LT((arm.chain().forward(q).translation() - Eigen::Vector3d(0.526, 0, 0.78)).norm(), 1e-5);
  EXPECT_FALSE(solution["feasible_arm_angles"].empty());

  const auto far = test::run_cli({"arm", "ik", "--pose", "3", "0", "0", "0", "0", "0", "1"});
  ASSERT_EQ(far.exit_code, 0) << far.err;
  EXPECT_FALSE(nlohmann::json::parse(far.out)["reachable"].get<bool>());
}

// A URDF as simulators publish it: package://meshes/... paths, no package.xml, and here no mesh
// files at all. The commands that need only kinematics must not care.
TEST(ArmCli, KinematicsOnlyCommandsNeedNoMeshes) {
  const auto dir = test::temp_dir("arm_cli_no_meshes");
  const std::string urdf =
      std::regex_replace(ArmModel::default_arm_urdf(), std::regex("<cylinder[^>]*/>"),
                         "<mesh filename=\"package://meshes/link.stl\"/>");
  ASSERT_NE(urdf, ArmModel::default_arm_urdf());
  test::write_bytes(dir / "arm.urdf", urdf);
  const std::vector<std::string> arm{
      "--arm", (dir / "arm.urdf").string(), "--base", "base_link", "--tip", "flange"};
  const auto with_arm = [&](std::vector<std::string> args) {
    args.insert(args.end(), arm.begin(), arm.end());
    return args;
  };

  const auto info = test::run_cli(with_arm({"arm", "info"}));
  ASSERT_EQ(info.exit_code, 0) << info.err;
  EXPECT_EQ(nlohmann::json::parse(info.out)["solver"], "srs-analytic");
  const auto fk = test::run_cli(
      with_arm({"arm", "fk", "--joints", "0", "0", "0", "1.5707963267948966", "0", "0", "0"}));
  ASSERT_EQ(fk.exit_code, 0) << fk.err;
  EXPECT_NEAR(nlohmann::json::parse(fk.out)["position"][0].get<double>(), 0.526, 1e-9);
  const auto ik =
      test::run_cli(with_arm({"arm", "ik", "--pose", "0.526", "0", "0.78", "0", "0", "0", "1"}));
  ASSERT_EQ(ik.exit_code, 0) << ik.err;
  EXPECT_TRUE(nlohmann::json::parse(ik.out)["reachable"].get<bool>());

  const std::string map = (dir / "arm.h5").string();
  const auto build = test::run_cli(with_arm(
      {"capmap", "build", "--voxel", "0.3", "--points", "20", "--rolls", "1", "--out", map}));
  ASSERT_EQ(build.exit_code, 0) << build.err;
  const auto eval = test::run_cli(with_arm({"capmap", "eval", map, "--samples", "2000"}));
  ASSERT_EQ(eval.exit_code, 0) << eval.err;
  EXPECT_GT(nlohmann::json::parse(eval.out)["cube"]["agreement"].get<double>(), 0.8);
  const auto query =
      test::run_cli({"capmap", "query", map, "--pose", "0.4", "0", "0.5", "0", "0", "0", "1"});
  ASSERT_EQ(query.exit_code, 0) << query.err;
  // No guessing happened, so nothing to warn about.
  EXPECT_EQ(build.err.find("warning"), std::string::npos) << build.err;
}

// The same URDF with its meshes beside it in meshes/ (the simulator's layout): the paths are
// guessed there, and every command that loads the arm names the guess in one warning.
TEST(ArmCli, PackageGuessIsNamedInAWarning) {
  const auto dir = test::temp_dir("arm_cli_package_guess");
  std::filesystem::create_directories(dir / "meshes");
  test::write_bytes(dir / "meshes" / "link.stl", "solid link\nendsolid link\n");
  test::write_bytes(dir / "arm.urdf",
                    std::regex_replace(ArmModel::default_arm_urdf(), std::regex("<cylinder[^>]*/>"),
                                       "<mesh filename=\"package://meshes/link.stl\"/>"));
  const std::vector<std::string> arm{
      "--arm", (dir / "arm.urdf").string(), "--base", "base_link", "--tip", "flange"};
  const std::string guess = (dir / "meshes" / "link.stl").lexically_normal().string();
  for (std::vector<std::string> args :
       {std::vector<std::string>{"arm", "ik", "--pose", "0.526", "0", "0.78", "0", "0", "0", "1"},
        std::vector<std::string>{"capmap", "build", "--voxel", "0.3", "--points", "20", "--rolls",
                                 "1", "--out", (dir / "arm.h5").string()}}) {
    args.insert(args.end(), arm.begin(), arm.end());
    const auto result = test::run_cli(args);
    ASSERT_EQ(result.exit_code, 0) << args[0] << ": " << result.err;
    const auto at = result.err.find("graspmap: warning: no package.xml names package 'meshes'");
    EXPECT_NE(at, std::string::npos) << args[0] << ": " << result.err;
    EXPECT_NE(result.err.find(guess), std::string::npos) << args[0] << ": " << result.err;
    EXPECT_NE(
        result.err.find("taken relative to " + (dir / "meshes").lexically_normal().string() + ")"),
        std::string::npos)
        << result.err;
    // One warning for the package, not one per link.
    EXPECT_EQ(result.err.find("graspmap: warning:", at + 1), std::string::npos) << result.err;
  }
}

// The UR5 gets the UR solver, and arm info says so and why; arm ik solves its own FK pose.
TEST(ArmCli, Ur5GetsTheUrSolver) {
  GRASPMAP_REQUIRE_SHARED(urdf,
                          "arms/example-robot-data/robots/ur_description/urdf/ur5_robot.urdf");
  const std::vector<std::string> arm{"--arm",     urdf.string(), "--base",
                                     "base_link", "--tip",       "tool0"};
  std::vector<std::string> args{"arm", "info"};
  args.insert(args.end(), arm.begin(), arm.end());
  const auto info = test::run_cli(args);
  ASSERT_EQ(info.exit_code, 0) << info.err;
  const auto json = nlohmann::json::parse(info.out);
  EXPECT_EQ(json["solver"], "ur-analytic");
  EXPECT_NE(json["solver_reason"].get<std::string>().find("axes 2-4 parallel"), std::string::npos);
  EXPECT_NEAR(json["ur"]["upper_arm"].get<double>(), 0.425, 1e-12);
  EXPECT_TRUE(json["srs"].is_null());
  // tool0 at q = 0 (see UrIk.GeometryOfTheShippedUr5), turned: reachable, FK-verified.
  args = {"arm", "ik", "--pose", "0.81725", "0.19145", "-0.005491", "0", "0", "0", "1"};
  args.insert(args.end(), arm.begin(), arm.end());
  const auto ik = test::run_cli(args);
  ASSERT_EQ(ik.exit_code, 0) << ik.err;
  const auto solution = nlohmann::json::parse(ik.out);
  EXPECT_EQ(solution["solver"], "ur-analytic");
  EXPECT_TRUE(solution["exact"].get<bool>());
  EXPECT_TRUE(solution["reachable"].get<bool>());
  EXPECT_LT(solution["position_error"].get<double>(), 1e-6);
}

// A 6-joint arm with a spherical wrist (the IRB 120's geometry) gets the spherical-wrist solver:
// arm info says so and why, arm ik solves its own FK pose exactly, capmap build uses it.
TEST(ArmCli, SphericalWristArmGetsItsClosedForm) {
  const std::string urdf = (test::project_dir() / "tests/data/arms/irb_like.urdf").string();
  const std::vector<std::string> arm{"--arm", urdf, "--base", "base", "--tip", "flange"};
  const auto with_arm = [&](std::vector<std::string> args) {
    args.insert(args.end(), arm.begin(), arm.end());
    return args;
  };
  const auto info = test::run_cli(with_arm({"arm", "info"}));
  ASSERT_EQ(info.exit_code, 0) << info.err;
  const auto json = nlohmann::json::parse(info.out);
  EXPECT_EQ(json["solver"], "spherical-wrist-analytic");
  EXPECT_NE(json["solver_reason"].get<std::string>().find("axes 4-6 meeting"), std::string::npos);
  EXPECT_NEAR(json["spherical_wrist"]["upper_arm"].get<double>(), 0.27, 1e-12);
  EXPECT_TRUE(json["ur"].is_null());
  // q = (0.3, -0.4, 0.5, 1, 0.7, -2): FK, then IK of that pose.
  const auto fk =
      test::run_cli(with_arm({"arm", "fk", "--joints", "0.3", "-0.4", "0.5", "1", "0.7", "-2"}));
  ASSERT_EQ(fk.exit_code, 0) << fk.err;
  const auto pose = nlohmann::json::parse(fk.out);
  std::vector<std::string> args{"arm", "ik", "--pose"};
  for (const auto& v : pose["position"]) args.push_back(std::to_string(v.get<double>()));
  for (const auto& v : pose["quaternion_xyzw"]) args.push_back(std::to_string(v.get<double>()));
  const auto ik = test::run_cli(with_arm(args));
  ASSERT_EQ(ik.exit_code, 0) << ik.err;
  const auto solution = nlohmann::json::parse(ik.out);
  EXPECT_EQ(solution["solver"], "spherical-wrist-analytic");
  EXPECT_TRUE(solution["exact"].get<bool>());
  EXPECT_TRUE(solution["reachable"].get<bool>());

  const std::string map = (test::temp_dir("arm_cli_wrist") / "irb.h5").string();
  const auto build = test::run_cli(with_arm(
      {"capmap", "build", "--voxel", "0.2", "--points", "20", "--rolls", "2", "--out", map}));
  ASSERT_EQ(build.exit_code, 0) << build.err;
  EXPECT_EQ(nlohmann::json::parse(build.out)["arm"]["solver"], "spherical-wrist-analytic");
}

TEST(ArmCli, BadInputIsAClearError) {
  const auto dir = test::temp_dir("arm_cli");
  test::write_bytes(dir / "broken.urdf", "<robot name=\"r\">\n<link name=\"a\">\n");
  const auto broken = test::run_cli(
      {"arm", "info", "--arm", (dir / "broken.urdf").string(), "--base", "a", "--tip", "a"});
  EXPECT_EQ(broken.exit_code, 1);
  EXPECT_NE(broken.err.find("graspmap: error: "), std::string::npos) << broken.err;
  EXPECT_NE(broken.err.find("malformed XML"), std::string::npos) << broken.err;

  const auto missing = test::run_cli(
      {"arm", "info", "--arm", (dir / "none.urdf").string(), "--base", "a", "--tip", "b"});
  EXPECT_EQ(missing.exit_code, 1);
  EXPECT_NE(missing.err.find("file not found"), std::string::npos) << missing.err;

  const auto no_links = test::run_cli({"arm", "info", "--arm", (dir / "broken.urdf").string()});
  EXPECT_EQ(no_links.exit_code, 1);
  EXPECT_NE(no_links.err.find("--base LINK and --tip LINK"), std::string::npos) << no_links.err;

  const auto wrong_count = test::run_cli({"arm", "fk", "--joints", "1", "2"});
  EXPECT_EQ(wrong_count.exit_code, 1);
  EXPECT_NE(wrong_count.err.find("needs 7 values"), std::string::npos) << wrong_count.err;

  // NaN joints printed a pose of nulls with exit 0.
  const auto nan_joint =
      test::run_cli({"arm", "fk", "--joints", "0", "0", "0", "nan", "0", "0", "0"});
  EXPECT_EQ(nan_joint.exit_code, 1);
  EXPECT_NE(nan_joint.err.find("--joints must be finite"), std::string::npos) << nan_joint.err;
  EXPECT_TRUE(nan_joint.out.empty()) << nan_joint.out;

  const auto bad_solver = test::run_cli(
      {"arm", "ik", "--pose", "0.5", "0", "0.5", "0", "0", "0", "1", "--solver", "magic"});
  EXPECT_EQ(bad_solver.exit_code, 1);
}

}  // namespace
}  // namespace graspmap
