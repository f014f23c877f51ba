#include "graspmap/kinematics/kinematic_model.hpp"

#include "graspmap/core/error.hpp"

namespace graspmap {

Eigen::Isometry3d joint_motion(JointType type, const Eigen::Vector3d& axis, double q) {
  Eigen::Isometry3d motion = Eigen::Isometry3d::Identity();
  if (type == JointType::Revolute || type == JointType::Continuous) {
    motion.linear() = Eigen::AngleAxisd(q, axis).toRotationMatrix();
  } else if (type == JointType::Prismatic) {
    motion.translation() = q * axis;
  }
  return motion;
}

std::optional<std::size_t> KinematicModel::find_link(std::string_view name) const {
  for (std::size_t i = 0; i < links_.size(); ++i) {
    if (links_[i].name == name) return i;
  }
  return std::nullopt;
}

std::optional<std::size_t> KinematicModel::find_joint(std::string_view name) const {
  for (std::size_t i = 0; i < joints_.size(); ++i) {
    if (joints_[i].name == name) return i;
  }
  return std::nullopt;
}

std::size_t KinematicModel::link_index(std::string_view name) const {
  if (const auto index = find_link(name)) return *index;
  std::string known;
  for (const auto& link : links_) known += (known.empty() ? "" : ", ") + link.name;
  throw InputError(source_ + ": unknown link '" + std::string(name) + "' (links: " + known + ")");
}

std::size_t KinematicModel::joint_index(std::string_view name) const {
  if (const auto index = find_joint(name)) return *index;
  std::string known;
  for (const auto& joint : joints_) known += (known.empty() ? "" : ", ") + joint.name;
  throw InputError(source_ + ": unknown joint '" + std::string(name) + "' (joints: " + known + ")");
}

std::vector<std::size_t> KinematicModel::joint_path(std::size_t base_link,
                                                    std::size_t tip_link) const {
  std::vector<std::size_t> path;
  std::size_t link = tip_link;
  while (link != base_link) {
    const auto& parent = links_.at(link).parent_joint;
    if (!parent) {
      throw InputError(source_ + ": link '" + links_.at(tip_link).name + "' is not below link '" +
                       links_.at(base_link).name + "'");
    }
    path.push_back(*parent);
    link = joints_[*parent].parent_link;
  }
  return {path.rbegin(), path.rend()};
}

void KinematicModel::link_frames(const Eigen::VectorXd& positions,
                                 std::vector<Eigen::Isometry3d>& link_in_root) const {
  if (positions.size() != static_cast<Eigen::Index>(joints_.size())) {
    throw InputError("link_frames: " + std::to_string(positions.size()) + " positions for " +
                     std::to_string(joints_.size()) + " joints");
  }
  link_in_root.resize(links_.size());
  link_in_root[root_link_] = Eigen::Isometry3d::Identity();
  for (const std::size_t j : topological_joints_) {
    const Joint& joint = joints_[j];
    double q = positions[static_cast<Eigen::Index>(j)];
    if (joint.mimic) {
      q = joint.mimic->multiplier * positions[static_cast<Eigen::Index>(joint.mimic->master)] +
          joint.mimic->offset;
    }
    link_in_root[joint.child_link] =
        link_in_root[joint.parent_link] * joint.origin * joint_motion(joint.type, joint.axis, q);
  }
}

}  // namespace graspmap
