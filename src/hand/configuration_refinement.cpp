#include "configuration_refinement.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <tuple>

#include <Eigen/Cholesky>

#include "graspmap/core/small_cholesky.hpp"
#include "graspmap/mesh/distance_field.hpp"

namespace graspmap::hand_detail {

namespace {
/// Per finger: 3 position residuals and 1 friction-cone residual.
constexpr int kRowsPerFinger = 4;
/// Radians of pad-direction error that weigh like one metre of position error. 1 rad ~ 2 cm.
constexpr double kDirectionWeight = 0.02;
/// The refinement stops early once every fingertip is this fraction of the tolerance away.
constexpr double kTargetFraction = 0.5;
/// Iterations over which stall_ratio is measured, and the damping that counts as heavy.
constexpr std::size_t kStallWindow = 5;
constexpr double kStallLambda = 0.1;

/// Solves a x = b in place for the columns of `coupling` and for `gradient`, with `a` the
/// damped finger block, factored in place. False (nothing solved) when `a` is not positive
/// definite.
template <int Size>  ///< the block's size, or 0: a.rows()
bool solve_finger_block_of(FingerMatrix& a, FingerCoupling& coupling, FingerVector& gradient) {
  std::array<double, kMaxFingerDof> inverse_diagonal{};
  if (!small_cholesky_factor<Size>(a, inverse_diagonal.data())) return false;
  small_cholesky_solve<Size>(a, inverse_diagonal.data(), coupling);
  small_cholesky_solve<Size>(a, inverse_diagonal.data(), gradient);
  return true;
}

/// The common finger sizes with loop bounds known at compile time (unrolled: ~1.15x faster
/// configure() calls than with run-time bounds).
bool solve_finger_block(FingerMatrix& a, FingerCoupling& coupling, FingerVector& gradient) {
  switch (a.rows()) {
    case 3:
      return solve_finger_block_of<3>(a, coupling, gradient);
    case 4:
      return solve_finger_block_of<4>(a, coupling, gradient);
    default:
      return solve_finger_block_of<0>(a, coupling, gradient);
  }
}
}  // namespace

Refinement::Refinement(const HandModel& hand, const ConfiguratorOptions& options,
                       ConfiguratorScratch::Data& s, const std::vector<ClearanceProxy>& proxies,
                       const SignedDistanceField* obstacle,
                       const std::vector<ClearanceProxy>& finger_spheres,
                       const std::vector<std::array<std::uint32_t, 2>>& separated_pairs)
    : hand_(hand),
      options_(options),
      s_(s),
      proxies_(proxies),
      obstacle_(obstacle),
      finger_spheres_(finger_spheres),
      separated_pairs_(separated_pairs) {
  cone_ = std::atan(options.mu);
  aim_ = std::max(0.0, cone_ - options.direction_margin);
  cos_cone_ = std::cos(cone_);
  cos_aim_ = std::cos(aim_);
  fingers_ = hand.num_fingers();
  dof_ = hand.total_finger_dof();
  const int rows = kRowsPerFinger * static_cast<int>(fingers_);
  const int cols = 6 + dof_;
  s_.jacobian.resize(rows, cols);
  s_.residual.resize(rows);
  s_.finger_blocks.resize(fingers_);
  s_.couplings.resize(fingers_);
  s_.finger_gradients.resize(fingers_);
  s_.solved_couplings.resize(fingers_);
  s_.solved_gradients.resize(fingers_);
  s_.step.resize(cols);
  s_.q_trial.resize(dof_);
  s_.centers.resize(fingers_);
  s_.pads.resize(fingers_);
  s_.link_frames.resize(fingers_);
}

double Refinement::intrusion(const Eigen::Isometry3d& palm, const Eigen::VectorXd& q) {
  if (!obstacle_) return 0.0;
  const bool was = clearance_;
  clearance_ = true;
  evaluate(palm, q, false);
  clearance_ = was;
  return s_.max_intrusion;
}

double Refinement::evaluate(const Eigen::Isometry3d& palm, const Eigen::VectorXd& q,
                            bool with_jacobian) {
  int offset = 0;
  ChainJacobian chain_jacobian;
  for (std::size_t f = 0; f < fingers_; ++f) {
    const Finger& finger = hand_.fingers()[f];
    const int dof = finger.chain.dof();
    const JointVector qf = q.segment(offset, dof);
    Eigen::Isometry3d tip;
    if (with_jacobian)
      finger.chain.jacobian(qf, chain_jacobian, &tip);
    else
      tip = finger.chain.forward(qf);
    const Eigen::Vector3d center_palm = tip * finger.tip.center;
    const Eigen::Vector3d center = palm * center_palm;
    const Eigen::Vector3d pad = palm.linear() * (tip.linear() * finger.tip.pointing);
    s_.centers[f] = center;
    s_.pads[f] = pad;
    const int row = kRowsPerFinger * static_cast<int>(f);
    s_.residual.segment<3>(row) = center - s_.targets[f];

    const Eigen::Vector3d& push = s_.pushes[f];
    // Pad and push are unit vectors: their angle exceeds aim_ exactly when their cosine is
    // below cos(aim_), so the arc tangent is needed only then.
    const bool beyond = pad.dot(push) < cos_aim_;
    const Eigen::Vector3d axis = beyond ? pad.cross(push) : Eigen::Vector3d::Zero();
    const double angle = beyond ? std::atan2(axis.norm(), pad.dot(push)) : 0.0;
    s_.residual[row + 3] = beyond ? kDirectionWeight * std::max(0.0, angle - aim_) : 0.0;

    if (!with_jacobian) {
      offset += dof;
      continue;
    }
    auto J = s_.jacobian.middleRows(row, kRowsPerFinger);
    J.setZero();
    // Palm twist (v, w) applied on the left in the object frame: dx = v + w x x.
    J.block<3, 3>(0, 0).setIdentity();
    J.block<3, 3>(0, 3) = -skew(center);
    // Finger joints: centre velocity in the palm frame, then rotated into the object frame.
    const Eigen::Vector3d lever = center_palm - tip.translation();
    for (int v = 0; v < dof; ++v) {
      const Eigen::Vector3d linear = chain_jacobian.block<3, 1>(0, v);
      const Eigen::Vector3d angular = chain_jacobian.block<3, 1>(3, v);
      J.block<3, 1>(0, 6 + offset + v) = palm.linear() * (linear + angular.cross(lever));
      if (beyond) {
        // d angle = -(pad x push) . w / sin(angle) for a rotation w of the pad.
        const Eigen::Vector3d w = palm.linear() * angular;
        J(3, 6 + offset + v) = -kDirectionWeight * axis.dot(w) / axis.norm();
      }
    }
    if (beyond) J.block<1, 3>(3, 3) = -kDirectionWeight * axis.transpose() / axis.norm();
    offset += dof;
  }
  double cost = 0.5 * s_.residual.squaredNorm();
  if (clearance_) cost += clearance_cost(palm, q, with_jacobian);
  return cost;
}

double Refinement::clearance_cost(const Eigen::Isometry3d& palm, const Eigen::VectorXd& q,
                                  bool with_jacobian) {
  s_.intrusions.clear();
  s_.max_intrusion = -std::numeric_limits<double>::infinity();
  int offset = 0;
  for (std::size_t f = 0; f < fingers_; ++f) {
    const KinematicChain& chain = hand_.fingers()[f].chain;
    chain.forward_links(q.segment(offset, chain.dof()), s_.link_frames[f]);
    offset += chain.dof();
  }
  const double weight = options_.clearance_weight;
  double cost = 0.0;
  PointJacobian point_jacobian;
  for (const ClearanceProxy& proxy : proxies_) {
    const auto f = static_cast<std::size_t>(proxy.finger);
    const Eigen::Vector3d in_palm =
        proxy.finger < 0 ? proxy.center : s_.link_frames[f][proxy.path_link] * proxy.center;
    const Eigen::Vector3d center = palm * in_palm;
    Eigen::Vector3d gradient;
    const double distance = obstacle_->distance(center, gradient);
    s_.max_intrusion = std::max(s_.max_intrusion, proxy.radius - distance);
    const double overlap = proxy.radius + options_.clearance_margin - distance;
    if (overlap <= 0.0) continue;
    const double residual = weight * overlap;
    cost += 0.5 * residual * residual;
    if (!with_jacobian) continue;
    ConfiguratorScratch::Data::Intrusion intrusion;
    intrusion.finger = proxy.finger;
    intrusion.residual = residual;
    // r = w (radius + margin - d(c)); dc = v + w x c for a palm twist (v, w).
    intrusion.palm.head<3>() = -weight * gradient;
    intrusion.palm.tail<3>() = -weight * center.cross(gradient);
    if (proxy.finger >= 0) {
      const KinematicChain& chain = hand_.fingers()[f].chain;
      chain.point_jacobian(s_.link_frames[f], proxy.path_link, in_palm, point_jacobian);
      intrusion.joints =
          -weight * (point_jacobian.transpose() * (palm.linear().transpose() * gradient));
    }
    s_.intrusions.push_back(intrusion);
  }
  for (const auto& [a, b] : separated_pairs_) {
    const ClearanceProxy& first = finger_spheres_[a];
    const ClearanceProxy& second = finger_spheres_[b];
    const auto fa = static_cast<std::size_t>(first.finger);
    const auto fb = static_cast<std::size_t>(second.finger);
    const Eigen::Vector3d ca = s_.link_frames[fa][first.path_link] * first.center;
    const Eigen::Vector3d cb = s_.link_frames[fb][second.path_link] * second.center;
    const double distance = (ca - cb).norm();
    s_.max_intrusion = std::max(s_.max_intrusion, first.radius + second.radius - distance);
    const double overlap = first.radius + second.radius + options_.clearance_margin - distance;
    if (overlap <= 0.0 || !(distance > 0.0)) continue;
    const double residual = weight * overlap;
    cost += 0.5 * residual * residual;
    if (!with_jacobian) continue;
    // r = w (ra + rb + margin - |ca - cb|): the palm moves both alike (no palm term); each
    // finger's joints move its own sphere. The two fingers' cross term of J^T J is left out
    // (the normal matrix keeps its arrow shape); the gradient is exact.
    const Eigen::Vector3d away = (ca - cb) / distance;
    for (const auto& [sphere, centre, sign] :
         {std::tuple{&first, ca, 1.0}, std::tuple{&second, cb, -1.0}}) {
      const auto f = static_cast<std::size_t>(sphere->finger);
      hand_.fingers()[f].chain.point_jacobian(s_.link_frames[f], sphere->path_link, centre,
                                              point_jacobian);
      ConfiguratorScratch::Data::Intrusion intrusion;
      intrusion.finger = sphere->finger;
      intrusion.residual = residual;
      intrusion.joints = -weight * sign * (point_jacobian.transpose() * away);
      s_.intrusions.push_back(intrusion);
    }
  }
  return cost;
}

void Refinement::normal_equations() {
  s_.palm_block.setZero();
  s_.palm_gradient.setZero();
  int offset = 0;
  for (std::size_t f = 0; f < fingers_; ++f) {
    const int dof = hand_.fingers()[f].chain.dof();
    const int row = kRowsPerFinger * static_cast<int>(f);
    const auto palm_rows = s_.jacobian.block<kRowsPerFinger, 6>(row, 0);
    const auto finger_rows = s_.jacobian.block(row, 6 + offset, kRowsPerFinger, dof);
    const auto residual = s_.residual.segment<kRowsPerFinger>(row);
    // Coefficient-wise (lazy) products: these blocks are a few rows deep, far below the size
    // at which Eigen's GEMM kernels pay off.
    s_.palm_block.noalias() += palm_rows.transpose().lazyProduct(palm_rows);
    s_.palm_gradient.noalias() += palm_rows.transpose().lazyProduct(residual);
    s_.finger_blocks[f].noalias() = finger_rows.transpose().lazyProduct(finger_rows);
    s_.couplings[f].noalias() = finger_rows.transpose().lazyProduct(palm_rows);
    s_.finger_gradients[f].noalias() = finger_rows.transpose().lazyProduct(residual);
    offset += dof;
  }
  if (!clearance_) return;
  for (const auto& intrusion : s_.intrusions) {
    s_.palm_block.noalias() += intrusion.palm * intrusion.palm.transpose();
    s_.palm_gradient += intrusion.residual * intrusion.palm;
    if (intrusion.finger < 0) continue;
    const auto f = static_cast<std::size_t>(intrusion.finger);
    s_.finger_blocks[f].noalias() += intrusion.joints * intrusion.joints.transpose();
    s_.couplings[f].noalias() += intrusion.joints * intrusion.palm.transpose();
    s_.finger_gradients[f] += intrusion.residual * intrusion.joints;
  }
}

bool Refinement::solve_damped(double lambda) {
  Eigen::Matrix<double, 6, 6> schur = s_.palm_block;
  schur.diagonal().array() += lambda * (s_.palm_block.diagonal().array() + 1e-9);
  Eigen::Matrix<double, 6, 1> rhs = -s_.palm_gradient;
  for (std::size_t f = 0; f < fingers_; ++f) {
    FingerMatrix damped = s_.finger_blocks[f];
    damped.diagonal().array() += lambda * (s_.finger_blocks[f].diagonal().array() + 1e-9);
    s_.solved_couplings[f] = s_.couplings[f];
    s_.solved_gradients[f] = s_.finger_gradients[f];
    if (!solve_finger_block(damped, s_.solved_couplings[f], s_.solved_gradients[f])) return false;
    schur.noalias() -= s_.couplings[f].transpose().lazyProduct(s_.solved_couplings[f]);
    rhs.noalias() += s_.couplings[f].transpose().lazyProduct(s_.solved_gradients[f]);
  }
  const Eigen::LLT<Eigen::Matrix<double, 6, 6>> palm_llt(schur);
  if (palm_llt.info() != Eigen::Success) return false;
  const Eigen::Matrix<double, 6, 1> palm_step = palm_llt.solve(rhs);
  s_.step.head<6>() = palm_step;
  int offset = 0;
  for (std::size_t f = 0; f < fingers_; ++f) {
    const auto dof = s_.solved_gradients[f].size();
    s_.step.segment(6 + offset, dof) = -s_.solved_gradients[f] - s_.solved_couplings[f] * palm_step;
    offset += static_cast<int>(dof);
  }
  return true;
}

void Refinement::errors(double& position, double& direction) const {
  position = 0.0;
  direction = 0.0;
  for (std::size_t f = 0; f < fingers_; ++f) {
    position = std::max(position, (s_.centers[f] - s_.targets[f]).norm());
    const double cosine = s_.pads[f].dot(s_.pushes[f]);
    if (cosine >= cos_cone_) continue;  // inside the cone: adds nothing
    const double angle = std::atan2(s_.pads[f].cross(s_.pushes[f]).norm(), cosine);
    direction = std::max(direction, angle - cone_);
  }
}

void Refinement::solve(Eigen::Isometry3d& palm, Eigen::VectorXd& q, int iterations) {
  double lambda = 1e-3;
  double cost = evaluate(palm, q, true);
  std::array<double, kStallWindow> history{};
  for (int iteration = 0; iteration < iterations; ++iteration) {
    if (converged() || hopeless(iteration)) return;
    // Heavy damping and little progress: the start sits in a local minimum that is not a
    // solution (the pads stuck outside the cone, typically).
    double& window_start = history[static_cast<std::size_t>(iteration) % kStallWindow];
    if (iteration >= 10 && lambda >= kStallLambda && cost > options_.stall_ratio * window_start)
      return;
    window_start = cost;
    normal_equations();
    bool improved = false;
    while (!improved && lambda < 1e10) {
      if (!solve_damped(lambda)) {
        lambda *= 4.0;
        continue;
      }

      const Eigen::Isometry3d palm_trial = apply_twist(palm);
      int offset = 0;
      for (const Finger& finger : hand_.fingers()) {
        const int dof = finger.chain.dof();
        for (int v = 0; v < dof; ++v)
          s_.q_trial[offset + v] = std::clamp(q[offset + v] + s_.step[6 + offset + v],
                                              finger.chain.lower()[v], finger.chain.upper()[v]);
        offset += dof;
      }
      // With its Jacobian: the normal equations of this iteration are already built, and an
      // accepted trial needs no second evaluation.
      const double trial_cost = evaluate(palm_trial, s_.q_trial, true);
      if (trial_cost < cost) {
        palm = palm_trial;
        q = s_.q_trial;
        cost = trial_cost;
        lambda = std::max(lambda / 3.0, 1e-9);
        improved = true;
      } else {
        lambda *= 4.0;
      }
    }
    if (!improved) break;  // no descent direction left: a local minimum
  }
  evaluate(palm, q, false);
}

bool Refinement::hopeless(int iteration) const {
  if (iteration < 10 || iteration % 10 != 0) return false;
  double position = 0.0, direction = 0.0;
  errors(position, direction);
  const double allowed = iteration == 10 ? 12.0 : iteration == 20 ? 6.0 : 3.0;
  return position > allowed * options_.position_tolerance;
}

bool Refinement::converged() const {
  double position = 0.0, direction = 0.0;
  errors(position, direction);
  return position <= kTargetFraction * options_.position_tolerance && direction <= 0.0 &&
         (!clearance_ || s_.max_intrusion <= 0.0);
}

Eigen::Isometry3d Refinement::apply_twist(const Eigen::Isometry3d& palm) const {
  const Eigen::Vector3d v = s_.step.segment<3>(0);
  const Eigen::Vector3d w = s_.step.segment<3>(3);
  Eigen::Isometry3d delta = Eigen::Isometry3d::Identity();
  const double angle = w.norm();
  if (angle > 1e-12) delta.linear() = Eigen::AngleAxisd(angle, w / angle).toRotationMatrix();
  delta.translation() = v;
  Eigen::Isometry3d result = delta * palm;
  // Keep the rotation orthonormal over many small updates.
  result.linear() = Eigen::Quaterniond(result.linear()).normalized().toRotationMatrix();
  return result;
}

Eigen::Matrix3d Refinement::skew(const Eigen::Vector3d& x) {
  Eigen::Matrix3d m;
  m << 0, -x.z(), x.y(), x.z(), 0, -x.x(), -x.y(), x.x(), 0;
  return m;
}

}  // namespace graspmap::hand_detail
