#pragma once

// The JSON forms of planner results, for the command-line tool, the benchmarks' JSON and the
// tests. Internal (src/io, not installed): the public headers stay free of nlohmann/json.

#include <vector>

#include <nlohmann/json.hpp>

#include "graspmap/hand/hand_model.hpp"
#include "graspmap/kinematics/kinematic_chain.hpp"
#include "graspmap/planner/grasp_diversity.hpp"
#include "graspmap/planner/grasp_planner.hpp"

namespace graspmap {

/// One grasp as a JSON object (a line of the grasps.jsonl file): contacts (points, outward
/// normals, faces, finger names), the palm pose [x,y,z,qx,qy,qz,qw] in the object frame, joint
/// angles by name, quality, robust quality, the attempt index and its funnel. With `arm` and a
/// grasp planned for it: also "arm_joints" (by joint name, radians) and "flange_pose" (the arm's
/// forward kinematics of those joints, [x,y,z,qx,qy,qz,qw] in the arm's base frame).
nlohmann::json grasp_to_json(const Grasp& grasp, const HandModel& hand,
                             const KinematicChain* arm = nullptr);

/// The funnel as [{"stage", "in", "out", "seconds"}, ...], plus "counters": {name: count} for a
/// stage that counts events (e.g. hand_configuration's "capability_rejected").
nlohmann::json funnel_to_json(const std::vector<StageCount>& funnel);

/// {"palm_pose_clusters", "distinct_faces"}.
nlohmann::json diversity_to_json(const GraspDiversity& diversity);

/// The --stats object: grasps, seconds, time_per_grasp_ms, mean_quality, diversity
/// (grasp_diversity), attempts, attempts_run, exhausted, funnel.
nlohmann::json plan_stats_to_json(const PlanResult& result);

}  // namespace graspmap
