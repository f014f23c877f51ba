#include "graspmap/kinematics/spherical_wrist_ik_solver.hpp"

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

/// The distance of point x from the line through p along the unit vector w.
double distance_from_line(const Eigen::Vector3d& x, const Eigen::Vector3d& p,
                          const Eigen::Vector3d& w) {
  return perpendicular(x - p, w).norm();
}

}  // namespace

std::optional<SphericalWristGeometry> SphericalWristIkSolver::analyse(const KinematicChain& chain,
                                                                      std::string* why_not,
                                                                      double tolerance) {
  const auto refuse = [&](const std::string& reason) -> std::optional<SphericalWristGeometry> {
    if (why_not != nullptr) *why_not = reason;
    return std::nullopt;
  };
  const auto screws = detail::revolute_screws(chain, 6, "a spherical-wrist arm", why_not);
  if (!screws) return std::nullopt;
  SphericalWristGeometry g;
  for (std::size_t i = 0; i < 6; ++i) {
    g.w[i] = screws->direction[i];
    g.p[i] = screws->point[i];
  }
  g.a = g.w[1];
  if (g.w[2].cross(g.a).norm() > tolerance) return refuse("joint 3 is not parallel to joint 2");
  g.a_sign3 = g.w[2].dot(g.a) > 0 ? 1.0 : -1.0;
  // Below these angles the closed form degenerates (joint 1 would not move X across a, or the
  // wrist's subproblem would have no unique pair of axes); no real arm is built so.
  constexpr double kMinAngle = 1e-6;
  if (g.w[0].cross(g.a).norm() < kMinAngle) return refuse("joint 1 is parallel to joints 2-3");
  if (g.w[3].cross(g.w[4]).norm() < kMinAngle) return refuse("joints 4 and 5 are parallel");
  if (g.w[4].cross(g.w[5]).norm() < kMinAngle) return refuse("joints 5 and 6 are parallel");
  const double miss45 = detail::line_distance(g.p[3], g.w[3], g.p[4], g.w[4]);
  if (miss45 > tolerance) {
    return refuse("joint 5's axis misses joint 4's by " + fmt(miss45) + " m (no wrist point)");
  }
  g.wrist = detail::nearest_point_on_line(g.p[3], g.w[3], g.p[4], g.w[4]);
  const double miss6 = distance_from_line(g.wrist, g.p[5], g.w[5]);
  if (miss6 > tolerance) {
    return refuse("joint 6's axis misses the point where joints 4 and 5 meet by " + fmt(miss6) +
                  " m (no spherical wrist)");
  }
  g.upper_arm = perpendicular(g.p[2] - g.p[1], g.a).norm();
  g.forearm = distance_from_line(g.wrist, g.p[2], g.a);
  if (g.upper_arm <= tolerance) return refuse("the axes of joints 2 and 3 coincide");
  if (g.forearm <= tolerance) return refuse("the wrist point lies on joint 3's axis");
  g.home = chain.forward(chain.zero());
  g.wrist_in_tip = g.home.inverse() * g.wrist;
  g.wrist_offset = (g.wrist - g.p[0]).dot(g.a);

  // X - C = R_1 [(P_2 - C) + R_2 ((P_3 - P_2) + R_3 (X_0 - P_3))] with P_2, P_3 the feet of the
  // common perpendiculars: the first two terms and X_0 - P_3 less its part h along a are
  // perpendicular to a, which R_2 and R_3 keep, so |X - C|^2 <= (e + upper + fore)^2 + h^2.
  g.reach_center = detail::nearest_point_on_line(g.p[0], g.w[0], g.p[1], g.a);
  const double e = detail::line_distance(g.p[0], g.w[0], g.p[1], g.a);
  const double h = (g.wrist - g.reach_center).dot(g.a);
  g.reach_radius =
      std::hypot(h, e + g.upper_arm + g.forearm) + (g.home.translation() - g.wrist).norm();
  return g;
}

SphericalWristIkSolver::SphericalWristIkSolver(const KinematicChain& chain, IkTolerance tolerance)
    : chain_(chain), tolerance_(tolerance) {
  std::string why_not;
  const auto geometry = analyse(chain_, &why_not);
  if (!geometry) {
    throw InputError(chain_.model().source() + ": chain " + chain_.base_link() + " -> " +
                     chain_.tip_link() +
                     " is not a 6-joint arm with a spherical wrist: " + why_not);
  }
  geometry_ = *geometry;
}

SphericalWristSolutions SphericalWristIkSolver::all_solutions(
    const Eigen::Isometry3d& tip_in_base) const {
  const SphericalWristGeometry& g = geometry_;
  SphericalWristSolutions out;
  const Eigen::Vector3d wrist = tip_in_base * g.wrist_in_tip;
  const Eigen::Matrix3d target_over_home = tip_in_base.linear() * g.home.linear().transpose();
  const Eigen::Vector3d& a = g.a;
  const Eigen::Vector3d& w1 = g.w[0];
  const Eigen::Vector3d& w4 = g.w[3];
  const Eigen::Vector3d& w5 = g.w[4];
  const Eigen::Vector3d& w6 = g.w[5];

  // (1) Joints 2 and 3 keep X's component along joint 1's turn of a.
  std::array<double, 2> q1s;
  const int n1 = detail::shoulder_angles(w1, g.p[0], a, wrist, g.wrist_offset, q1s);

  // (3) The wrist as Paden-Kahan subproblem 2: e^{w4 q4} e^{w5 q5} w6 = u has z = e^{w5 q5} w6
  // = alpha w4 + beta w5 + gamma (w4 x w5) with z . w4 = u . w4, z . w5 = w6 . w5, |z| = 1.
  const double k45 = w4.dot(w5);
  const Eigen::Vector3d n45 = w4.cross(w5);
  const double c5 = w6.dot(w5);
  const Eigen::Vector3d v6 = perpendicular(w5, w6).normalized();  // w5 is not along w6

  // X before joint 1's turn, and the planar 2R arm of joints 2 and 3 about a.
  const Eigen::Vector3d u3 = perpendicular(g.wrist - g.p[2], a);
  const Eigen::Vector3d v3 = perpendicular(g.p[1] - g.p[2], a);
  const double phi = angle_about(a, u3, v3);
  for (int i1 = 0; i1 < n1; ++i1) {
    const double q1 = q1s[static_cast<std::size_t>(i1)];
    const Eigen::Vector3d x1 = screw_motion(w1, g.p[0], -q1) * wrist;
    // (2) The law of cosines at joint 3: |X - axis 2|^2 = |u3|^2 + |v3|^2 - 2 u3' . v3.
    const Eigen::Vector3d to_x = perpendicular(x1 - g.p[1], a);
    const double cos_elbow = (u3.squaredNorm() + v3.squaredNorm() - to_x.squaredNorm()) /
                             (2.0 * g.upper_arm * g.forearm);
    if (cos_elbow < -1.0 || cos_elbow > 1.0) continue;
    const double bend = std::acos(cos_elbow);
    for (int i3 = 0; i3 < 2; ++i3) {
      const double alpha3 = phi - (i3 == 0 ? bend : -bend);  // turn about a
      const Eigen::Vector3d moved = g.p[2] + Eigen::AngleAxisd(alpha3, a) * (g.wrist - g.p[2]);
      const double alpha2 = angle_about(a, perpendicular(moved - g.p[1], a), to_x);
      // R_4 R_5 R_6 = (R_1 R_2 R_3)^T R_target R_home^T.
      const Eigen::Matrix3d arm =
          (Eigen::AngleAxisd(q1, w1) * Eigen::AngleAxisd(alpha2, a) * Eigen::AngleAxisd(alpha3, a))
              .toRotationMatrix();
      const Eigen::Matrix3d rest = arm.transpose() * target_over_home;
      const Eigen::Vector3d u = rest * w6;
      const double c4 = u.dot(w4);
      const double alpha = (c4 - k45 * c5) / (1.0 - k45 * k45);
      const double beta = (c5 - k45 * c4) / (1.0 - k45 * k45);
      double gamma2 =
          (1.0 - alpha * alpha - beta * beta - 2.0 * alpha * beta * k45) / n45.squaredNorm();
      // Rounding turns the tangency (axis 6 on axis 4's cone boundary) slightly negative.
      if (gamma2 < 0.0 && gamma2 > -1e-12) gamma2 = 0.0;
      if (gamma2 < 0.0) continue;
      const double gamma = std::sqrt(gamma2);
      for (int i5 = 0; i5 < 2; ++i5) {
        const Eigen::Vector3d z = alpha * w4 + beta * w5 + (i5 == 0 ? gamma : -gamma) * n45;
        const double q5 = angle_about(w5, perpendicular(w6, w5), perpendicular(z, w5));
        // Axis 6 along axis 4 (both perpendiculars vanish): q4 and q6 trade off; q4 = 0.
        const double q4 = angle_about(w4, perpendicular(z, w4), perpendicular(u, w4));
        const Eigen::Matrix3d r6 =
            (Eigen::AngleAxisd(q4, w4) * Eigen::AngleAxisd(q5, w5)).toRotationMatrix().transpose() *
            rest;
        const double q6 = angle_about(w6, v6, perpendicular(r6 * v6, w6));
        auto& q = out.q[static_cast<std::size_t>(out.count)];
        q = {q1,
             wrap_angle(alpha2),
             wrap_angle(g.a_sign3 * alpha3),
             wrap_angle(q4),
             wrap_angle(q5),
             wrap_angle(q6)};
        out.configuration[static_cast<std::size_t>(out.count)] = i1 | (i3 << 1) | (i5 << 2);
        ++out.count;
      }
    }
  }
  return out;
}

bool SphericalWristIkSolver::reachable(const Eigen::Isometry3d& tip_in_base, IkScratch&) const {
  const SphericalWristSolutions solutions = all_solutions(tip_in_base);
  return detail::best_of_six_joint_candidates(chain_, tolerance_, tip_in_base, solutions.q,
                                              solutions.count, nullptr, true)
      .has_value();
}

std::optional<JointVector> SphericalWristIkSolver::solve(const Eigen::Isometry3d& tip_in_base,
                                                         IkScratch&,
                                                         const JointVector* seed) const {
  const SphericalWristSolutions solutions = all_solutions(tip_in_base);
  return detail::best_of_six_joint_candidates(chain_, tolerance_, tip_in_base, solutions.q,
                                              solutions.count, seed, false);
}

}  // namespace graspmap
