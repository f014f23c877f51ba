#include "grasp_json.hpp"

#include "graspmap/core/pose.hpp"

namespace graspmap {

namespace {
nlohmann::json vec(const Eigen::Vector3d& v) {
  return {v.x(), v.y(), v.z()};
}
}  // namespace

nlohmann::json funnel_to_json(const std::vector<StageCount>& funnel) {
  nlohmann::json stages = nlohmann::json::array();
  for (const StageCount& s : funnel) {
    nlohmann::json stage = {
        {"stage", s.stage}, {"in", s.in}, {"out", s.out}, {"seconds", s.seconds}};
    if (!s.counters.empty()) {
      nlohmann::json counters = nlohmann::json::object();
      for (const StageCounter& counter : s.counters) counters[counter.name] = counter.count;
      stage["counters"] = counters;
    }
    stages.push_back(stage);
  }
  return stages;
}

nlohmann::json grasp_to_json(const Grasp& grasp, const HandModel& hand, const KinematicChain* arm) {
  nlohmann::json points = nlohmann::json::array(), normals = nlohmann::json::array(),
                 faces = nlohmann::json::array(), fingers = nlohmann::json::array();
  for (std::size_t i = 0; i < grasp.contacts.size(); ++i) {
    points.push_back(vec(grasp.contacts[i].point));
    normals.push_back(vec(grasp.contacts[i].normal));
    faces.push_back(grasp.contacts[i].face);
    fingers.push_back(i < hand.num_fingers() ? hand.fingers()[i].name : std::string("?"));
  }
  nlohmann::json joints = nlohmann::json::object();
  for (const auto& [name, value] : grasp.hand.named_joints(hand)) joints[name] = value;
  const auto pose = pose_to_xyz_quat(grasp.hand.palm_in_object);
  nlohmann::json out = {{"attempt", grasp.attempt},
                        {"points", points},
                        {"normals", normals},
                        {"faces", faces},
                        {"fingers", fingers},
                        {"palm_pose", pose},
                        {"joints", joints},
                        {"quality", grasp.quality},
                        {"robust_quality", grasp.robust_quality},
                        {"max_fingertip_error", grasp.hand.max_position_error},
                        {"funnel", funnel_to_json(grasp.funnel)}};
  if (arm && grasp.arm_joints) {
    nlohmann::json arm_joints = nlohmann::json::object();
    const auto names = arm->variable_names();
    for (int i = 0; i < arm->dof(); ++i)
      arm_joints[names[static_cast<std::size_t>(i)]] = (*grasp.arm_joints)[i];
    out["arm_joints"] = arm_joints;
    out["flange_pose"] = pose_to_xyz_quat(arm->forward(*grasp.arm_joints));
  }
  return out;
}

nlohmann::json diversity_to_json(const GraspDiversity& diversity) {
  return {{"palm_pose_clusters", diversity.palm_pose_clusters},
          {"distinct_faces", diversity.distinct_faces}};
}

nlohmann::json plan_stats_to_json(const PlanResult& result) {
  return {{"grasps", result.grasps.size()},
          {"seconds", result.seconds},
          {"time_per_grasp_ms", result.grasps.empty() ? nlohmann::json(nullptr)
                                                      : nlohmann::json(result.time_per_grasp_ms())},
          {"mean_quality", result.mean_quality()},
          {"diversity", diversity_to_json(grasp_diversity(result.grasps))},
          {"attempts", result.attempts},
          {"attempts_run", result.attempts_run},
          {"exhausted", result.exhausted},
          {"funnel", funnel_to_json(result.funnel)}};
}

}  // namespace graspmap
