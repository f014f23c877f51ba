#include "ik_math.hpp"

#include <algorithm>
#include <limits>
#include <string>

#include "graspmap/core/error.hpp"

namespace graspmap::detail {

std::optional<JointScrews> revolute_screws(const KinematicChain& chain, int joints,
                                           const std::string& arm, std::string* why_not) {
  if (chain.dof() != joints) {
    if (why_not != nullptr)
      *why_not = "the chain has " + std::to_string(chain.dof()) + " joints, " + arm + " has " +
                 std::to_string(joints);
    return std::nullopt;
  }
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

std::optional<JointVector> best_of_six_joint_candidates(
    const KinematicChain& chain, const IkTolerance& tolerance, const Eigen::Isometry3d& target,
    const std::array<std::array<double, 6>, 8>& candidates, int count, const JointVector* seed,
    bool first_found) {
  if (seed != nullptr && seed->size() != 6)
    throw InputError("IK seed of size " + std::to_string(seed->size()) + " for a 6-joint arm");
  std::optional<JointVector> best;
  double best_score = std::numeric_limits<double>::infinity();
  JointVector q(6);
  for (int k = 0; k < count; ++k) {
    const auto& candidate = candidates[static_cast<std::size_t>(k)];
    bool within = true;
    for (int i = 0; i < 6 && within; ++i) {
      const auto value = within_turns(candidate[static_cast<std::size_t>(i)], chain.lower()[i],
                                      chain.upper()[i], seed != nullptr ? (*seed)[i] : 0.0);
      within = value.has_value();
      if (within) q[i] = *value;
    }
    if (!within || !chain.within_limits(q)) continue;
    const FrameError error = frame_error(chain.forward(q), target);
    if (error.position > tolerance.position || error.angle > tolerance.orientation) continue;
    if (first_found) return q;
    double score = 0.0;
    if (seed != nullptr) {
      score = (q - *seed).norm();
    } else {
      // Farthest from the limits: the largest smallest margin (continuous joints have none).
      double margin = std::numeric_limits<double>::infinity();
      for (int j = 0; j < 6; ++j)
        margin = std::min({margin, q[j] - chain.lower()[j], chain.upper()[j] - q[j]});
      score = -margin;
    }
    if (score < best_score) {
      best_score = score;
      best = q;
    }
  }
  return best;
}

}  // namespace graspmap::detail
