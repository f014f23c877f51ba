// Planning on a simplified copy (issue 23): every grasp reported is re-verified on the original
// mesh here by code paths of the test's own (the Qhull reference for force closure and quality,
// brute-force surface distances, the hand model's tree kinematics, winding numbers).

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "grasp_json.hpp"
#include "grasp_verifier.hpp"
#include "graspmap/mesh/builtin_objects.hpp"
#include "graspmap/mesh/mesh_io.hpp"
#include "graspmap/mesh/mesh_simplification.hpp"
#include "graspmap/planner/original_surface.hpp"
#include "graspmap/planner/standard_planner.hpp"
#include "surface_distance.hpp"
#include "test_support.hpp"

namespace graspmap {
namespace {

/// A planner on `faces` faces of `original` whose grasps are re-verified on `original`.
struct SimplifiedPlanner {
  std::shared_ptr<const TriangleMesh> original, simplified;
  std::shared_ptr<const HandModel> hand = HandModel::load_default();
  PlannerSetup setup;
  OriginalSurface surface;
  std::unique_ptr<GraspPlanner> planner;

  SimplifiedPlanner(std::shared_ptr<const TriangleMesh> mesh, std::size_t faces)
      : original(std::move(mesh)),
        simplified(std::make_shared<const TriangleMesh>(
            simplify_mesh(*original, {.target_faces = faces}).mesh)) {
    setup.sampling = ContactSampling::Hand;
    const PlanningContext context = PlanningContext::create(simplified, hand, setup);
    surface = OriginalSurface::create(original, hand, setup);
    PlannerPipeline pipeline = standard_pipeline(context);
    pipeline.score(std::make_shared<OriginalSurfaceStage>(surface, hand, setup));
    planner = std::make_unique<GraspPlanner>(pipeline);
  }

  PlanResult plan(std::size_t count, std::uint64_t seed, int threads) const {
    PlannerOptions options;
    options.count = count;
    options.seed = seed;
    options.threads = threads;
    return planner->plan(options);
  }
};

std::shared_ptr<const TriangleMesh> banana_scan(const std::filesystem::path& scan) {
  LoadOptions options;
  options.scale = 0.01;  // the YCB scans are in centimetres
  return std::make_shared<const TriangleMesh>(load_mesh(scan, options).mesh);
}

void expect_verified_on_original(const SimplifiedPlanner& planner, const PlanResult& result) {
  const TriangleMesh& original = *planner.original;
  // The reference backend with the original's OWS (a model input, not a result).
  QualityOptions options;
  options.friction = planner.setup.friction;
  options.backend = QualityBackend::Qhull;
  options.metrics.ows = true;
  options.prefilter = false;
  const QualityEvaluator reference(planner.surface.evaluator->reference(), options,
                                   planner.surface.evaluator->object_wrench_space());
  // The torque reference is the original's, not the simplified copy's.
  EXPECT_EQ(planner.surface.evaluator->reference().center, original.center());
  const SurfaceLocator locator(original);
  for (const Grasp& grasp : result.grasps) {
    SCOPED_TRACE("attempt " + std::to_string(grasp.attempt));
    for (const Contact& contact : grasp.contacts) {
      ASSERT_LT(contact.face, original.num_faces());
      EXPECT_LT(test::brute_force_distance(original, contact.point), 1e-9);
    }
    test::verify_grasp(grasp, original, *planner.hand, reference, locator, {});
  }
}

TEST(SimplifiedPlanning, BananaScanGraspsHoldOnTheOriginal) {
  GRASPMAP_REQUIRE_SHARED(scan, "objects/ycb_011_banana/textured.obj");
  const SimplifiedPlanner planner(banana_scan(scan), 1500);
  ASSERT_EQ(planner.simplified->num_faces(), 1500u);
  ASSERT_GT(planner.original->num_faces(), 6000u);
  const std::size_t count = test::scaled_count(8, 4);
  const PlanResult result = planner.plan(count, 5, 2);
  ASSERT_EQ(result.grasps.size(), count);
  expect_verified_on_original(planner, result);
  // The re-verification is the last stage, and every candidate it dropped is counted once.
  const StageCount& last = result.funnel.back();
  ASSERT_EQ(last.stage, "original_surface");
  std::uint64_t rejected = 0;
  for (const StageCounter& counter : last.counters) rejected += counter.count;
  EXPECT_EQ(rejected, last.in - last.out);
  EXPECT_EQ(last.out, count);
}

TEST(SimplifiedPlanning, MugGraspsHoldOnTheOriginal) {
  // The mug's thin wall and handle: the collision against the original matters here.
  const SimplifiedPlanner planner(std::make_shared<const TriangleMesh>(make_builtin_object("mug")),
                                  2000);
  const std::size_t count = test::scaled_count(4, 2);
  const PlanResult result = planner.plan(count, 11, 2);
  ASSERT_EQ(result.grasps.size(), count);
  expect_verified_on_original(planner, result);
}

TEST(SimplifiedPlanning, SameSeedSameGraspsForAnyThreadCount) {
  const SimplifiedPlanner planner(std::make_shared<const TriangleMesh>(make_builtin_object("mug")),
                                  2000);
  std::vector<std::string> outputs;
  for (int threads : {1, 2}) {
    const PlanResult result = planner.plan(test::scaled_count(3, 3), 3, threads);
    std::string lines;
    for (const Grasp& grasp : result.grasps) {
      nlohmann::json json = grasp_to_json(grasp, *planner.hand);
      for (auto& stage : json["funnel"]) stage.erase("seconds");
      lines += json.dump() + "\n";
    }
    for (const StageCount& stage : result.funnel)
      lines += std::to_string(stage.in) + "/" + std::to_string(stage.out) + " ";
    outputs.push_back(lines);
  }
  EXPECT_EQ(outputs[0], outputs[1]);
}

TEST(PlanCli, SimplifyReportsTheCopyAndTheRejections) {
  const auto dir = test::temp_dir("plan-simplify");
  const std::string stats = (dir / "stats.json").string();
  const test::CommandResult result =
      test::run_cli({"plan", "--object", "mug", "--simplify", "2000", "--count", "2", "--seed", "3",
                     "--out", (dir / "g.jsonl").string(), "--stats", stats});
  ASSERT_EQ(result.exit_code, 0) << result.err;
  EXPECT_NE(result.err.find("simplified"), std::string::npos) << result.err;
  std::ifstream in(stats);
  const nlohmann::json json = nlohmann::json::parse(in);
  const nlohmann::json& simplify = json.at("simplify");
  EXPECT_EQ(simplify.at("faces").get<std::size_t>(), 2000u);
  EXPECT_EQ(simplify.at("original_faces").get<std::size_t>(),
            make_builtin_object("mug").num_faces());
  EXPECT_GT(simplify.at("max_deviation_m").get<double>(), 0.0);
  const nlohmann::json& last = json.at("funnel").back();
  EXPECT_EQ(last.at("stage"), "original_surface");
  EXPECT_EQ(simplify.at("rejected").get<std::uint64_t>(),
            last.at("in").get<std::uint64_t>() - last.at("out").get<std::uint64_t>());
}

TEST(PlanCli, BadSimplifyValuesAreRefused) {
  const std::size_t faces = make_builtin_object("sphere").num_faces();
  for (const auto& [option, value] :
       std::vector<std::pair<std::string, std::string>>{{"--simplify", "3"},
                                                        {"--simplify", "0"},
                                                        {"--simplify", "-5"},
                                                        {"--simplify", "nan"},
                                                        {"--simplify", "many"},
                                                        {"--simplify", std::to_string(faces)},
                                                        {"--simplify-error", "nan"},
                                                        {"--simplify-error", "-0.001"},
                                                        {"--simplify-error", "0"},
                                                        {"--simplify-error", "inf"}}) {
    const test::CommandResult result =
        test::run_cli({"plan", "--object", "sphere", option, value, "--count", "1"});
    EXPECT_NE(result.exit_code, 0) << option << " " << value;
    EXPECT_NE(result.err.find(option), std::string::npos)
        << option << " " << value << ": " << result.err;
    EXPECT_TRUE(result.out.empty()) << option << " " << value;
  }
  // A learning map would be fed grasps on the original's faces.
  const test::CommandResult learn = test::run_cli(
      {"plan", "--object", "sphere", "--simplify", "1000", "--map",
       (test::temp_dir("simplify-learn") / "m.h5").string(), "--learn", "--count", "1"});
  EXPECT_NE(learn.exit_code, 0);
  EXPECT_NE(learn.err.find("--learn"), std::string::npos) << learn.err;
}

}  // namespace
}  // namespace graspmap
