#include "graspmap/kinematics/kinematic_chain.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>

#include "graspmap/core/error.hpp"
#include "graspmap/core/fnv1a.hpp"

namespace graspmap {
namespace {

/// The chain's fingerprint hashes -0 and +0 alike.
void add_signless(Fnv1a& hash, double value) {
  hash.add(value == 0.0 ? 0.0 : value);
}

void add_signless(Fnv1a& hash, const Eigen::Isometry3d& t) {
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 4; ++c) add_signless(hash, t.matrix()(r, c));
}

/// Joint vectors of the wrong size would read unset entries of the inline storage.
void check_size(const JointVector& q, int dof) {
  if (q.size() != dof) {
    throw InputError("joint vector of size " + std::to_string(q.size()) + " for a chain of " +
                     std::to_string(dof) + " joints");
  }
}

bool is_rotation(JointType type) {
  return type == JointType::Revolute || type == JointType::Continuous;
}

}  // namespace

KinematicChain::KinematicChain(std::shared_ptr<const KinematicModel> model,
                               std::string_view base_link, std::string_view tip_link)
    : model_(std::move(model)), base_name_(base_link), tip_name_(tip_link) {
  if (!model_) throw InputError("KinematicChain: no model");
  const std::size_t base = model_->link_index(base_link);
  const std::size_t tip = model_->link_index(tip_link);
  const std::vector<std::size_t> path = model_->joint_path(base, tip);
  const auto& joints = model_->joints();

  // Variables: movable, non-mimic joints in path order.
  for (const std::size_t j : path) {
    if (joints[j].movable() && !joints[j].mimic) variable_joints_.push_back(j);
  }
  if (variable_joints_.size() > static_cast<std::size_t>(kMaxChainDof)) {
    throw InputError(model_->source() + ": chain " + base_name_ + " -> " + tip_name_ + " has " +
                     std::to_string(variable_joints_.size()) + " joints, more than the " +
                     std::to_string(kMaxChainDof) + " supported");
  }
  auto variable_of = [&](std::size_t joint) -> int {
    const auto it = std::find(variable_joints_.begin(), variable_joints_.end(), joint);
    return it == variable_joints_.end() ? -1 : static_cast<int>(it - variable_joints_.begin());
  };

  path_link_names_.push_back(model_->links()[base].name);
  Eigen::Isometry3d pending = Eigen::Isometry3d::Identity();
  double prismatic_travel = 0.0;
  for (const std::size_t j : path) {
    const Joint& joint = joints[j];
    path_link_names_.push_back(model_->links()[joint.child_link].name);
    PathJoint entry{j, -1, 1.0, 0.0};
    if (joint.movable()) {
      if (joint.mimic) {
        entry.variable = variable_of(joint.mimic->master);
        if (entry.variable < 0) {
          throw InputError(model_->source() + ": joint '" + joint.name + "' mimics '" +
                           joints[joint.mimic->master].name + "', which is not on the chain " +
                           base_name_ + " -> " + tip_name_);
        }
        entry.multiplier = joint.mimic->multiplier;
        entry.offset = joint.mimic->offset;
      } else {
        entry.variable = variable_of(j);
      }
    }
    path_joints_.push_back(entry);
    pending = pending * joint.origin;
    if (!joint.movable()) continue;
    if (segments_.size() >= static_cast<std::size_t>(kMaxSegments)) {
      throw InputError(model_->source() + ": chain " + base_name_ + " -> " + tip_name_ +
                       " has too many movable joints");
    }
    Segment segment;
    segment.before = pending;
    segment.axis = joint.axis;
    segment.type = joint.type;
    segment.variable = entry.variable;
    segment.multiplier = entry.multiplier;
    segment.offset = entry.offset;
    for (int k = 0; k < 3; ++k) {
      if (std::abs(std::abs(joint.axis[k]) - 1.0) < 1e-15) {
        segment.principal_axis = k;
        segment.principal_sign = joint.axis[k] > 0 ? 1.0 : -1.0;
      }
    }
    segment.before_is_translation = pending.linear().isIdentity(0.0);
    segments_.push_back(segment);
    reach_bound_ += pending.translation().norm();
    if (joint.type == JointType::Prismatic && !joint.mimic) {
      prismatic_travel += std::max(std::abs(joint.lower), std::abs(joint.upper));
    } else if (joint.type == JointType::Prismatic) {
      prismatic_travel +=
          std::abs(joint.mimic->offset) +
          std::abs(joint.mimic->multiplier) * std::max(std::abs(joints[joint.mimic->master].lower),
                                                       std::abs(joints[joint.mimic->master].upper));
    }
    pending = Eigen::Isometry3d::Identity();
  }
  after_ = pending;
  reach_bound_ += after_.translation().norm() + prismatic_travel;

  lower_.resize(dof());
  upper_.resize(dof());
  for (int i = 0; i < dof(); ++i) {
    lower_[i] = joints[variable_joints_[static_cast<std::size_t>(i)]].lower;
    upper_[i] = joints[variable_joints_[static_cast<std::size_t>(i)]].upper;
  }

  Fnv1a hash;
  for (const Segment& s : segments_) {
    add_signless(hash, s.before);
    for (int k = 0; k < 3; ++k) add_signless(hash, s.axis[k]);
    add_signless(hash, static_cast<double>(s.type));
    add_signless(hash, static_cast<double>(s.variable));
    add_signless(hash, s.multiplier);
    add_signless(hash, s.offset);
  }
  add_signless(hash, after_);
  for (int i = 0; i < dof(); ++i) {
    add_signless(hash, lower_[i]);
    add_signless(hash, upper_[i]);
  }
  fingerprint_ = hash.value();
}

std::vector<std::string> KinematicChain::variable_names() const {
  std::vector<std::string> names;
  for (const std::size_t j : variable_joints_) names.push_back(model_->joints()[j].name);
  return names;
}

JointType KinematicChain::variable_type(int i) const {
  return model_->joints()[variable_joints_.at(static_cast<std::size_t>(i))].type;
}

bool KinematicChain::within_limits(const JointVector& q, double tolerance) const {
  if (q.size() != dof()) return false;
  for (int i = 0; i < dof(); ++i) {
    if (!(q[i] >= lower_[i] - tolerance && q[i] <= upper_[i] + tolerance)) return false;
  }
  return true;
}

JointVector KinematicChain::clamp_to_limits(const JointVector& q) const {
  JointVector out = q;
  for (int i = 0; i < dof(); ++i) out[i] = std::clamp(q[i], lower_[i], upper_[i]);
  return out;
}

void KinematicChain::apply_before(Eigen::Isometry3d& t, const Segment& s) {
  t.translation() += t.linear() * s.before.translation();
  if (!s.before_is_translation) t.linear() = t.linear() * s.before.linear();
}

void KinematicChain::apply_motion(Eigen::Isometry3d& t, const Segment& s, double value) {
  if (s.type == JointType::Prismatic) {
    t.translation() += value * (t.linear() * s.axis);
    return;
  }
  if (s.principal_axis < 0) {
    t.linear() = t.linear() * Eigen::AngleAxisd(value, s.axis).toRotationMatrix();
    return;
  }
  // Right-multiplying by a rotation about axis k mixes the two other columns.
  const double c = std::cos(value), sn = s.principal_sign * std::sin(value);
  const int i = (s.principal_axis + 1) % 3, j = (s.principal_axis + 2) % 3;
  const Eigen::Vector3d ci = t.linear().col(i), cj = t.linear().col(j);
  t.linear().col(i) = c * ci + sn * cj;
  t.linear().col(j) = c * cj - sn * ci;
}

Eigen::Isometry3d KinematicChain::forward(const JointVector& q) const {
  check_size(q, dof());
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  for (const Segment& s : segments_) {
    const double value = s.multiplier * q[s.variable] + s.offset;
    apply_before(t, s);
    apply_motion(t, s, value);
  }
  return t * after_;
}

void KinematicChain::forward_links(const JointVector& q,
                                   std::vector<Eigen::Isometry3d>& frames) const {
  check_size(q, dof());
  frames.resize(path_joints_.size() + 1);
  frames[0] = Eigen::Isometry3d::Identity();
  const auto& joints = model_->joints();
  for (std::size_t i = 0; i < path_joints_.size(); ++i) {
    const PathJoint& entry = path_joints_[i];
    const Joint& joint = joints[entry.joint];
    const double value =
        entry.variable < 0 ? 0.0 : entry.multiplier * q[entry.variable] + entry.offset;
    frames[i + 1] = frames[i] * joint.origin * joint_motion(joint.type, joint.axis, value);
  }
}

void KinematicChain::point_jacobian(const std::vector<Eigen::Isometry3d>& frames, std::size_t link,
                                    const Eigen::Vector3d& point, PointJacobian& jac) const {
  if (frames.size() != path_joints_.size() + 1)
    throw InputError("point_jacobian: frames must come from forward_links of this chain");
  if (link >= frames.size()) throw InputError("point_jacobian: link index out of range");
  jac.setZero(3, dof());
  const auto& joints = model_->joints();
  // Path joint i moves frames[i + 1] and everything after it; its axis (joint frame) is the
  // same in the child frame, whose origin is the joint's.
  for (std::size_t i = 0; i < link; ++i) {
    const PathJoint& entry = path_joints_[i];
    if (entry.variable < 0) continue;
    const Joint& joint = joints[entry.joint];
    const Eigen::Vector3d axis = frames[i + 1].linear() * joint.axis;
    const Eigen::Vector3d motion =
        joint.type == JointType::Prismatic
            ? axis
            : Eigen::Vector3d(axis.cross(point - frames[i + 1].translation()));
    jac.col(entry.variable) += entry.multiplier * motion;
  }
}

void KinematicChain::jacobian(const JointVector& q, ChainJacobian& jac,
                              Eigen::Isometry3d* tip) const {
  check_size(q, dof());
  std::array<Eigen::Vector3d, kMaxSegments> axis_in_base;
  std::array<Eigen::Vector3d, kMaxSegments> origin_in_base;
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  for (std::size_t i = 0; i < segments_.size(); ++i) {
    const Segment& s = segments_[i];
    apply_before(t, s);
    axis_in_base[i] = t.linear() * s.axis;
    origin_in_base[i] = t.translation();
    apply_motion(t, s, s.multiplier * q[s.variable] + s.offset);
  }
  t = t * after_;
  const Eigen::Vector3d p = t.translation();
  jac.setZero(6, dof());
  for (std::size_t i = 0; i < segments_.size(); ++i) {
    const Segment& s = segments_[i];
    if (is_rotation(s.type)) {
      jac.col(s.variable).head<3>() += s.multiplier * axis_in_base[i].cross(p - origin_in_base[i]);
      jac.col(s.variable).tail<3>() += s.multiplier * axis_in_base[i];
    } else {
      jac.col(s.variable).head<3>() += s.multiplier * axis_in_base[i];
    }
  }
  if (tip != nullptr) *tip = t;
}

}  // namespace graspmap
