#pragma once

#include <array>
#include <optional>
#include <string>

#include <Eigen/Geometry>

#include "graspmap/kinematics/ik_solver.hpp"
#include "graspmap/kinematics/kinematic_chain.hpp"

namespace graspmap {

/// The layout of a 6-joint arm with the Universal Robots geometry, found by UrIkSolver::analyse
/// from the chain's joint screws at q = 0 (axis directions w_i and points p_i on the axes, base
/// frame): joints 2, 3 and 4 turn about parallel axes (direction `a`), and the axes of joints 5
/// and 6 meet in one point (the wrist point X). Forward kinematics is the product of exponentials
///   T_base_tip(q) = e^{xi_1 q_1} ... e^{xi_6 q_6} home,
/// where e^{xi q} turns by q about the axis through p along w. No DH table is assumed: UR3, UR5,
/// UR10 and any arm of the same family differ only in these numbers.
struct UrGeometry {
  std::array<Eigen::Vector3d, 6> w;              ///< axis directions at q = 0 (unit, base frame)
  std::array<Eigen::Vector3d, 6> p;              ///< a point on each axis at q = 0
  Eigen::Vector3d a = Eigen::Vector3d::UnitY();  ///< direction of axes 2-4 (= w[1])
  std::array<double, 3> a_sign{1, 1, 1};         ///< w[i] = a_sign[i - 1] * a for i = 1, 2, 3
  Eigen::Isometry3d home = Eigen::Isometry3d::Identity();   ///< tip frame at q = 0
  Eigen::Vector3d wrist_in_tip = Eigen::Vector3d::Zero();   ///< X in the tip frame (fixed)
  Eigen::Vector3d axis6_in_tip = Eigen::Vector3d::UnitZ();  ///< joint 6's axis in the tip frame
  /// (X - p_1) . (joint 1's turn of a): the same for every q, since joints 2-4 keep a-components.
  double wrist_offset = 0.0;
  double upper_arm = 0.0;  ///< distance of axes 2 and 3
  double forearm = 0.0;    ///< distance of axes 3 and 4
  /// A ball holding every reachable tip position: centred on joint 1's axis where it comes
  /// closest to joint 2's, radius sqrt(h^2 + (e + upper_arm + forearm + l3)^2) + |tip - X|
  /// (e: distance of axes 1 and 2, h: X's offset along a, l3: X's distance from axis 4).
  Eigen::Vector3d reach_center = Eigen::Vector3d::Zero();
  double reach_radius = 0.0;
  std::array<double, 6> lower{};  ///< joint limits (continuous: -inf/+inf)
  std::array<double, 6> upper{};
};

/// Up to 8 closed-form solutions of one target, before the limits are applied: configuration k
/// has the shoulder sign in bit 0 (the two roots for q_1), the wrist sign in bit 1 (q_5) and the
/// elbow sign in bit 2 (q_3). Angles are in [-pi, pi).
struct UrSolutions {
  int count = 0;
  std::array<std::array<double, 6>, 8> q{};
  std::array<int, 8> configuration{};
};

/// Analytic inverse kinematics of UR-type 6-joint arms (Hawkins, "Analytic Inverse Kinematics for
/// the Universal Robots UR-5/UR-10 Arms", 2013: the same steps, written with joint screws and
/// Paden-Kahan subproblems instead of DH parameters). The target fixes the wrist point X and the
/// direction of axis 6; (1) q_1 puts X at the fixed offset along the turned axis direction a
/// (two roots of a sinusoid), (2) q_5 gives axis 6 its angle to a (two roots), (3) q_6 turns a
/// onto its place in the tip frame (one), (4) what is left is a planar 3R arm about a: q_3 from
/// the distance of axes 2 and 4 (law of cosines, two), q_2 by one rotation, q_4 from the sum.
/// Each of the 8 is checked against the limits over every turn (UR joints span +-2 pi), so
/// reachable() is exact up to rounding and singular sets of measure zero (X on axis 1, where q_1
/// is free; axis 6 parallel to a, where q_6 and q_2 + q_3 + q_4 trade off, is solved with q_6 =
/// 0). Every answer is verified by forward kinematics. Does not allocate.
class UrIkSolver final : public IkSolver {
 public:
  /// The chain's UR layout, or nothing with the reason in `why_not`. Requires 6 revolute or
  /// continuous variables without mimic joints, axes 2-4 parallel, axis 1 not parallel to them,
  /// axis 5 not parallel to them, and axes 5 and 6 meeting at a point (within `tolerance`, m and
  /// rad).
  static std::optional<UrGeometry> analyse(const KinematicChain& chain, std::string* why_not,
                                           double tolerance = 1e-9);

  /// InputError (with the reason) when the chain does not have the UR layout.
  explicit UrIkSolver(const KinematicChain& chain, IkTolerance tolerance = {});

  std::string_view name() const override { return "ur-analytic"; }
  const KinematicChain& chain() const override { return chain_; }
  const UrGeometry& geometry() const { return geometry_; }
  bool exact() const override { return true; }
  IkTolerance tolerance() const override { return tolerance_; }

  /// Among the solutions within the limits and verified by FK: the one nearest `seed` (each
  /// joint's turn chosen nearest the seed), else the one farthest from its limits.
  std::optional<JointVector> solve(const Eigen::Isometry3d& tip_in_base, IkScratch& scratch,
                                   const JointVector* seed = nullptr) const override;
  bool reachable(const Eigen::Isometry3d& tip_in_base, IkScratch& scratch) const override;

  /// The closed-form solutions of the target, limits not applied (FK of each equals the target
  /// whenever the target is reachable by the joint geometry alone).
  UrSolutions all_solutions(const Eigen::Isometry3d& tip_in_base) const;

 private:
  KinematicChain chain_;
  UrGeometry geometry_;
  IkTolerance tolerance_;
};

}  // namespace graspmap
