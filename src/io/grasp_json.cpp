#include "grasp_json.hpp"

#include <sstream>

#include "graspmap/core/atomic_file.hpp"
#include "graspmap/core/error.hpp"
#include "graspmap/core/pose.hpp"
#include "graspmap/core/text.hpp"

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

std::string grasps_to_jsonl(const std::vector<Grasp>& grasps, const HandModel& hand,
                            const KinematicChain* arm) {
  std::string lines;
  for (const Grasp& grasp : grasps) lines += grasp_to_json(grasp, hand, arm).dump() + '\n';
  return lines;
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

namespace {

const nlohmann::json& member(const nlohmann::json& line, const char* key) {
  if (!line.contains(key)) throw InputError(std::string("no \"") + key + "\"");
  return line[key];
}

double number(const nlohmann::json& value, const std::string& what) {
  if (!value.is_number()) throw InputError(what + " is not a number");
  return value.get<double>();
}

std::vector<Eigen::Vector3d> vectors(const nlohmann::json& line, const char* key) {
  const nlohmann::json& value = member(line, key);
  if (!value.is_array()) throw InputError(std::string("\"") + key + "\" is not an array");
  std::vector<Eigen::Vector3d> out;
  for (const nlohmann::json& v : value) {
    if (!v.is_array() || v.size() != 3)
      throw InputError(std::string("\"") + key + "\" holds an entry that is not [x, y, z]");
    out.emplace_back(number(v[0], key), number(v[1], key), number(v[2], key));
  }
  return out;
}

std::array<double, 7> pose7(const nlohmann::json& value, const char* key) {
  if (!value.is_array() || value.size() != 7)
    throw InputError(std::string("\"") + key + "\" is not [x, y, z, qx, qy, qz, qw]");
  std::array<double, 7> pose{};
  for (std::size_t i = 0; i < 7; ++i) pose[i] = number(value[i], key);
  return pose;
}

std::vector<std::pair<std::string, double>> named_values(const nlohmann::json& value,
                                                         const char* key) {
  if (!value.is_object()) throw InputError(std::string("\"") + key + "\" is not an object");
  std::vector<std::pair<std::string, double>> out;
  for (const auto& [name, v] : value.items()) out.emplace_back(name, number(v, key));
  return out;
}

}  // namespace

GraspRecord grasp_record_from_json(const nlohmann::json& line) {
  if (!line.is_object()) throw InputError("not a JSON object");
  GraspRecord record;
  const nlohmann::json& attempt = member(line, "attempt");
  if (!attempt.is_number_unsigned()) throw InputError("\"attempt\" is not a count");
  record.attempt = attempt.get<std::uint64_t>();
  record.points = vectors(line, "points");
  record.normals = vectors(line, "normals");
  const nlohmann::json& faces = member(line, "faces");
  const nlohmann::json& fingers = member(line, "fingers");
  if (!faces.is_array() || !fingers.is_array() || faces.size() != record.points.size() ||
      fingers.size() != record.points.size() || record.normals.size() != record.points.size())
    throw InputError("\"points\", \"normals\", \"faces\" and \"fingers\" differ in length");
  for (const nlohmann::json& f : faces) {
    if (!f.is_number_unsigned()) throw InputError("\"faces\" holds an entry that is not an index");
    record.faces.push_back(f.get<std::int64_t>());
  }
  for (const nlohmann::json& f : fingers) {
    if (!f.is_string()) throw InputError("\"fingers\" holds an entry that is not a name");
    record.fingers.push_back(f.get<std::string>());
  }
  record.palm_pose = pose7(member(line, "palm_pose"), "palm_pose");
  record.joints = named_values(member(line, "joints"), "joints");
  record.quality = number(member(line, "quality"), "\"quality\"");
  record.robust_quality = number(member(line, "robust_quality"), "\"robust_quality\"");
  if (line.contains("max_fingertip_error"))
    record.max_fingertip_error = number(line["max_fingertip_error"], "\"max_fingertip_error\"");
  if (line.contains("funnel")) record.funnel = line["funnel"];
  if (line.contains("arm_joints"))
    record.arm_joints = named_values(line["arm_joints"], "arm_joints");
  if (line.contains("flange_pose")) record.flange_pose = pose7(line["flange_pose"], "flange_pose");
  return record;
}

std::vector<GraspRecord> read_grasp_records(const std::filesystem::path& path) {
  std::istringstream text(read_file(path));
  std::vector<GraspRecord> records;
  std::string line;
  for (std::size_t number = 1; std::getline(text, line); ++number) {
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    const std::string where = "line " + std::to_string(number) + ": ";
    try {
      records.push_back(grasp_record_from_json(nlohmann::json::parse(line)));
    } catch (const nlohmann::json::exception& e) {  // it quotes the bytes
      throw FileError(path.string(), where + "malformed JSON: " + printable(e.what()));
    } catch (const InputError& e) {
      throw FileError(path.string(), where + e.what());
    }
  }
  return records;
}

}  // namespace graspmap
