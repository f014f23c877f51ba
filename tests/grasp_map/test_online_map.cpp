// Grasp maps learned while planning (`plan --map --learn`, OnlineGraspMap) and the sampler's
// spread on small maps. Planner output is re-verified independently (grasp_verifier.hpp).
#include "graspmap/grasp_map/online_grasp_map.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <iostream>

#include <nlohmann/json.hpp>

#include "grasp_verifier.hpp"
#include "graspmap/core/atomic_file.hpp"
#include "graspmap/core/error.hpp"
#include "graspmap/grasp_map/grasp_map_builder.hpp"
#include "graspmap/grasp_map/grasp_map_file.hpp"
#include "graspmap/mesh/builtin_objects.hpp"
#include "graspmap/planner/grasp_diversity.hpp"
#include "test_support.hpp"

namespace graspmap {
namespace {

namespace fs = std::filesystem;

std::shared_ptr<const PlanningContext> sphere16_context() {
  static const auto context = std::make_shared<const PlanningContext>(PlanningContext::create(
      std::make_shared<const TriangleMesh>(make_builtin_object("sphere", 16)),
      HandModel::load_default(), {}));
  return context;
}

struct Learned {
  PlanResult result;
  GraspMap map;
};

/// Plans `count` grasps on `context` learning into `start`.
Learned learn(const PlanningContext& context, GraspMap start, std::size_t count, std::uint64_t seed,
              int threads, const fs::path& file = {}, std::uint64_t checkpoint = 0) {
  OnlineGraspMapOptions options;
  options.seed = seed;
  options.file = file;
  options.checkpoint_grasps = checkpoint;
  OnlineGraspMap online(std::move(start), context.mesh, options);
  const GraspPlanner planner(standard_stages(context, online.sampler()));
  PlannerOptions plan;
  plan.count = count;
  plan.seed = seed;
  plan.threads = threads;
  plan.on_round = [&](const PlannerRound& round) { online.learn(round); };
  Learned learned;
  learned.result = planner.plan(plan);
  learned.map = online.finish();
  return learned;
}

std::vector<std::size_t> sorted_faces(const std::vector<Contact>& contacts) {
  std::vector<std::size_t> faces;
  for (const Contact& contact : contacts) faces.push_back(contact.face);
  std::sort(faces.begin(), faces.end());
  return faces;
}

// The hook sees every counted attempt once, in order, and exactly the grasps of the result.
TEST(PlannerRounds, ReportEveryCountedAttemptOnceInAttemptOrder) {
  const auto context = sphere16_context();
  const GraspPlanner planner(standard_stages(*context));
  PlannerOptions options;
  options.count = test::scaled_count(6, 3);
  options.seed = 3;
  options.threads = 2;
  std::vector<std::vector<std::size_t>> faces;  // per attempt
  std::vector<Grasp> grasps;
  std::uint64_t rounds = 0;
  options.on_round = [&](const PlannerRound& round) {
    EXPECT_EQ(round.first_attempt, faces.size()) << "round " << rounds;
    faces.insert(faces.end(), round.candidate_faces.begin(), round.candidate_faces.end());
    grasps.insert(grasps.end(), round.grasps.begin(), round.grasps.end());
    ++rounds;
  };
  const PlanResult result = planner.plan(options);
  ASSERT_EQ(result.grasps.size(), options.count);
  EXPECT_EQ(faces.size(), result.attempts);
  ASSERT_EQ(grasps.size(), result.grasps.size());
  for (std::size_t g = 0; g < grasps.size(); ++g) {
    EXPECT_EQ(grasps[g].attempt, result.grasps[g].attempt);
    // The grasp's contacts are the drawn ones, perhaps assigned to other fingers.
    std::vector<std::size_t> drawn = faces[grasps[g].attempt];
    std::sort(drawn.begin(), drawn.end());
    EXPECT_EQ(drawn, sorted_faces(grasps[g].contacts));
  }
  // Uniform contact generation always draws one face per finger.
  for (const auto& drawn : faces) EXPECT_EQ(drawn.size(), context->hand->num_fingers());
  // The same seed without the hook: the same grasps (the hook only observes).
  options.on_round = nullptr;
  const PlanResult plain = planner.plan(options);
  ASSERT_EQ(plain.grasps.size(), result.grasps.size());
  for (std::size_t g = 0; g < plain.grasps.size(); ++g)
    EXPECT_EQ(plain.grasps[g].attempt, result.grasps[g].attempt);
}

// From an empty map: the same grasps and the same learned map for one and two threads; every
// counted attempt is a candidate of the map, every grasp a grasp of it; grasps re-verified.
TEST(OnlineGraspMap, LearningIsTheSameForOneAndTwoThreadsAndRecordsALearningRun) {
  const auto context = sphere16_context();
  const GraspMap empty(*context->mesh, grasp_map_parameters(*context));
  const std::size_t count = test::scaled_count(12, 4);
  const Learned one = learn(*context, empty, count, 4, 1);
  const Learned two = learn(*context, empty, count, 4, 2);
  ASSERT_EQ(one.result.grasps.size(), count);
  ASSERT_EQ(two.result.grasps.size(), count);
  for (std::size_t g = 0; g < count; ++g) {
    EXPECT_EQ(one.result.grasps[g].attempt, two.result.grasps[g].attempt);
    EXPECT_EQ(one.result.grasps[g].quality, two.result.grasps[g].quality);
  }
  EXPECT_EQ(one.map, two.map);
  EXPECT_EQ(one.map.grasps(), count);
  EXPECT_EQ(one.map.candidates(), one.result.attempts);
  EXPECT_EQ(one.map.attempts(), one.result.attempts);
  EXPECT_EQ(one.map.learned_grasps(), count);
  ASSERT_EQ(one.map.runs().size(), 1u);
  EXPECT_EQ(one.map.runs()[0], (GraspMapRun{4, one.result.attempts, count, true}));
  const QualityEvaluator reference = test::reference_evaluator(*context);
  for (const Grasp& grasp : one.result.grasps) {
    SCOPED_TRACE("attempt " + std::to_string(grasp.attempt));
    test::verify_grasp(grasp, *context->mesh, *context->hand, reference, *context->locator, {});
  }
  // The learning changed what was drawn: the uniform planner's grasps of the same seed differ
  // (even the first round, whose distribution is uniform, draws through the alias table).
  PlannerOptions uniform_options;
  uniform_options.count = count;
  uniform_options.seed = 4;
  uniform_options.threads = 2;
  const PlanResult uniform = GraspPlanner(standard_stages(*context)).plan(uniform_options);
  bool differs = false;
  for (std::size_t g = 0; g < count; ++g)
    differs = differs || uniform.grasps[g].attempt != one.result.grasps[g].attempt;
  EXPECT_TRUE(differs);
  // A second learning run with the seed of the first is refused (its run would be recorded
  // twice); another seed adds to the map.
  EXPECT_THROW(OnlineGraspMap(one.map, context->mesh, {{}, 4, {}, 0}), InputError);
  const Learned again = learn(*context, one.map, 2, 5, 2);
  EXPECT_EQ(again.map.grasps(), count + 2);
  EXPECT_EQ(again.map.learned_grasps(), count + 2);
}

// Checkpoints are written atomically during the run and hold the run so far; the final file is
// the learned map (format 3 keeps the runs' grasps and learning flag).
TEST(OnlineGraspMap, CheckpointsAndTheFinalFileHoldTheRunSoFar) {
  const auto context = sphere16_context();
  const fs::path dir = test::temp_dir("online-map-checkpoint");
  const fs::path file = dir / "learned.h5";
  OnlineGraspMapOptions options;
  options.seed = 8;
  options.file = file;
  options.checkpoint_grasps = 1;
  OnlineGraspMap online(GraspMap(*context->mesh, grasp_map_parameters(*context)), context->mesh,
                        options);
  const GraspPlanner planner(standard_stages(*context, online.sampler()));
  PlannerOptions plan;
  plan.count = 3;
  plan.seed = 8;
  plan.threads = 2;
  std::vector<std::uint64_t> checkpointed;  // grasps in the file after each round with grasps
  plan.on_round = [&](const PlannerRound& round) {
    online.learn(round);
    if (!round.grasps.empty()) {
      const GraspMap saved = load_grasp_map(file, *context->mesh);
      EXPECT_EQ(saved, online.snapshot());
      checkpointed.push_back(saved.runs().at(0).grasps);
    }
  };
  const PlanResult result = planner.plan(plan);
  ASSERT_EQ(result.grasps.size(), 3u);
  ASSERT_FALSE(checkpointed.empty());
  EXPECT_EQ(checkpointed.back(), 3u);
  const GraspMap final_map = online.finish();
  EXPECT_EQ(load_grasp_map(file, *context->mesh), final_map);
  EXPECT_TRUE(final_map.runs().at(0).learning);
  EXPECT_EQ(final_map.runs().at(0).attempts, result.attempts);
}

// The demo's case on the mug: a map of 10 grasps of the original planner. Without the
// perplexity bound the 50 grasps planned with it touched 8 faces in 15 palm-pose clusters
// (docs/BENCHMARKS.md); with the default bound they must touch at least 100 faces in at least
// 40 clusters, 0.8 of the uniform planner's 49 (measured: 127 faces, 46 clusters; the uniform
// planner's 50: 192 faces).
// And a map learned online from empty over the same 10 grasps must give at least half the
// offline map's saving in attempts per grasp (the uniform planner's attempts cancel).
TEST(OnlineGraspMap, MugSmallMapsStaySpreadAndLearningReachesHalfTheOfflineSaving) {
  if (test::kSanitized) GTEST_SKIP() << "statistical, on the mug: run in the normal build";
  auto mesh = std::make_shared<const TriangleMesh>(make_builtin_object("mug"));
  const PlanningContext context = PlanningContext::create(mesh, HandModel::load_default(), {});
  GraspMapBuildOptions build;
  build.grasps = 10;
  build.seed = 1;
  build.threads = 2;
  const GraspMap offline = build_grasp_map(context, build);
  const Learned online = learn(context, GraspMap(*mesh, grasp_map_parameters(context)), 10, 1, 2);
  ASSERT_EQ(online.map.grasps(), 10u);

  PlannerOptions plan;
  plan.count = 50;
  plan.seed = 2;
  plan.threads = 2;
  const PlanResult with_offline =
      GraspPlanner(
          standard_stages(context, std::make_shared<const GraspMapSampler>(offline, *mesh)))
          .plan(plan);
  ASSERT_EQ(with_offline.grasps.size(), 50u);
  const GraspDiversity spread = grasp_diversity(with_offline.grasps);
  EXPECT_GE(spread.distinct_faces, 100u);
  EXPECT_GE(spread.palm_pose_clusters, 40u);
  const QualityEvaluator reference = test::reference_evaluator(context);
  for (std::size_t g = 0; g < with_offline.grasps.size(); g += 10)
    test::verify_grasp(with_offline.grasps[g], *mesh, *context.hand, reference, *context.locator,
                       {});

  plan.count = 20;
  const PlanResult with_online =
      GraspPlanner(
          standard_stages(context, std::make_shared<const GraspMapSampler>(online.map, *mesh)))
          .plan(plan);
  ASSERT_EQ(with_online.grasps.size(), 20u);
  const double uniform = static_cast<double>(offline.attempts()) / 10.0;
  const double offline_saving = uniform / (static_cast<double>(with_offline.attempts) / 50.0);
  const double online_saving = uniform / (static_cast<double>(with_online.attempts) / 20.0);
  EXPECT_GT(offline_saving, 3.0) << "uniform " << uniform << " attempts per grasp";
  EXPECT_GE(online_saving, 0.5 * offline_saving)
      << "offline " << offline_saving << "x, online " << online_saving << "x";
  std::cout << "mug, 10-grasp maps: offline " << offline_saving << "x, online " << online_saving
            << "x fewer attempts per grasp than uniform (" << uniform
            << "); offline 50 grasps: " << spread.palm_pose_clusters << " clusters, "
            << spread.distinct_faces << " faces\n";
}

// `plan --map new.h5 --learn` on a fresh path, `map info` on the result, `plan --map` without
// --learn, then the refusals: the same seed again, a corrupted file, a map of another mesh; each
// refused map is left byte for byte as it was.
TEST(OnlineGraspMapCli, LearnsIntoANewFileThenPlansWithItAndRefusesBadMaps) {
  const fs::path dir = test::temp_dir("online-map-cli");
  const std::string map = (dir / "new.h5").string();
  const std::vector<std::string> sphere16 = {"--object", "sphere",    "--resolution",
                                             "16",       "--sampler", "uniform"};
  auto plan = [&](std::vector<std::string> extra) {
    std::vector<std::string> args = {"plan", "--count", "2", "--threads", "2"};
    args.insert(args.end(), sphere16.begin(), sphere16.end());
    args.insert(args.end(), extra.begin(), extra.end());
    return test::run_cli(args);
  };
  const test::CommandResult learned = plan({"--map", map, "--learn", "--checkpoint", "1"});
  ASSERT_EQ(learned.exit_code, 0) << learned.err;
  EXPECT_NE(learned.err.find("now holds 2 grasps (2 from learning runs)"), std::string::npos)
      << learned.err;
  const test::CommandResult info = test::run_cli({"map", "info", map});
  ASSERT_EQ(info.exit_code, 0) << info.err;
  const nlohmann::json json = nlohmann::json::parse(info.out);
  EXPECT_EQ(json["format_version"], kGraspMapFormatVersion);
  EXPECT_EQ(json["grasps"], 2);
  EXPECT_EQ(json["learned_grasps"], 2);
  ASSERT_EQ(json["runs"].size(), 1u);
  EXPECT_EQ(json["runs"][0]["seed"], 1);
  EXPECT_EQ(json["runs"][0]["grasps"], 2);
  EXPECT_EQ(json["runs"][0]["learning"], true);
  const test::CommandResult uses = plan({"--map", map});
  EXPECT_EQ(uses.exit_code, 0) << uses.err;

  const std::string before = read_file(map);
  const test::CommandResult same_seed = plan({"--map", map, "--learn"});
  EXPECT_EQ(same_seed.exit_code, 1);
  EXPECT_NE(same_seed.err.find(map + ": the grasp map already holds a run with seed 1"),
            std::string::npos)
      << same_seed.err;
  EXPECT_NE(same_seed.err.find("learn with another seed"), std::string::npos) << same_seed.err;
  EXPECT_EQ(read_file(map), before);
  const test::CommandResult next = plan({"--map", map, "--learn", "--seed", "2"});
  ASSERT_EQ(next.exit_code, 0) << next.err;
  EXPECT_NE(next.err.find("now holds 4 grasps (4 from learning runs)"), std::string::npos)
      << next.err;

  std::string damaged = read_file(map);
  damaged[damaged.size() / 2] ^= 0x5a;
  const fs::path corrupted = dir / "corrupted.h5";
  test::write_bytes(corrupted, damaged);
  const test::CommandResult refused = plan({"--map", corrupted.string(), "--learn", "--seed", "3"});
  EXPECT_EQ(refused.exit_code, 1);
  EXPECT_NE(refused.err.find(corrupted.string() + ": corrupted file"), std::string::npos)
      << refused.err;
  EXPECT_EQ(read_file(corrupted), damaged);
  // A map of the sphere at its default resolution is foreign to the 16-segment sphere.
  const fs::path foreign = dir / "foreign.h5";
  save_grasp_map(GraspMap(make_builtin_object("sphere"), grasp_map_parameters(*sphere16_context())),
                 foreign);
  const std::string foreign_bytes = read_file(foreign);
  const test::CommandResult wrong_mesh =
      plan({"--map", foreign.string(), "--learn", "--seed", "9"});
  EXPECT_EQ(wrong_mesh.exit_code, 1);
  EXPECT_NE(wrong_mesh.err.find(foreign.string() + ": the grasp map was built for a mesh"),
            std::string::npos)
      << wrong_mesh.err;
  EXPECT_EQ(read_file(foreign), foreign_bytes);
  const test::CommandResult needs_map = plan({"--learn"});
  EXPECT_NE(needs_map.exit_code, 0);
}

}  // namespace
}  // namespace graspmap
