#include "graspmap/kinematics/srs_ik_solver.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

#include "graspmap/core/error.hpp"
#include "ik_math.hpp"

namespace graspmap {
namespace {

using detail::fmt;
using detail::kPi;
using detail::kTwoPi;
using detail::skew;
using detail::wrap_angle;

Eigen::Matrix3d rot_y(double a) {
  return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitY()).matrix();
}
Eigen::Matrix3d rot_z(double a) {
  return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ()).matrix();
}

/// A rotation matrix that is a sinusoid of the arm angle: M(psi) = A sin psi + B cos psi + C.
struct SinusoidMatrix {
  Eigen::Matrix3d a, b, c;
  double at(int r, int col, double s, double co) const {
    return a(r, col) * s + b(r, col) * co + c(r, col);
  }
  Eigen::Matrix3d at(double psi) const { return a * std::sin(psi) + b * std::cos(psi) + c; }
};

/// A scalar sinusoid of psi: a sin psi + b cos psi + c.
struct Sinusoid {
  double a = 0, b = 0, c = 0;
  double at(double s, double co) const { return a * s + b * co + c; }
};

Sinusoid entry(const SinusoidMatrix& m, int r, int col, double sign = 1.0) {
  return {sign * m.a(r, col), sign * m.b(r, col), sign * m.c(r, col)};
}

/// Up to 4 sorted roots in [-pi, pi).
struct Roots {
  std::array<double, 8> value{};
  int count = 0;
  /// Adds the roots of a sin psi + b cos psi + c = 0 (none when the sinusoid is constant).
  void add_zeros_of(const Sinusoid& f) {
    std::array<double, 2> zeros;
    const int n = detail::sinusoid_zeros(f.a, f.b, f.c, zeros);
    for (int i = 0; i < n; ++i)
      value[static_cast<std::size_t>(count++)] = zeros[static_cast<std::size_t>(i)];
  }
  void sort() { std::sort(value.begin(), value.begin() + count); }
};

/// Appends [lo, hi] to `set`, merging with the last interval when they touch.
void append(ArmAngleSet& set, double lo, double hi) {
  if (set.count > 0 && lo <= set.intervals[static_cast<std::size_t>(set.count - 1)].hi) {
    auto& last = set.intervals[static_cast<std::size_t>(set.count - 1)];
    last.hi = std::max(last.hi, hi);
    return;
  }
  if (set.count < ArmAngleSet::kMaxIntervals) {
    set.intervals[static_cast<std::size_t>(set.count++)] = {lo, hi};
  }
}

ArmAngleSet full_circle() {
  ArmAngleSet set;
  set.count = 1;
  set.intervals[0] = {-kPi, kPi};
  return set;
}

/// Feasible sets for the two signs of a spherical group's middle joint: [0] for +1, [1] for -1.
/// Both come from the same roots, since flipping the sign only turns the outer joints by pi.
using SignedSets = std::array<ArmAngleSet, 2>;

/// The arcs between consecutive roots on which `feasible(psi)` (one flag per sign) holds at the
/// arc's midpoint. Feasibility can only change at a root, so this is the exact feasible set.
template <class Feasible>
SignedSets feasible_arcs(Roots& roots, const Feasible& feasible) {
  SignedSets sets;
  if (roots.count == 0) {
    const std::array<bool, 2> ok = feasible(0.0);
    for (std::size_t k = 0; k < 2; ++k) {
      if (ok[k]) sets[k] = full_circle();
    }
    return sets;
  }
  roots.sort();
  const int n = roots.count;
  const auto root = [&](int i) { return roots.value[static_cast<std::size_t>(i)]; };
  // The arc across +-pi, from the last root to the first, is split at -pi/pi.
  const std::array<bool, 2> wrap_ok = feasible(wrap_angle(0.5 * (root(n - 1) + root(0) + kTwoPi)));
  for (std::size_t k = 0; k < 2; ++k) {
    if (wrap_ok[k]) append(sets[k], -kPi, root(0));
  }
  for (int i = 0; i + 1 < n; ++i) {
    if (root(i + 1) - root(i) <= 0.0) continue;
    const std::array<bool, 2> ok = feasible(0.5 * (root(i) + root(i + 1)));
    for (std::size_t k = 0; k < 2; ++k) {
      if (ok[k]) append(sets[k], root(i), root(i + 1));
    }
  }
  for (std::size_t k = 0; k < 2; ++k) {
    if (wrap_ok[k]) append(sets[k], root(n - 1), kPi);
  }
  return sets;
}

ArmAngleSet intersect(const ArmAngleSet& x, const ArmAngleSet& y) {
  ArmAngleSet out;
  int i = 0, j = 0;
  while (i < x.count && j < y.count) {
    const auto& a = x.intervals[static_cast<std::size_t>(i)];
    const auto& b = y.intervals[static_cast<std::size_t>(j)];
    const double lo = std::max(a.lo, b.lo);
    const double hi = std::min(a.hi, b.hi);
    if (lo <= hi && out.count < ArmAngleSet::kMaxIntervals) {
      out.intervals[static_cast<std::size_t>(out.count++)] = {lo, hi};
    }
    if (a.hi < b.hi) {
      ++i;
    } else {
      ++j;
    }
  }
  return out;
}

bool full_range(double lo, double hi) {
  return lo <= -kPi && hi >= kPi;
}

/// Feasible arm angles of a joint angle atan2(sign * num(psi), sign * den(psi)) in its limits,
/// for sign = +1 and -1.
SignedSets tangent_joint_sets(const Sinusoid& num, const Sinusoid& den, const SrsGeometry& g,
                              std::size_t joint) {
  const double lo = g.lower[joint], hi = g.upper[joint];
  if (full_range(lo, hi)) return {full_circle(), full_circle()};
  Roots roots;
  // angle = L (or L + pi) exactly where num cos L - den sin L = 0; points where num = den = 0
  // (the group's singularity, where the angle jumps) are among these roots as well.
  for (const bool upper : {false, true}) {
    const double cl = upper ? g.cos_upper[joint] : g.cos_lower[joint];
    const double sl = upper ? g.sin_upper[joint] : g.sin_lower[joint];
    roots.add_zeros_of({num.a * cl - den.a * sl, num.b * cl - den.b * sl, num.c * cl - den.c * sl});
  }
  // atan2(y, x) lies in [lo, hi] (width < 2 pi) iff the point turned back by the range's middle
  // m has a polar angle of at most the half width w: x cos m + y sin m >= |(x, y)| cos w. The
  // flipped sign, atan2(-y, -x), is the same test of the opposite point.
  const double cm = g.cos_middle[joint], sm = g.sin_middle[joint], cw = g.cos_half_width[joint];
  return feasible_arcs(roots, [&](double psi) {
    const double s = std::sin(psi), c = std::cos(psi);
    const double y = num.at(s, c), x = den.at(s, c);
    const double along = x * cm + y * sm;
    const double bound = std::sqrt(x * x + y * y) * cw;
    return std::array<bool, 2>{along >= bound, -along >= bound};
  });
}

/// The cosine range [x_lo, x_hi] such that sign * acos(x) lies in [lo, hi]; empty if x_lo > x_hi.
std::pair<double, double> cosine_range(double sign, double lo, double hi) {
  const double a_lo = sign > 0 ? std::max(0.0, lo) : std::max(0.0, -hi);
  const double a_hi = sign > 0 ? std::min(kPi, hi) : std::min(kPi, -lo);
  if (a_lo > a_hi) return {1.0, -1.0};
  return {std::cos(a_hi), std::cos(a_lo)};
}

/// Feasible arm angles of a joint angle sign * acos(x(psi)) in [lo, hi], for sign = +1 and -1.
SignedSets cosine_joint_sets(const Sinusoid& x, double lo, double hi) {
  const auto plus = cosine_range(1.0, lo, hi);
  const auto minus = cosine_range(-1.0, lo, hi);
  Roots roots;
  for (const double bound : {plus.first, plus.second}) {
    if (plus.first <= plus.second) roots.add_zeros_of({x.a, x.b, x.c - bound});
  }
  if (minus != plus) {
    for (const double bound : {minus.first, minus.second}) {
      if (minus.first <= minus.second) roots.add_zeros_of({x.a, x.b, x.c - bound});
    }
  }
  return feasible_arcs(roots, [&](double psi) {
    const double value = x.at(std::sin(psi), std::cos(psi));
    return std::array<bool, 2>{value >= plus.first && value <= plus.second,
                               value >= minus.first && value <= minus.second};
  });
}

/// The frames one target fixes before the arm angle is chosen.
struct WristTarget {
  Eigen::Matrix3d r07;  ///< wrist frame orientation in C
  Eigen::Vector3d p;    ///< wrist centre in C (shoulder at the origin)
  double cos_elbow = 0;
};

/// Everything that depends on the target and the elbow sign but not on psi.
struct ElbowBranch {
  double c4 = 0;
  SinusoidMatrix shoulder;    ///< R03(psi)
  SinusoidMatrix wrist;       ///< R47(psi)
  Eigen::Matrix3d reference;  ///< R03 at psi = 0 (joint 3 at zero)
  Eigen::Vector3d u;          ///< unit shoulder-wrist direction
};

WristTarget wrist_target(const SrsGeometry& g, const Eigen::Isometry3d& tip_in_base) {
  const Eigen::Isometry3d wrist =
      g.base_to_shoulder.inverse() * tip_in_base * g.wrist_to_tip.inverse();
  WristTarget t;
  t.r07 = wrist.linear();
  t.p = wrist.translation();
  const double l1 = g.upper_arm, l2 = g.forearm;
  t.cos_elbow = (t.p.squaredNorm() - l1 * l1 - l2 * l2) / (2.0 * l1 * l2);
  return t;
}

ElbowBranch elbow_branch(const SrsGeometry& g, const WristTarget& t, double elbow_sign) {
  ElbowBranch b;
  b.c4 = elbow_sign * std::acos(std::clamp(t.cos_elbow, -1.0, 1.0));
  const double l1 = g.upper_arm, l2 = g.forearm;
  // With joint 3 at zero, Rz(t1) Ry(t2) must carry v (the wrist in frame 3) onto p.
  const Eigen::Vector3d v(l2 * std::sin(b.c4), 0.0, l1 + l2 * std::cos(b.c4));
  const double rho = std::sqrt(t.p.x() * t.p.x() + t.p.y() * t.p.y());
  const double t1 = rho > 1e-12 ? std::atan2(t.p.y(), t.p.x()) : 0.0;
  const double t2 = std::atan2(rho, t.p.z()) - std::atan2(v.x(), v.z());
  b.reference = rot_z(t1) * rot_y(t2);
  const double d = t.p.norm();
  b.u = d > 1e-12 ? Eigen::Vector3d(t.p / d) : Eigen::Vector3d::UnitZ();
  // Rotating the reference about u by psi keeps the wrist at p (Rodrigues' formula).
  const Eigen::Matrix3d k = skew(b.u);
  b.shoulder.a = k * b.reference;
  b.shoulder.b = -k * k * b.reference;
  b.shoulder.c = (Eigen::Matrix3d::Identity() + k * k) * b.reference;
  const Eigen::Matrix3d r34t = rot_y(b.c4).transpose();
  b.wrist.a = r34t * b.shoulder.a.transpose() * t.r07;
  b.wrist.b = r34t * b.shoulder.b.transpose() * t.r07;
  b.wrist.c = r34t * b.shoulder.c.transpose() * t.r07;
  return b;
}

bool reachable_elbow(double cos_elbow) {
  return cos_elbow >= -1.0 && cos_elbow <= 1.0;
}

/// Feasible psi of one spherical group (canonical joints first..first+2, Rz Ry Rz of `m`) for
/// both signs of its middle joint.
SignedSets group_sets(const SinusoidMatrix& m, const SrsGeometry& g, int first) {
  const auto f = static_cast<std::size_t>(first);
  const auto empty = [](const SignedSets& sets) {
    return sets[0].count == 0 && sets[1].count == 0;
  };
  SignedSets sets = cosine_joint_sets(entry(m, 2, 2), g.lower[f + 1], g.upper[f + 1]);
  if (empty(sets)) return sets;
  const SignedSets outer_first = tangent_joint_sets(entry(m, 1, 2), entry(m, 0, 2), g, f);
  for (std::size_t k = 0; k < 2; ++k) sets[k] = intersect(sets[k], outer_first[k]);
  if (empty(sets)) return sets;
  const SignedSets outer_last = tangent_joint_sets(entry(m, 2, 1), entry(m, 2, 0, -1.0), g, f + 2);
  for (std::size_t k = 0; k < 2; ++k) sets[k] = intersect(sets[k], outer_last[k]);
  return sets;
}

bool elbow_within_limits(const SrsGeometry& g, double c4) {
  return c4 >= g.lower[3] && c4 <= g.upper[3];
}

/// Rz(a) Ry(b) Rz(c) = r with b = sign * acos(r22).
void decompose_zyz(const Eigen::Matrix3d& r, double sign, double& a, double& b, double& c) {
  b = sign * std::acos(std::clamp(r(2, 2), -1.0, 1.0));
  a = std::atan2(sign * r(1, 2), sign * r(0, 2));
  c = std::atan2(sign * r(2, 1), -sign * r(2, 0));
}

double elbow_sign_of(int configuration) {
  return (configuration & 1) ? -1.0 : 1.0;
}
double shoulder_sign_of(int configuration) {
  return (configuration & 2) ? -1.0 : 1.0;
}
double wrist_sign_of(int configuration) {
  return (configuration & 4) ? -1.0 : 1.0;
}

/// The arm angle of a rotation r ~ R_psi * reference about u (exact when r maps v onto p).
double arm_angle_between(const Eigen::Matrix3d& r03, const ElbowBranch& b) {
  const Eigen::Matrix3d r = r03 * b.reference.transpose();
  const Eigen::Vector3d vee(r(2, 1) - r(1, 2), r(0, 2) - r(2, 0), r(1, 0) - r(0, 1));
  return std::atan2(0.5 * b.u.dot(vee), 0.5 * (r.trace() - 1.0));
}

}  // namespace

double ArmAngleSet::measure() const {
  double total = 0.0;
  for (int i = 0; i < count; ++i) {
    total += intervals[static_cast<std::size_t>(i)].hi - intervals[static_cast<std::size_t>(i)].lo;
  }
  return total;
}

std::optional<SrsGeometry> SrsIkSolver::analyse(const KinematicChain& chain, std::string* why_not,
                                                double tolerance) {
  const auto refuse = [&](const std::string& reason) -> std::optional<SrsGeometry> {
    if (why_not != nullptr) *why_not = reason;
    return std::nullopt;
  };
  // Joint screws at q = 0: axis direction and a point on the axis, in the base frame.
  const auto screws = detail::revolute_screws(chain, 7, "an SRS arm", why_not);
  if (!screws) return std::nullopt;
  const auto& w = screws->direction;
  const auto& p = screws->point;
  const Eigen::Vector3d z = w[0];
  if (std::abs(z.dot(w[1])) > tolerance) return refuse("joint 2 is not perpendicular to joint 1");
  const Eigen::Vector3d y = (w[1] - z.dot(w[1]) * z).normalized();
  const Eigen::Vector3d x = y.cross(z);
  SrsGeometry g;
  for (const int i : {2, 4, 6}) {
    if (w[static_cast<std::size_t>(i)].cross(z).norm() > tolerance) {
      return refuse("at q = 0, joint " + std::to_string(i + 1) +
                    " is not parallel to joint 1 (the arm must be straight at zero)");
    }
    g.axis_sign[static_cast<std::size_t>(i)] = w[static_cast<std::size_t>(i)].dot(z) > 0 ? 1 : -1;
  }
  for (const int i : {1, 3, 5}) {
    if (w[static_cast<std::size_t>(i)].cross(y).norm() > tolerance) {
      return refuse("at q = 0, joint " + std::to_string(i + 1) + " is not parallel to joint 2");
    }
    g.axis_sign[static_cast<std::size_t>(i)] = w[static_cast<std::size_t>(i)].dot(y) > 0 ? 1 : -1;
  }
  // Joint 1's axis is the line S + s z. Joint 2's axis (direction y) meets it iff the offset
  // between the two lines has no x component; the shoulder S is the meeting point.
  const Eigen::Vector3d d12 = p[1] - p[0];
  if (std::abs(d12.dot(x)) > tolerance) {
    return refuse("joint 2's axis misses joint 1's axis by " + fmt(std::abs(d12.dot(x))) +
                  " m (no spherical shoulder)");
  }
  const Eigen::Vector3d shoulder = p[0] + d12.dot(z) * z;
  const auto off_line = [&](const Eigen::Vector3d& point) {
    const Eigen::Vector3d r = point - shoulder;
    return (r - r.dot(z) * z).norm();
  };
  for (const int i : {2, 4, 6}) {
    const double miss = off_line(p[static_cast<std::size_t>(i)]);
    if (miss > tolerance) {
      return refuse("joint " + std::to_string(i + 1) + "'s axis is " + fmt(miss) +
                    " m off joint 1's axis (offsets must be zero)");
    }
  }
  for (const int i : {3, 5}) {
    const double miss = std::abs((p[static_cast<std::size_t>(i)] - shoulder).dot(x));
    if (miss > tolerance) {
      return refuse("joint " + std::to_string(i + 1) + "'s axis misses joint 1's axis by " +
                    fmt(miss) + " m");
    }
  }
  const double elbow = (p[3] - shoulder).dot(z);
  const double wrist = (p[5] - shoulder).dot(z);
  g.upper_arm = elbow;
  g.forearm = wrist - elbow;
  if (g.upper_arm <= tolerance || g.forearm <= tolerance) {
    return refuse("the elbow must lie between shoulder and wrist along joint 1's axis");
  }
  g.base_to_shoulder = Eigen::Isometry3d::Identity();
  g.base_to_shoulder.linear().col(0) = x;
  g.base_to_shoulder.linear().col(1) = y;
  g.base_to_shoulder.linear().col(2) = z;
  g.base_to_shoulder.translation() = shoulder;
  Eigen::Isometry3d straight = Eigen::Isometry3d::Identity();
  straight.translation().z() = g.upper_arm + g.forearm;
  g.wrist_to_tip = (g.base_to_shoulder * straight).inverse() * chain.forward(chain.zero());

  for (int i = 0; i < 7; ++i) {
    const auto u = static_cast<std::size_t>(i);
    double lo = chain.lower()[i], hi = chain.upper()[i];
    if (!(hi - lo < kTwoPi)) {
      lo = -kPi;
      hi = kPi;
    } else if (lo < -kPi - 1e-12 || hi > kPi + 1e-12) {
      return refuse("joint " + std::to_string(i + 1) +
                    " has limits beyond [-pi, pi] that are not a full turn");
    }
    g.lower[u] = g.axis_sign[u] > 0 ? lo : -hi;
    g.upper[u] = g.axis_sign[u] > 0 ? hi : -lo;
    g.cos_lower[u] = std::cos(g.lower[u]);
    g.sin_lower[u] = std::sin(g.lower[u]);
    g.cos_upper[u] = std::cos(g.upper[u]);
    g.sin_upper[u] = std::sin(g.upper[u]);
    g.cos_middle[u] = std::cos(0.5 * (g.lower[u] + g.upper[u]));
    g.sin_middle[u] = std::sin(0.5 * (g.lower[u] + g.upper[u]));
    g.cos_half_width[u] = std::cos(0.5 * (g.upper[u] - g.lower[u]));
  }
  return g;
}

SrsIkSolver::SrsIkSolver(const KinematicChain& chain, IkTolerance tolerance)
    : chain_(chain), tolerance_(tolerance) {
  std::string why_not;
  const auto geometry = analyse(chain_, &why_not);
  if (!geometry) {
    throw InputError(chain_.model().source() + ": chain " + chain_.base_link() + " -> " +
                     chain_.tip_link() + " is not a 7-DOF SRS arm: " + why_not);
  }
  geometry_ = *geometry;
}

bool SrsIkSolver::reachable(const Eigen::Isometry3d& tip_in_base, IkScratch&) const {
  const WristTarget target = wrist_target(geometry_, tip_in_base);
  if (!reachable_elbow(target.cos_elbow) || target.p.norm() < 1e-12) return false;
  for (const double elbow_sign : {1.0, -1.0}) {
    const double c4 = elbow_sign * std::acos(target.cos_elbow);
    if (!elbow_within_limits(geometry_, c4)) continue;
    const ElbowBranch branch = elbow_branch(geometry_, target, elbow_sign);
    const SignedSets shoulder = group_sets(branch.shoulder, geometry_, 0);
    if (shoulder[0].count == 0 && shoulder[1].count == 0) continue;
    const SignedSets wrist = group_sets(branch.wrist, geometry_, 4);
    for (const auto& s : shoulder) {
      for (const auto& w : wrist) {
        if (s.count > 0 && w.count > 0 && intersect(s, w).count > 0) return true;
      }
    }
  }
  return false;
}

namespace {

/// The 8 configurations' feasible sets and the two elbow branches they came from.
struct FeasibleSets {
  std::array<ArmAngleSet, 8> sets;
  std::array<ElbowBranch, 2> branches;
  std::array<bool, 2> branch_valid{false, false};
  int non_empty = 0;
};

void compute_feasible_sets(const SrsGeometry& g, const Eigen::Isometry3d& tip_in_base,
                           FeasibleSets& out) {
  for (auto& set : out.sets) set.count = 0;
  out.branch_valid = {false, false};
  out.non_empty = 0;
  const WristTarget target = wrist_target(g, tip_in_base);
  if (!reachable_elbow(target.cos_elbow) || target.p.norm() < 1e-12) return;
  for (int e = 0; e < 2; ++e) {
    const double elbow_sign = elbow_sign_of(e);
    if (!elbow_within_limits(g, elbow_sign * std::acos(target.cos_elbow))) continue;
    const auto ei = static_cast<std::size_t>(e);
    out.branches[ei] = elbow_branch(g, target, elbow_sign);
    out.branch_valid[ei] = true;
    const SignedSets shoulder = group_sets(out.branches[ei].shoulder, g, 0);
    const SignedSets wrist = group_sets(out.branches[ei].wrist, g, 4);
    for (int s = 0; s < 2; ++s) {
      for (int w = 0; w < 2; ++w) {
        const int configuration = e | (s << 1) | (w << 2);
        auto& set = out.sets[static_cast<std::size_t>(configuration)];
        set = intersect(shoulder[static_cast<std::size_t>(s)], wrist[static_cast<std::size_t>(w)]);
        if (set.count > 0) ++out.non_empty;
      }
    }
  }
}

JointVector joints_of(const SrsGeometry& g, const ElbowBranch& branch, int configuration,
                      double psi) {
  std::array<double, 7> c{};
  decompose_zyz(branch.shoulder.at(psi), shoulder_sign_of(configuration), c[0], c[1], c[2]);
  c[3] = branch.c4;
  decompose_zyz(branch.wrist.at(psi), wrist_sign_of(configuration), c[4], c[5], c[6]);
  JointVector q(7);
  for (int i = 0; i < 7; ++i) {
    q[i] = g.axis_sign[static_cast<std::size_t>(i)] * c[static_cast<std::size_t>(i)];
  }
  return q;
}

}  // namespace

int SrsIkSolver::feasible_arm_angles(const Eigen::Isometry3d& tip_in_base,
                                     std::array<ArmAngleSet, 8>& sets) const {
  FeasibleSets feasible;
  compute_feasible_sets(geometry_, tip_in_base, feasible);
  sets = feasible.sets;
  return feasible.non_empty;
}

std::optional<JointVector> SrsIkSolver::joints_at(const Eigen::Isometry3d& tip_in_base,
                                                  int configuration, double psi) const {
  const WristTarget target = wrist_target(geometry_, tip_in_base);
  if (!reachable_elbow(target.cos_elbow)) return std::nullopt;
  const ElbowBranch branch = elbow_branch(geometry_, target, elbow_sign_of(configuration));
  return joints_of(geometry_, branch, configuration, psi);
}

double SrsIkSolver::arm_angle(const JointVector& q) const {
  if (q.size() != 7) throw InputError("arm_angle: a 7-joint vector is needed");
  const WristTarget target = wrist_target(geometry_, chain_.forward(q));
  const double c4 = geometry_.axis_sign[3] * q[3];
  const ElbowBranch branch = elbow_branch(geometry_, target, c4 < 0 ? -1.0 : 1.0);
  const auto c = [&](int i) { return geometry_.axis_sign[static_cast<std::size_t>(i)] * q[i]; };
  const Eigen::Matrix3d r03 = rot_z(c(0)) * rot_y(c(1)) * rot_z(c(2));
  return arm_angle_between(r03, branch);
}

std::optional<JointVector> SrsIkSolver::solve(const Eigen::Isometry3d& tip_in_base, IkScratch&,
                                              const JointVector* seed) const {
  if (seed != nullptr && seed->size() != 7) {
    throw InputError("IK seed of size " + std::to_string(seed->size()) + " for a 7-joint arm");
  }
  FeasibleSets feasible;
  compute_feasible_sets(geometry_, tip_in_base, feasible);
  if (feasible.non_empty == 0) return std::nullopt;
  // Candidates: each interval's midpoint (scored by the interval's width: the widest is
  // farthest from the limits along psi), and with a seed, the seed's arm angle moved into each
  // interval (scored by the distance to the seed). A point a hair inside the interval keeps
  // rounding from putting a joint past a limit.
  struct Candidate {
    int configuration;
    double psi;
    double score;
  };
  constexpr int kMaxCandidates = 8 * ArmAngleSet::kMaxIntervals * 2;
  std::array<Candidate, kMaxCandidates> candidates;
  int count = 0;
  const double seed_psi = seed != nullptr ? arm_angle(*seed) : 0.0;
  for (int configuration = 0; configuration < 8; ++configuration) {
    const ArmAngleSet& set = feasible.sets[static_cast<std::size_t>(configuration)];
    const ElbowBranch& branch = feasible.branches[static_cast<std::size_t>(configuration & 1)];
    for (int i = 0; i < set.count; ++i) {
      const ArmAngleInterval& interval = set.intervals[static_cast<std::size_t>(i)];
      const double width = interval.hi - interval.lo;
      const double middle = 0.5 * (interval.lo + interval.hi);
      if (seed == nullptr) {
        candidates[static_cast<std::size_t>(count++)] = {configuration, middle, -width};
        continue;
      }
      const double margin = std::min(1e-9, 0.25 * width);
      for (const double psi :
           {middle, std::clamp(seed_psi, interval.lo + margin, interval.hi - margin)}) {
        const double distance = (joints_of(geometry_, branch, configuration, psi) - *seed).norm();
        candidates[static_cast<std::size_t>(count++)] = {configuration, psi, distance};
      }
    }
  }
  std::sort(candidates.begin(), candidates.begin() + count,
            [](const Candidate& a, const Candidate& b) { return a.score < b.score; });
  // Every answer is checked by forward kinematics; a candidate that fails (rounding at a limit)
  // gives way to the next.
  for (int i = 0; i < count; ++i) {
    const Candidate& c = candidates[static_cast<std::size_t>(i)];
    const JointVector q =
        joints_of(geometry_, feasible.branches[static_cast<std::size_t>(c.configuration & 1)],
                  c.configuration, c.psi);
    if (!chain_.within_limits(q)) continue;
    const FrameError error = frame_error(chain_.forward(q), tip_in_base);
    if (error.position <= tolerance_.position && error.angle <= tolerance_.orientation) return q;
  }
  return std::nullopt;
}

}  // namespace graspmap
