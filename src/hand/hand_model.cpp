#include "graspmap/hand/hand_model.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <numbers>
#include <sstream>

#include <nlohmann/json.hpp>

#include "graspmap/core/atomic_file.hpp"
#include "graspmap/core/data_dir.hpp"
#include "graspmap/core/error.hpp"
#include "graspmap/core/fnv1a.hpp"
#include "graspmap/core/text.hpp"

namespace graspmap {

namespace fs = std::filesystem;
using nlohmann::json;

/// Reads and checks one descriptor; a friend of HandModel so it can fill the private fields.
class HandModelLoader {
 public:
  explicit HandModelLoader(fs::path descriptor) : path_(std::move(descriptor)) {}

  std::shared_ptr<const HandModel> load() {
    const json root = parse();
    auto hand = std::shared_ptr<HandModel>(new HandModel());
    hand->descriptor_path_ = path_;
    if (!root.is_object()) fail("the descriptor must be a JSON object");
    hand->name_ = root.contains("name") ? string_field(root, "name") : path_.stem().string();

    const fs::path urdf = path_.parent_path() / string_field(root, "urdf");
    if (!fs::exists(urdf)) fail("URDF file " + urdf.string() + " does not exist");
    hand->model_ = std::make_shared<const KinematicModel>(KinematicModel::load(urdf));
    const KinematicModel& model = *hand->model_;

    hand->palm_link_ = link(model, string_field(root, "palm_link"), "palm_link");
    hand->mount_in_palm_ = root.contains("mount_in_palm")
                               ? pose_field(root["mount_in_palm"], "mount_in_palm")
                               : Eigen::Isometry3d::Identity();
    if (root.contains("collision_geometry")) {
      const std::string source = string_field(root, "collision_geometry");
      if (source == "collision")
        hand->geometry_source_ = HandGeometrySource::Collision;
      else if (source == "visual")
        hand->geometry_source_ = HandGeometrySource::Visual;
      else
        fail("collision_geometry must be \"collision\" or \"visual\", not \"" + source + "\"");
    }

    if (!root.contains("fingers") || !root["fingers"].is_array() || root["fingers"].empty())
      fail("the descriptor names no fingertips (\"fingers\" must be a non-empty array)");
    const std::string palm_name = model.links()[hand->palm_link_].name;
    for (const json& entry : root["fingers"])
      hand->fingers_.push_back(finger(model, hand, entry, palm_name));
    // A precision grasp of point contacts needs two fingers at least; without this the planner
    // refused the hand later, in a message that did not name the descriptor.
    if (hand->fingers_.size() < 2)
      fail("a hand needs at least two fingers, the descriptor names one");
    check_unique_fingers(hand->fingers_);
    if (root.contains("coupled_joints")) check_couplings(model, root["coupled_joints"]);

    for (const Finger& f : hand->fingers_) hand->total_finger_dof_ += f.chain.dof();
    compute_reach(*hand);
    hand->fingerprint_ = fingerprint(*hand);
    return hand;
  }

 private:
  [[noreturn]] void fail(const std::string& problem) const {
    throw FileError(path_.string(), problem);
  }

  json parse() const {
    if (!fs::exists(path_)) fail("hand descriptor does not exist");
    // read_file refuses a directory (which an ifstream opens and reads as empty: the message was
    // "malformed JSON ... unexpected end of input").
    const std::string text = read_file(path_);
    try {
      return json::parse(text);
    } catch (const json::exception& e) {
      fail("malformed JSON: " + printable(e.what()));  // nlohmann quotes the offending bytes
    }
  }

  std::string string_field(const json& object, const char* key) const {
    if (!object.contains(key)) fail(std::string("missing field \"") + key + "\"");
    if (!object[key].is_string()) fail(std::string("field \"") + key + "\" must be a string");
    return object[key].get<std::string>();
  }

  double number(const json& value, const std::string& what) const {
    if (!value.is_number()) fail(what + " must be a number");
    const double x = value.get<double>();
    if (!std::isfinite(x)) fail(what + " must be finite");
    return x;
  }

  template <int N>
  Eigen::Matrix<double, N, 1> vector_field(const json& object, const char* key,
                                           const std::string& where) const {
    const std::string what = where + "." + key;
    if (!object.contains(key)) fail("missing field \"" + what + "\"");
    const json& value = object[key];
    if (!value.is_array() || value.size() != N)
      fail("\"" + what + "\" must be an array of " + std::to_string(N) + " numbers");
    Eigen::Matrix<double, N, 1> v;
    for (int i = 0; i < N; ++i) v[i] = number(value[static_cast<std::size_t>(i)], what);
    return v;
  }

  Eigen::Isometry3d pose_field(const json& object, const std::string& where) const {
    if (!object.is_object())
      fail("\"" + where + "\" must be an object with position and orientation");
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.translation() = vector_field<3>(object, "position", where);
    if (pose.translation().norm() > 10.0)
      fail("\"" + where + ".position\" must be within 10 m of the palm (units are metres)");
    const Eigen::Vector4d q = vector_field<4>(object, "orientation", where);  // [qx,qy,qz,qw]
    if (std::abs(q.norm() - 1.0) > 1e-3)
      fail("\"" + where + ".orientation\" must be a unit quaternion [qx,qy,qz,qw]");
    pose.linear() = Eigen::Quaterniond(q[3], q[0], q[1], q[2]).normalized().toRotationMatrix();
    return pose;
  }

  std::size_t link(const KinematicModel& model, const std::string& name,
                   const std::string& field) const {
    if (const auto index = model.find_link(name)) return *index;
    std::string known;
    for (const Link& l : model.links()) known += (known.empty() ? "" : ", ") + l.name;
    fail(field + " names unknown link \"" + name + "\" (the URDF has: " + known + ")");
  }

  Finger finger(const KinematicModel& model, const std::shared_ptr<HandModel>& hand,
                const json& entry, const std::string& palm_name) const {
    if (!entry.is_object()) fail("each entry of \"fingers\" must be an object");
    const std::string name = string_field(entry, "name");
    const std::string where = "fingers[" + name + "]";
    const std::string tip_name = string_field(entry, "tip_link");
    const std::size_t tip_link = link(model, tip_name, where + ".tip_link");
    if (tip_link == hand->palm_link_) fail(where + ".tip_link is the palm link");
    std::optional<KinematicChain> chain;
    try {
      chain.emplace(hand->model_, palm_name, tip_name);
    } catch (const InputError& e) {
      fail(where + ": " + e.what());
    }
    if (chain->dof() == 0) fail(where + ": no movable joint between the palm and " + tip_name);

    Finger f{name, std::move(*chain), {}, false};
    if (entry.contains("thumb")) {
      if (!entry["thumb"].is_boolean()) fail(where + ".thumb must be true or false");
      f.thumb = entry["thumb"].get<bool>();
    }
    if (!entry.contains("tip") || !entry["tip"].is_object())
      fail("missing object \"" + where + ".tip\"");
    const json& tip = entry["tip"];
    f.tip.center = vector_field<3>(tip, "center", where + ".tip");
    // The centre is in the tip link's frame: a metre off is a unit or frame mistake (a finite
    // 1e300 made every pair of contacts out of reach, silently: no grasp, exit 4).
    if (f.tip.center.norm() > 1.0)
      fail(where + ".tip.center must be within 1 m of the tip link's origin (units are metres)");
    if (!tip.contains("radius")) fail("missing field \"" + where + ".tip.radius\"");
    f.tip.radius = number(tip["radius"], where + ".tip.radius");
    if (!(f.tip.radius > 0.0) || f.tip.radius > 0.1)
      fail(where + ".tip.radius must be in (0, 0.1] m, got " + std::to_string(f.tip.radius));
    const Eigen::Vector3d pointing = vector_field<3>(tip, "pointing", where + ".tip");
    if (pointing.norm() < 1e-9) fail(where + ".tip.pointing must not be zero");
    f.tip.pointing = pointing.normalized();
    return f;
  }

  void check_unique_fingers(const std::vector<Finger>& fingers) const {
    for (std::size_t i = 0; i < fingers.size(); ++i)
      for (std::size_t j = 0; j < i; ++j) {
        if (fingers[i].name == fingers[j].name)
          fail("two fingers are named \"" + fingers[i].name + "\"");
        if (fingers[i].chain.tip_link() == fingers[j].chain.tip_link())
          fail("fingers \"" + fingers[j].name + "\" and \"" + fingers[i].name +
               "\" share the tip link " + fingers[i].chain.tip_link());
      }
  }

  /// Coupled joints are realised by URDF <mimic>; the descriptor states them so a URDF that lost
  /// its coupling (or couples differently) is caught at load time instead of planning wrongly.
  void check_couplings(const KinematicModel& model, const json& couplings) const {
    if (!couplings.is_array()) fail("\"coupled_joints\" must be an array");
    for (const json& c : couplings) {
      if (!c.is_object()) fail("each entry of \"coupled_joints\" must be an object");
      const std::string joint = string_field(c, "joint");
      const std::string master = string_field(c, "master");
      const auto j = model.find_joint(joint);
      if (!j) fail("coupled_joints names unknown joint \"" + joint + "\"");
      const auto m = model.find_joint(master);
      if (!m) fail("coupled_joints names unknown joint \"" + master + "\"");
      const double multiplier =
          c.contains("multiplier") ? number(c["multiplier"], "multiplier") : 1.0;
      const double offset = c.contains("offset") ? number(c["offset"], "offset") : 0.0;
      const auto& mimic = model.joints()[*j].mimic;
      if (!mimic || mimic->master != *m || std::abs(mimic->multiplier - multiplier) > 1e-9 ||
          std::abs(mimic->offset - offset) > 1e-9)
        fail("coupled joint \"" + joint + "\" = " + std::to_string(multiplier) + " * \"" + master +
             "\" + " + std::to_string(offset) +
             " is not a matching <mimic> in the URDF (add it there)");
    }
  }

  /// Ball around the first movable joint's origin holding every contact point (see the header).
  static void compute_reach(HandModel& hand) {
    const KinematicModel& model = *hand.model_;
    for (const Finger& f : hand.fingers_) {
      const auto path = model.joint_path(hand.palm_link_, model.link_index(f.chain.tip_link()));
      Eigen::Isometry3d before = Eigen::Isometry3d::Identity();
      Eigen::Vector3d center = Eigen::Vector3d::Zero();
      double radius = 0.0;
      bool moving = false;
      for (const std::size_t index : path) {
        const Joint& joint = model.joints()[index];
        const double travel = joint.type == JointType::Prismatic
                                  ? std::max(std::abs(joint.lower), std::abs(joint.upper))
                                  : 0.0;
        if (!moving) {
          before = before * joint.origin;
          if (joint.movable()) {
            moving = true;
            center = before.translation();
            radius += travel;
          }
        } else {
          radius += joint.origin.translation().norm() + travel;
        }
      }
      radius += f.tip.center.norm() + f.tip.radius;
      hand.reach_center_.push_back(center);
      hand.reach_radius_.push_back(radius);
    }
  }

  static std::uint64_t fingerprint(const HandModel& hand) {
    Fnv1a h;
    h.add(hand.mount_in_palm_);
    h.add(static_cast<std::uint64_t>(hand.geometry_source_));
    for (const Finger& f : hand.fingers_) {
      h.add(f.name);
      h.add(f.chain.fingerprint());
      h.add(f.tip.center);
      h.add(f.tip.radius);
      h.add(f.tip.pointing);
      h.add(static_cast<std::uint64_t>(f.thumb));
    }
    for (const Link& link : hand.model_->links()) {
      h.add(link.name);
      for (const LinkShape& s :
           hand.geometry_source_ == HandGeometrySource::Visual ? link.visual : link.collision) {
        h.add(static_cast<std::uint64_t>(s.kind));
        h.add(s.origin);
        h.add(s.box_size);
        h.add(s.radius);
        h.add(s.length);
        h.add(s.mesh_scale);
        h.add(s.mesh_file.filename().string());
      }
    }
    return h.value();
  }

  fs::path path_;
};

std::shared_ptr<const HandModel> HandModel::load(const fs::path& descriptor_json) {
  return HandModelLoader(descriptor_json).load();
}

fs::path HandModel::shipped_hands_dir() {
  if (const char* env = std::getenv("GRASPMAP_HANDS_DIR"); env != nullptr && *env != '\0')
    return fs::path(env);
  return data_dir() / "hands";
}

std::shared_ptr<const HandModel> HandModel::load_default() {
  return load(shipped_hands_dir() / "default" / "hand.json");
}

std::shared_ptr<const HandModel> HandModel::load_named(const std::string& name_or_path) {
  if (name_or_path == "default") return load_default();
  if (name_or_path == "allegro") return load(shipped_hands_dir() / "allegro.json");
  if (!fs::exists(name_or_path) && name_or_path.find('/') == std::string::npos &&
      name_or_path.find(".json") == std::string::npos)
    throw InputError("unknown hand \"" + name_or_path +
                     "\": use default, allegro or the path of a hand descriptor (.json)");
  return load(name_or_path);
}

double HandModel::max_pair_distance(std::size_t i, std::size_t j) const {
  return (reach_center_.at(i) - reach_center_.at(j)).norm() + reach_radius_.at(i) +
         reach_radius_.at(j);
}

double HandModel::max_contact_span() const {
  double span = 0.0;
  for (std::size_t i = 0; i < fingers_.size(); ++i)
    for (std::size_t j = i + 1; j < fingers_.size(); ++j)
      span = std::max(span, max_pair_distance(i, j));
  return span;
}

double HandModel::min_pair_distance(std::size_t i, std::size_t j) const {
  const double gap = (reach_center_.at(i) - reach_center_.at(j)).norm() - reach_radius_.at(i) -
                     reach_radius_.at(j);
  return std::max(0.0, gap);
}

std::size_t HandModel::finger_index(const std::string& name) const {
  for (std::size_t i = 0; i < fingers_.size(); ++i)
    if (fingers_[i].name == name) return i;
  throw InputError("hand " + name_ + " has no finger \"" + name + "\"");
}

std::pair<double, double> sampling_range(const KinematicChain& chain, int v) {
  const double lo = chain.lower()[v], hi = chain.upper()[v];
  return {std::isfinite(lo) ? lo : -std::numbers::pi, std::isfinite(hi) ? hi : std::numbers::pi};
}

std::string object_size_mismatch(const HandModel& hand, const TriangleMesh& mesh) {
  const double span = hand.max_contact_span();
  double smallest_tip = std::numeric_limits<double>::infinity();
  for (const Finger& finger : hand.fingers())
    smallest_tip = std::min(smallest_tip, finger.tip.radius);
  const Eigen::Vector3d extents = principal_extents(mesh);
  // Both overestimate the smallest width; the smaller is the closer (a cube's principal axes are
  // arbitrary, and its box is not).
  const double thinnest = std::min(extents[2], mesh.bounds().sizes().minCoeff());
  std::ostringstream hint;
  hint.precision(3);
  if (thinnest > span)
    hint << "the object is " << thinnest << " m across at its thinnest, the hand's contacts span "
         << "at most " << span << " m: is the mesh in other units (--units, --scale)?";
  else if (extents[0] < smallest_tip)
    hint << "the object is " << extents[0] << " m long, smaller than a fingertip (radius "
         << smallest_tip << " m): is the mesh in other units (--units, --scale)?";
  return hint.str();
}

}  // namespace graspmap
