// The grasp-map planner (`plan --map`): the planner with the biased sampler, in the library and
// on the command line. Its grasps must pass the same independent re-verification as the
// original planner's (tests/support/grasp_verifier.hpp).
#include <gtest/gtest.h>

#include <tuple>

#include <sstream>

#include "grasp_json.hpp"
#include "grasp_verifier.hpp"
#include "graspmap/grasp_map/grasp_map_builder.hpp"
#include "graspmap/grasp_map/grasp_map_file.hpp"
#include "graspmap/grasp_map/grasp_map_sampler.hpp"
#include "graspmap/mesh/builtin_objects.hpp"
#include "test_support.hpp"

namespace graspmap {
namespace {

namespace fs = std::filesystem;

/// The planner's JSON lines without the measured times (everything else is deterministic).
std::string without_times(const std::string& lines) {
  std::istringstream in(lines);
  std::string line, out;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    nlohmann::json json = nlohmann::json::parse(line);
    for (auto& stage : json["funnel"]) stage.erase("seconds");
    out += json.dump() + "\n";
  }
  return out;
}

// The coarse sphere (cheapest grasps), one map built once for the whole suite and saved for the
// command line.
class MapPlannerTest : public ::testing::Test {
 protected:
  static constexpr std::uint64_t kSeed = 5;
  static void SetUpTestSuite() {
    auto mesh = std::make_shared<const TriangleMesh>(make_builtin_object("sphere", 16));
    context_ = new PlanningContext(PlanningContext::create(mesh, HandModel::load_default(), {}));
    GraspMapBuildOptions build;
    build.grasps = test::scaled_count(3, 3);
    build.seed = 1;
    map_ = new GraspMap(build_grasp_map(*context_, build));
    dir_ = new fs::path(test::temp_dir("map-planner"));
    save_grasp_map(*map_, *dir_ / "sphere16.h5");
  }
  static void TearDownTestSuite() {
    delete context_;
    delete map_;
    delete dir_;
  }
  static PlanResult plan(std::shared_ptr<const FaceSampler> sampler, std::size_t count) {
    const GraspPlanner planner(standard_stages(*context_, std::move(sampler)));
    PlannerOptions options;
    options.count = count;
    options.seed = kSeed;
    options.threads = 2;
    return planner.plan(options);
  }
  static std::string lines_of(const PlanResult& result) {
    std::string lines;
    for (const Grasp& grasp : result.grasps)
      lines += grasp_to_json(grasp, *context_->hand).dump() + "\n";
    return without_times(lines);
  }
  static PlanningContext* context_;
  static GraspMap* map_;
  static fs::path* dir_;
};
PlanningContext* MapPlannerTest::context_ = nullptr;
GraspMap* MapPlannerTest::map_ = nullptr;
fs::path* MapPlannerTest::dir_ = nullptr;

// Library and command line in one test: the CLI's grasps must be the library's grasps (same map,
// seed and sampler options), which are re-verified independently.
TEST_F(MapPlannerTest, GraspsPassReverificationAndTheCliPlansTheSame) {
  const std::size_t count = test::scaled_count(2, 2);
  GraspMapSamplerOptions sampler_options;
  sampler_options.theta_max_quality = 3.0;
  sampler_options.floor = 0.1;
  const auto sampler =
      std::make_shared<const GraspMapSampler>(*map_, *context_->mesh, sampler_options);
  const PlanResult result = plan(sampler, count);
  ASSERT_EQ(result.grasps.size(), count) << "attempts " << result.attempts;
  const QualityEvaluator reference = test::reference_evaluator(*context_);
  for (const Grasp& grasp : result.grasps) {
    SCOPED_TRACE("attempt " + std::to_string(grasp.attempt));
    test::verify_grasp(grasp, *context_->mesh, *context_->hand, reference, *context_->locator, {});
  }
  // The map changes what is drawn: the uniform planner's grasps of the same seed differ.
  const std::string with_map = lines_of(result);
  EXPECT_NE(with_map.substr(0, with_map.find('\n') + 1), lines_of(plan(nullptr, 1)));

  // --no-self-collision: the library's paper set-up it is compared with.
  const test::CommandResult cli = test::run_cli({"plan",
                                                 "--object",
                                                 "sphere",
                                                 "--resolution",
                                                 "16",
                                                 "--count",
                                                 std::to_string(count),
                                                 "--seed",
                                                 std::to_string(kSeed),
                                                 "--threads",
                                                 "1",
                                                 "--map",
                                                 (*dir_ / "sphere16.h5").string(),
                                                 "--theta-quality",
                                                 "3",
                                                 "--floor",
                                                 "0.1",
                                                 "--sampler",
                                                 "uniform",
                                                 "--no-self-collision"});
  ASSERT_EQ(cli.exit_code, 0) << cli.err;
  EXPECT_EQ(without_times(cli.out), with_map);
}

// Refusals need no grasps, only a map of the right mesh and parameters: an empty one (no planner
// run, so this test is cheap).
TEST(MapPlanner, CliRefusesAMapOfAnotherMeshOrOtherParameters) {
  auto mesh = std::make_shared<const TriangleMesh>(make_builtin_object("sphere", 16));
  const PlanningContext context = PlanningContext::create(mesh, HandModel::load_default(), {});
  const fs::path dir = test::temp_dir("map-planner-refusals");
  const std::string map = (dir / "sphere16.h5").string();
  save_grasp_map(GraspMap(*mesh, grasp_map_parameters(context)), map);
  const test::CommandResult other_mesh =
      test::run_cli({"plan", "--object", "sphere", "--count", "1", "--map", map});
  EXPECT_EQ(other_mesh.exit_code, 1);
  EXPECT_NE(other_mesh.err.find("graspmap: error: " + map + ": the grasp map was built for a mesh"),
            std::string::npos)
      << other_mesh.err;
  EXPECT_TRUE(other_mesh.out.empty());
  const test::CommandResult other_mu = test::run_cli(
      {"plan", "--object", "sphere", "--resolution", "16", "--mu", "0.4", "--map", map});
  EXPECT_EQ(other_mu.exit_code, 1);
  EXPECT_NE(other_mu.err.find(map + ": the grasp map was built with other planner parameters"),
            std::string::npos)
      << other_mu.err;
  EXPECT_NE(other_mu.err.find("mu"), std::string::npos) << other_mu.err;
  // The quality's conventions are checked like mu: the map holds l1 / cone qualities.
  for (const auto& [option, value, why] :
       {std::tuple{"--gws", "linf", "gws l1 vs linf"}, {"--ows", "normal", "ows cone vs normal"}}) {
    const test::CommandResult other = test::run_cli(
        {"plan", "--object", "sphere", "--resolution", "16", option, value, "--map", map});
    EXPECT_EQ(other.exit_code, 1) << option;
    EXPECT_NE(
        other.err.find(map + ": the grasp map was built with other planner parameters: " + why),
        std::string::npos)
        << other.err;
  }
  const test::CommandResult bad_gws =
      test::run_cli({"plan", "--object", "sphere", "--gws", "l2", "--count", "1"});
  EXPECT_EQ(bad_gws.exit_code, 1);
  EXPECT_NE(bad_gws.err.find("graspmap: error: --gws"), std::string::npos) << bad_gws.err;
  const test::CommandResult missing =
      test::run_cli({"plan", "--object", "sphere", "--map", (dir / "none.h5").string()});
  EXPECT_EQ(missing.exit_code, 1);
  EXPECT_NE(missing.err.find("no such file"), std::string::npos) << missing.err;
}

}  // namespace
}  // namespace graspmap
