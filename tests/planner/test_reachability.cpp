// Reachable grasps (issue 7): the capability filter in the prefilter, the arm's IK at the end.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>

#include "grasp_json.hpp"
#include "grasp_verifier.hpp"
#include "graspmap/capability/arm_reachability_oracle.hpp"
#include "graspmap/capability/map_file.hpp"
#include "graspmap/capability/sphere_map_builder.hpp"
#include "graspmap/core/error.hpp"
#include "graspmap/core/pose.hpp"
#include "graspmap/mesh/builtin_objects.hpp"
#include "graspmap/planner/grasp_io.hpp"
#include "graspmap/planner/reachability_stages.hpp"
#include "graspmap/planner/workspace_placement.hpp"
#include "test_support.hpp"

namespace graspmap {
namespace {

// A coarse map of the default arm (12 cm voxels, 40 directions, 4 rolls), built once per test
// process: well under a second, and coarse enough that its false negatives are measurable.
struct CoarseArm {
  std::shared_ptr<const ArmModel> arm;
  ReachabilitySphereMap spheres;
  std::shared_ptr<const CapabilityMap> map;
};

const CoarseArm& coarse_arm() {
  static const CoarseArm fixture = [] {
    CoarseArm f;
    f.arm = std::make_shared<const ArmModel>(ArmModel::default_arm());
    MapSettings settings;
    settings.voxel_edge = 0.12;
    settings.points = 40;
    settings.rolls = 4;
    BuildOptions options;
    options.threads = 2;
    f.spheres = build_sphere_map(ArmReachabilityOracle(*f.arm, "default"), settings, options);
    f.map = std::make_shared<const CapabilityMap>(CapabilityMap::fit(f.spheres, 2));
    return f;
  }();
  return fixture;
}

struct Scene {
  std::shared_ptr<const TriangleMesh> mesh;
  PlanningContext context;
  ArmScene arm;
};

// The sphere on the way from the workspace centre (toward = 0) to its border (toward = 1), where
// part of the hand poses around it are out of reach (the filter then has something to remove).
Scene sphere_scene(double toward) {
  Scene s;
  s.mesh = std::make_shared<const TriangleMesh>(make_builtin_object("sphere"));
  s.context = PlanningContext::create(s.mesh, HandModel::load_default(), PlannerSetup{});
  const CoarseArm& arm = coarse_arm();
  const double radius = hand_reach(*s.context.hand);
  const WorkspacePoint centre = workspace_centre(*arm.map, radius);
  const WorkspacePoint border = workspace_border(*arm.map, centre, radius, 0.1);
  s.arm.arm = arm.arm;
  s.arm.object_in_base =
      object_pose_at(*s.mesh, centre.position + toward * (border.position - centre.position), 0.3);
  return s;
}

// The flange frame by the arm's whole-tree forward kinematics (KinematicModel::link_frames, not
// the chain the solver used) for the grasp's arm joints.
Eigen::Isometry3d flange_by_tree_fk(const ArmModel& arm, const JointVector& q) {
  const KinematicModel& model = arm.model();
  Eigen::VectorXd positions =
      Eigen::VectorXd::Zero(static_cast<Eigen::Index>(model.joints().size()));
  const auto& variables = arm.chain().variable_joints();
  for (std::size_t i = 0; i < variables.size(); ++i)
    positions[static_cast<Eigen::Index>(variables[i])] = q[static_cast<Eigen::Index>(i)];
  std::vector<Eigen::Isometry3d> frames;
  model.link_frames(positions, frames);
  const Eigen::Isometry3d base = frames[model.link_index(arm.chain().base_link())];
  return base.inverse() * frames[model.link_index(arm.chain().tip_link())];
}

// The stage of this name in the funnel (only the reachability stages' own names are used).
const StageCount& funnel_stage(const PlanResult& result, const std::string& name) {
  for (const StageCount& s : result.funnel)
    if (s.stage == name) return s;
  throw std::runtime_error("no stage " + name);
}

std::uint64_t stage_counter(const PlanResult& result, const std::string& stage,
                            const std::string& counter) {
  for (const StageCounter& c : funnel_stage(result, stage).counters)
    if (c.name == counter) return c.count;
  throw std::runtime_error("no counter " + counter + " in stage " + stage);
}

// The map's false-negative rate on flange frames reachable by construction (forward kinematics
// of random joints) within the hand's reach of `object` (base frame).
double map_false_negative_rate(const CoarseArm& arm, const Eigen::Vector3d& object, double radius,
                               Rng& rng) {
  const KinematicChain& chain = arm.arm->chain();
  std::size_t near_frames = 0, near_misses = 0;
  for (int i = 0; i < 40000; ++i) {  // FK and a map query: cheap even under the sanitizers
    JointVector q = chain.zero();
    for (int j = 0; j < chain.dof(); ++j)
      q[j] = chain.lower()[j] + rng.uniform() * (chain.upper()[j] - chain.lower()[j]);
    const Eigen::Isometry3d flange = chain.forward(q);
    if ((flange.translation() - object).norm() > radius) continue;
    ++near_frames;
    near_misses += !arm.map->reachable(flange);
  }
  EXPECT_GT(near_frames, 20u);
  return static_cast<double>(near_misses) /
         static_cast<double>(std::max<std::size_t>(near_frames, 1));
}

TEST(Reachability, EveryGraspIsVerifiedByArmForwardKinematicsAndReverification) {
  const Scene s = sphere_scene(1.0);  // at the border, where the filter has something to remove
  const CoarseArm& arm = coarse_arm();
  const std::size_t count = test::scaled_count(4, 2);
  const GraspPlanner planner(reachable_stages(s.context, nullptr, s.arm, arm.map));
  PlannerOptions options;
  options.count = count;
  options.seed = 5;
  options.threads = 2;
  const PlanResult result = planner.plan(options);
  ASSERT_EQ(result.grasps.size(), count) << "attempts " << result.attempts;

  const QualityEvaluator reference = test::reference_evaluator(s.context);
  const KinematicChain& chain = arm.arm->chain();
  for (const Grasp& grasp : result.grasps) {
    SCOPED_TRACE("attempt " + std::to_string(grasp.attempt));
    test::verify_grasp(grasp, *s.mesh, *s.context.hand, reference, *s.context.locator, {});
    ASSERT_TRUE(grasp.arm_joints.has_value());
    const JointVector& q = *grasp.arm_joints;
    ASSERT_EQ(q.size(), chain.dof());
    for (int i = 0; i < chain.dof(); ++i) {
      EXPECT_GE(q[i], chain.lower()[i] - 1e-9);
      EXPECT_LE(q[i], chain.upper()[i] + 1e-9);
    }
    // The flange must carry the hand's mount exactly where the configured palm needs it.
    const Eigen::Isometry3d mount_in_base =
        s.arm.object_in_base * grasp.hand.palm_in_object * s.context.hand->mount_in_palm();
    const FrameError error = frame_error(flange_by_tree_fk(*arm.arm, q), mount_in_base);
    EXPECT_LT(error.position, 1e-3);
    EXPECT_LT(error.angle, 0.01);
    // The JSON carries the same joints and the flange pose.
    const nlohmann::json json = grasp_to_json(grasp, *s.context.hand, &chain);
    ASSERT_EQ(json.at("arm_joints").size(), static_cast<std::size_t>(chain.dof()));
    EXPECT_DOUBLE_EQ(json["arm_joints"][chain.variable_names().front()].get<double>(), q[0]);
    EXPECT_EQ(json.at("flange_pose").size(), 7u);
  }
  // The new stages are in the funnel, which stays a chain: the reach prefilter right before
  // quality, the arm check last; the capability check inside the hand configuration rejected
  // configured hands here, and its counters reach the JSON and Markdown funnels.
  EXPECT_EQ(result.funnel.front().in, result.attempts);
  for (std::size_t i = 0; i + 1 < result.funnel.size(); ++i)
    EXPECT_EQ(result.funnel[i].out, result.funnel[i + 1].in) << result.funnel[i].stage;
  const auto reach = std::find_if(result.funnel.begin(), result.funnel.end(),
                                  [](const StageCount& c) { return c.stage == "prefilter_reach"; });
  ASSERT_NE(reach, result.funnel.end());
  EXPECT_EQ(std::next(reach)->stage, "force_closure");
  // The arm check is the last test; only the quality measure of accepted grasps follows.
  ASSERT_GE(result.funnel.size(), 2u);
  EXPECT_EQ(result.funnel[result.funnel.size() - 2].stage, "arm_ik");
  EXPECT_EQ(result.funnel.back().stage, "quality");
  EXPECT_EQ(result.funnel.back().in, count);
  EXPECT_EQ(result.funnel.back().out, count);
  EXPECT_GT(stage_counter(result, "hand_configuration", "capability_rejected"), 0u);
  EXPECT_LE(stage_counter(result, "hand_configuration", "capability_lost"),
            funnel_stage(result, "hand_configuration").in);
  const nlohmann::json stats = plan_stats_to_json(result);
  bool found = false;
  for (const auto& stage : stats.at("funnel"))
    if (stage.at("stage") == "hand_configuration")
      found = stage.at("counters").at("capability_rejected").get<std::uint64_t>() > 0;
  EXPECT_TRUE(found) << stats.dump();
  EXPECT_NE(funnel_to_markdown(result.funnel).find("- hand_configuration: capability_rejected "),
            std::string::npos);
}

TEST(Reachability, ObjectOutOfReachGivesNoGraspAfterBoundedAttempts) {
  Scene s = sphere_scene(0.0);
  s.arm.object_in_base.translation() = Eigen::Vector3d(2.5, 0.0, 0.3);  // reach is under 1.2 m
  const GraspPlanner planner(reachable_stages(s.context, nullptr, s.arm, coarse_arm().map));
  PlannerOptions options;
  options.count = 2;
  options.max_attempts = test::scaled_count(1000, 5);
  const PlanResult result = planner.plan(options);
  EXPECT_TRUE(result.grasps.empty());
  EXPECT_TRUE(result.exhausted);
  EXPECT_EQ(result.attempts, options.max_attempts);
  // Nothing got past the reach prefilter, so no quality test or hand configuration was spent.
  const StageCount& reach = funnel_stage(result, "prefilter_reach");
  EXPECT_GT(reach.in, 0u);
  EXPECT_EQ(reach.out, 0u);
  const ReachPrefilterStage prefilter(coarse_arm().map, s.arm, *s.context.hand, s.mesh->center(),
                                      s.mesh->rho(), 0.002);
  EXPECT_EQ(prefilter.candidate_voxels(), 0u);
}

// Records the candidates that reach it (contacts, open finger assignments, configured hand) and
// rejects them.
class Recorder final : public PlannerStage {
 public:
  std::string name() const override { return "recorder"; }
  bool process(GraspCandidate& c, StageScratch*, Rng&) const override {
    seen.push_back(c);  // the test runs one thread
    return false;
  }
  mutable std::vector<GraspCandidate> seen;
};

// The configured, collision-free hands of the standard pipeline (no arm, no map) at a placement.
std::vector<GraspCandidate> configured_hands(const Scene& s, std::uint64_t attempts,
                                             std::uint64_t seed) {
  auto stages = standard_stages(s.context);
  const auto recorder = std::make_shared<Recorder>();
  stages.push_back(recorder);
  PlannerOptions options;
  options.count = 1;
  options.max_attempts = attempts;
  options.threads = 1;
  options.seed = seed;
  GraspPlanner(stages).plan(options);
  return std::move(recorder->seen);
}

TEST(Reachability, CapabilityCheckRejectsUnreachableConfigurationsAndPrefilterIsConservative) {
  // The check inside the hand configuration decides on the configured palm: near the border it
  // must reject configurations, mostly ones the arm's exact IK cannot reach either, and accept
  // IK-reachable ones up to the map's false-negative rate.
  const Scene s = sphere_scene(1.0);
  const CoarseArm& arm = coarse_arm();
  const std::vector<GraspCandidate> hands = configured_hands(s, test::scaled_count(1500, 4), 3);
  ASSERT_GT(hands.size(), test::kSanitized ? 2u : 15u);
  const CapabilityCheck check(arm.map, s.arm, s.context.hand);
  IkScratch ik;
  std::size_t rejected = 0, rejected_reachable = 0, reachable = 0, missed = 0;
  for (const GraspCandidate& c : hands) {
    ASSERT_TRUE(c.hand.has_value());
    const bool accepted = check.accept(*c.hand, nullptr);
    const bool truth = arm.arm->solver().reachable(
        s.arm.flange_in_base(c.hand->palm_in_object, *s.context.hand), ik);
    EXPECT_EQ(accepted,
              arm.map->reachable(s.arm.flange_in_base(c.hand->palm_in_object, *s.context.hand)));
    rejected += !accepted;
    rejected_reachable += !accepted && truth;
    reachable += truth;
    missed += truth && !accepted;
  }
  Rng rng(7);
  const double map_fn = map_false_negative_rate(arm, s.arm.object_in_base * s.mesh->center(),
                                                hand_reach(*s.context.hand), rng);
  RecordProperty("configured", static_cast<int>(hands.size()));
  RecordProperty("rejected", static_cast<int>(rejected));
  RecordProperty("rejected_but_reachable", static_cast<int>(rejected_reachable));
  RecordProperty("ik_reachable", static_cast<int>(reachable));
  RecordProperty("map_false_negative_permille", static_cast<int>(1000 * map_fn));
  EXPECT_GT(rejected, 0u) << "a check that cannot fail";
  EXPECT_LT(rejected, hands.size()) << "a check that rejects everything";
  EXPECT_LE(static_cast<double>(rejected_reachable), 0.5 * static_cast<double>(rejected))
      << "the check rejects mostly configurations IK cannot reach";
  if (reachable > 0) {
    EXPECT_LE(static_cast<double>(missed) / static_cast<double>(reachable), map_fn + 0.15);
  }

  // The reach prefilter never rejects a candidate with a configuration the map accepts: the same
  // grasps (fixed in the object frame) tried with the object moved outward, through the border.
  const WorkspacePoint centre = workspace_centre(*arm.map, hand_reach(*s.context.hand));
  const Eigen::Vector3d outward = outward_direction(*arm.map, centre.position);
  std::size_t prefilter_rejected = 0, accepted_somewhere = 0;
  for (int step = 0; step <= 12; ++step) {
    ArmScene moved = s.arm;
    moved.object_in_base.pretranslate(0.05 * step * outward);
    const ReachPrefilterStage prefilter(arm.map, moved, *s.context.hand, s.mesh->center(),
                                        s.mesh->rho(),
                                        s.context.setup.configurator.position_tolerance);
    const CapabilityCheck moved_check(arm.map, moved, s.context.hand);
    for (const GraspCandidate& c : hands) {
      GraspCandidate copy = c;
      const bool passed = prefilter.process(copy, nullptr, rng);
      const bool accepted = moved_check.accept(*c.hand, nullptr);
      prefilter_rejected += !passed;
      accepted_somewhere += accepted;
      if (accepted) {
        ASSERT_TRUE(passed) << "step " << step << ", attempt with an accepted hand";
      }
    }
  }
  EXPECT_GT(prefilter_rejected, 0u) << "the prefilter removed nothing even far out";
  EXPECT_GT(accepted_somewhere, 0u);
}

TEST(Reachability, OriginalPlannerKeepsTheConfiguredHandsTheArmReachesForEachYaw) {
  // The workspace sweep's original planner gave the same attempt counts for yaw 0 and 180 deg at
  // the centre. Its stages before the arm's IK work in the object frame, so every yaw sees the
  // same configured hands (the same attempts); the yaw only changes which of them IK keeps, and
  // the count is the attempt of the hand that completes the N-th kept grasp. Here the expected
  // grasps are derived from the no-arm pipeline's hands and a direct IK call per hand, with the
  // object turned about the vertical through its centre (the rotation written out, not taken
  // from object_pose_at).
  const CoarseArm& arm = coarse_arm();
  Scene s = sphere_scene(0.0);
  PlannerOptions plain;  // every accepted grasp of the no-arm pipeline in these attempts
  plain.count = 100000;
  plain.max_attempts = test::scaled_count(1500, 4);
  plain.seed = 11;
  plain.threads = 1;
  const std::vector<Grasp> hands = GraspPlanner(standard_stages(s.context)).plan(plain).grasps;
  const std::size_t count = test::scaled_count(5, 2);
  const Eigen::Vector3d centre = workspace_centre(*arm.map, hand_reach(*s.context.hand)).position;
  std::vector<std::vector<std::uint64_t>> kept_by_yaw;
  for (const double yaw : {0.0, std::numbers::pi}) {
    SCOPED_TRACE("yaw " + std::to_string(yaw));
    const double c = std::cos(yaw), sn = std::sin(yaw);
    Eigen::Matrix3d turn;
    turn << c, -sn, 0.0, sn, c, 0.0, 0.0, 0.0, 1.0;
    ArmScene scene = s.arm;
    scene.object_in_base = object_pose_at(*s.mesh, centre, yaw);
    EXPECT_LT((scene.object_in_base.linear() - turn).norm(), 1e-12);
    EXPECT_LT((scene.object_in_base.translation() - (centre - turn * s.mesh->center())).norm(),
              1e-12);
    // The grasps IK keeps, in attempt order, up to the count asked for.
    IkScratch ik;
    std::vector<std::uint64_t> expected;
    std::uint64_t configured_before_last = 0;
    for (const Grasp& hand : hands) {
      if (expected.size() == count) break;
      ++configured_before_last;
      const Eigen::Isometry3d flange =
          scene.object_in_base * hand.hand.palm_in_object * s.context.hand->mount_in_palm();
      if (arm.arm->solver().reachable(flange, ik)) expected.push_back(hand.attempt);
    }
    ASSERT_EQ(expected.size(), count) << "too few reachable hands in the recorded attempts";
    PlannerOptions options;
    options.count = count;
    options.seed = 11;
    options.threads = 1;
    const PlanResult result =
        GraspPlanner(reachable_stages(s.context, nullptr, scene, nullptr)).plan(options);
    ASSERT_EQ(result.grasps.size(), count);
    std::vector<std::uint64_t> attempts;
    for (const Grasp& g : result.grasps) attempts.push_back(g.attempt);
    EXPECT_EQ(attempts, expected);
    EXPECT_EQ(result.attempts, expected.back() + 1);
    EXPECT_EQ(funnel_stage(result, "arm_ik").in, configured_before_last);
    kept_by_yaw.push_back(attempts);
  }
  // The yaw is applied: the arm keeps other hands when the object is turned half round.
  EXPECT_NE(kept_by_yaw[0], kept_by_yaw[1]);
}

TEST(Reachability, CapabilityCheckOnAndOffLoseAtMostTheMapsFalseNegatives) {
  // The same attempts (seed, scene) with and without the capability map: every attempt that gave
  // a reachable grasp without the map must give one with it too, except where the map misses a
  // reachable flange frame (its false negatives); the map also wins grasps the plain planner
  // loses to the arm IK (a rejected configuration lets the configurator try its next start).
  const Scene s = sphere_scene(0.8);
  const CoarseArm& arm = coarse_arm();
  PlannerOptions options;
  options.count = 100000;  // run out the attempts: every attempt counts
  options.max_attempts = test::scaled_count(1200, 8);
  options.threads = 2;
  options.seed = 21;
  const PlanResult off =
      GraspPlanner(reachable_stages(s.context, nullptr, s.arm, {})).plan(options);
  const PlanResult on =
      GraspPlanner(reachable_stages(s.context, nullptr, s.arm, arm.map)).plan(options);
  ASSERT_GT(off.grasps.size(), test::kSanitized ? 0u : 5u);
  std::vector<std::uint64_t> with_map;
  for (const Grasp& g : on.grasps) with_map.push_back(g.attempt);
  std::size_t lost = 0;
  for (const Grasp& g : off.grasps)
    lost += !std::binary_search(with_map.begin(), with_map.end(), g.attempt);
  Rng rng(9);
  const double map_fn = map_false_negative_rate(arm, s.arm.object_in_base * s.mesh->center(),
                                                hand_reach(*s.context.hand), rng);
  const double lost_rate = static_cast<double>(lost) / static_cast<double>(off.grasps.size());
  RecordProperty("grasps_without_map", static_cast<int>(off.grasps.size()));
  RecordProperty("grasps_with_map", static_cast<int>(on.grasps.size()));
  RecordProperty("lost", static_cast<int>(lost));
  RecordProperty("map_false_negative_permille", static_cast<int>(1000 * map_fn));
  EXPECT_LE(lost_rate, map_fn + 0.1);
  // Without a map nothing is rejected inside the configuration but collisions.
  EXPECT_THROW(stage_counter(off, "hand_configuration", "capability_rejected"), std::runtime_error);
}

TEST(Reachability, TheArmCheckAuditsTheMapAgainstTheIk) {
  // Original planner, audited by the map: a false negative is a hand the IK reaches and the map
  // rejects, and every hand the IK reaches becomes a grasp, so the false negatives are exactly
  // the returned grasps whose flange the map rejects (recomputed here). The false positives are
  // among the IK's rejections. With the map as a check, every tested hand passed it: no false
  // negatives, and every IK rejection is a false positive.
  const Scene s = sphere_scene(0.8);
  const CoarseArm& arm = coarse_arm();
  PlannerOptions options;
  options.count = 100000;
  options.max_attempts = test::scaled_count(1200, 8);
  options.threads = 2;
  options.seed = 21;
  const PlanResult audited =
      GraspPlanner(reachable_stages(s.context, nullptr, s.arm, nullptr, arm.map)).plan(options);
  ASSERT_GT(audited.grasps.size(), 0u);
  std::uint64_t map_rejects = 0;
  for (const Grasp& g : audited.grasps)
    map_rejects +=
        !arm.map->reachable(s.arm.flange_in_base(g.hand.palm_in_object, *s.context.hand));
  const StageCount& ik = funnel_stage(audited, "arm_ik");
  RecordProperty("false_negatives", static_cast<int>(map_rejects));
  RecordProperty("false_positives",
                 static_cast<int>(stage_counter(audited, "arm_ik", "capability_false_positive")));
  EXPECT_EQ(stage_counter(audited, "arm_ik", "capability_false_negative"), map_rejects);
  EXPECT_LE(stage_counter(audited, "arm_ik", "capability_false_positive"), ik.in - ik.out);
  // The audit changes nothing: the same grasps as without it.
  const PlanResult plain =
      GraspPlanner(reachable_stages(s.context, nullptr, s.arm, nullptr)).plan(options);
  ASSERT_EQ(plain.grasps.size(), audited.grasps.size());
  for (std::size_t k = 0; k < plain.grasps.size(); ++k)
    EXPECT_EQ(plain.grasps[k].attempt, audited.grasps[k].attempt);
  EXPECT_THROW(stage_counter(plain, "arm_ik", "capability_false_positive"), std::runtime_error);

  const PlanResult checked =
      GraspPlanner(reachable_stages(s.context, nullptr, s.arm, arm.map)).plan(options);
  const StageCount& checked_ik = funnel_stage(checked, "arm_ik");
  EXPECT_EQ(stage_counter(checked, "arm_ik", "capability_false_negative"), 0u);
  EXPECT_EQ(stage_counter(checked, "arm_ik", "capability_false_positive"),
            checked_ik.in - checked_ik.out);
}

TEST(Reachability, ChecksAndStagesRefuseBadInput) {
  const Scene s = sphere_scene(0.0);
  const CoarseArm& arm = coarse_arm();
  EXPECT_THROW(CapabilityCheck(nullptr, s.arm, s.context.hand), InputError);
  EXPECT_THROW(CapabilityCheck(arm.map, s.arm, nullptr), InputError);
  EXPECT_THROW(CollisionCheck(nullptr), InputError);
  EXPECT_THROW(ReachPrefilterStage(nullptr, s.arm, *s.context.hand, s.mesh->center(), 0.1, 0.002),
               InputError);
  EXPECT_THROW(
      ReachPrefilterStage(arm.map, s.arm, *s.context.hand, s.mesh->center(), std::nan(""), 0.002),
      InputError);
  EXPECT_THROW(ReachPrefilterStage(arm.map, s.arm, *s.context.hand, s.mesh->center(), 0.1, -1.0),
               InputError);
  EXPECT_THROW(HandConfigurationStage(s.context.configurator, {}, {nullptr}), InputError);
  const auto check = std::make_shared<CapabilityCheck>(arm.map, s.arm, s.context.hand);
  EXPECT_THROW(
      HandConfigurationStage(s.context.configurator, {}, {check, check, check, check, check}),
      InputError);
  ArmScene no_arm = s.arm;
  no_arm.arm = nullptr;
  EXPECT_THROW(reachable_stages(s.context, nullptr, no_arm, arm.map), InputError);
}

TEST(Reachability, WorkspaceCentreIsReachableAndTheBorderLessSo) {
  const CoarseArm& arm = coarse_arm();
  const double radius = hand_reach(*HandModel::load_default());
  EXPECT_GT(radius, 0.05);
  EXPECT_LT(radius, 0.5);
  const WorkspacePoint centre = workspace_centre(*arm.map, radius);
  EXPECT_GE(centre.position.z(), 0.0);
  EXPECT_GT(centre.mean_index, 0.0);
  EXPECT_NEAR(mean_reachability(*arm.map, centre.position, radius), centre.mean_index, 1e-9);
  // No voxel centre above the mounting plane has better surroundings.
  for (std::size_t v = 0; v < arm.map->size(); ++v) {
    if (arm.map->grid().center(v).z() < 0.0) continue;
    ASSERT_LE(mean_reachability(*arm.map, arm.map->grid().center(v), radius),
              centre.mean_index + 1e-9);
  }
  const WorkspacePoint border = workspace_border(*arm.map, centre, radius, 0.25);
  EXPECT_GT((border.position - centre.position).norm(), arm.map->grid().edge() - 1e-9);
  EXPECT_LT(border.mean_index, centre.mean_index);
  EXPECT_GE(border.mean_index, 0.25 * centre.mean_index);
  EXPECT_NEAR(border.position.z(), centre.position.z(), 1e-12);
  const TriangleMesh mug = make_builtin_object("mug");
  const Eigen::Isometry3d pose = object_pose_at(mug, centre.position, 1.0);
  EXPECT_LT((pose * mug.center() - centre.position).norm(), 1e-12);
  EXPECT_NEAR(pose.linear()(2, 2), 1.0, 1e-12);
  EXPECT_THROW(workspace_border(*arm.map, centre, radius, 1.5), InputError);
}

TEST(Reachability, PlanCliReturnsReachableGraspsWithArmJointsAndRefusesBadScenes) {
  const CoarseArm& arm = coarse_arm();
  const auto dir = test::temp_dir("reach_cli");
  const std::string map_file = (dir / "coarse.h5").string();
  save_capability_file(map_file, arm.spheres, *arm.map);
  const auto hand = HandModel::load_default();
  const auto mesh = make_builtin_object("sphere");
  const WorkspacePoint centre = workspace_centre(*arm.map, hand_reach(*hand));
  const auto pose = pose_to_xyz_quat(object_pose_at(mesh, centre.position));
  std::vector<std::string> pose_args;
  for (double v : pose) pose_args.push_back(std::to_string(v));

  std::vector<std::string> args = {"plan",    "--object",  "sphere", "--count",
                                   "1",       "--threads", "2",      "--arm",
                                   "default", "--capmap",  map_file, "--object-pose"};
  args.insert(args.end(), pose_args.begin(), pose_args.end());
  const test::CommandResult ok = test::run_cli(args);
  ASSERT_EQ(ok.exit_code, 0) << ok.err;
  const nlohmann::json grasp = nlohmann::json::parse(ok.out.substr(0, ok.out.find('\n')));
  EXPECT_EQ(grasp.at("arm_joints").size(), 7u);
  EXPECT_EQ(grasp.at("flange_pose").size(), 7u);

  const test::CommandResult far =
      test::run_cli({"plan", "--object", "sphere", "--capmap", map_file, "--object-pose", "3", "0",
                     "0.5", "0", "0", "0", "1", "--max-attempts", "500"});
  EXPECT_EQ(far.exit_code, 4);
  EXPECT_TRUE(far.out.empty());
  EXPECT_NE(far.err.find("no reachable grasp in 500 attempts"), std::string::npos) << far.err;

  const std::vector<std::pair<std::vector<std::string>, std::string>> bad = {
      {{"--arm", "default"}, "--object-pose"},
      {{"--object-pose", "0.5", "0", "0.5", "0", "0", "0", "0"}, "quaternion is zero"},
      {{"--object-pose", "0.5", "nan", "0.5", "0", "0", "0", "1"}, "NaN"},
      {{"--capmap", (dir / "missing.h5").string(), "--object-pose", "0.5", "0", "0.5", "0", "0",
        "0", "1"},
       "missing.h5"},
  };
  for (const auto& [extra, message] : bad) {
    std::vector<std::string> command = {"plan", "--object", "sphere"};
    command.insert(command.end(), extra.begin(), extra.end());
    const test::CommandResult r = test::run_cli(command);
    EXPECT_EQ(r.exit_code, 1) << extra.front();
    EXPECT_NE(r.err.find(message), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  }
}

TEST(Reachability, BenchTable2AndSweepRunEndToEndOnACoarseMap) {
  const CoarseArm& arm = coarse_arm();
  const auto dir = test::temp_dir("reach_bench");
  const std::string map_file = (dir / "coarse.h5").string();
  save_capability_file(map_file, arm.spheres, *arm.map);
  const std::string cache = (dir / "cache").string();
  const std::string json_file = (dir / "t2.json").string();
  const test::CommandResult t2 =
      test::run_cli({"bench", "table2", "--objects", "sphere", "--grasps", "1", "--map-grasps", "1",
                     "--capmap", map_file, "--cache-dir", cache, "--out", json_file});
  ASSERT_EQ(t2.exit_code, 0) << t2.err;
  EXPECT_NE(t2.err.find("built its grasp map"), std::string::npos) << t2.err;
  EXPECT_FALSE(t2.out.empty());  // the Markdown tables
  std::ifstream in(json_file);
  const nlohmann::json json = nlohmann::json::parse(in);
  ASSERT_EQ(json.at("placements").size(), 1u);
  const auto& row = json["placements"][0];
  EXPECT_EQ(row.at("object"), "sphere");
  // The improved planner's funnel has the reach prefilter, the capability check's counters in
  // the hand configuration and the arm's IK; the original's has the IK too.
  const auto stage_of = [](const nlohmann::json& funnel, const std::string& name) {
    for (const auto& stage : funnel)
      if (stage.at("stage") == name) return stage;
    return nlohmann::json();
  };
  EXPECT_FALSE(stage_of(row.at("improved").at("funnel"), "prefilter_reach").is_null());
  EXPECT_TRUE(stage_of(row.at("improved").at("funnel"), "hand_configuration")
                  .at("counters")
                  .contains("capability_rejected"));
  EXPECT_FALSE(stage_of(row.at("improved").at("funnel"), "arm_ik").is_null());
  EXPECT_FALSE(stage_of(row.at("original").at("funnel"), "arm_ik").is_null());
  EXPECT_EQ(row.at("original").at("grasps"), 1);
  EXPECT_EQ(row.at("improved").at("grasps"), 1);
  EXPECT_GT(row.at("speedup").get<double>(), 0.0);
  EXPECT_DOUBLE_EQ(row.at("paper").at("original_ms").get<double>(), 120.0);
  // One grasp per run: one cluster each, recall 1 or 0 (the second run's one grasp hits or
  // misses the original's one cluster), and the table prints what the JSON holds.
  EXPECT_EQ(row.at("second_original").at("grasps"), 1);
  EXPECT_EQ(row.at("diversity").at("cluster_ratio"), 1.0);
  EXPECT_TRUE(row.at("diversity").contains("family_recall")) << row.dump();
  // The grasp map went to the cache once and is reused: a second run builds nothing.
  const auto cached = std::distance(std::filesystem::directory_iterator(cache),
                                    std::filesystem::directory_iterator());
  EXPECT_EQ(cached, 1);
  const std::string heatmap = (dir / "sweep.csv").string();
  const test::CommandResult sweep =
      test::run_cli({"bench",          "sweep",
                     "--object",       "sphere",
                     "--positions",    "2",
                     "--orientations", "1",
                     "--grasps",       "1",
                     "--map-grasps",   "1",
                     "--capmap",       map_file,
                     "--cache-dir",    cache,
                     "--heatmap",      heatmap,
                     "--max-attempts", "200",  // placements without a grasp are fine here
                     "--out",          (dir / "sweep.json").string()});
  ASSERT_EQ(sweep.exit_code, 0) << sweep.err;
  // Every placement's runs went through the arm's IK, which keeps at most the hands it tests.
  std::ifstream sweep_in(dir / "sweep.json");
  const nlohmann::json sweep_json = nlohmann::json::parse(sweep_in);
  ASSERT_EQ(sweep_json.at("placements").size(), 2u);
  for (const auto& placement : sweep_json["placements"])
    for (const char* run : {"original", "improved"}) {
      const nlohmann::json ik = stage_of(placement.at(run).at("funnel"), "arm_ik");
      ASSERT_FALSE(ik.is_null()) << placement.dump();
      EXPECT_LE(ik.at("out").get<std::uint64_t>(), ik.at("in").get<std::uint64_t>());
    }
  EXPECT_EQ(sweep.err.find("built its grasp map"), std::string::npos) << sweep.err;
  for (const auto& placement : sweep_json["placements"])
    EXPECT_TRUE(placement.at("diversity").contains("family_recall")) << placement.dump();
  std::ifstream csv(heatmap);
  std::string header, line;
  std::getline(csv, header);
  EXPECT_EQ(header.rfind("x,y,z,yaw_deg", 0), 0u);
  int lines = 0;
  while (std::getline(csv, line)) ++lines;
  EXPECT_EQ(lines, 2);

  const test::CommandResult bad = test::run_cli({"bench", "sweep", "--positions", "0"});
  EXPECT_NE(bad.exit_code, 0);
  const test::CommandResult wrong_map = test::run_cli(
      {"bench", "table2", "--capmap", (dir / "none.h5").string(), "--cache-dir", cache});
  EXPECT_EQ(wrong_map.exit_code, 1);
  EXPECT_NE(wrong_map.err.find("none.h5"), std::string::npos) << wrong_map.err;
}

}  // namespace
}  // namespace graspmap
