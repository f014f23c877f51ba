#pragma once

#include <array>
#include <optional>
#include <string>

#include <Eigen/Geometry>

#include "graspmap/kinematics/ik_solver.hpp"
#include "graspmap/kinematics/kinematic_chain.hpp"

namespace graspmap {

/// The layout of a 7-joint arm with a spherical shoulder and an offset wrist, such as the Franka
/// Panda, found by PandaIkSolver::analyse from the joint screws at q = 0 (axis directions w_i,
/// points p_i, base frame): axes 1, 2 and 3 meet at the shoulder S, axis 4 (the elbow) passes
/// through neither S nor the wrist point, and axes 5 and 6 meet at the wrist point W; axis 7 may
/// be anywhere (the Panda's is 0.088 m off W). Forward kinematics is the product of exponentials
///   T_base_tip(q) = e^{xi_1 q_1} ... e^{xi_7 q_7} home.
struct PandaGeometry {
  std::array<Eigen::Vector3d, 7> w;  ///< axis directions at q = 0 (unit, base frame)
  std::array<Eigen::Vector3d, 7> p;  ///< a point on each axis at q = 0
  Eigen::Vector3d shoulder = Eigen::Vector3d::Zero();      ///< S
  Eigen::Vector3d wrist = Eigen::Vector3d::Zero();         ///< W at q = 0
  Eigen::Isometry3d home = Eigen::Isometry3d::Identity();  ///< tip frame at q = 0
  /// The range of |W - S| over joint 4's limits (joints 1-3 turn about S, 5-6 keep W).
  double min_reach = 0.0;
  double max_reach = 0.0;
  std::array<double, 7> lower{};  ///< joint limits (continuous: -inf/+inf)
  std::array<double, 7> upper{};
};

/// Up to 8 closed-form solutions of one target for a fixed q7: configuration k has the elbow sign
/// in bit 0 (q4), the wrist sign in bit 1 (the self-motion angle about S-W that fixes q5 and q6)
/// and the shoulder sign in bit 2 (q2). Angles in [-pi, pi) except q7 as given.
struct PandaSolutions {
  int count = 0;
  std::array<std::array<double, 7>, 8> q{};
  std::array<int, 8> configuration{};
};

/// Analytic inverse kinematics of Panda-type 7-joint arms with q7 as the free parameter (He and
/// Liu, "Analytical Inverse Kinematics for Franka Emika Panda - a Geometrical Solver for 7-DOF
/// Manipulators with Unconventional Design", ICCMA 2021: q7 parametrises the redundancy, up to 4
/// solutions per q7 within the Panda's elbow range), written with joint screws and Paden-Kahan
/// subproblems rather than the Panda's DH numbers. For a given q7 the frame of link 6 is known,
/// hence W; (1) q4 from |W - S| (law of cosines about axis 4, two signs), (2) the shoulder
/// rotation R_s = R1 R2 R3 must carry E4 W into W: a one-parameter family R_s = Rot(S-W, phi) R_0,
/// and axes 5 and 6 can realise the rest only if w5 . (R56 w6) = w5 . w6, a sinusoid in phi (two
/// roots), (3) q5 and q6 by one rotation each, (4) q1, q2 from R_s w3 (two intersecting axes:
/// Paden-Kahan 2, two signs) and q3 by one rotation.
///
/// Redundancy: solve() and reachable() sweep q7 over the part of its limits where |W - S| is
/// within the elbow's range (closed form: |W(q7) - S|^2 is a sinusoid in q7), at kSweepSamples x
/// that part's fraction of the range evenly spaced values, at least kMinSweepSamples. So
/// reachable() is not exact: a frame reachable only in q7 intervals narrower than the spacing
/// (made narrow by the other joints' limits) would be missed; when the sweep finds nothing, the
/// sample whose solutions come nearest the joint limits is refined (the q7 limits next to it, then
/// a golden-section search of the limit violation between its neighbours), which finds most of
/// them. Misses are false negatives, never false positives: every answer is verified by FK.
namespace detail {
class Q7Sweep;
}

class PandaIkSolver final : public IkSolver {
 public:
  static constexpr int kSweepSamples = 64;
  static constexpr int kMinSweepSamples = 16;

  /// The chain's layout, or nothing with the reason in `why_not`.
  static std::optional<PandaGeometry> analyse(const KinematicChain& chain, std::string* why_not,
                                              double tolerance = 1e-9);

  /// InputError (with the reason) when the chain does not have the layout.
  explicit PandaIkSolver(const KinematicChain& chain, IkTolerance tolerance = {});

  /// "-2": the q7 sweep over the elbow's range and the refinement near the joint limits changed
  /// the answers of the first "panda-analytic" (a capability map records the name it was built
  /// with, so `capmap info` tells the maps of the old sweep apart).
  std::string_view name() const override { return "panda-analytic-2"; }
  const KinematicChain& chain() const override { return chain_; }
  const PandaGeometry& geometry() const { return geometry_; }
  /// False: the q7 sweep may miss narrow feasible q7 intervals.
  bool exact() const override { return false; }
  IkTolerance tolerance() const override { return tolerance_; }

  /// Without a seed: over the sweep, the verified solution farthest from its limits. With a seed:
  /// first the seed's own q7, then the sweep; the verified solution nearest the seed.
  std::optional<JointVector> solve(const Eigen::Isometry3d& tip_in_base, IkScratch& scratch,
                                   const JointVector* seed = nullptr) const override;
  /// Stops at the first verified solution within the limits along the sweep.
  bool reachable(const Eigen::Isometry3d& tip_in_base, IkScratch& scratch) const override;
  /// reachable() with the sweep started at its sample nearest `q7_hint` and going outwards (NaN:
  /// in order). The same samples are tried, so the answer is reachable()'s (a warm start: a frame
  /// solved near the hint stops early). When reachable, *solved_q7 (if given) is the q7 of the
  /// solution found.
  bool reachable_near(const Eigen::Isometry3d& tip_in_base, double q7_hint,
                      double* solved_q7) const;
  /// A q7 to start reachable_near at for `tip_in_base`, from a frame solved with q7 = solved_q7:
  /// that q7 turned by the roll between the frames about axis 7.
  double q7_hint(const Eigen::Isometry3d& solved_tip, double solved_q7,
                 const Eigen::Isometry3d& tip_in_base) const;

  /// The closed-form solutions for a fixed q7 (limits of q1-q6 not applied).
  PandaSolutions solutions_at(const Eigen::Isometry3d& tip_in_base, double q7) const;
  /// solutions_at without the solutions that leave a joint's limits by more than prune_above
  /// (rad, signed violation of the turn nearest the range's middle), in the same order and bit for
  /// bit the same; a branch is dropped as soon as one of its joints is out, before its other
  /// joints are computed. The sweep needs no more: solutions out of the limits are never used,
  /// and their violation only when it is below the refinement's bound and the least so far.
  PandaSolutions solutions_below(const Eigen::Isometry3d& tip_in_base, double q7,
                                 double prune_above) const;

 private:
  /// The q7 values to solve at for this frame.
  detail::Q7Sweep sweep(const Eigen::Isometry3d& tip_in_base) const;
  static constexpr double kNoSolution = 10.0;
  /// Joint `joint`'s signed violation of its limits at angle x (the turn nearest the middle of
  /// the range; -inf for a continuous joint).
  double joint_violation(int joint, double x) const;

  /// The least, over the closed-form solutions at q7, of the largest signed limit violation of
  /// their joints (<= 0: within the limits; kNoSolution without solutions).
  double limit_violation(const Eigen::Isometry3d& tip_in_base, double q7) const;
  double least_violation(const PandaSolutions& solutions) const;
  /// The sweep's sample of least limit violation (-1: none yet).
  struct SweepNearest {
    int sample = -1;
    double violation = kNoSolution;
  };
  /// After a sweep without a solution: when a sample's limit violation is below kRefineBelow
  /// (rad), the q7 limits near it and a golden-section search of kRefineIterations steps between
  /// its neighbours look for a q7 within the limits; calls visit like for_each_verified.
  template <class Visit>
  bool refine(const Eigen::Isometry3d& tip_in_base, const detail::Q7Sweep& q7s,
              const SweepNearest& nearest, const JointVector* preferred, const Visit& visit) const;
  static constexpr double kRefineBelow = 0.25;
  static constexpr int kRefineIterations = 12;
  /// Calls visit(q) for each solution at q7 within the limits and verified by FK, until it
  /// returns true; returns whether one did. With `nearest`, records sample `sample`'s least
  /// limit violation there when it is the least so far.
  template <class Visit>
  bool for_each_verified(const Eigen::Isometry3d& tip_in_base, double q7,
                         const JointVector* preferred, const Visit& visit,
                         SweepNearest* nearest = nullptr, int sample = -1) const;

  KinematicChain chain_;
  PandaGeometry geometry_;
  IkTolerance tolerance_;
  /// What the closed form needs of the geometry alone (solutions_at's names).
  struct Constants {
    Eigen::Isometry3d home_inverse = Eigen::Isometry3d::Identity();
    double h = 0, uv_squared = 0, uv_twice = 0, phi0 = 0, b12 = 0, w5_dot_w6 = 0;
    Eigen::Vector3d e6, e3, w1xw2, w6_across_w5, w3_across_w2;
  };
  Constants constants_;
  Eigen::Vector3d roll_axis_ = Eigen::Vector3d::UnitZ();       ///< axis 7 in the tip frame
  Eigen::Vector3d roll_reference_ = Eigen::Vector3d::UnitX();  ///< across it
};

}  // namespace graspmap
