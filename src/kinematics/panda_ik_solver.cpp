#include "graspmap/kinematics/panda_ik_solver.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "graspmap/core/error.hpp"
#include "ik_math.hpp"

namespace graspmap {
namespace {

using detail::angle_about;
using detail::fmt;
using detail::perpendicular;
using detail::screw_motion;
using detail::wrap_angle;

/// |W(q7) - S|^2 = c + b cos q7 + a sin q7: W turns on a circle about axis 7 as q7 changes.
struct ReachSinusoid {
  double a = 0, b = 0, c = 0;
};

ReachSinusoid reach_sinusoid(const PandaGeometry& g, const Eigen::Isometry3d& tip_over_home) {
  const Eigen::Vector3d& w7 = g.w[6];
  const Eigen::Vector3d r = g.wrist - g.p[6];
  const Eigen::Vector3d a0 = tip_over_home * (g.p[6] + r.dot(w7) * w7) - g.shoulder;
  const Eigen::Vector3d a1 = tip_over_home.linear() * perpendicular(r, w7);
  const Eigen::Vector3d a2 = -(tip_over_home.linear() * w7.cross(r));
  return {2.0 * a0.dot(a2), 2.0 * a0.dot(a1), a0.squaredNorm() + a1.squaredNorm()};
}

}  // namespace

namespace detail {

/// The q7 values the sweep solves at: the q7 range (continuous joints: one turn) cut to where
/// |W(q7) - S|^2 = c + b cos q7 + a sin q7 lies within the elbow's range [lo, hi] (elsewhere no
/// q7 solves), then `count` evenly spaced midpoints over what is left, count = kSweepSamples x the
/// fraction left, at least kMinSweepSamples: a frame whose feasible q7 set is narrow (near the
/// workspace border) is sampled as densely as a wide one, not skipped between two samples.
class Q7Sweep {
 public:
  Q7Sweep(const PandaGeometry& g, const ReachSinusoid& reach, double lo, double hi) {
    const double lower = std::isfinite(g.lower[6]) ? g.lower[6] : -detail::kPi;
    const double upper = std::isfinite(g.upper[6]) ? g.upper[6] : detail::kPi;
    const double amplitude = std::hypot(reach.a, reach.b);
    if (amplitude < 1e-12) {
      if (reach.c >= lo && reach.c <= hi) add(lower, upper);
    } else {
      // c + A cos(q7 - phase) in [lo, hi]: cos(theta) in [alpha, beta], theta = q7 - phase, i.e.
      // theta in [acos beta, acos alpha] or [-acos alpha, -acos beta] (mod 2 pi).
      const double phase = std::atan2(reach.a, reach.b);
      const double alpha = std::clamp((lo - reach.c) / amplitude, -1.0, 1.0);
      const double beta = std::clamp((hi - reach.c) / amplitude, -1.0, 1.0);
      if (alpha <= beta) {
        const double inner = std::acos(beta), outer = std::acos(alpha);
        for (int k = -2; k <= 2; ++k) {
          const double shift = phase + k * 2.0 * detail::kPi;
          if (inner <= 0.0) {  // the two arcs meet at theta = 0
            clip(shift - outer, shift + outer, lower, upper);
          } else {
            clip(shift + inner, shift + outer, lower, upper);
            clip(shift - outer, shift - inner, lower, upper);
          }
        }
      }
    }
    double length = 0.0;
    for (int i = 0; i < intervals_; ++i) length += end_[i] - begin_[i];
    length_ = length;
    if (length <= 0.0) return;
    count_ = std::clamp(
        static_cast<int>(std::ceil(PandaIkSolver::kSweepSamples * length / (upper - lower) - 1e-9)),
        PandaIkSolver::kMinSweepSamples, PandaIkSolver::kSweepSamples);
  }
  int count() const { return count_; }
  /// The distance between neighbouring samples.
  double spacing() const { return count_ > 0 ? length_ / count_ : 0.0; }
  /// Sample j of count(): the midpoint of the j-th of count() equal parts of the feasible set.
  double value(int j) const {
    double at = (j + 0.5) * length_ / count_;
    for (int i = 0; i < intervals_; ++i) {
      const double width = end_[i] - begin_[i];
      if (at <= width || i + 1 == intervals_) return begin_[i] + std::min(at, width);
      at -= width;
    }
    return 0.0;  // not reached: count() is 0 without intervals
  }

 private:
  void clip(double begin, double end, double lower, double upper) {
    begin = std::max(begin, lower);
    end = std::min(end, upper);
    if (end > begin) add(begin, end);
  }
  void add(double begin, double end) {
    if (intervals_ < kMaxIntervals) {
      begin_[intervals_] = begin;
      end_[intervals_] = end;
      ++intervals_;
    }
  }
  static constexpr int kMaxIntervals = 10;
  std::array<double, kMaxIntervals> begin_{};
  std::array<double, kMaxIntervals> end_{};
  int intervals_ = 0;
  int count_ = 0;
  double length_ = 0.0;
};

}  // namespace detail

std::optional<PandaGeometry> PandaIkSolver::analyse(const KinematicChain& chain,
                                                    std::string* why_not, double tolerance) {
  const auto refuse = [&](const std::string& reason) -> std::optional<PandaGeometry> {
    if (why_not != nullptr) *why_not = reason;
    return std::nullopt;
  };
  const auto screws = detail::revolute_screws(chain, 7, "a Panda-type arm", why_not);
  if (!screws) return std::nullopt;
  PandaGeometry g;
  for (std::size_t i = 0; i < 7; ++i) {
    g.w[i] = screws->direction[i];
    g.p[i] = screws->point[i];
  }
  constexpr double kMinAngle = 1e-6;  // below it the subproblems degenerate
  for (const std::size_t i : {0, 1, 4}) {
    if (g.w[i].cross(g.w[i + 1]).norm() < kMinAngle) {
      return refuse("joints " + std::to_string(i + 1) + " and " + std::to_string(i + 2) +
                    " are parallel");
    }
  }
  const double miss12 = detail::line_distance(g.p[0], g.w[0], g.p[1], g.w[1]);
  if (miss12 > tolerance) {
    return refuse("joint 2's axis misses joint 1's by " + fmt(miss12) +
                  " m (no spherical shoulder)");
  }
  g.shoulder = detail::nearest_point_on_line(g.p[0], g.w[0], g.p[1], g.w[1]);
  const double miss3 = perpendicular(g.shoulder - g.p[2], g.w[2]).norm();
  if (miss3 > tolerance) {
    return refuse("joint 3's axis misses the shoulder by " + fmt(miss3) +
                  " m (no spherical shoulder)");
  }
  const double miss56 = detail::line_distance(g.p[4], g.w[4], g.p[5], g.w[5]);
  if (miss56 > tolerance) {
    return refuse("joint 6's axis misses joint 5's by " + fmt(miss56) + " m (no wrist point)");
  }
  g.wrist = detail::nearest_point_on_line(g.p[4], g.w[4], g.p[5], g.w[5]);
  const Eigen::Vector3d& w4 = g.w[3];
  const Eigen::Vector3d u = perpendicular(g.wrist - g.p[3], w4);
  const Eigen::Vector3d v = perpendicular(g.shoulder - g.p[3], w4);
  if (u.norm() <= tolerance || v.norm() <= tolerance) {
    return refuse("joint 4's axis passes through the shoulder or the wrist point (no elbow)");
  }
  g.home = chain.forward(chain.zero());
  for (int i = 0; i < 7; ++i) {
    g.lower[static_cast<std::size_t>(i)] = chain.lower()[i];
    g.upper[static_cast<std::size_t>(i)] = chain.upper()[i];
  }
  // |W - S|^2 = h^2 + |u|^2 + |v|^2 - 2 |u| |v| cos(phi0 - q4): extremes at the limits of q4 or
  // where the cosine is +-1 inside them.
  const double h = (g.wrist - g.p[3]).dot(w4) - (g.shoulder - g.p[3]).dot(w4);
  const double phi0 = angle_about(w4, u, v);
  const auto reach = [&](double q4) {
    return std::sqrt(std::max(0.0, h * h + u.squaredNorm() + v.squaredNorm() -
                                       2.0 * u.norm() * v.norm() * std::cos(phi0 - q4)));
  };
  const double lo = std::isfinite(g.lower[3]) ? g.lower[3] : -detail::kPi;
  const double hi = std::isfinite(g.upper[3]) ? g.upper[3] : detail::kPi;
  g.min_reach = std::min(reach(lo), reach(hi));
  g.max_reach = std::max(reach(lo), reach(hi));
  for (double k = std::ceil((lo - phi0) / detail::kPi); phi0 + k * detail::kPi <= hi; k += 1.0) {
    g.min_reach = std::min(g.min_reach, reach(phi0 + k * detail::kPi));
    g.max_reach = std::max(g.max_reach, reach(phi0 + k * detail::kPi));
  }
  return g;
}

PandaIkSolver::PandaIkSolver(const KinematicChain& chain, IkTolerance tolerance)
    : chain_(chain), tolerance_(tolerance) {
  std::string why_not;
  const auto geometry = analyse(chain_, &why_not);
  if (!geometry) {
    throw InputError(chain_.model().source() + ": chain " + chain_.base_link() + " -> " +
                     chain_.tip_link() + " is not a Panda-type arm: " + why_not);
  }
  geometry_ = *geometry;
  // The closed form's constants, computed by the same expressions it used per call.
  const PandaGeometry& g = geometry_;
  Constants& k = constants_;
  k.home_inverse = g.home.inverse();
  const Eigen::Vector3d& w4 = g.w[3];
  const Eigen::Vector3d u = perpendicular(g.wrist - g.p[3], w4);
  const Eigen::Vector3d v = perpendicular(g.shoulder - g.p[3], w4);
  k.h = (g.wrist - g.p[3]).dot(w4) - (g.shoulder - g.p[3]).dot(w4);
  k.uv_squared = u.squaredNorm() + v.squaredNorm();
  k.uv_twice = 2.0 * u.norm() * v.norm();
  k.phi0 = angle_about(w4, u, v);
  k.e6 = perpendicular(g.w[4], g.w[5]).normalized();
  k.e3 = perpendicular(g.w[0], g.w[2]).norm() > 1e-6 ? perpendicular(g.w[0], g.w[2]).normalized()
                                                     : perpendicular(g.w[1], g.w[2]).normalized();
  k.b12 = g.w[0].dot(g.w[1]);
  k.w1xw2 = g.w[0].cross(g.w[1]);
  k.w5_dot_w6 = g.w[4].dot(g.w[5]);
  k.w6_across_w5 = perpendicular(g.w[5], g.w[4]);
  k.w3_across_w2 = perpendicular(g.w[2], g.w[1]);
  // Axis 7 and a direction across it, in the tip frame (for q7_hint).
  roll_axis_ = geometry_.home.linear().transpose() * geometry_.w[6];
  roll_reference_ = perpendicular(Eigen::Vector3d::UnitX(), roll_axis_).norm() > 0.5
                        ? perpendicular(Eigen::Vector3d::UnitX(), roll_axis_).normalized()
                        : perpendicular(Eigen::Vector3d::UnitY(), roll_axis_).normalized();
}

PandaSolutions PandaIkSolver::solutions_at(const Eigen::Isometry3d& tip_in_base, double q7) const {
  return solutions_below(tip_in_base, q7, std::numeric_limits<double>::infinity());
}

double PandaIkSolver::joint_violation(int joint, double x) const {
  const auto i = static_cast<std::size_t>(joint);
  const double lo = geometry_.lower[i], hi = geometry_.upper[i];
  if (!std::isfinite(lo) || !std::isfinite(hi)) return -std::numeric_limits<double>::infinity();
  // The nearest turn of the angle to the range's middle decides.
  const double mid = 0.5 * (lo + hi);
  const double turned = mid + wrap_angle(x - mid);
  return std::max(lo - turned, turned - hi);
}

PandaSolutions PandaIkSolver::solutions_below(const Eigen::Isometry3d& tip_in_base, double q7,
                                              double prune_above) const {
  const PandaGeometry& g = geometry_;
  PandaSolutions out;
  // A branch is dropped as soon as one of its joints is further than prune_above outside its
  // limits: the computation of the solutions kept is unchanged, so they are bit for bit the same.
  const auto pruned = [&](int joint, double x) { return joint_violation(joint, x) > prune_above; };
  const Constants& k = constants_;
  // Joints 1-6 must produce T6 = T home^-1 e^{-xi7 q7}.
  const Eigen::Isometry3d t6 = tip_in_base * k.home_inverse * screw_motion(g.w[6], g.p[6], -q7);
  const Eigen::Matrix3d& q_rot = t6.linear();
  const Eigen::Vector3d target = t6 * g.wrist - g.shoulder;
  const Eigen::Vector3d& w1 = g.w[0];
  const Eigen::Vector3d& w2 = g.w[1];
  const Eigen::Vector3d& w3 = g.w[2];
  const Eigen::Vector3d& w4 = g.w[3];
  const Eigen::Vector3d& w5 = g.w[4];
  const Eigen::Vector3d& w6 = g.w[5];
  // (1) The elbow: |e^{xi4 q4} W - S| = |target|, about axis 4 (Paden-Kahan 3).
  const double h = k.h;
  const double planar = target.squaredNorm() - h * h;
  if (planar < 0.0) return out;
  const double cos_bend = (k.uv_squared - planar) / k.uv_twice;
  if (cos_bend < -1.0 || cos_bend > 1.0) return out;
  const double phi0 = k.phi0;
  const double bend = std::acos(cos_bend);
  const double d = target.norm();
  if (d < 1e-12) return out;
  const Eigen::Vector3d n = target / d;
  const Eigen::Vector3d& e6 = k.e6;
  const Eigen::Vector3d& e3 = k.e3;
  const double b12 = k.b12;
  const Eigen::Vector3d& w1xw2 = k.w1xw2;
  for (int i4 = 0; i4 < 2; ++i4) {
    const double q4 = wrap_angle(phi0 - (i4 == 0 ? bend : -bend));
    if (pruned(3, q4)) continue;
    const Eigen::Matrix3d r4 = Eigen::AngleAxisd(q4, w4).toRotationMatrix();
    const Eigen::Vector3d moved = g.p[3] + r4 * (g.wrist - g.p[3]) - g.shoulder;
    // (2) R_s = Rot(n, phi) R_0 with R_0 the shortest turn of `moved` onto `target`.
    const Eigen::Matrix3d r0 = Eigen::Quaterniond::FromTwoVectors(moved, target).toRotationMatrix();
    const Eigen::Vector3d x = r0 * r4 * w5;
    const Eigen::Vector3d y = q_rot * w6;
    const Eigen::Vector3d x_par = x.dot(n) * n;
    std::array<double, 2> phis;
    const int n_phi = detail::sinusoid_zeros(n.cross(x).dot(y), (x - x_par).dot(y),
                                             x_par.dot(y) - k.w5_dot_w6, phis);
    for (int ip = 0; ip < n_phi; ++ip) {
      const Eigen::Matrix3d rs =
          Eigen::AngleAxisd(phis[static_cast<std::size_t>(ip)], n).toRotationMatrix() * r0;
      const Eigen::Matrix3d r56 = r4.transpose() * rs.transpose() * q_rot;
      // (3) R56 = Rot(w5, q5) Rot(w6, q6).
      const double q5 = angle_about(w5, k.w6_across_w5, perpendicular(r56 * w6, w5));
      if (pruned(4, q5)) continue;
      const Eigen::Matrix3d r6 = Eigen::AngleAxisd(-q5, w5).toRotationMatrix() * r56;
      const double q6 = angle_about(w6, e6, perpendicular(r6 * e6, w6));
      if (pruned(5, q6)) continue;
      // (4) Rot(w1, q1) Rot(w2, q2) w3 = R_s w3 (Paden-Kahan 2): c = Rot(w2, q2) w3 has
      // c . w2 = w3 . w2, c . w1 = t . w1 and |c| = 1.
      const Eigen::Vector3d t = rs * w3;
      const double alpha = (w1.dot(t) - b12 * w2.dot(w3)) / (1.0 - b12 * b12);
      const double beta = (w2.dot(w3) - b12 * w1.dot(t)) / (1.0 - b12 * b12);
      double gamma2 =
          (1.0 - alpha * alpha - beta * beta - 2.0 * alpha * beta * b12) / w1xw2.squaredNorm();
      if (gamma2 < 0.0) {
        if (gamma2 < -1e-12) continue;
        gamma2 = 0.0;
      }
      for (int is = 0; is < 2; ++is) {
        const double gamma = (is == 0 ? 1.0 : -1.0) * std::sqrt(gamma2);
        const Eigen::Vector3d c = alpha * w1 + beta * w2 + gamma * w1xw2;
        const double q2 = angle_about(w2, k.w3_across_w2, perpendicular(c, w2));
        if (pruned(1, q2)) continue;
        const double q1 = angle_about(w1, perpendicular(c, w1), perpendicular(t, w1));
        if (pruned(0, q1)) continue;
        const Eigen::Matrix3d r3 = Eigen::AngleAxisd(-q2, w2).toRotationMatrix() *
                                   Eigen::AngleAxisd(-q1, w1).toRotationMatrix() * rs;
        const double q3 = angle_about(w3, e3, perpendicular(r3 * e3, w3));
        if (pruned(2, q3)) continue;
        out.q[static_cast<std::size_t>(out.count)] = {q1, q2, q3, q4, q5, q6, q7};
        out.configuration[static_cast<std::size_t>(out.count)] = i4 | (ip << 1) | (is << 2);
        ++out.count;
      }
    }
  }
  return out;
}

double PandaIkSolver::least_violation(const PandaSolutions& solutions) const {
  double best = kNoSolution;
  for (int k = 0; k < solutions.count; ++k) {
    double worst = -std::numeric_limits<double>::infinity();
    for (int i = 0; i < 7; ++i)
      worst = std::max(
          worst, joint_violation(
                     i, solutions.q[static_cast<std::size_t>(k)][static_cast<std::size_t>(i)]));
    best = std::min(best, worst);
  }
  return best;
}

double PandaIkSolver::limit_violation(const Eigen::Isometry3d& tip_in_base, double q7) const {
  return least_violation(solutions_at(tip_in_base, q7));
}

template <class Visit>
bool PandaIkSolver::refine(const Eigen::Isometry3d& tip_in_base, const detail::Q7Sweep& q7s,
                           const SweepNearest& nearest, const JointVector* preferred,
                           const Visit& visit) const {
  if (nearest.sample < 0 || !(nearest.violation < kRefineBelow)) return false;
  const int best_j = nearest.sample;
  const double lower = std::isfinite(geometry_.lower[6]) ? geometry_.lower[6] : -detail::kPi;
  const double upper = std::isfinite(geometry_.upper[6]) ? geometry_.upper[6] : detail::kPi;
  const double at = q7s.value(best_j);
  const double spacing = q7s.spacing();
  // Golden-section search of the smallest violation between the neighbouring samples (clipped to
  // q7's limits, which are tried themselves first: feasible sets often end on them).
  for (const double end : {lower, upper}) {
    if (std::abs(end - at) <= spacing && limit_violation(tip_in_base, end) <= 0.0 &&
        for_each_verified(tip_in_base, end, preferred, visit))
      return true;
  }
  double a = std::max(lower, at - spacing), b = std::min(upper, at + spacing);
  constexpr double kInverseGolden = 0.6180339887498949;
  double x1 = b - kInverseGolden * (b - a), x2 = a + kInverseGolden * (b - a);
  double f1 = limit_violation(tip_in_base, x1), f2 = limit_violation(tip_in_base, x2);
  for (int iteration = 0; iteration < kRefineIterations; ++iteration) {
    if (f1 <= 0.0 && for_each_verified(tip_in_base, x1, preferred, visit)) return true;
    if (f2 <= 0.0 && for_each_verified(tip_in_base, x2, preferred, visit)) return true;
    if (f1 < f2) {
      b = x2;
      x2 = x1;
      f2 = f1;
      x1 = b - kInverseGolden * (b - a);
      f1 = limit_violation(tip_in_base, x1);
    } else {
      a = x1;
      x1 = x2;
      f1 = f2;
      x2 = a + kInverseGolden * (b - a);
      f2 = limit_violation(tip_in_base, x2);
    }
  }
  return false;
}

template <class Visit>
bool PandaIkSolver::for_each_verified(const Eigen::Isometry3d& tip_in_base, double q7,
                                      const JointVector* preferred, const Visit& visit,
                                      SweepNearest* nearest, int sample) const {
  // Only solutions within the limits are visited, and the sweep's nearest sample matters only
  // below kRefineBelow and below the nearest so far: a branch further outside the limits than
  // that cannot change either (the 1e-9 keeps the borderline ones for within_turns to decide).
  double prune_above = 1e-9;
  if (nearest != nullptr)
    prune_above = std::max(prune_above, std::min(nearest->violation, kRefineBelow));
  const PandaSolutions solutions = solutions_below(tip_in_base, q7, prune_above);
  if (nearest != nullptr) {
    // Ties go to the lower sample, as in a sweep in order: they are common (the violation is
    // often symmetric about a q7, equal to the last bit at two samples), and the refinement
    // searches next to the sample chosen, so a warm start's order must not choose another.
    const double violation = least_violation(solutions);
    if (violation < nearest->violation ||
        (violation == nearest->violation && sample < nearest->sample))
      *nearest = {sample, violation};
  }
  JointVector q(7);
  for (int k = 0; k < solutions.count; ++k) {
    bool inside = true;
    for (int i = 0; i < 7 && inside; ++i) {
      const auto u = static_cast<std::size_t>(i);
      const auto value = detail::within_turns(
          wrap_angle(solutions.q[static_cast<std::size_t>(k)][u]), geometry_.lower[u],
          geometry_.upper[u], preferred != nullptr ? (*preferred)[i] : 0.0);
      inside = value.has_value();
      if (inside) q[i] = *value;
    }
    if (!inside || !chain_.within_limits(q)) continue;
    const FrameError error = frame_error(chain_.forward(q), tip_in_base);
    if (error.position > tolerance_.position || error.angle > tolerance_.orientation) continue;
    if (visit(q)) return true;
  }
  return false;
}

detail::Q7Sweep PandaIkSolver::sweep(const Eigen::Isometry3d& tip_in_base) const {
  const PandaGeometry& g = geometry_;
  const ReachSinusoid reach = reach_sinusoid(g, tip_in_base * g.home.inverse());
  // Rounding margin on the squared reach; the FK check decides at the border.
  return detail::Q7Sweep(g, reach, g.min_reach * g.min_reach - 1e-9,
                         g.max_reach * g.max_reach + 1e-9);
}

bool PandaIkSolver::reachable(const Eigen::Isometry3d& tip_in_base, IkScratch&) const {
  return reachable_near(tip_in_base, std::numeric_limits<double>::quiet_NaN(), nullptr);
}

bool PandaIkSolver::reachable_near(const Eigen::Isometry3d& tip_in_base, double q7_hint,
                                   double* solved_q7) const {
  const detail::Q7Sweep q7s = sweep(tip_in_base);
  double found = 0.0;
  const auto stop = [&](const JointVector& q) {
    found = q[6];
    return true;
  };
  SweepNearest nearest;
  const int count = q7s.count();
  // The sweep from the sample nearest the hint outwards (j0, j0 - 1, j0 + 1, ...): the same
  // samples as in order, so the same answer; the nearest sample for the refinement is the least
  // violation's, the lowest of equal ones, whatever the order.
  int j0 = 0;
  if (std::isfinite(q7_hint) && count > 1) {
    double best = std::numeric_limits<double>::infinity();
    for (int j = 0; j < count; ++j) {
      const double distance = std::abs(wrap_angle(q7s.value(j) - q7_hint));
      if (distance < best) {
        best = distance;
        j0 = j;
      }
    }
  }
  bool solved = false;
  for (int step = 0; step < 2 * count && !solved; ++step) {
    const int j = j0 + (step % 2 == 0 ? step / 2 : -(step + 1) / 2);
    if (j < 0 || j >= count) continue;
    solved = for_each_verified(tip_in_base, q7s.value(j), nullptr, stop, &nearest, j);
  }
  if (!solved) solved = refine(tip_in_base, q7s, nearest, nullptr, stop);
  if (solved && solved_q7 != nullptr) *solved_q7 = found;
  return solved;
}

double PandaIkSolver::q7_hint(const Eigen::Isometry3d& solved_tip, double solved_q7,
                              const Eigen::Isometry3d& tip_in_base) const {
  // Turning the tip about axis 7 turns q7 by the same angle (axis 7 is the tip's z when the tip
  // lies on it, as the Panda's flange does): the roll between the two frames about the new z.
  const Eigen::Vector3d z = tip_in_base.linear() * roll_axis_;
  const double roll = angle_about(z, perpendicular(solved_tip.linear() * roll_reference_, z),
                                  perpendicular(tip_in_base.linear() * roll_reference_, z));
  return wrap_angle(solved_q7 + roll);
}

std::optional<JointVector> PandaIkSolver::solve(const Eigen::Isometry3d& tip_in_base, IkScratch&,
                                                const JointVector* seed) const {
  if (seed != nullptr && seed->size() != 7) {
    throw InputError("IK seed of size " + std::to_string(seed->size()) + " for a 7-joint arm");
  }
  std::optional<JointVector> best;
  double best_score = std::numeric_limits<double>::infinity();
  const auto consider = [&](const JointVector& q) {
    double score = 0.0;
    if (seed != nullptr) {
      score = (q - *seed).norm();
    } else {
      double margin = std::numeric_limits<double>::infinity();
      for (int j = 0; j < 7; ++j)
        margin = std::min({margin, q[j] - chain_.lower()[j], chain_.upper()[j] - q[j]});
      score = -margin;
    }
    if (score < best_score) {
      best_score = score;
      best = q;
    }
    return false;  // look at every solution
  };
  if (seed != nullptr) for_each_verified(tip_in_base, (*seed)[6], seed, consider);
  const detail::Q7Sweep q7s = sweep(tip_in_base);
  SweepNearest nearest;
  for (int j = 0; j < q7s.count(); ++j)
    for_each_verified(tip_in_base, q7s.value(j), seed, consider, &nearest, j);
  if (!best) {
    refine(tip_in_base, q7s, nearest, seed, [&](const JointVector& q) {
      consider(q);
      return true;
    });
  }
  return best;
}

}  // namespace graspmap
