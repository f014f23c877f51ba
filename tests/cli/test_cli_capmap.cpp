#include <gtest/gtest.h>

#include <chrono>
#include <fstream>
#include <thread>

#include <nlohmann/json.hpp>

#include "graspmap/capability/map_file.hpp"
#include "graspmap/kinematics/arm_model.hpp"
#include "test_support.hpp"

namespace graspmap {
namespace {

namespace fs = std::filesystem;
using test::run_cli;

/// A small map of the default arm, fast enough for a test (30 cm voxels, 20 points, 1 roll).
fs::path tiny_map(const fs::path& dir) {
  const fs::path path = dir / "tiny.h5";
  const auto result = run_cli({"capmap", "build", "--voxel", "0.3", "--points", "20", "--rolls",
                               "1", "--out", path.string()});
  EXPECT_EQ(result.exit_code, 0) << result.err;
  return path;
}

// A tip frame whose z axis is off the last joint's axis gets a warning before the build: the
// IRB-like arm's l6 frame is a right angle off axis 6, its flange frame along it.
TEST(CapmapCli, WarnsAboutATipFrameOffTheLastJointsAxis) {
  const std::string urdf = (test::project_dir() / "tests/data/arms/irb_like.urdf").string();
  const auto estimate = [&](const std::string& tip) {
    return run_cli({"capmap", "build", "--arm", urdf, "--base", "base", "--tip", tip, "--voxel",
                    "0.3", "--points", "20", "--rolls", "1", "--threads", "1", "--estimate", "1"});
  };
  const auto off = estimate("l6");
  ASSERT_EQ(off.exit_code, 0) << off.err;
  EXPECT_NE(off.err.find("warning: the z axis of the tip frame 'l6' is 90.0 degrees off the axis "
                         "of the arm's last joint"),
            std::string::npos)
      << off.err;
  const auto along = estimate("flange");
  ASSERT_EQ(along.exit_code, 0) << along.err;
  EXPECT_EQ(along.err.find("degrees off"), std::string::npos) << along.err;
}

TEST(CapmapCli, BuildInfoQueryEvalExport) {
  const fs::path dir = test::temp_dir("cli");
  const fs::path map = tiny_map(dir);
  EXPECT_FALSE(fs::exists(map.string() + ".checkpoint"));

  const auto info = run_cli({"capmap", "info", map.string()});
  ASSERT_EQ(info.exit_code, 0) << info.err;
  const auto header = nlohmann::json::parse(info.out);
  EXPECT_EQ(header["points"], 20);
  EXPECT_EQ(header["solver"], "srs-analytic");
  EXPECT_GT(header["nonempty_voxels"].get<int>(), 0);

  // A frame inside the workspace lands in a voxel; one 5 m away is outside the map: unreachable.
  const auto query =
      run_cli({"capmap", "query", map.string(), "--pose", "0.4", "0", "0.5", "0", "0", "0", "1"});
  ASSERT_EQ(query.exit_code, 0) << query.err;
  const auto answer = nlohmann::json::parse(query.out);
  EXPECT_TRUE(answer.contains("reachable"));
  EXPECT_GE(answer["voxel"].get<int>(), 0);
  const auto outside =
      run_cli({"capmap", "query", map.string(), "--pose", "5", "0", "0", "0", "0", "0", "1"});
  ASSERT_EQ(outside.exit_code, 0) << outside.err;
  EXPECT_EQ(nlohmann::json::parse(outside.out)["reachable"], false);

  const auto eval = run_cli({"capmap", "eval", map.string(), "--samples", "3000"});
  ASSERT_EQ(eval.exit_code, 0) << eval.err;
  const auto figures = nlohmann::json::parse(eval.out);
  const double agreement = figures["cube"]["agreement"];
  const double fp = figures["cube"]["false_positives"];
  const double fn = figures["cube"]["false_negatives"];
  EXPECT_NEAR(agreement + fp + fn, 1.0, 1e-12);
  EXPECT_GT(agreement, 0.8);

  const auto exported = run_cli(
      {"capmap", "export", map.string(), "--what", "sfe", "--out", (dir / "sfe.ply").string()});
  ASSERT_EQ(exported.exit_code, 0) << exported.err;
  EXPECT_GT(fs::file_size(dir / "sfe.ply"), 1000u);
}

TEST(CapmapCli, BadInputIsAClearError) {
  const fs::path dir = test::temp_dir("cli-bad");
  test::write_bytes(dir / "broken.h5", "\x89HDF\r\n\x1a\n garbage");
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"capmap", "info", (dir / "broken.h5").string()},
        std::vector<std::string>{"capmap", "info", (dir / "missing.h5").string()},
        std::vector<std::string>{"capmap", "build", "--voxel", "0", "--out",
                                 (dir / "x.h5").string()},
        std::vector<std::string>{"capmap", "build", "--arm", (dir / "none.urdf").string(), "--out",
                                 (dir / "x.h5").string()},
        std::vector<std::string>{"capmap", "build", "--arm", "default", "--tip", "link_3", "--out",
                                 (dir / "x.h5").string()},
        // CLI::PositiveNumber let NaN through to the checkpoint timer.
        std::vector<std::string>{"capmap", "build", "--checkpoint-seconds", "nan", "--out",
                                 (dir / "x.h5").string()}}) {
    const auto result = run_cli(args);
    EXPECT_EQ(result.exit_code, 1) << args[1] << " " << args[2] << ": " << result.err;
    EXPECT_NE(result.err.find("graspmap: error:"), std::string::npos) << result.err;
  }
  const fs::path map = tiny_map(dir);
  const auto bad_pose =
      run_cli({"capmap", "query", map.string(), "--pose", "0", "0", "0", "0", "0", "0", "0"});
  EXPECT_EQ(bad_pose.exit_code, 1) << bad_pose.err;
}

TEST(CapmapCli, SolverChoiceAndBuildEstimate) {
  const fs::path dir = test::temp_dir("cli-solver");
  const fs::path urdf = dir / "iiwa14.urdf";
  test::write_bytes(urdf, ArmModel::default_arm_urdf());
  // --solver numeric: the map records the numeric solver and eval checks against it by default;
  // --solver analytic checks the same map against the exact SRS IK instead.
  const fs::path numeric = dir / "numeric.h5";
  const auto build = run_cli({"capmap", "build", "--voxel", "0.3", "--points", "8", "--rolls", "1",
                              "--solver", "numeric", "--out", numeric.string()});
  ASSERT_EQ(build.exit_code, 0) << build.err;
  EXPECT_EQ(nlohmann::json::parse(build.out)["arm"]["solver"], "numeric-dls-warm");
  const auto eval = run_cli({"capmap", "eval", numeric.string(), "--samples", "300"});
  ASSERT_EQ(eval.exit_code, 0) << eval.err;
  EXPECT_EQ(nlohmann::json::parse(eval.out)["solver"], "numeric-dls-warm");
  const auto exact =
      run_cli({"capmap", "eval", numeric.string(), "--samples", "300", "--solver", "analytic"});
  ASSERT_EQ(exact.exit_code, 0) << exact.err;
  const auto exact_json = nlohmann::json::parse(exact.out);
  EXPECT_EQ(exact_json["solver"], "srs-analytic");
  EXPECT_EQ(exact_json["headline"]["agreement"], exact_json["inside_reach_sphere"]["agreement"]);
  // The estimate times voxels and writes nothing.
  const auto estimate =
      run_cli({"capmap", "build", "--voxel", "0.1", "--estimate", "30", "--threads", "2"});
  ASSERT_EQ(estimate.exit_code, 0) << estimate.err;
  const auto figures = nlohmann::json::parse(estimate.out);
  EXPECT_EQ(figures["voxels_timed"], 30);
  EXPECT_EQ(figures["solver"], "srs-analytic");
  // The 10 cm map of the iiwa has 4,139 voxels inside the reach (docs/BENCHMARKS.md).
  EXPECT_EQ(figures["voxels_inside_reach"], 4139);
  EXPECT_GT(figures["ik_calls"].get<int>(), 0);
  EXPECT_GE(figures["extrapolated_sampling_seconds"].get<double>(),
            figures["seconds"].get<double>());
  // Bad choices are clear errors: an unknown solver, --analytic on a chain without one, --out
  // with --estimate.
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"capmap", "build", "--solver", "fast", "--out",
                                 (dir / "x.h5").string()},
        std::vector<std::string>{"capmap", "build", "--arm", urdf.string(), "--base", "base_link",
                                 "--tip", "link_4", "--solver", "analytic", "--out",
                                 (dir / "x.h5").string()},
        std::vector<std::string>{"capmap", "build", "--estimate", "3", "--out",
                                 (dir / "x.h5").string()}}) {
    const auto result = run_cli(args);
    EXPECT_EQ(result.exit_code, 1) << args[2] << ": " << result.err;
    EXPECT_NE(result.err.find("error"), std::string::npos) << result.err;
  }
  EXPECT_FALSE(fs::exists(dir / "x.h5"));
}

// capmap compare: the warm numeric map of the iiwa against its analytic one, point by point;
// --compare-solver with --estimate does the same on sampled voxels; maps of other grids and
// --compare-solver without --estimate are errors.
TEST(CapmapCli, CompareMapsPointByPoint) {
  const fs::path dir = test::temp_dir("cli-compare");
  const fs::path analytic = dir / "analytic.h5";
  const fs::path numeric = dir / "numeric.h5";
  for (const auto& [solver, path] :
       {std::pair{"analytic", analytic}, std::pair{"numeric", numeric}}) {
    const auto build = run_cli({"capmap", "build", "--voxel", "0.3", "--points", "20", "--rolls",
                                "2", "--solver", solver, "--out", path.string()});
    ASSERT_EQ(build.exit_code, 0) << build.err;
  }
  const auto compare = run_cli({"capmap", "compare", numeric.string(), analytic.string()});
  ASSERT_EQ(compare.exit_code, 0) << compare.err;
  const auto bits = nlohmann::json::parse(compare.out)["bits"];
  EXPECT_GT(bits["both"].get<int>(), 0);
  // The iiwa's SRS solver is exact: the numeric map may miss, never add.
  EXPECT_EQ(bits["only_second"].get<int>() + bits["only_first"].get<int>(),
            bits["points"].get<int>() - bits["both"].get<int>() - bits["neither"].get<int>());
  EXPECT_GE(bits["agreement"].get<double>(), 0.99);
  const auto estimate =
      run_cli({"capmap", "build", "--voxel", "0.2", "--points", "20", "--rolls", "2", "--solver",
               "numeric", "--estimate", "4", "--compare-solver", "analytic"});
  ASSERT_EQ(estimate.exit_code, 0) << estimate.err;
  const auto figures = nlohmann::json::parse(estimate.out);
  EXPECT_EQ(figures["compared_with"], "srs-analytic");
  EXPECT_EQ(figures["bits"]["voxels"], 4);
  EXPECT_EQ(figures["bits"]["points"], 80);
  const fs::path other = tiny_map(dir);  // 20 points, 1 roll: another grid's settings
  const auto mismatch = run_cli({"capmap", "compare", other.string(), analytic.string()});
  EXPECT_EQ(mismatch.exit_code, 1);
  EXPECT_NE(mismatch.err.find("cannot compare"), std::string::npos) << mismatch.err;
  const auto lonely = run_cli(
      {"capmap", "build", "--compare-solver", "analytic", "--out", (dir / "x.h5").string()});
  EXPECT_EQ(lonely.exit_code, 1);
  EXPECT_NE(lonely.err.find("--compare-solver needs --estimate"), std::string::npos) << lonely.err;
}

// bench table2 and sweep take the arm as other commands do; a bad arm is refused before any
// map is built.
TEST(CapmapCli, BenchArmOptionErrors) {
  const fs::path dir = test::temp_dir("cli-bench-arm");
  for (const std::string command : {"table2", "sweep"}) {
    const std::vector<std::vector<std::string>> bad{
        {"bench", command, "--arm", (dir / "missing.urdf").string(), "--base", "a", "--tip", "b",
         "--cache-dir", dir.string()},
        {"bench", command, "--arm", (dir / "missing.urdf").string(), "--cache-dir", dir.string()},
        {"bench", command, "--base", "nowhere", "--cache-dir", dir.string()}};
    for (const auto& args : bad) {
      const auto result = run_cli(args);
      EXPECT_EQ(result.exit_code, 1) << command << ": " << result.err;
      EXPECT_NE(result.err.find("graspmap: error:"), std::string::npos) << result.err;
    }
  }
  EXPECT_TRUE(fs::is_empty(dir));  // nothing cached, nothing built
}

// The planner with the default hand on the Panda's flange (panda_link8) and the UR5's tool0, each
// with a coarse capability map of its own built by the CLI: the grasps come out, and the arm's IK
// check after the map (the arm_ik stage) gives every one its joints.
TEST(CapmapCli, PlanOnThePandaAndTheUr5WithTheirMaps) {
  struct Arm {
    std::string urdf, base, tip;
  };
  const std::vector<Arm> arms{
      {"arms/example-robot-data/robots/panda_description/urdf/panda.urdf", "panda_link0",
       "panda_link8"},
      {"arms/example-robot-data/robots/ur_description/urdf/ur5_robot.urdf", "base_link", "tool0"}};
  const fs::path dir = test::temp_dir("cli-plan-arms");
  for (const Arm& arm : arms) {
    GRASPMAP_REQUIRE_SHARED(urdf, arm.urdf);
    const fs::path map = dir / (arm.tip + ".h5");
    const auto build = run_cli(
        {"capmap", "build", "--arm", urdf.string(), "--base", arm.base, "--tip", arm.tip, "--voxel",
         "0.1", "--points", test::kSanitized ? "12" : "40", "--rolls", "2", "--out", map.string()});
    ASSERT_EQ(build.exit_code, 0) << build.err;
    const fs::path stats = dir / (arm.tip + "_stats.json");
    const auto plan = run_cli({"plan",
                               "--object",
                               "mug",
                               "--count",
                               "2",
                               "--seed",
                               "1",
                               "--arm",
                               urdf.string(),
                               "--base",
                               arm.base,
                               "--tip",
                               arm.tip,
                               "--capmap",
                               map.string(),
                               "--object-pose",
                               "0.5",
                               "0",
                               "0.25",
                               "0",
                               "0",
                               "0",
                               "1",
                               "--out",
                               (dir / (arm.tip + ".jsonl")).string(),
                               "--stats",
                               stats.string()});
    ASSERT_EQ(plan.exit_code, 0) << arm.tip << ": " << plan.err;
    std::ifstream in(stats);
    const auto figures = nlohmann::json::parse(in);
    EXPECT_EQ(figures["grasps"], 2) << arm.tip;
    // Every grasp comes with the arm's joints (the exact IK's answer); the map may let through a
    // candidate the IK then rejects (its false positives), so the arm_ik stage may reject some.
    std::ifstream grasps(dir / (arm.tip + ".jsonl"));
    std::string line;
    int lines = 0;
    while (std::getline(grasps, line)) {
      const auto grasp = nlohmann::json::parse(line);
      ASSERT_TRUE(grasp.contains("arm_joints")) << arm.tip;
      EXPECT_EQ(grasp["arm_joints"].size(), arm.tip == "tool0" ? 6u : 7u) << arm.tip;
      EXPECT_TRUE(grasp.contains("flange_pose")) << arm.tip;
      ++lines;
    }
    EXPECT_EQ(lines, 2) << arm.tip;
  }
}

TEST(CapmapCli, KilledBuildResumesFromItsCheckpoint) {
  // A real kill -9 (no chance to clean up) after the first checkpoint; the rerun of the same
  // command resumes and must give the same map as a build that was never interrupted.
  const fs::path dir = test::temp_dir("cli-kill");
  // Large enough that the build outlasts its first checkpoint (0.05 s), small enough to be quick.
  const std::vector<std::string> settings = {"--voxel", "0.15", "--points",  "60",
                                             "--rolls", "8",    "--threads", "1"};
  auto build_args = [&](const fs::path& out) {
    std::vector<std::string> args = {"capmap", "build"};
    args.insert(args.end(), settings.begin(), settings.end());
    args.insert(args.end(), {"--checkpoint-seconds", "0.05", "--out", out.string()});
    return args;
  };
  const fs::path killed = dir / "killed.h5";
  std::string command = "'" + std::string(GRASPMAP_CLI_PATH) + "'";
  for (const auto& a : build_args(killed)) command += " '" + a + "'";
  command = "(" + command + " >/dev/null 2>&1 & pid=$!; i=0; while [ ! -f '" + killed.string() +
            ".checkpoint' ] && [ $i -lt 600 ]; do sleep 0.01; i=$((i+1)); done; kill -9 $pid; wait "
            "$pid) 2>/dev/null";
  std::system(command.c_str());
  ASSERT_TRUE(fs::exists(killed.string() + ".checkpoint")) << "no checkpoint was written";
  ASSERT_FALSE(fs::exists(killed)) << "the build finished before it could be killed";

  const auto resumed = run_cli(build_args(killed));
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
  EXPECT_GT(nlohmann::json::parse(resumed.out)["voxels_resumed"].get<int>(), 0);
  EXPECT_FALSE(fs::exists(killed.string() + ".checkpoint"));

  const fs::path whole = dir / "whole.h5";
  ASSERT_EQ(run_cli(build_args(whole)).exit_code, 0);
  EXPECT_TRUE(load_sphere_map(killed) == load_sphere_map(whole));
  const CapabilityMap a = load_capability_map(killed);
  const CapabilityMap b = load_capability_map(whole);
  EXPECT_EQ(a.sfes(), b.sfes());
  EXPECT_EQ(a.mean_sfe(), b.mean_sfe());
}

}  // namespace
}  // namespace graspmap
