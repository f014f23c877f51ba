#pragma once

#include <array>
#include <optional>
#include <string>

#include <Eigen/Geometry>

#include "graspmap/kinematics/ik_solver.hpp"
#include "graspmap/kinematics/kinematic_chain.hpp"

namespace graspmap {

/// The layout of a 7-DOF spherical-shoulder / revolute-elbow / spherical-wrist (SRS) arm such as
/// the KUKA LBR iiwa, found by SrsIkSolver::analyse from the chain's joint axes at q = 0.
///
/// In the canonical frame C (origin at the shoulder centre S, z along joint 1's axis, y along
/// joint 2's axis, both at q = 0) the chain's forward kinematics is exactly
///   T_base_tip(q) = base_to_shoulder * Rz(c1) Ry(c2) Rz(c3) Tz(upper_arm) Ry(c4) Tz(forearm)
///                   Rz(c5) Ry(c6) Rz(c7) * wrist_to_tip,      c_i = axis_sign[i] * q_i,
/// which is the product-of-exponentials formula for the same joint screws.
struct SrsGeometry {
  Eigen::Isometry3d base_to_shoulder = Eigen::Isometry3d::Identity();  ///< frame C in the base
  Eigen::Isometry3d wrist_to_tip = Eigen::Isometry3d::Identity();      ///< tip in wrist frame
  double upper_arm = 0.0;  ///< shoulder centre to elbow axis (d_se)
  double forearm = 0.0;    ///< elbow axis to wrist centre (d_ew)
  std::array<double, 7> axis_sign{1, 1, 1, 1, 1, 1, 1};
  /// Limits of the canonical angles c_i (signs applied; continuous joints -pi..pi).
  std::array<double, 7> lower{};
  std::array<double, 7> upper{};
  /// Derived from the limits to save trigonometry per query: cos and sin of lower and upper, of
  /// the range's middle, and cos of its half width.
  std::array<double, 7> cos_lower{}, sin_lower{}, cos_upper{}, sin_upper{};
  std::array<double, 7> cos_middle{}, sin_middle{}, cos_half_width{};
};

/// An interval of arm angles psi (rad, lo <= hi, within [-pi, pi]).
struct ArmAngleInterval {
  double lo = 0.0;
  double hi = 0.0;
};

/// The feasible arm angles of one global configuration (signs of the elbow, shoulder and wrist
/// angles): a union of disjoint, sorted intervals.
struct ArmAngleSet {
  static constexpr int kMaxIntervals = 16;
  int count = 0;
  std::array<ArmAngleInterval, kMaxIntervals> intervals{};
  double measure() const;
};

/// Analytic inverse kinematics of SRS arms, parametrised by the arm angle psi (Shimizu et al.,
/// IEEE T-RO 2008; Faria et al., MMT 2018). The wrist centre fixes the elbow angle up to its sign;
/// for each of the 8 global configurations every other joint angle is a closed-form function of
/// psi (atan2 of two sinusoids in psi, or acos of one), so the set of psi within the joint limits
/// is computed in closed form: the psi at which a joint reaches a limit are the roots of
/// a sin(psi) + b cos(psi) + c = 0, and between consecutive roots a joint is either within its
/// limits or not (tested at the midpoint). A frame is reachable iff that set is non-empty, so
/// reachable() is exact up to rounding (and up to psi sets of measure zero: frames reachable only
/// at one isolated arm angle, which lie on the boundary of the reachable set).
///
/// reachable() and solve() do not allocate; reachable() stops at the first feasible interval.
class SrsIkSolver final : public IkSolver {
 public:
  /// The chain's SRS layout, or nothing with the reason in `why_not` (if given). Geometric
  /// conditions (axes intersecting, parallel, perpendicular) are checked to `tolerance` (m and
  /// rad). Requires 7 revolute/continuous variables without mimic joints, a straight arm at
  /// q = 0 (all offsets zero) and limits within [-pi, pi] or a full turn.
  static std::optional<SrsGeometry> analyse(const KinematicChain& chain, std::string* why_not,
                                            double tolerance = 1e-9);

  /// InputError (with the reason) when the chain is not SRS.
  explicit SrsIkSolver(const KinematicChain& chain, IkTolerance tolerance = {});

  std::string_view name() const override { return "srs-analytic"; }
  const KinematicChain& chain() const override { return chain_; }
  const SrsGeometry& geometry() const { return geometry_; }
  bool exact() const override { return true; }
  IkTolerance tolerance() const override { return tolerance_; }

  /// The solution at the middle of the widest feasible arm-angle interval (farthest from the
  /// limits along psi), or with `seed`: the feasible solution closest to the seed among the
  /// interval midpoints and the seed's own arm angle. Every returned vector is checked by forward
  /// kinematics against the target (within tolerance()) and the limits.
  std::optional<JointVector> solve(const Eigen::Isometry3d& tip_in_base, IkScratch& scratch,
                                   const JointVector* seed = nullptr) const override;
  bool reachable(const Eigen::Isometry3d& tip_in_base, IkScratch& scratch) const override;

  /// Feasible arm angles for each global configuration k (bit 0: elbow sign, bit 1: shoulder,
  /// bit 2: wrist). Returns the number of configurations with a non-empty set.
  int feasible_arm_angles(const Eigen::Isometry3d& tip_in_base,
                          std::array<ArmAngleSet, 8>& sets) const;

  /// The joint vector of configuration k at arm angle psi (limits not checked), or nothing when
  /// the wrist centre is out of the elbow's range.
  std::optional<JointVector> joints_at(const Eigen::Isometry3d& tip_in_base, int configuration,
                                       double psi) const;

  /// The arm angle of a joint vector (the angle of its elbow about the shoulder-wrist line,
  /// measured from the reference plane the solver uses for the same target).
  double arm_angle(const JointVector& q) const;

 private:
  KinematicChain chain_;
  SrsGeometry geometry_;
  IkTolerance tolerance_;
};

}  // namespace graspmap
