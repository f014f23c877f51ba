#include "ik_math.hpp"

namespace graspmap::detail {

std::optional<JointScrews> revolute_screws(const KinematicChain& chain, std::string* why_not) {
  const KinematicModel& model = chain.model();
  const std::vector<std::size_t> path =
      model.joint_path(model.link_index(chain.base_link()), model.link_index(chain.tip_link()));
  JointScrews screws;
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  for (const std::size_t j : path) {
    const Joint& joint = model.joints()[j];
    t = t * joint.origin;
    if (!joint.movable()) continue;
    const auto refuse = [&](const std::string& reason) -> std::optional<JointScrews> {
      if (why_not != nullptr) *why_not = "joint '" + joint.name + "' is " + reason;
      return std::nullopt;
    };
    if (joint.mimic) return refuse("a mimic joint");
    if (joint.type == JointType::Prismatic) return refuse("prismatic");
    const auto k = static_cast<std::size_t>(screws.count++);
    screws.direction[k] = t.linear() * joint.axis;
    screws.point[k] = t.translation();
  }
  return screws;
}

}  // namespace graspmap::detail
