#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include <Eigen/Cholesky>
#include <Eigen/SVD>

#include "graspmap/core/error.hpp"
#include "graspmap/core/small_cholesky.hpp"
#include "graspmap/hand/clearance_proxies.hpp"
#include "graspmap/hand/hand_configuration.hpp"
#include "graspmap/mesh/distance_field.hpp"
#include "posture_library.hpp"

namespace graspmap {

using hand_detail::kAlignmentLever;

namespace {
/// Per finger: 3 position residuals and 1 friction-cone residual.
constexpr int kRowsPerFinger = 4;
/// Radians of pad-direction error that weigh like one metre of position error. 1 rad ~ 2 cm.
constexpr double kDirectionWeight = 0.02;
/// The refinement stops early once every fingertip is this fraction of the tolerance away.
constexpr double kTargetFraction = 0.5;
constexpr int kMaxStarts = 32;
/// Iterations over which stall_ratio is measured, and the damping that counts as heavy.
constexpr std::size_t kStallWindow = 5;
constexpr double kStallLambda = 0.1;
}  // namespace

void ConfiguratorOptions::validate() const {
  auto require = [](bool ok, const char* what) {
    if (!ok) throw InputError(std::string("hand configurator: ") + what);
  };
  require(std::isfinite(position_tolerance) && position_tolerance > 0.0,
          "position_tolerance must be > 0");
  require(std::isfinite(mu) && mu >= 0.0, "mu must be >= 0");
  require(max_iterations >= 1 && max_iterations <= 10000, "max_iterations must be in [1, 10000]");
  require(starts >= 1 && starts <= kMaxStarts, "starts must be in [1, 32]");
  require(std::isfinite(direction_margin) && direction_margin >= 0.0,
          "direction_margin must be >= 0");
  require(library_size >= 1 && library_size <= 1'000'000, "library_size must be in [1, 1000000]");
  require(std::isfinite(stall_ratio) && stall_ratio >= 0.0 && stall_ratio <= 1.0,
          "stall_ratio must be in [0, 1]");
  require(std::isfinite(estimate_tolerance) && estimate_tolerance > 0.0,
          "estimate_tolerance must be > 0");
  require(std::isfinite(clearance_margin) && clearance_margin >= 0.0 && clearance_margin <= 0.01,
          "clearance_margin must be in [0, 0.01] m");
  require(std::isfinite(clearance_weight) && clearance_weight > 0.0,
          "clearance_weight must be > 0");
  require(clearance_iterations >= 0 && clearance_iterations <= 10000,
          "clearance_iterations must be in [0, 10000]");
}

Eigen::Vector3d fingertip_contact_point(const FingertipGeometry& tip, const Eigen::Vector3d& center,
                                        const Eigen::Vector3d& normal) {
  return center - tip.radius * normal;
}

Eigen::Isometry3d rigid_alignment(std::span<const Eigen::Vector3d> source,
                                  std::span<const Eigen::Vector3d> target) {
  const std::size_t n = std::min(source.size(), target.size());
  if (n == 0) return Eigen::Isometry3d::Identity();
  Eigen::Vector3d source_mean = Eigen::Vector3d::Zero();
  Eigen::Vector3d target_mean = Eigen::Vector3d::Zero();
  for (std::size_t k = 0; k < n; ++k) {
    source_mean += source[k];
    target_mean += target[k];
  }
  source_mean /= static_cast<double>(n);
  target_mean /= static_cast<double>(n);
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  for (std::size_t k = 0; k < n; ++k)
    covariance += (target[k] - target_mean) * (source[k] - source_mean).transpose();
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(covariance,
                                              Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Vector3d signs = Eigen::Vector3d::Ones();
  // A reflection would fit better for degenerate sets; a hand cannot mirror itself.
  if ((svd.matrixU() * svd.matrixV().transpose()).determinant() < 0.0) signs[2] = -1.0;
  Eigen::Isometry3d result = Eigen::Isometry3d::Identity();
  result.linear() = svd.matrixU() * signs.asDiagonal() * svd.matrixV().transpose();
  result.translation() = target_mean - result.linear() * source_mean;
  return result;
}

namespace {
/// Joints per finger the block solver handles without heap memory; hands have 3 to 5.
constexpr int kMaxFingerDof = 8;
using FingerMatrix =
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxFingerDof, kMaxFingerDof>;
using FingerCoupling = Eigen::Matrix<double, Eigen::Dynamic, 6, 0, kMaxFingerDof, 6>;
using FingerVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxFingerDof, 1>;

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

struct ConfiguratorScratch::Data {
  std::vector<Eigen::Vector3d> targets;  ///< sphere-centre targets, object frame
  std::vector<Eigen::Vector3d> pushes;   ///< inward normals (the wanted pad directions)
  std::vector<double> signature;
  std::vector<float> library_scan;  ///< PostureLibrary::nearest's buffer
  std::array<std::size_t, kMaxStarts> best{};
  std::array<double, kMaxStarts> best_distance{};
  std::vector<Eigen::Vector3d> source_points;
  std::vector<Eigen::Vector3d> target_points;
  Eigen::VectorXd q;
  Eigen::VectorXd q_first;  ///< the solution before the clearance phase
  Eigen::VectorXd q_trial;
  Eigen::MatrixXd jacobian;
  Eigen::VectorXd residual;
  // The normal equations in blocks (see Refinement::solve_damped): palm-palm, and per finger
  // its own block, its coupling to the palm and its gradient.
  Eigen::Matrix<double, 6, 6> palm_block;
  Eigen::Matrix<double, 6, 1> palm_gradient;
  std::vector<FingerMatrix> finger_blocks;
  std::vector<FingerCoupling> couplings;
  std::vector<FingerVector> finger_gradients;
  std::vector<FingerCoupling> solved_couplings;  ///< A_f^-1 B_f
  std::vector<FingerVector> solved_gradients;    ///< A_f^-1 g_f
  Eigen::VectorXd step;
  std::vector<Eigen::Vector3d> centers;  ///< current sphere centres, object frame
  std::vector<Eigen::Vector3d> pads;     ///< current pad directions, object frame
  /// The clearance phase: link frames per finger (palm frame) and the proxies that intrude.
  std::vector<std::vector<Eigen::Isometry3d>> link_frames;
  struct Intrusion {
    int finger = -1;  ///< -1: rigid with the palm
    double residual = 0.0;
    Eigen::Matrix<double, 6, 1> palm = Eigen::Matrix<double, 6, 1>::Zero();  ///< d r / d twist
    FingerVector joints;                                                     ///< d r / d q_f
  };
  std::vector<Intrusion> intrusions;
  double max_intrusion = 0.0;  ///< m, the deepest proxy's overlap with the object (<= 0: clear)
};

ConfiguratorScratch::ConfiguratorScratch() : data_(std::make_unique<Data>()) {}
ConfiguratorScratch::~ConfiguratorScratch() = default;
ConfiguratorScratch::ConfiguratorScratch(ConfiguratorScratch&&) noexcept = default;
ConfiguratorScratch& ConfiguratorScratch::operator=(ConfiguratorScratch&&) noexcept = default;

namespace {

/// The refinement problem of one configure() call: targets, weights and the hand.
class Refinement {
 public:
  Refinement(const HandModel& hand, const ConfiguratorOptions& options,
             ConfiguratorScratch::Data& s, const std::vector<ClearanceProxy>& proxies,
             const SignedDistanceField* obstacle, const std::vector<ClearanceProxy>& finger_spheres,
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

  /// Whether the refinement also pushes the hand's links out of the object (the clearance
  /// phase); off, it matches fingertips and pads only.
  void set_clearance(bool on) { clearance_ = on && obstacle_ != nullptr; }

  /// Runs the proxies of the current configuration against the object (for the last evaluate's
  /// palm and joints): the deepest overlap, in m; <= 0 when every proxy is clear.
  double intrusion(const Eigen::Isometry3d& palm, const Eigen::VectorXd& q) {
    if (!obstacle_) return 0.0;
    const bool was = clearance_;
    clearance_ = true;
    evaluate(palm, q, false);
    clearance_ = was;
    return s_.max_intrusion;
  }

  /// Evaluates residuals (and the Jacobian when asked) at (palm, q); returns the cost 0.5 |r|^2.
  double evaluate(const Eigen::Isometry3d& palm, const Eigen::VectorXd& q, bool with_jacobian) {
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

  /// The clearance residuals: per proxy, weight * (radius + margin - distance) when positive.
  double clearance_cost(const Eigen::Isometry3d& palm, const Eigen::VectorXd& q,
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

  /// The blocks of J^T J and J^T r. A finger's rows depend only on the palm and its own joints,
  /// so the normal matrix is an arrow: a 6x6 palm block, one small block per finger and their
  /// couplings to the palm, nothing between fingers.
  void normal_equations() {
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

  /// Solves (N + lambda D) step = -g, D = diag(N) + 1e-9 (Marquardt's scaling: palm angles,
  /// palm translations and joint angles have different units; the floor covers zero columns),
  /// by eliminating the finger joints first (Schur complement on the palm block): small
  /// positive-definite solves instead of one dense one.
  /// False when a damped block is not positive definite (no step).
  bool solve_damped(double lambda) {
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
      s_.step.segment(6 + offset, dof) =
          -s_.solved_gradients[f] - s_.solved_couplings[f] * palm_step;
      offset += static_cast<int>(dof);
    }
    return true;
  }

  /// Worst position error (m) and worst angle beyond the friction cone (rad) of the last evaluate.
  void errors(double& position, double& direction) const {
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

  /// Levenberg-Marquardt from (palm, q); the joint limits are kept by projection (clamping).
  void solve(Eigen::Isometry3d& palm, Eigen::VectorXd& q, int iterations) {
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

 private:
  /// A start whose worst fingertip is still far off after some iterations rarely converges
  /// later: on known-feasible contact sets (default hand) no start that converged was more than
  /// 5 tolerances off at iteration 20 or 11 tolerances off at iteration 10, while most failing
  /// starts were. Abandoning those saves most of the cost of rejecting infeasible contacts.
  bool hopeless(int iteration) const {
    if (iteration < 10 || iteration % 10 != 0) return false;
    double position = 0.0, direction = 0.0;
    errors(position, direction);
    const double allowed = iteration == 10 ? 12.0 : iteration == 20 ? 6.0 : 3.0;
    return position > allowed * options_.position_tolerance;
  }

  bool converged() const {
    double position = 0.0, direction = 0.0;
    errors(position, direction);
    return position <= kTargetFraction * options_.position_tolerance && direction <= 0.0 &&
           (!clearance_ || s_.max_intrusion <= 0.0);
  }

  Eigen::Isometry3d apply_twist(const Eigen::Isometry3d& palm) const {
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

  static Eigen::Matrix3d skew(const Eigen::Vector3d& x) {
    Eigen::Matrix3d m;
    m << 0, -x.z(), x.y(), x.z(), 0, -x.x(), -x.y(), x.x(), 0;
    return m;
  }

  const HandModel& hand_;
  const ConfiguratorOptions& options_;
  ConfiguratorScratch::Data& s_;
  const std::vector<ClearanceProxy>& proxies_;
  const SignedDistanceField* obstacle_ = nullptr;
  const std::vector<ClearanceProxy>& finger_spheres_;
  const std::vector<std::array<std::uint32_t, 2>>& separated_pairs_;
  bool clearance_ = false;
  double cone_ = 0.0;
  double aim_ = 0.0;
  double cos_cone_ = 1.0;
  double cos_aim_ = 1.0;
  std::size_t fingers_ = 0;
  int dof_ = 0;
};

}  // namespace

HandConfigurator::HandConfigurator(std::shared_ptr<const HandModel> hand,
                                   ConfiguratorOptions options,
                                   std::shared_ptr<const SignedDistanceField> obstacle)
    : hand_(std::move(hand)), options_(options), obstacle_(std::move(obstacle)) {
  if (!hand_) throw InputError("hand configurator: no hand model");
  options_.validate();
  if (hand_->num_fingers() < 2)
    throw InputError("hand configurator: the hand needs at least two fingers");
  for (const Finger& finger : hand_->fingers())
    if (finger.chain.dof() > kMaxFingerDof)
      throw InputError("hand configurator: finger " + finger.name + " has " +
                       std::to_string(finger.chain.dof()) + " joints, at most " +
                       std::to_string(kMaxFingerDof) + " are supported");
  library_ = std::make_unique<const hand_detail::PostureLibrary>(
      *hand_, static_cast<std::size_t>(options_.library_size), options_.library_seed);
  if (obstacle_) proxies_ = clearance_proxies(*hand_);
  if (obstacle_ && options_.separate_fingers) separate_fingers();
}

void HandConfigurator::separate_fingers() {
  for (const ClearanceProxy& proxy : proxies_)
    if (proxy.finger >= 0) finger_spheres_.push_back(proxy);
  for (std::size_t f = 0; f < hand_->num_fingers(); ++f) {
    const Finger& finger = hand_->fingers()[f];
    ClearanceProxy tip;
    tip.finger = static_cast<int>(f);
    tip.path_link = finger.chain.path_links().size() - 1;
    tip.center = finger.tip.center;
    tip.radius = finger.tip.radius;
    finger_spheres_.push_back(tip);
  }
  // Sphere centres with every joint at zero (clamped to the limits), palm frame.
  std::vector<std::vector<Eigen::Isometry3d>> frames(hand_->num_fingers());
  for (std::size_t f = 0; f < hand_->num_fingers(); ++f) {
    const KinematicChain& chain = hand_->fingers()[f].chain;
    chain.forward_links(chain.clamp_to_limits(JointVector::Zero(chain.dof())), frames[f]);
  }
  for (std::size_t a = 0; a < finger_spheres_.size(); ++a)
    for (std::size_t b = a + 1; b < finger_spheres_.size(); ++b) {
      const ClearanceProxy& first = finger_spheres_[a];
      const ClearanceProxy& second = finger_spheres_[b];
      if (first.finger == second.finger) continue;
      const Eigen::Vector3d ca =
          frames[static_cast<std::size_t>(first.finger)][first.path_link] * first.center;
      const Eigen::Vector3d cb =
          frames[static_cast<std::size_t>(second.finger)][second.path_link] * second.center;
      if ((ca - cb).norm() <= first.radius + second.radius) continue;
      separated_pairs_.push_back({static_cast<std::uint32_t>(a), static_cast<std::uint32_t>(b)});
    }
}

HandConfigurator::~HandConfigurator() = default;
HandConfigurator::HandConfigurator(HandConfigurator&&) noexcept = default;
HandConfigurator& HandConfigurator::operator=(HandConfigurator&&) noexcept = default;

std::size_t HandConfigurator::library_size() const {
  return library_->size();
}

namespace {

/// Fills the targets (sphere centres), pushes and signature for `contacts`; false when a pair of
/// contacts is outside the hand's conservative pair-distance bounds (no configuration exists).
bool prepare(const HandModel& hand, std::span<const Contact> contacts,
             ConfiguratorScratch::Data& s) {
  const std::size_t n = hand.num_fingers();
  if (contacts.size() != n)
    throw InputError("hand configurator: " + std::to_string(contacts.size()) + " contacts for " +
                     std::to_string(n) + " fingers");
  s.targets.resize(n);
  s.pushes.resize(n);
  s.signature.resize(hand_detail::signature_size(n));
  for (std::size_t f = 0; f < n; ++f) {
    const Eigen::Vector3d& normal = contacts[f].normal;
    if (!contacts[f].point.allFinite() || !normal.allFinite() ||
        std::abs(normal.norm() - 1.0) > 1e-6)
      throw InputError("hand configurator: contact " + std::to_string(f) +
                       " needs a finite point and a unit outward normal");
    s.targets[f] = contacts[f].point + hand.fingers()[f].tip.radius * normal;
    s.pushes[f] = -normal;
  }
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j) {
      const double d = (contacts[i].point - contacts[j].point).norm();
      if (d > hand.max_pair_distance(i, j) || d < hand.min_pair_distance(i, j)) return false;
    }
  hand_detail::fingertip_signature(s.targets, s.pushes, s.signature);
  return true;
}

/// Palm pose that best aligns posture k's fingertips (centres and pad directions) to the targets.
Eigen::Isometry3d align(const hand_detail::PostureLibrary& library, std::size_t k,
                        ConfiguratorScratch::Data& s) {
  const std::size_t n = library.fingers();
  s.source_points.resize(2 * n);
  s.target_points.resize(2 * n);
  const auto centers = library.centers(k);
  const auto pads = library.pad_directions(k);
  for (std::size_t f = 0; f < n; ++f) {
    s.source_points[2 * f] = centers[f];
    s.source_points[2 * f + 1] = centers[f] + kAlignmentLever * pads[f];
    s.target_points[2 * f] = s.targets[f];
    s.target_points[2 * f + 1] = s.targets[f] + kAlignmentLever * s.pushes[f];
  }
  return rigid_alignment(s.source_points, s.target_points);
}

double centre_rms(const hand_detail::PostureLibrary& library, std::size_t k,
                  const Eigen::Isometry3d& palm, const ConfiguratorScratch::Data& s) {
  const auto centers = library.centers(k);
  double sum = 0.0;
  for (std::size_t f = 0; f < library.fingers(); ++f)
    sum += (palm * centers[f] - s.targets[f]).squaredNorm();
  return std::sqrt(sum / static_cast<double>(library.fingers()));
}

/// Refines one start (palm, s.q) onto the prepared targets: the fingertips first, then, when
/// links cut into the object, the clearance phase. The configuration if it converges and
/// `accept` (when set) approves it.
std::optional<HandConfiguration> refine_start(
    const HandModel& hand, const ConfiguratorOptions& options, std::span<const Contact> contacts,
    Eigen::Isometry3d& palm, Refinement& refinement, ConfiguratorScratch::Data& s,
    const std::function<bool(const HandConfiguration&)>& accept) {
  refinement.set_clearance(false);
  refinement.solve(palm, s.q, options.max_iterations);
  double position = 0.0, direction = 0.0;
  refinement.errors(position, direction);
  if (position > options.position_tolerance || direction > 0.0) return std::nullopt;
  // The fingertips are on their contacts; if links cut into the object, push them out while
  // keeping the fingertips there (cheaper than the next start, and most converged hands of
  // thin-walled objects intersect them).
  // When the refinement loses the contacts, the first solution goes to the accept check
  // after all (the proxies are a generous cover: it may still be collision free).
  if (options.clearance_iterations > 0 && refinement.intrusion(palm, s.q) > 0.0) {
    const Eigen::Isometry3d first_palm = palm;
    s.q_first = s.q;
    refinement.set_clearance(true);
    refinement.solve(palm, s.q, options.clearance_iterations);
    refinement.set_clearance(false);
    refinement.errors(position, direction);
    if (position > options.position_tolerance || direction > 0.0) {
      palm = first_palm;
      s.q = s.q_first;
      refinement.evaluate(palm, s.q, false);
      refinement.errors(position, direction);
    }
  }

  HandConfiguration result;
  result.palm_in_object = palm;
  result.max_position_error = position;
  result.max_direction_error = std::max(0.0, direction);
  result.finger_joints.reserve(hand.num_fingers());
  result.fingertip_points.reserve(hand.num_fingers());
  int offset = 0;
  for (std::size_t f = 0; f < hand.num_fingers(); ++f) {
    const Finger& finger = hand.fingers()[f];
    result.finger_joints.emplace_back(s.q.segment(offset, finger.chain.dof()));
    result.fingertip_points.push_back(
        fingertip_contact_point(finger.tip, s.centers[f], contacts[f].normal));
    offset += finger.chain.dof();
  }
  if (accept && !accept(result)) return std::nullopt;
  return result;
}

}  // namespace

std::optional<Eigen::Isometry3d> HandConfigurator::estimate_palm_pose(
    std::span<const Contact> contacts, ConfiguratorScratch& scratch) const {
  ConfiguratorScratch::Data& s = scratch.data();
  if (!prepare(*hand_, contacts, s)) return std::nullopt;
  const std::size_t count =
      std::min<std::size_t>(static_cast<std::size_t>(options_.starts), library_->size());
  library_->nearest(s.signature, {s.best.data(), count}, {s.best_distance.data(), count},
                    s.library_scan);
  std::optional<Eigen::Isometry3d> best;
  double best_rms = options_.estimate_tolerance;
  for (std::size_t b = 0; b < count; ++b) {
    const Eigen::Isometry3d palm = align(*library_, s.best[b], s);
    const double rms = centre_rms(*library_, s.best[b], palm, s);
    if (rms <= best_rms) {
      best_rms = rms;
      best = palm;
    }
  }
  return best;
}

std::optional<HandConfiguration> HandConfigurator::configure(std::span<const Contact> contacts,
                                                             ConfiguratorScratch& scratch,
                                                             Rng& rng) const {
  return configure(contacts, scratch, rng, {});
}

std::optional<HandConfiguration> HandConfigurator::configure(
    std::span<const Contact> contacts, ConfiguratorScratch& scratch, Rng& rng,
    const std::function<bool(const HandConfiguration&)>& accept) const {
  ConfiguratorScratch::Data& s = scratch.data();
  if (!prepare(*hand_, contacts, s)) return std::nullopt;
  const auto starts =
      std::min<std::size_t>(static_cast<std::size_t>(options_.starts), library_->size());
  // Most starts come from the nearest signatures; the last quarter are random postures, which
  // escape the signature's blind spots (it ignores where the contacts sit relative to the palm).
  const std::size_t random_starts = starts >= 4 ? starts / 4 : 0;
  const std::size_t nearest = starts - random_starts;
  library_->nearest(s.signature, {s.best.data(), nearest}, {s.best_distance.data(), nearest},
                    s.library_scan);
  for (std::size_t b = nearest; b < starts; ++b) s.best[b] = rng.below(library_->size());

  Refinement refinement(*hand_, options_, s, proxies_, obstacle_.get(), finger_spheres_,
                        separated_pairs_);
  s.q.resize(hand_->total_finger_dof());
  for (std::size_t b = 0; b < starts; ++b) {
    const std::size_t k = s.best[b];
    Eigen::Isometry3d palm = align(*library_, k, s);
    const auto joints = library_->joints(k);
    for (int v = 0; v < s.q.size(); ++v) s.q[v] = joints[static_cast<std::size_t>(v)];
    if (auto result = refine_start(*hand_, options_, contacts, palm, refinement, s, accept))
      return result;
  }
  return std::nullopt;
}

std::optional<HandConfiguration> HandConfigurator::configure_from(
    std::span<const Contact> contacts, const HandStart& start, ConfiguratorScratch& scratch,
    const std::function<bool(const HandConfiguration&)>& accept) const {
  if (start.joints.size() != static_cast<std::size_t>(hand_->total_finger_dof()))
    throw InputError("hand configurator: a start with " + std::to_string(start.joints.size()) +
                     " joint values for a hand with " + std::to_string(hand_->total_finger_dof()) +
                     " finger variables");
  ConfiguratorScratch::Data& s = scratch.data();
  if (!prepare(*hand_, contacts, s)) return std::nullopt;
  Refinement refinement(*hand_, options_, s, proxies_, obstacle_.get(), finger_spheres_,
                        separated_pairs_);
  s.q = Eigen::Map<const Eigen::VectorXd>(start.joints.data(),
                                          static_cast<Eigen::Index>(start.joints.size()));
  Eigen::Isometry3d palm = start.palm_in_object;
  return refine_start(*hand_, options_, contacts, palm, refinement, s, accept);
}

LibraryPosture HandConfigurator::library_posture(std::size_t k) const {
  if (k >= library_->size())
    throw InputError("hand configurator: posture " + std::to_string(k) + " of " +
                     std::to_string(library_->size()));
  return {library_->centers(k), library_->pad_directions(k), library_->joints(k)};
}

void HandConfiguration::model_positions(const HandModel& hand, Eigen::VectorXd& positions) const {
  const KinematicModel& model = hand.model();
  positions.setZero(static_cast<Eigen::Index>(model.joints().size()));
  for (std::size_t f = 0; f < hand.num_fingers() && f < finger_joints.size(); ++f) {
    const auto& variables = hand.fingers()[f].chain.variable_joints();
    for (std::size_t v = 0; v < variables.size(); ++v)
      positions[static_cast<Eigen::Index>(variables[v])] =
          finger_joints[f][static_cast<Eigen::Index>(v)];
  }
  for (std::size_t j = 0; j < model.joints().size(); ++j)
    if (const auto& mimic = model.joints()[j].mimic)
      positions[static_cast<Eigen::Index>(j)] =
          mimic->multiplier * positions[static_cast<Eigen::Index>(mimic->master)] + mimic->offset;
}

HandConfiguration named_posture(const HandModel& hand, const std::string& name) {
  if (name != "zero" && name != "middle" && name != "lower" && name != "upper")
    throw InputError("unknown hand posture '" + name + "' (use zero, middle, lower or upper)");
  HandConfiguration configuration;
  for (const Finger& finger : hand.fingers()) {
    JointVector q(finger.chain.dof());
    for (int v = 0; v < q.size(); ++v) {
      const auto [lo, hi] = sampling_range(finger.chain, v);
      q[v] = name == "zero"    ? std::clamp(0.0, lo, hi)
             : name == "lower" ? lo
             : name == "upper" ? hi
                               : 0.5 * (lo + hi);
    }
    configuration.finger_joints.push_back(q);
  }
  return configuration;
}

std::vector<std::pair<std::string, double>> HandConfiguration::named_joints(
    const HandModel& hand) const {
  Eigen::VectorXd positions;
  model_positions(hand, positions);
  std::vector<std::pair<std::string, double>> named;
  for (std::size_t j = 0; j < hand.model().joints().size(); ++j)
    if (hand.model().joints()[j].movable())
      named.emplace_back(hand.model().joints()[j].name, positions[static_cast<Eigen::Index>(j)]);
  return named;
}

}  // namespace graspmap
