#pragma once

#include <filesystem>
#include <memory>
#include <string>
#include <string_view>

#include <Eigen/Core>

#include "graspmap/kinematics/ik_solver.hpp"
#include "graspmap/kinematics/kinematic_chain.hpp"
#include "graspmap/kinematics/kinematic_model.hpp"
#include "graspmap/kinematics/numeric_ik_solver.hpp"
#include "graspmap/kinematics/panda_ik_solver.hpp"
#include "graspmap/kinematics/spherical_wrist_ik_solver.hpp"
#include "graspmap/kinematics/srs_ik_solver.hpp"
#include "graspmap/kinematics/ur_ik_solver.hpp"

namespace graspmap {

/// A robot arm for reachability: its chain from base to flange and its IK solvers. An analytic
/// solver is chosen from the chain's geometry: SRS (7 joints, spherical shoulder and wrist), UR
/// (6 joints, axes 2-4 parallel, axes 5 and 6 meeting), spherical wrist (6 joints, axes 2 and 3
/// parallel, axes 4-6 meeting) or Panda (7 joints, spherical shoulder, axes 5 and 6 meeting,
/// joint 7 offset; q7 swept); the numeric one otherwise. Immutable and
/// cheap to copy (shared state); share one between threads, each with its own IkScratch.
class ArmModel {
 public:
  /// Loads a URDF arm. Collision meshes are not required (reachability does not use them).
  static ArmModel load(const std::filesystem::path& urdf_file, std::string_view base_link,
                       std::string_view tip_link);
  /// The shipped default arm (data/arms/iiwa14.urdf, compiled into the library): KUKA LBR iiwa
  /// 14 R820 parameters, base link "base_link", tip link "flange".
  static ArmModel default_arm();
  /// The text of data/arms/iiwa14.urdf as compiled in.
  static const std::string& default_arm_urdf();
  static constexpr std::string_view kDefaultBaseLink = "base_link";
  static constexpr std::string_view kDefaultTipLink = "flange";

  explicit ArmModel(const KinematicChain& chain);

  const KinematicChain& chain() const { return *chain_; }
  const KinematicModel& model() const { return chain_->model(); }
  /// The analytic solver if available, else the numeric one.
  const IkSolver& solver() const;
  const NumericIkSolver& numeric_solver() const { return *numeric_; }
  /// The analytic solver (SRS, UR, spherical wrist or Panda), or null; see
  /// analytic_unavailable_reason().
  const IkSolver* analytic_solver() const;
  /// The SRS, UR, spherical-wrist or Panda solver when that is the one the chain has, else null.
  const SrsIkSolver* srs_solver() const { return srs_.get(); }
  const UrIkSolver* ur_solver() const { return ur_.get(); }
  const SphericalWristIkSolver* spherical_wrist_solver() const { return wrist_.get(); }
  const PandaIkSolver* panda_solver() const { return panda_.get(); }
  /// Why no analytic solver applies: each layout's reason ("not SRS: ...; not UR-type: ...").
  const std::string& analytic_unavailable_reason() const { return why_not_analytic_; }
  /// Why solver() is the solver it is, for `arm info`.
  std::string solver_reason() const;

  /// A ball (in the base frame) containing every reachable tip position. For SRS arms: centred at
  /// the shoulder, radius upper arm + forearm + |wrist -> tip offset| (exact reach of the tip
  /// origin when the offset is along the last axis); for UR and spherical-wrist arms their
  /// geometry's ball (UrGeometry, SphericalWristGeometry); for Panda arms centred at the shoulder,
  /// radius max |W - S| + max |tip - W| over q7; otherwise centred at the base origin with radius
  /// chain().reach_bound().
  const Eigen::Vector3d& reach_center() const { return reach_center_; }
  double reach_radius() const { return reach_radius_; }

 private:
  std::shared_ptr<const KinematicChain> chain_;
  std::shared_ptr<const SrsIkSolver> srs_;
  std::shared_ptr<const UrIkSolver> ur_;
  std::shared_ptr<const SphericalWristIkSolver> wrist_;
  std::shared_ptr<const PandaIkSolver> panda_;
  std::shared_ptr<const NumericIkSolver> numeric_;
  std::string why_not_analytic_;
  Eigen::Vector3d reach_center_ = Eigen::Vector3d::Zero();
  double reach_radius_ = 0.0;
};

}  // namespace graspmap
