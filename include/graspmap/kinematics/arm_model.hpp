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
#include "graspmap/kinematics/srs_ik_solver.hpp"

namespace graspmap {

/// A robot arm for reachability: its chain from base to flange and its IK solvers. The analytic
/// SRS solver is used when the chain has the SRS layout, the numeric one otherwise. Immutable and
/// cheap to copy (shared state); share one between threads, each with its own IkScratch.
class ArmModel {
 public:
  /// Loads a URDF arm. Collision meshes are not required (reachability does not use them).
  static ArmModel load(const std::filesystem::path& urdf_file, std::string_view base_link,
                       std::string_view tip_link);
  /// The shipped default arm (data/arms/iiwa14.urdf, compiled into the library): KUKA LBR iiwa
  /// 14 R820 parameters, base link "base_link", tip link "flange".
  static ArmModel default_arm();
  /// The arm a command line names: "default" (then base and tip must be empty or the default
  /// arm's links) or a URDF file (then both links are required). InputError otherwise.
  static ArmModel select(const std::string& arm, const std::string& base_link,
                         const std::string& tip_link);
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
  /// Null when the chain is not SRS; see analytic_unavailable_reason().
  const SrsIkSolver* analytic_solver() const { return analytic_.get(); }
  const std::string& analytic_unavailable_reason() const { return why_not_analytic_; }

  /// A ball (in the base frame) containing every reachable tip position. For SRS arms: centred at
  /// the shoulder, radius upper arm + forearm + |wrist -> tip offset| (exact reach of the tip
  /// origin when the offset is along the last axis); otherwise centred at the base origin with
  /// radius chain().reach_bound().
  const Eigen::Vector3d& reach_center() const { return reach_center_; }
  double reach_radius() const { return reach_radius_; }

 private:
  std::shared_ptr<const KinematicChain> chain_;
  std::shared_ptr<const SrsIkSolver> analytic_;
  std::shared_ptr<const NumericIkSolver> numeric_;
  std::string why_not_analytic_;
  Eigen::Vector3d reach_center_ = Eigen::Vector3d::Zero();
  double reach_radius_ = 0.0;
};

}  // namespace graspmap
