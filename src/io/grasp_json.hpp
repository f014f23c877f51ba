#pragma once

// The JSON forms of planner results, for the command-line tool, the benchmarks' JSON and the
// tests. Internal (src/io, not installed): the public headers stay free of nlohmann/json.

#include <array>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <utility>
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

/// The grasps.jsonl text: one grasp_to_json line per grasp.
std::string grasps_to_jsonl(const std::vector<Grasp>& grasps, const HandModel& hand,
                            const KinematicChain* arm = nullptr);

/// The funnel as [{"stage", "in", "out", "seconds"}, ...], plus "counters": {name: count} for a
/// stage that counts events (e.g. hand_configuration's "capability_rejected").
nlohmann::json funnel_to_json(const std::vector<StageCount>& funnel);

/// {"palm_pose_clusters", "distinct_faces"}.
nlohmann::json diversity_to_json(const GraspDiversity& diversity);

/// The --stats object: grasps, seconds, time_per_grasp_ms, mean_quality, diversity
/// (grasp_diversity), attempts, attempts_run, exhausted, funnel.
nlohmann::json plan_stats_to_json(const PlanResult& result);

/// A grasp as a line of grasps.jsonl holds it (grasp_to_json's layout, read back): what the
/// Python bindings' Grasp is, whether it was planned in the process or read from a file.
struct GraspRecord {
  std::uint64_t attempt = 0;
  std::vector<Eigen::Vector3d> points;
  std::vector<Eigen::Vector3d> normals;
  std::vector<std::int64_t> faces;
  std::vector<std::string> fingers;
  std::array<double, 7> palm_pose{};  ///< x, y, z, qx, qy, qz, qw in the object frame
  std::vector<std::pair<std::string, double>> joints;
  double quality = 0.0;
  double robust_quality = 0.0;
  double max_fingertip_error = 0.0;
  std::optional<std::vector<std::pair<std::string, double>>> arm_joints;
  std::optional<std::array<double, 7>> flange_pose;
  nlohmann::json funnel;  ///< funnel_to_json's array, as written
};

/// One line of grasps.jsonl; InputError naming the key that is missing or of the wrong type.
GraspRecord grasp_record_from_json(const nlohmann::json& line);

/// Every grasp of a grasps.jsonl file (blank lines skipped); FileError naming the file and the
/// line for a missing file, malformed JSON or a line that is not a grasp.
std::vector<GraspRecord> read_grasp_records(const std::filesystem::path& path);

}  // namespace graspmap
