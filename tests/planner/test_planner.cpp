#include <gtest/gtest.h>

#include <atomic>
#include <fstream>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "grasp_json.hpp"
#include "grasp_verifier.hpp"
#include "graspmap/core/cancelled.hpp"
#include "graspmap/core/error.hpp"
#include "graspmap/mesh/builtin_objects.hpp"
#include "graspmap/planner/standard_planner.hpp"
#include "test_support.hpp"

namespace graspmap {
namespace {

std::shared_ptr<const TriangleMesh> builtin(const std::string& name) {
  return std::make_shared<const TriangleMesh>(make_builtin_object(name));
}

void plan_and_verify(const std::string& object, const std::string& hand_name, std::size_t count) {
  const auto mesh = builtin(object);
  const auto hand = HandModel::load_named(hand_name);
  const PlanningContext context = PlanningContext::create(mesh, hand, PlannerSetup{});
  const GraspPlanner planner(standard_stages(context));
  PlannerOptions options;
  options.count = count;
  options.seed = 7;
  options.threads = 2;
  const PlanResult result = planner.plan(options);
  ASSERT_EQ(result.grasps.size(), count) << "attempts " << result.attempts;
  EXPECT_FALSE(result.exhausted);
  const QualityEvaluator reference = test::reference_evaluator(context);
  for (const Grasp& grasp : result.grasps) {
    SCOPED_TRACE("attempt " + std::to_string(grasp.attempt));
    test::verify_grasp(grasp, *mesh, *hand, reference, *context.locator, {});
  }
  // The funnel is a chain: each stage passes on what the next one receives.
  ASSERT_EQ(result.funnel.size(), planner.stages().size());
  EXPECT_EQ(result.funnel.front().in, result.attempts);
  for (std::size_t s = 0; s + 1 < result.funnel.size(); ++s)
    EXPECT_EQ(result.funnel[s].out, result.funnel[s + 1].in) << result.funnel[s].stage;
  EXPECT_EQ(result.funnel.back().out, count);
  // Per-grasp funnels add up to the whole funnel (the request was met, so nothing is left over).
  std::uint64_t first_stage = 0;
  for (const Grasp& grasp : result.grasps) first_stage += grasp.funnel.front().in;
  EXPECT_EQ(first_stage, result.attempts);
}

TEST(Planner, MugWithDefaultHandPassesReverification) {
  plan_and_verify("mug", "default", test::scaled_count(4, 4));
}

TEST(Planner, SphereAndMartiniWithDefaultHand) {
  plan_and_verify("sphere", "default", test::scaled_count(3, 3));
  plan_and_verify("martini", "default", test::scaled_count(2, 2));
}

TEST(Planner, MugWithAllegroHand) {
  GRASPMAP_REQUIRE_SHARED(
      urdf, "hands/allegro/allegro_hand_description/allegro_hand_description_right.urdf");
  plan_and_verify("mug", "allegro", test::scaled_count(2, 2));
}

TEST(Planner, SameSeedSameGraspsForAnyThreadCount) {
  const auto mesh = builtin("mug");
  const auto hand = HandModel::load_default();
  const PlanningContext context = PlanningContext::create(mesh, hand, PlannerSetup{});
  const GraspPlanner planner(standard_stages(context));
  PlannerOptions options;
  options.count = test::scaled_count(3, 3);
  options.seed = 3;
  std::vector<std::string> outputs;
  for (int threads : {1, 2}) {
    options.threads = threads;
    const PlanResult result = planner.plan(options);
    std::string lines;
    for (const Grasp& g : result.grasps) {
      // Everything but the measured times must be identical.
      nlohmann::json json = grasp_to_json(g, *hand);
      for (auto& stage : json["funnel"]) stage.erase("seconds");
      lines += json.dump() + "\n";
    }
    for (std::size_t s = 0; s < result.funnel.size(); ++s)
      lines +=
          std::to_string(result.funnel[s].in) + "/" + std::to_string(result.funnel[s].out) + " ";
    outputs.push_back(lines);
  }
  EXPECT_EQ(outputs[0], outputs[1]);
  options.seed = 4;
  options.threads = 2;
  nlohmann::json other = grasp_to_json(planner.plan(options).grasps.front(), *hand);
  for (auto& stage : other["funnel"]) stage.erase("seconds");
  EXPECT_NE(other.dump(), outputs[0].substr(0, outputs[0].find('\n')));
}

TEST(Planner, ObjectFarLargerThanTheHandGivesNoGraspAfterBoundedAttempts) {
  // The 4 cm sphere scaled 25 times (radius 1 m): no two points of it that admit force closure
  // are within the hand's span.
  const TriangleMesh small = make_builtin_object("sphere");
  std::vector<Eigen::Vector3d> v = small.vertices();
  for (auto& p : v) p *= 25.0;
  const auto mesh = std::make_shared<const TriangleMesh>(v, small.faces());
  const PlanningContext context =
      PlanningContext::create(mesh, HandModel::load_default(), PlannerSetup{});
  const GraspPlanner planner(standard_stages(context));
  PlannerOptions options;
  options.count = 3;
  options.max_attempts = 5000;
  const PlanResult result = planner.plan(options);
  EXPECT_TRUE(result.grasps.empty());
  EXPECT_TRUE(result.exhausted);
  EXPECT_EQ(result.attempts, 5000u);
  EXPECT_EQ(result.funnel.front().in, 5000u);
}

// A stage injected into the pipeline: rejects every candidate whose first contact lies in the
// upper half of the object.
class LowerHalfOnly final : public PlannerStage {
 public:
  explicit LowerHalfOnly(double z) : z_(z) {}
  std::string name() const override { return "lower_half"; }
  bool process(GraspCandidate& c, StageScratch*, Rng&) const override {
    return c.contacts.front().point.z() < z_;
  }

 private:
  double z_;
};

TEST(Planner, StagesAreComposable) {
  const auto mesh = builtin("mug");
  const PlanningContext context =
      PlanningContext::create(mesh, HandModel::load_default(), PlannerSetup{});
  const double middle = mesh->bounds().center().z();
  const GraspPlanner planner(
      standard_pipeline(context).prefilter(std::make_shared<LowerHalfOnly>(middle)));
  PlannerOptions options;
  options.count = 1;
  const PlanResult result = planner.plan(options);
  ASSERT_EQ(result.grasps.size(), options.count);
  for (const Grasp& g : result.grasps) EXPECT_LT(g.contacts.front().point.z(), middle);
  // After the standard prefilter, before the filters.
  ASSERT_GE(result.funnel.size(), 4u);
  EXPECT_EQ(result.funnel[1].stage, "prefilter_cone");
  EXPECT_EQ(result.funnel[2].stage, "lower_half");
  EXPECT_EQ(result.funnel[3].stage, "force_closure");
  EXPECT_LT(result.funnel[2].out, result.funnel[2].in);
}

// A stage that only has a name, for the pipeline's order.
class Named final : public PlannerStage {
 public:
  explicit Named(std::string name) : name_(std::move(name)) {}
  std::string name() const override { return name_; }
  bool process(GraspCandidate&, StageScratch*, Rng&) const override { return true; }

 private:
  std::string name_;
};

TEST(PlannerPipeline, StagesRunInSlotOrderAndInOrderAddedWithinASlot) {
  auto named = [](const std::string& name) { return std::make_shared<Named>(name); };
  PlannerPipeline pipeline;
  EXPECT_THROW(pipeline.stages(), InputError);  // no generator
  pipeline.score(named("score"))
      .check(named("check"))
      .configure(named("configure"))
      .filter(named("filter_1"))
      .prefilter(named("prefilter"))
      .filter(named("filter_2"))
      .generate(named("first_generator"))
      .generate(named("generate"));  // replaces the first
  std::vector<std::string> names;
  for (const auto& stage : pipeline.stages()) names.push_back(stage->name());
  EXPECT_EQ(names, (std::vector<std::string>{"generate", "prefilter", "filter_1", "filter_2",
                                             "configure", "check", "score"}));
  EXPECT_EQ(pipeline.slot(StageSlot::Filter).size(), 2u);
  EXPECT_THROW(pipeline.add(StageSlot::Check, nullptr), InputError);
}

// The standard pipeline has no stage after the hand configuration that can reject nothing:
// the collision checks run inside the configuration, the quality is the only score.
TEST(PlannerPipeline, StandardSlots) {
  const PlanningContext context =
      PlanningContext::create(builtin("sphere"), HandModel::load_default(), PlannerSetup{});
  const PlannerPipeline pipeline = standard_pipeline(context);
  ASSERT_EQ(pipeline.slot(StageSlot::Configure).size(), 1u);
  EXPECT_EQ(pipeline.slot(StageSlot::Configure).front()->name(), "hand_configuration");
  EXPECT_TRUE(pipeline.slot(StageSlot::Check).empty());
  ASSERT_EQ(pipeline.slot(StageSlot::Score).size(), 1u);
  EXPECT_EQ(pipeline.slot(StageSlot::Score).front()->name(), "quality");
  EXPECT_EQ(pipeline.stages().size(), 7u);
}

// Accepts attempt 287 (the 288th), then every 75th: a first grasp that makes the acceptance
// rate look four times lower than it is. Counts its calls, so only for one thread (attempt order).
class LateFirstGrasp final : public PlannerStage {
 public:
  std::string name() const override { return "late_first_grasp"; }
  bool process(GraspCandidate&, StageScratch*, Rng&) const override {
    const std::uint64_t call = calls_++;
    return call >= 287 && (call - 287) % 75 == 0;
  }
  std::uint64_t calls() const { return calls_; }

 private:
  mutable std::atomic<std::uint64_t> calls_{0};
};

// A generator that checks the candidate arrives reset, then leaves every field set, as a
// stage of an earlier attempt might have; the next stage rejects, so nothing clears it but the
// planner.
class LeavesEverythingSet final : public PlannerStage {
 public:
  std::string name() const override { return "leaves_everything_set"; }
  bool process(GraspCandidate& c, StageScratch*, Rng&) const override {
    const bool clean = c.contacts.empty() && c.perturbed.empty() && c.quality == 0.0 &&
                       c.robust_quality == 0.0 && c.open_assignments.empty() &&
                       !c.assignments_screened && !c.hand_start && !c.hand && !c.arm_joints;
    if (!clean) dirty_ = true;
    c.contacts.assign(2, Contact{Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ(), 0});
    c.perturbed = c.contacts;
    c.quality = c.robust_quality = 1.0;
    c.open_assignments = {0};
    c.assignments_screened = true;
    c.hand_start = HandStart{};
    c.hand = HandConfiguration{};
    c.arm_joints = JointVector::Zero(1);
    return true;
  }
  mutable std::atomic<bool> dirty_{false};
};

class RejectsAll final : public PlannerStage {
 public:
  std::string name() const override { return "rejects_all"; }
  bool process(GraspCandidate&, StageScratch*, Rng&) const override { return false; }
};

TEST(Planner, ResetsTheCandidateBeforeEachAttempt) {
  const auto generator = std::make_shared<LeavesEverythingSet>();
  const GraspPlanner planner(
      PlannerPipeline().generate(generator).filter(std::make_shared<RejectsAll>()));
  PlannerOptions options;
  options.count = 1;
  options.max_attempts = 100;
  options.threads = 2;
  const PlanResult result = planner.plan(options);
  EXPECT_TRUE(result.exhausted);
  EXPECT_FALSE(generator->dirty_);
}

TEST(Planner, AMisleadingFirstRateWastesFewAttempts) {
  const GraspPlanner planner({std::make_shared<LateFirstGrasp>()});
  PlannerOptions options;
  options.count = 30;
  options.threads = 1;
  const PlanResult result = planner.plan(options);
  ASSERT_EQ(result.grasps.size(), 30u);
  EXPECT_EQ(result.attempts, 287u + 29u * 75u + 1u);  // up to and including the 30th grasp
  // Rounds are never larger than everything before them, so the surplus after the last grasp
  // needed is bounded; here the rate estimate settles quickly and the surplus stays small. (With
  // the estimate alone, the round after the first grasp ran 4,176 attempts: 1.8 times the total.)
  EXPECT_GE(result.attempts_run, result.attempts);
  EXPECT_LE(result.attempts_run, 2 * result.attempts + 32);
  EXPECT_LE(static_cast<double>(result.attempts_run), 1.25 * static_cast<double>(result.attempts));
}

// A stop request ends plan() within one task of attempts per thread, not at the end of a round
// (the Python module's Ctrl-C relies on it): the stage counts the attempts that ran.
TEST(Planner, StopRequestEndsPlanningWithinATaskOfAttempts) {
  const auto stage = std::make_shared<LateFirstGrasp>();
  const GraspPlanner planner({stage});
  PlannerOptions options;
  options.count = 1000000;  // far more than the attempts below give: only the stop ends it
  options.threads = 2;
  std::atomic<int> polls{0};
  options.stop_requested = [&polls] { return ++polls > 100; };
  EXPECT_THROW(planner.plan(options), Cancelled);
  // 100 polls let a task of at most 16 attempts run (fewer at the end of a round), and at most
  // one task per thread was under way when the stop came.
  const std::uint64_t ran = stage->calls();
  EXPECT_GE(ran, 100u);
  EXPECT_LE(ran, 102u * 16u);
}

TEST(PlanCli, OutOfRangeOptionsAreRefusedWithTheirName) {
  for (const auto& [option, value] :
       std::vector<std::pair<std::string, std::string>>{{"--starts", "0"},
                                                        {"--starts", "33"},
                                                        {"--configurations", "0"},
                                                        {"--configurations", "25"},
                                                        {"--clearance-iterations", "-1"},
                                                        {"--tolerance", "nan"},
                                                        {"--count", "0"}}) {
    const test::CommandResult result =
        test::run_cli({"plan", "--object", "sphere", option, value, "--count", "1"});
    EXPECT_NE(result.exit_code, 0) << option << " " << value;
    EXPECT_NE(result.err.find(option), std::string::npos) << option << ": " << result.err;
    EXPECT_TRUE(result.out.empty()) << option;
  }
}

TEST(PlanCli, StatsCountTheAttemptsRunAfterTheLastGrasp) {
  const auto dir = test::temp_dir("plan-stats");
  const std::string stats = (dir / "stats.json").string();
  const test::CommandResult result =
      test::run_cli({"plan", "--object", "mug", "--count", "2", "--starts", "2", "--seed", "3",
                     "--threads", "1", "--out", (dir / "g.jsonl").string(), "--stats", stats});
  ASSERT_EQ(result.exit_code, 0) << result.err;
  std::ifstream in(stats);
  const nlohmann::json json = nlohmann::json::parse(in);
  EXPECT_EQ(json.at("grasps").get<int>(), 2);
  const auto attempts = json.at("attempts").get<std::uint64_t>();
  const auto run = json.at("attempts_run").get<std::uint64_t>();
  EXPECT_EQ(json.at("funnel").at(0).at("in").get<std::uint64_t>(), attempts);
  EXPECT_GE(run, attempts);
  EXPECT_LE(run, 2 * attempts + 32);
  // The set-up figures (issue 23): the steps' seconds add up to at most the whole set-up's.
  const double setup = json.at("setup_seconds").get<double>();
  EXPECT_GT(setup, 0.0);
  EXPECT_GT(json.at("setup_cpu_seconds").get<double>(), 0.0);
  const double peak = json.at("peak_rss_mb").get<double>();
  double steps = 0.0;
  bool field = false, collision = false;
  for (const auto& step : json.at("setup_steps")) {
    steps += step.at("seconds").get<double>();
    EXPECT_LE(step.at("peak_rss_mb").get<double>(), peak + 1e-9);
    field |= step.at("step") == "distance field";
    collision |= step.at("step") == "collision shapes";
  }
  EXPECT_LE(steps, setup);
  EXPECT_TRUE(field && collision) << json.at("setup_steps").dump();
}

TEST(Planner, RejectsBadOptions) {
  const auto mesh = builtin("sphere");
  const PlanningContext context =
      PlanningContext::create(mesh, HandModel::load_default(), PlannerSetup{});
  const GraspPlanner planner(standard_stages(context));
  PlannerOptions options;
  options.count = 0;
  EXPECT_THROW(planner.plan(options), InputError);
  EXPECT_THROW(GraspPlanner(std::vector<std::shared_ptr<const PlannerStage>>{}), InputError);
  EXPECT_THROW(GraspPlanner(PlannerPipeline{}), InputError);  // no generator
  PlannerSetup bad;
  bad.friction.mu = -1;
  EXPECT_THROW(PlanningContext::create(mesh, HandModel::load_default(), bad), InputError);
}

}  // namespace
}  // namespace graspmap
