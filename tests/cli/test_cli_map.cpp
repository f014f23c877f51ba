// The map commands on the real binary: info and export of a saved map, and their errors.
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "grasp_map_file_edits.hpp"
#include "graspmap/core/atomic_file.hpp"
#include "graspmap/grasp_map/grasp_map_file.hpp"
#include "graspmap/mesh/builtin_objects.hpp"
#include "graspmap/mesh/mesh_io.hpp"
#include "graspmap_fixtures.hpp"
#include "test_support.hpp"

namespace graspmap {
namespace {

namespace fs = std::filesystem;

TEST(GraspMapCli, InfoAndExportOfASavedMap) {
  const fs::path dir = test::temp_dir("map-cli");
  save_mesh(test::grid_mesh(3), dir / "grid.ply");
  const TriangleMesh mesh = load_mesh(dir / "grid.ply").mesh;  // as the CLI will see it
  const GraspMap map = test::random_map(mesh, 40, 6);
  save_grasp_map(map, dir / "map.h5");

  const test::CommandResult info = test::run_cli({"map", "info", (dir / "map.h5").string()});
  ASSERT_EQ(info.exit_code, 0) << info.err;
  const nlohmann::json summary = nlohmann::json::parse(info.out);
  EXPECT_EQ(summary["faces"], mesh.num_faces());
  EXPECT_EQ(summary["grasps"], 40);
  EXPECT_DOUBLE_EQ(summary["coverage"].get<double>(), map.coverage());
  EXPECT_EQ(summary["parameters"]["hand"], "test-hand");
  EXPECT_EQ(summary["runs"][0]["seed"], 6);

  for (const std::string attribute : {"frequency", "mean", "probability"}) {
    const fs::path out = dir / (attribute + ".ply");
    const test::CommandResult exported = test::run_cli(
        {"map", "export", (dir / "map.h5").string(), "--object", (dir / "grid.ply").string(),
         "--attribute", attribute, "--out", out.string()});
    ASSERT_EQ(exported.exit_code, 0) << exported.err;
    // The PLY names the face property and holds the faces of the mesh.
    const std::string ply = read_file(out);
    EXPECT_NE(ply.find("element face " + std::to_string(mesh.num_faces())), std::string::npos);
    EXPECT_NE(ply.find(attribute), std::string::npos);
  }
}

TEST(GraspMapCli, ErrorsAreReportedNotCrashes) {
  const fs::path dir = test::temp_dir("map-cli");
  save_mesh(test::grid_mesh(3), dir / "grid.ply");
  save_grasp_map(test::random_map(load_mesh(dir / "grid.ply").mesh, 10, 1), dir / "map.h5");
  const test::CommandResult wrong_mesh =
      test::run_cli({"map", "export", (dir / "map.h5").string(), "--object", "sphere", "--out",
                     (dir / "x.ply").string()});
  EXPECT_EQ(wrong_mesh.exit_code, 1);
  EXPECT_NE(wrong_mesh.err.find("graspmap: error:"), std::string::npos) << wrong_mesh.err;
  EXPECT_FALSE(fs::exists(dir / "x.ply"));
  test::write_bytes(dir / "broken.h5", read_file(dir / "map.h5").substr(0, 700));
  const test::CommandResult broken = test::run_cli({"map", "info", (dir / "broken.h5").string()});
  EXPECT_EQ(broken.exit_code, 1);
  EXPECT_NE(broken.err.find("truncated"), std::string::npos) << broken.err;
}

// A legacy map (format 4) is refused by every reader with the one-line upgrade, which makes it
// readable again, unchanged (in place here).
TEST(GraspMapCli, LegacyMapsAreRefusedNamingTheUpgradeThatReadsThem) {
  const fs::path dir = test::temp_dir("map-cli");
  save_mesh(test::grid_mesh(3), dir / "grid.ply");
  const GraspMap map = test::random_map(load_mesh(dir / "grid.ply").mesh, 20, 2);
  const std::string legacy = (dir / "legacy.h5").string();
  save_grasp_map(map, legacy);
  test::make_legacy(legacy, 4);
  const test::CommandResult refused = test::run_cli({"map", "info", legacy});
  EXPECT_EQ(refused.exit_code, 1);
  EXPECT_NE(refused.err.find("graspmap map upgrade " + legacy + " NEW.h5"), std::string::npos)
      << refused.err;
  const test::CommandResult upgraded = test::run_cli({"map", "upgrade", legacy, legacy});
  ASSERT_EQ(upgraded.exit_code, 0) << upgraded.err;
  EXPECT_NE(upgraded.err.find("format version 4 -> 5"), std::string::npos) << upgraded.err;
  EXPECT_EQ(nlohmann::json::parse(upgraded.out)["format_version"], 5);
  EXPECT_TRUE(load_grasp_map(legacy) == map);
  const test::CommandResult info = test::run_cli({"map", "info", legacy});
  EXPECT_EQ(info.exit_code, 0) << info.err;
  // A missing input is an error, and nothing is written.
  const test::CommandResult missing =
      test::run_cli({"map", "upgrade", (dir / "none.h5").string(), (dir / "out.h5").string()});
  EXPECT_EQ(missing.exit_code, 1);
  EXPECT_FALSE(fs::exists(dir / "out.h5"));
}

namespace tuning {

/// Per grasp line of `plan --out`: its attempt and contact faces (what the seed decides; the
/// funnel's timings differ run to run).
std::vector<std::string> grasp_keys(const fs::path& jsonl) {
  std::vector<std::string> keys;
  std::istringstream lines(read_file(jsonl));
  for (std::string line; std::getline(lines, line);) {
    const nlohmann::json grasp = nlohmann::json::parse(line);
    keys.push_back(grasp["attempt"].dump() + grasp["faces"].dump());
  }
  return keys;
}

}  // namespace tuning

TEST(GraspMapCli, TunedParametersAreStoredShownAndUsedUnlessOverridden) {
  const fs::path dir = test::temp_dir("map-tune-cli");
  const std::string plain = (dir / "mug.h5").string();
  const test::CommandResult built =
      test::run_cli({"map", "build", "--object", "mug", "--sampler", "hand", "--grasps", "30",
                     "--seed", "5", "--out", plain});
  ASSERT_EQ(built.exit_code, 0) << built.err;

  // A search too small to matter still runs, reports and writes only when it beat the start.
  const std::string searched = (dir / "searched.h5").string();
  const test::CommandResult tune = test::run_cli(
      {"map", "tune",     plain, "--object",   "mug",   "--budget",         "4", "--population",
       "2",   "--grasps", "5",   "--held-out", "1",     "--training-seeds", "2", "--cluster-margin",
       "0.1", "--seed",   "4",   "--out",      searched});
  ASSERT_EQ(tune.exit_code, 0) << tune.err;
  const nlohmann::json report = nlohmann::json::parse(tune.out);
  EXPECT_EQ(report["method"], "cross-entropy");
  ASSERT_EQ(report["candidates"].size(), 4u);
  for (const nlohmann::json& candidate : report["candidates"]) {
    ASSERT_EQ(candidate["runs"].size(), 2u);
    EXPECT_EQ(candidate["runs"][0]["seed"], 4);
    EXPECT_EQ(candidate["runs"][1]["seed"], 5);
    EXPECT_TRUE(candidate["feasible"].is_boolean());
  }
  ASSERT_EQ(report["training"]["without_map"].size(), 2u);
  ASSERT_EQ(report["training"]["min_clusters"].size(), 2u);
  for (int k = 0; k < 2; ++k) {
    // The search floor: ceil((0.8 + 0.1) x the planner without the map's clusters).
    const double clusters = report["training"]["without_map"][k]["palm_pose_clusters"];
    EXPECT_EQ(report["training"]["min_clusters"][k], std::ceil(0.9 * clusters - 1e-9));
  }
  ASSERT_EQ(report["held_out"]["runs"].size(), 1u);
  EXPECT_EQ(report["held_out"]["runs"][0]["best"]["seed"], 6) << "after the training seeds";
  EXPECT_EQ(fs::exists(searched), report["stored"].get<bool>());

  // Parameters stored in the map are what `plan --map` uses, as if given as options.
  GraspMap map = load_grasp_map(plain);
  GraspMapSamplerOptions tuned;
  tuned.theta_max_quality = 12.0;
  tuned.theta_frequency = 2.0;
  tuned.theta_mean_quality = 4.0;
  tuned.floor = 0.1;
  tuned.min_perplexity = 0.2;
  tuned.smoothing_rings = 1;
  tuned.min_support_perplexity = 0.5;
  map.set_tuned_sampler(tuned);
  const std::string stored = (dir / "stored.h5").string();
  save_grasp_map(map, stored);
  const test::CommandResult info = test::run_cli({"map", "info", stored});
  ASSERT_EQ(info.exit_code, 0) << info.err;
  EXPECT_EQ(nlohmann::json::parse(info.out)["tuned_sampler"]["theta_quality"], 12.0);

  auto plan = [&](const std::string& map_file, const std::string& out,
                  std::vector<std::string> extra) {
    std::vector<std::string> args = {
        "plan",  "--object",          "mug", "--map", map_file, "--count", "4", "--seed", "3",
        "--out", (dir / out).string()};
    args.insert(args.end(), extra.begin(), extra.end());
    const test::CommandResult result = test::run_cli(args);
    EXPECT_EQ(result.exit_code, 0) << result.err;
    return tuning::grasp_keys(dir / out);
  };
  const auto with_stored = plan(stored, "stored.jsonl", {});
  const auto as_options = plan(
      plain, "options.jsonl",
      {"--theta-quality", "12", "--theta-frequency", "2", "--theta-mean", "4", "--floor", "0.1",
       "--min-perplexity", "0.2", "--smoothing", "1", "--min-support-perplexity", "0.5"});
  const auto defaults = plan(plain, "defaults.jsonl", {});
  ASSERT_EQ(with_stored.size(), 4u);
  EXPECT_EQ(with_stored, as_options);
  EXPECT_NE(with_stored, defaults) << "the stored parameters changed nothing: test is void";
  // An option on the command line overrides the stored value; the others stay stored.
  const auto overridden = plan(stored, "overridden.jsonl", {"--theta-quality", "8"});
  const auto overridden_as_options =
      plan(plain, "overridden_options.jsonl",
           {"--theta-quality", "8", "--theta-frequency", "2", "--theta-mean", "4", "--floor", "0.1",
            "--min-perplexity", "0.2", "--smoothing", "1", "--min-support-perplexity", "0.5"});
  EXPECT_EQ(overridden, overridden_as_options);
}

TEST(GraspMapCli, MapOfASimplifiedCopyServesOnlyThatCopy) {
  const fs::path dir = test::temp_dir("map-simplify-cli");
  const std::string map = (dir / "mug-2000.h5").string();
  const test::CommandResult built =
      test::run_cli({"map", "build", "--object", "mug", "--sampler", "hand", "--simplify", "2000",
                     "--grasps", "5", "--seed", "2", "--out", map});
  ASSERT_EQ(built.exit_code, 0) << built.err;
  const nlohmann::json info = nlohmann::json::parse(built.out);
  EXPECT_EQ(info["faces"], 2000);
  EXPECT_EQ(info["simplified_from"]["faces"], make_builtin_object("mug").num_faces());

  // Refused for the original, saying why; used by a plan on the same simplified copy.
  const test::CommandResult original = test::run_cli(
      {"plan", "--object", "mug", "--map", map, "--count", "1", "--out", "/dev/null"});
  EXPECT_EQ(original.exit_code, 1);
  EXPECT_NE(original.err.find("simplified"), std::string::npos) << original.err;
  EXPECT_NE(original.err.find("--simplify"), std::string::npos) << original.err;
  const test::CommandResult copy =
      test::run_cli({"plan", "--object", "mug", "--simplify", "2000", "--map", map, "--count", "2",
                     "--seed", "4", "--out", (dir / "g.jsonl").string()});
  EXPECT_EQ(copy.exit_code, 0) << copy.err;
}

TEST(GraspMapCli, TuneErrorsAreReportedNotCrashes) {
  const fs::path dir = test::temp_dir("map-tune-cli");
  const test::CommandResult missing =
      test::run_cli({"map", "tune", (dir / "none.h5").string(), "--object", "mug"});
  EXPECT_EQ(missing.exit_code, 1);
  EXPECT_NE(missing.err.find("none.h5"), std::string::npos) << missing.err;
  save_mesh(test::grid_mesh(3), dir / "grid.ply");
  save_grasp_map(test::random_map(load_mesh(dir / "grid.ply").mesh, 10, 1), dir / "grid.h5");
  const std::string bytes = read_file(dir / "grid.h5");
  const test::CommandResult foreign =
      test::run_cli({"map", "tune", (dir / "grid.h5").string(), "--object", "mug"});
  EXPECT_EQ(foreign.exit_code, 1);
  EXPECT_NE(foreign.err.find("graspmap: error:"), std::string::npos) << foreign.err;
  EXPECT_EQ(read_file(dir / "grid.h5"), bytes) << "a refused map is left untouched";
  const test::CommandResult budget = test::run_cli(
      {"map", "tune", (dir / "grid.h5").string(), "--object", "mug", "--budget", "0"});
  EXPECT_NE(budget.exit_code, 0);
  EXPECT_NE(budget.err.find("budget"), std::string::npos) << budget.err;
  for (const auto& [option, value] : std::vector<std::pair<std::string, std::string>>{
           {"--training-seeds", "0"}, {"--cluster-margin", "1.5"}, {"--cluster-margin", "nan"}}) {
    const test::CommandResult refused = test::run_cli(
        {"map", "tune", (dir / "grid.h5").string(), "--object", "mug", option, value});
    EXPECT_NE(refused.exit_code, 0) << option << ' ' << value;
    EXPECT_NE(refused.err.find(option), std::string::npos) << refused.err;
  }
  EXPECT_EQ(read_file(dir / "grid.h5"), bytes);
}

}  // namespace
}  // namespace graspmap
