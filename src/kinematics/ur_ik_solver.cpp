#include "graspmap/kinematics/ur_ik_solver.hpp"

#include <cmath>

#include "graspmap/core/error.hpp"
#include "ik_math.hpp"

namespace graspmap {
namespace {

using detail::angle_about;
using detail::fmt;
using detail::perpendicular;
using detail::screw_motion;
using detail::wrap_angle;

}  // namespace

std::optional<UrGeometry> UrIkSolver::analyse(const KinematicChain& chain, std::string* why_not,
                                              double tolerance) {
  const auto refuse = [&](const std::string& reason) -> std::optional<UrGeometry> {
    if (why_not != nullptr) *why_not = reason;
    return std::nullopt;
  };
  const auto screws = detail::revolute_screws(chain, 6, "a UR-type arm", why_not);
  if (!screws) return std::nullopt;
  UrGeometry g;
  for (std::size_t i = 0; i < 6; ++i) {
    g.w[i] = screws->direction[i];
    g.p[i] = screws->point[i];
  }
  g.a = g.w[1];
  for (const std::size_t i : {2, 3}) {
    if (g.w[i].cross(g.a).norm() > tolerance) {
      return refuse("joint " + std::to_string(i + 1) + " is not parallel to joint 2");
    }
    g.a_sign[i - 1] = g.w[i].dot(g.a) > 0 ? 1.0 : -1.0;
  }
  // Below these angles the closed form's sinusoids degenerate (the joint would not move the
  // quantity it is solved from); such arms are far from any real design.
  constexpr double kMinAngle = 1e-6;
  if (g.w[0].cross(g.a).norm() < kMinAngle) return refuse("joint 1 is parallel to joints 2-4");
  if (g.w[4].cross(g.a).norm() < kMinAngle) return refuse("joint 5 is parallel to joints 2-4");
  if (g.w[4].cross(g.w[5]).norm() < kMinAngle) return refuse("joints 5 and 6 are parallel");
  const double miss = detail::line_distance(g.p[4], g.w[4], g.p[5], g.w[5]);
  if (miss > tolerance) {
    return refuse("joint 6's axis misses joint 5's by " + fmt(miss) + " m (no wrist point)");
  }
  const Eigen::Vector3d wrist = detail::nearest_point_on_line(g.p[4], g.w[4], g.p[5], g.w[5]);
  g.upper_arm = perpendicular(g.p[2] - g.p[1], g.a).norm();
  g.forearm = perpendicular(g.p[3] - g.p[2], g.a).norm();
  if (g.upper_arm <= tolerance) return refuse("the axes of joints 2 and 3 coincide");
  if (g.forearm <= tolerance) return refuse("the axes of joints 3 and 4 coincide");
  g.home = chain.forward(chain.zero());
  g.wrist_in_tip = g.home.inverse() * wrist;
  g.axis6_in_tip = g.home.linear().transpose() * g.w[5];
  g.wrist_offset = (wrist - g.p[0]).dot(g.a);

  // The point C of axis 1 nearest axis 2, and the distance e of the two axes.
  g.reach_center = detail::nearest_point_on_line(g.p[0], g.w[0], g.p[1], g.a);
  const double e = detail::line_distance(g.p[0], g.w[0], g.p[1], g.a);
  const double h = (wrist - g.reach_center).dot(g.a);
  const double l3 = perpendicular(wrist - g.p[3], g.a).norm();
  g.reach_radius =
      std::hypot(h, e + g.upper_arm + g.forearm + l3) + (g.home.translation() - wrist).norm();
  for (int i = 0; i < 6; ++i) {
    g.lower[static_cast<std::size_t>(i)] = chain.lower()[i];
    g.upper[static_cast<std::size_t>(i)] = chain.upper()[i];
  }
  return g;
}

UrIkSolver::UrIkSolver(const KinematicChain& chain, IkTolerance tolerance)
    : chain_(chain), tolerance_(tolerance) {
  std::string why_not;
  const auto geometry = analyse(chain_, &why_not);
  if (!geometry) {
    throw InputError(chain_.model().source() + ": chain " + chain_.base_link() + " -> " +
                     chain_.tip_link() + " is not a UR-type arm: " + why_not);
  }
  geometry_ = *geometry;
}

UrSolutions UrIkSolver::all_solutions(const Eigen::Isometry3d& tip_in_base) const {
  const UrGeometry& g = geometry_;
  UrSolutions out;
  const Eigen::Vector3d wrist = tip_in_base * g.wrist_in_tip;
  const Eigen::Vector3d z6 = tip_in_base.linear() * g.axis6_in_tip;
  const Eigen::Matrix3d tip_to_home = g.home.linear() * tip_in_base.linear().transpose();
  const Eigen::Isometry3d target_over_home = tip_in_base * g.home.inverse();
  const Eigen::Vector3d& a = g.a;
  const Eigen::Vector3d& w1 = g.w[0];
  const Eigen::Vector3d& w5 = g.w[4];
  const Eigen::Vector3d& w6 = g.w[5];

  // (1) Joint 1 turns a into a1(q1) = a_par + cos q1 a_perp + sin q1 (w1 x a); joints 2-4 keep
  // the wrist point's component along a1, so (X - p1) . a1(q1) = wrist_offset.
  const Eigen::Vector3d a_par = a.dot(w1) * w1;
  const Eigen::Vector3d a_perp = a - a_par;
  const Eigen::Vector3d a_cross = w1.cross(a);
  std::array<double, 2> q1s;
  const int n1 = detail::shoulder_angles(w1, g.p[0], a, wrist, g.wrist_offset, q1s);
  // (2) a1 . z6 = a . e^{w5 q5} w6: joints 2-4 turn about a and joint 6 about its own axis.
  const Eigen::Vector3d w6_par = w6.dot(w5) * w5;
  const Eigen::Vector3d w6_perp = w6 - w6_par;
  const Eigen::Vector3d w5_cross_w6 = w5.cross(w6);
  for (int i1 = 0; i1 < n1; ++i1) {
    const double q1 = q1s[static_cast<std::size_t>(i1)];
    const Eigen::Vector3d a1 = a_par + std::cos(q1) * a_perp + std::sin(q1) * a_cross;
    std::array<double, 2> q5s;
    const int n5 =
        detail::sinusoid_zeros(a.dot(w5_cross_w6), a.dot(w6_perp), a.dot(w6_par) - a1.dot(z6), q5s);
    for (int i5 = 0; i5 < n5; ++i5) {
      const double q5 = q5s[static_cast<std::size_t>(i5)];
      // (3) R6^T R5^T a = R_home R_tip^T a1: q6 turns v onto u about w6.
      const Eigen::Vector3d u = perpendicular(Eigen::AngleAxisd(-q5, w5) * a, w6);
      const Eigen::Vector3d v = perpendicular(tip_to_home * a1, w6);
      // Axis 6 parallel to a: q6 and q2 + q3 + q4 turn about the same direction; take q6 = 0.
      const double q6 = u.norm() > 1e-9 && v.norm() > 1e-9 ? angle_about(w6, v, u) : 0.0;
      // (4) What joints 2-4 must do: a planar motion about a.
      const Eigen::Isometry3d planar = screw_motion(w1, g.p[0], -q1) * target_over_home *
                                       screw_motion(w6, g.p[5], -q6) *
                                       screw_motion(w5, g.p[4], -q5);
      const Eigen::Vector3d e = perpendicular(g.p[2] - g.p[1], a).normalized();
      const double sum = angle_about(a, e, perpendicular(planar.linear() * e, a));
      // Joint 4's axis point moves only with joints 2 and 3: the law of cosines at joint 3.
      const Eigen::Vector3d target4 = planar * g.p[3];
      const Eigen::Vector3d u3 = perpendicular(g.p[3] - g.p[2], a);
      const Eigen::Vector3d v3 = perpendicular(g.p[1] - g.p[2], a);
      const double reach = perpendicular(target4 - g.p[1], a).squaredNorm();
      const double cos_elbow =
          (u3.squaredNorm() + v3.squaredNorm() - reach) / (2.0 * g.upper_arm * g.forearm);
      if (cos_elbow < -1.0 || cos_elbow > 1.0) continue;
      const double phi = angle_about(a, u3, v3);
      const double bend = std::acos(cos_elbow);
      for (int i3 = 0; i3 < 2; ++i3) {
        const double alpha3 = phi - (i3 == 0 ? bend : -bend);  // turn about a
        const Eigen::Vector3d moved4 = g.p[2] + Eigen::AngleAxisd(alpha3, a) * (g.p[3] - g.p[2]);
        const double alpha2 =
            angle_about(a, perpendicular(moved4 - g.p[1], a), perpendicular(target4 - g.p[1], a));
        const double alpha4 = sum - alpha2 - alpha3;
        auto& q = out.q[static_cast<std::size_t>(out.count)];
        q = {q1,
             wrap_angle(g.a_sign[0] * alpha2),
             wrap_angle(g.a_sign[1] * alpha3),
             wrap_angle(g.a_sign[2] * alpha4),
             q5,
             wrap_angle(q6)};
        out.configuration[static_cast<std::size_t>(out.count)] = i1 | (i5 << 1) | (i3 << 2);
        ++out.count;
      }
    }
  }
  return out;
}

bool UrIkSolver::reachable(const Eigen::Isometry3d& tip_in_base, IkScratch&) const {
  const UrSolutions solutions = all_solutions(tip_in_base);
  return detail::best_of_six_joint_candidates(chain_, tolerance_, tip_in_base, solutions.q,
                                              solutions.count, nullptr, true)
      .has_value();
}

std::optional<JointVector> UrIkSolver::solve(const Eigen::Isometry3d& tip_in_base, IkScratch&,
                                             const JointVector* seed) const {
  const UrSolutions solutions = all_solutions(tip_in_base);
  return detail::best_of_six_joint_candidates(chain_, tolerance_, tip_in_base, solutions.q,
                                              solutions.count, seed, false);
}

}  // namespace graspmap
