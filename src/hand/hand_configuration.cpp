#include "graspmap/hand/hand_configuration.hpp"

#include <algorithm>

#include "graspmap/core/error.hpp"

namespace graspmap {

Eigen::Vector3d fingertip_contact_point(const FingertipGeometry& tip, const Eigen::Vector3d& center,
                                        const Eigen::Vector3d& normal) {
  return center - tip.radius * normal;
}

void HandConfiguration::model_positions(const HandModel& hand, Eigen::VectorXd& positions) const {
  const KinematicModel& model = hand.model();
  positions.setZero(static_cast<Eigen::Index>(model.joints().size()));
  for (std::size_t f = 0; f < hand.num_fingers() && f < finger_joints.size(); ++f) {
    const auto& variables = hand.fingers()[f].chain.variable_joints();
    for (std::size_t v = 0; v < variables.size(); ++v)
      positions[static_cast<Eigen::Index>(variables[v])] =
          finger_joints[f][static_cast<Eigen::Index>(v)];
  }
  for (std::size_t j = 0; j < model.joints().size(); ++j)
    if (const auto& mimic = model.joints()[j].mimic)
      positions[static_cast<Eigen::Index>(j)] =
          mimic->multiplier * positions[static_cast<Eigen::Index>(mimic->master)] + mimic->offset;
}

HandConfiguration named_posture(const HandModel& hand, const std::string& name) {
  if (name != "zero" && name != "middle" && name != "lower" && name != "upper")
    throw InputError("unknown hand posture '" + name + "' (use zero, middle, lower or upper)");
  HandConfiguration configuration;
  for (const Finger& finger : hand.fingers()) {
    JointVector q(finger.chain.dof());
    for (int v = 0; v < q.size(); ++v) {
      const auto [lo, hi] = sampling_range(finger.chain, v);
      q[v] = name == "zero"    ? std::clamp(0.0, lo, hi)
             : name == "lower" ? lo
             : name == "upper" ? hi
                               : 0.5 * (lo + hi);
    }
    configuration.finger_joints.push_back(q);
  }
  return configuration;
}

std::vector<std::pair<std::string, double>> HandConfiguration::named_joints(
    const HandModel& hand) const {
  Eigen::VectorXd positions;
  model_positions(hand, positions);
  std::vector<std::pair<std::string, double>> named;
  for (std::size_t j = 0; j < hand.model().joints().size(); ++j)
    if (hand.model().joints()[j].movable())
      named.emplace_back(hand.model().joints()[j].name, positions[static_cast<Eigen::Index>(j)]);
  return named;
}

}  // namespace graspmap
