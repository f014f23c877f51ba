#pragma once

#include <nlohmann/json.hpp>

#include "graspmap/hand/hand_model.hpp"
#include "graspmap/planner/grasp_planner.hpp"

namespace graspmap {

/// One grasp as a JSON object (a line of the grasps.jsonl file): contacts (points, outward
/// normals, faces, finger names), the palm pose [x,y,z,qx,qy,qz,qw] in the object frame, joint
/// angles by name, quality, robust quality, the attempt index and its funnel.
nlohmann::json grasp_to_json(const Grasp& grasp, const HandModel& hand);

/// The funnel as [{"stage", "in", "out", "seconds"}, ...].
nlohmann::json funnel_to_json(const std::vector<StageCount>& funnel);

/// The --stats object: grasps, seconds, time_per_grasp_ms, mean_quality, attempts, exhausted,
/// funnel.
nlohmann::json plan_stats_to_json(const PlanResult& result);

}  // namespace graspmap
