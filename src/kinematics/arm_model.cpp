#include "graspmap/kinematics/arm_model.hpp"

#include <cmath>

#include "graspmap/core/error.hpp"

namespace graspmap {
namespace detail {
extern const char* const kDefaultArmUrdf;  // generated from data/arms/iiwa14.urdf
}  // namespace detail

ArmModel ArmModel::load(const std::filesystem::path& urdf_file, std::string_view base_link,
                        std::string_view tip_link) {
  UrdfOptions options;
  options.require_meshes = false;
  options.resolve_meshes = true;
  auto model = std::make_shared<const KinematicModel>(KinematicModel::load(urdf_file, options));
  return ArmModel(KinematicChain(model, base_link, tip_link));
}

const std::string& ArmModel::default_arm_urdf() {
  static const std::string text(detail::kDefaultArmUrdf);
  return text;
}

ArmModel ArmModel::default_arm() {
  auto model = std::make_shared<const KinematicModel>(KinematicModel::from_urdf_string(
      default_arm_urdf(), "data/arms/iiwa14.urdf (built in)", std::filesystem::path(".")));
  return ArmModel(KinematicChain(model, kDefaultBaseLink, kDefaultTipLink));
}

ArmModel::ArmModel(const KinematicChain& chain)
    : chain_(std::make_shared<const KinematicChain>(chain)),
      numeric_(std::make_shared<const NumericIkSolver>(chain)) {
  std::string not_srs, not_ur, not_wrist, not_panda;
  if (SrsIkSolver::analyse(chain, &not_srs)) {
    srs_ = std::make_shared<const SrsIkSolver>(chain);
    const SrsGeometry& g = srs_->geometry();
    reach_center_ = g.base_to_shoulder.translation();
    reach_radius_ = g.upper_arm + g.forearm + g.wrist_to_tip.translation().norm();
  } else if (UrIkSolver::analyse(chain, &not_ur)) {
    ur_ = std::make_shared<const UrIkSolver>(chain);
    reach_center_ = ur_->geometry().reach_center;
    reach_radius_ = ur_->geometry().reach_radius;
  } else if (SphericalWristIkSolver::analyse(chain, &not_wrist)) {
    wrist_ = std::make_shared<const SphericalWristIkSolver>(chain);
    reach_center_ = wrist_->geometry().reach_center;
    reach_radius_ = wrist_->geometry().reach_radius;
  } else if (PandaIkSolver::analyse(chain, &not_panda)) {
    panda_ = std::make_shared<const PandaIkSolver>(chain);
    const PandaGeometry& g = panda_->geometry();
    reach_center_ = g.shoulder;
    // Joints 5 and 6 keep W and the tip's distance to it; joint 7 turns the tip about its axis,
    // so |tip - W| <= sqrt(dh^2 + (rho_tip + rho_wrist)^2) with dh the two points' offsets along
    // axis 7 and rho their distances from it.
    const Eigen::Vector3d& w7 = g.w[6];
    const Eigen::Vector3d tip = g.home.translation() - g.p[6];
    const Eigen::Vector3d wrist = g.wrist - g.p[6];
    const double tip_from_wrist =
        std::hypot(tip.dot(w7) - wrist.dot(w7),
                   (tip - tip.dot(w7) * w7).norm() + (wrist - wrist.dot(w7) * w7).norm());
    reach_radius_ = g.max_reach + tip_from_wrist;
  } else {
    why_not_analytic_ = "not SRS: " + not_srs + "; not UR-type: " + not_ur +
                        "; not a spherical-wrist 6-joint arm: " + not_wrist +
                        "; not Panda-type: " + not_panda;
    reach_radius_ = chain.reach_bound();
  }
}

const IkSolver* ArmModel::analytic_solver() const {
  if (srs_) return srs_.get();
  if (ur_) return ur_.get();
  if (wrist_) return wrist_.get();
  if (panda_) return panda_.get();
  return nullptr;
}

const IkSolver& ArmModel::solver() const {
  if (const IkSolver* analytic = analytic_solver()) return *analytic;
  return *numeric_;
}

std::string ArmModel::solver_reason() const {
  if (srs_) {
    return "7 revolute joints with a spherical shoulder (axes 1-3 meet), an elbow and a "
           "spherical wrist (axes 5-7 meet): closed form by the arm angle (Shimizu et al. 2008)";
  }
  if (ur_) {
    return "6 revolute joints, axes 2-4 parallel and axes 5 and 6 meeting: closed form with up "
           "to 8 solutions (Hawkins 2013)";
  }
  if (wrist_) {
    return "6 revolute joints, axes 2 and 3 parallel and axes 4-6 meeting in a spherical wrist: "
           "closed form with up to 8 solutions (Pieper 1968)";
  }
  if (panda_) {
    return "7 revolute joints with a spherical shoulder (axes 1-3 meet), an elbow, axes 5 and 6 "
           "meeting and joint 7 offset: closed form per q7 with up to 8 solutions (He and Liu "
           "2021), q7 swept at " +
           std::to_string(PandaIkSolver::kSweepSamples) + " values";
  }
  return "no closed form: " + why_not_analytic_;
}

}  // namespace graspmap
