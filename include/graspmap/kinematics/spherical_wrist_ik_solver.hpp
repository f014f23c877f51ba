#pragma once

#include <array>
#include <optional>
#include <string>

#include <Eigen/Geometry>

#include "graspmap/kinematics/ik_solver.hpp"
#include "graspmap/kinematics/kinematic_chain.hpp"

namespace graspmap {

/// The layout of a 6-joint arm with a spherical wrist, as most industrial arms have it (PUMA 560,
/// ABB IRB, KUKA KR, Fanuc, Staeubli), found by SphericalWristIkSolver::analyse from the chain's
/// joint screws at q = 0 (axis directions w_i and points p_i on the axes, base frame): joints 2
/// and 3 turn about parallel axes (direction `a`), joint 1's axis is not parallel to them, and the
/// axes of joints 4, 5 and 6 meet in one point (the wrist point X). Forward kinematics is the
/// product of exponentials T_base_tip(q) = e^{xi_1 q_1} ... e^{xi_6 q_6} home. No DH table is
/// assumed: shoulder offsets (the PUMA's d3), elbow offsets and any frame convention are only
/// these numbers.
struct SphericalWristGeometry {
  std::array<Eigen::Vector3d, 6> w;              ///< axis directions at q = 0 (unit, base frame)
  std::array<Eigen::Vector3d, 6> p;              ///< a point on each axis at q = 0
  Eigen::Vector3d a = Eigen::Vector3d::UnitY();  ///< direction of axes 2 and 3 (= w[1])
  double a_sign3 = 1.0;                          ///< w[2] = a_sign3 * a
  Eigen::Isometry3d home = Eigen::Isometry3d::Identity();  ///< tip frame at q = 0
  Eigen::Vector3d wrist = Eigen::Vector3d::Zero();         ///< X at q = 0 (base frame)
  Eigen::Vector3d wrist_in_tip = Eigen::Vector3d::Zero();  ///< X in the tip frame (fixed)
  /// (X - p_1) . (joint 1's turn of a): the same for every q, since joints 2 and 3 keep
  /// a-components and joints 4-6 do not move X (the shoulder offset, signed).
  double wrist_offset = 0.0;
  double upper_arm = 0.0;  ///< distance of axes 2 and 3
  double forearm = 0.0;    ///< distance of X from axis 3
  /// A ball holding every reachable tip position: centred on joint 1's axis where it comes
  /// closest to joint 2's, radius sqrt(h^2 + (e + upper_arm + forearm)^2) + |tip - X| (e:
  /// distance of axes 1 and 2, h: X's offset along a from the centre).
  Eigen::Vector3d reach_center = Eigen::Vector3d::Zero();
  double reach_radius = 0.0;
};

/// Up to 8 closed-form solutions of one target, before the limits are applied: configuration k
/// has the shoulder sign in bit 0 (the two roots for q_1), the elbow sign in bit 1 (q_3) and the
/// wrist sign in bit 2 (q_5). Angles are in [-pi, pi).
struct SphericalWristSolutions {
  int count = 0;
  std::array<std::array<double, 6>, 8> q{};
  std::array<int, 8> configuration{};
};

/// Analytic inverse kinematics of 6-joint arms with a spherical wrist and parallel axes 2 and 3
/// (Pieper 1968: the wrist point decouples position from orientation; the steps as in Siciliano
/// et al., "Robotics: Modelling, Planning and Control", 2009, sec. 2.12, written with joint
/// screws and Paden-Kahan subproblems instead of DH parameters). The target fixes X; (1) q_1 puts
/// X at the fixed offset along the turned axis direction a (two roots of a sinusoid, as for the
/// UR arms), (2) what is left of the position is a planar 2R arm about a: q_3 from X's distance
/// to axis 2 (law of cosines, two), q_2 by one rotation, (3) the wrist's rotation R_4 R_5 R_6 is
/// then known: q_4 and q_5 turn axis 6 onto its target direction (subproblem 2, two), q_6 the
/// rest (one). Each of the 8 is checked against the limits over every turn, so reachable() is
/// exact up to rounding and singular sets of measure zero (X on axis 1, where q_1 is free; axis 6
/// along axis 4, where q_4 and q_6 trade off, solved with q_4 = 0). Every answer is verified by
/// forward kinematics. Does not allocate.
class SphericalWristIkSolver final : public IkSolver {
 public:
  /// The chain's layout, or nothing with the reason in `why_not`. Requires 6 revolute or
  /// continuous variables without mimic joints, axes 2 and 3 parallel, axis 1 not parallel to
  /// them, axes 4 and 5 and axes 5 and 6 not parallel, the axes of joints 4, 5 and 6 meeting at a
  /// point (within `tolerance`, m and rad), and X off axis 3.
  static std::optional<SphericalWristGeometry> analyse(const KinematicChain& chain,
                                                       std::string* why_not,
                                                       double tolerance = 1e-9);

  /// InputError (with the reason) when the chain does not have the layout.
  explicit SphericalWristIkSolver(const KinematicChain& chain, IkTolerance tolerance = {});

  std::string_view name() const override { return "spherical-wrist-analytic"; }
  const KinematicChain& chain() const override { return chain_; }
  const SphericalWristGeometry& geometry() const { return geometry_; }
  bool exact() const override { return true; }
  IkTolerance tolerance() const override { return tolerance_; }

  /// Among the solutions within the limits and verified by FK: the one nearest `seed` (each
  /// joint's turn chosen nearest the seed), else the one farthest from its limits.
  std::optional<JointVector> solve(const Eigen::Isometry3d& tip_in_base, IkScratch& scratch,
                                   const JointVector* seed = nullptr) const override;
  bool reachable(const Eigen::Isometry3d& tip_in_base, IkScratch& scratch) const override;

  /// The closed-form solutions of the target, limits not applied (FK of each equals the target
  /// whenever the target is reachable by the joint geometry alone).
  SphericalWristSolutions all_solutions(const Eigen::Isometry3d& tip_in_base) const;

 private:
  KinematicChain chain_;
  SphericalWristGeometry geometry_;
  IkTolerance tolerance_;
};

}  // namespace graspmap
