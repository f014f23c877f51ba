#pragma once
// Internal helpers shared by the analytic IK solvers (SRS, UR, Panda, spherical wrist): angle
// wrapping, the roots of a sinusoid, and the joint screws of a chain at q = 0 from which each
// solver derives its layout.

#include <array>
#include <cmath>
#include <numbers>
#include <optional>
#include <sstream>
#include <string>

#include <Eigen/Geometry>

#include "graspmap/kinematics/ik_solver.hpp"
#include "graspmap/kinematics/kinematic_chain.hpp"

namespace graspmap::detail {

inline constexpr double kPi = std::numbers::pi;
inline constexpr double kTwoPi = 2.0 * std::numbers::pi;

/// The angle in [-pi, pi). Arguments here are within a few turns of zero, so a loop beats fmod.
inline double wrap_angle(double a) {
  while (a >= kPi) a -= kTwoPi;
  while (a < -kPi) a += kTwoPi;
  return a;
}

inline Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d k;
  k << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return k;
}

/// A number for a refusal message (shortest round-trip form).
inline std::string fmt(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

/// e^{xi q}: the turn by q about the axis through p along the unit vector w.
inline Eigen::Isometry3d screw_motion(const Eigen::Vector3d& w, const Eigen::Vector3d& p,
                                      double q) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = Eigen::AngleAxisd(q, w).toRotationMatrix();
  t.translation() = p - t.linear() * p;
  return t;
}

/// The part of v perpendicular to the unit vector n.
inline Eigen::Vector3d perpendicular(const Eigen::Vector3d& v, const Eigen::Vector3d& n) {
  return v - v.dot(n) * n;
}

/// The signed angle about the unit vector n that turns u onto v (both perpendicular to n):
/// Paden-Kahan subproblem 1.
inline double angle_about(const Eigen::Vector3d& n, const Eigen::Vector3d& u,
                          const Eigen::Vector3d& v) {
  return std::atan2(n.dot(u.cross(v)), u.dot(v));
}

/// The distance between two lines p + s u and q + t v (unit directions, not parallel).
inline double line_distance(const Eigen::Vector3d& p, const Eigen::Vector3d& u,
                            const Eigen::Vector3d& q, const Eigen::Vector3d& v) {
  return std::abs((p - q).dot(u.cross(v).normalized()));
}

/// The point of line p + s u nearest line q + t v (unit directions, not parallel).
inline Eigen::Vector3d nearest_point_on_line(const Eigen::Vector3d& p, const Eigen::Vector3d& u,
                                             const Eigen::Vector3d& q, const Eigen::Vector3d& v) {
  const double b = u.dot(v);
  const Eigen::Vector3d d = p - q;
  return p + (b * v.dot(d) - u.dot(d)) / (1.0 - b * b) * u;
}

/// The roots in [-pi, pi) of a sin x + b cos x + c = 0: none, or two (equal at a tangency).
/// None as well when the sinusoid is constant (|(a, b)| < 1e-14).
inline int sinusoid_zeros(double a, double b, double c, std::array<double, 2>& roots) {
  const double r = std::sqrt(a * a + b * b);  // no overflow risk: |a|, |b| are a few units
  if (r < 1e-14) return 0;
  const double x = -c / r;
  if (x < -1.0 || x > 1.0) return 0;
  const double phi = std::atan2(a, b);
  const double delta = std::acos(x);
  roots[0] = wrap_angle(phi + delta);
  roots[1] = wrap_angle(phi - delta);
  return 2;
}

/// The q1 in [-pi, pi) that put the point x at the signed offset `offset` along joint 1's turn
/// of the direction a: (x - p1) . a1(q1) = offset with a1(q1) = a_par + cos q1 a_perp + sin q1
/// (w1 x a) for joint 1 about w1 through p1 (none or two roots). The first step of the UR and
/// spherical-wrist closed forms: the joints after joint 1 keep the wrist point's component along
/// a1.
inline int shoulder_angles(const Eigen::Vector3d& w1, const Eigen::Vector3d& p1,
                           const Eigen::Vector3d& a, const Eigen::Vector3d& x, double offset,
                           std::array<double, 2>& roots) {
  const Eigen::Vector3d a_par = a.dot(w1) * w1;
  const Eigen::Vector3d y = x - p1;
  return sinusoid_zeros(y.dot(w1.cross(a)), y.dot(a - a_par), y.dot(a_par) - offset, roots);
}

/// The joints of a chain at q = 0 as screws in the base frame: unit axis directions and a point
/// on each axis (the joint frame's origin). Both analytic solvers work from these, so they do
/// not depend on how the URDF places its link frames.
struct JointScrews {
  int count = 0;
  std::array<Eigen::Vector3d, kMaxChainDof> direction;
  std::array<Eigen::Vector3d, kMaxChainDof> point;
};

/// The screws of a chain of `joints` revolute or continuous joints, the closed forms' first test;
/// nothing (reason in `why_not`) for another joint count ("the chain has 7 joints, `arm` has 6")
/// or a prismatic or mimic joint.
std::optional<JointScrews> revolute_screws(const KinematicChain& chain, int joints,
                                           const std::string& arm, std::string* why_not);

/// The representation theta + 2 pi k within [lo, hi] nearest `preferred` (theta in [-pi, pi));
/// nothing when no turn of theta is within the limits. For joints whose range exceeds a turn
/// (the UR's +-2 pi) several are; `preferred` picks one (0: the one nearest zero).
inline std::optional<double> within_turns(double theta, double lo, double hi,
                                          double preferred = 0.0) {
  std::optional<double> best;
  // Limits are finite up to a few turns, or infinite (continuous joints: theta itself).
  if (!std::isfinite(lo) || !std::isfinite(hi)) {
    const double k = std::round((preferred - theta) / kTwoPi);
    return theta + kTwoPi * k;
  }
  const double k_lo = std::ceil((lo - theta) / kTwoPi);
  const double k_hi = std::floor((hi - theta) / kTwoPi);
  for (double k = k_lo; k <= k_hi; k += 1.0) {
    const double value = theta + kTwoPi * k;
    if (!best || std::abs(value - preferred) < std::abs(*best - preferred)) best = value;
  }
  return best;
}

/// Of up to 8 closed-form candidates of a 6-joint arm (limits not applied), the answer of
/// solve(): each joint's turn within its limits nearest `seed` (nearest 0 without one), verified
/// by forward kinematics within `tolerance`; of those, the one nearest the seed, else the one
/// farthest from its limits (the largest smallest margin). With `first_found`, the first
/// candidate that passes (all reachable() needs). Nothing when none passes. InputError for a
/// seed that is not of 6 joints.
std::optional<JointVector> best_of_six_joint_candidates(
    const KinematicChain& chain, const IkTolerance& tolerance, const Eigen::Isometry3d& target,
    const std::array<std::array<double, 6>, 8>& candidates, int count, const JointVector* seed,
    bool first_found);

}  // namespace graspmap::detail
