#include "graspmap/kinematics/numeric_ik_solver.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <Eigen/Cholesky>

#include "graspmap/core/error.hpp"

namespace graspmap {
namespace {

using Vector6 = Eigen::Matrix<double, 6, 1>;

/// The weighted 6-D error that moves `tip` onto `target`: [position; weight * rotation vector],
/// the rotation vector w with exp([w]) R_tip = R_target, both in the base frame.
Vector6 frame_residual(const Eigen::Isometry3d& target, const Eigen::Isometry3d& tip,
                       double orientation_weight, double& angle) {
  Vector6 e;
  e.head<3>() = target.translation() - tip.translation();
  const Eigen::AngleAxisd rotation(target.linear() * tip.linear().transpose());
  angle = rotation.angle();
  e.tail<3>() = orientation_weight * rotation.angle() * rotation.axis();
  return e;
}

}  // namespace

NumericIkSolver::NumericIkSolver(const KinematicChain& chain, NumericIkOptions options)
    : chain_(chain), options_(options) {
  if (chain_.dof() == 0) throw InputError("numeric IK: the chain has no movable joint");
  if (options_.max_iterations < 1 || options_.restarts < 0 || !(options_.damping > 0) ||
      !(options_.max_step > 0) || !(options_.orientation_weight > 0)) {
    throw InputError(
        "numeric IK: iterations >= 1, restarts >= 0 and positive damping, step and "
        "orientation weight required");
  }
  sample_lower_ = chain_.lower();
  sample_upper_ = chain_.upper();
  for (int i = 0; i < chain_.dof(); ++i) {
    // Unlimited joints (continuous) are sampled over one turn; prismatic ones must be limited.
    if (!std::isfinite(sample_lower_[i]) || !std::isfinite(sample_upper_[i])) {
      sample_lower_[i] = -std::numbers::pi;
      sample_upper_[i] = std::numbers::pi;
    }
  }
}

bool NumericIkSolver::descend(const Eigen::Isometry3d& tip_in_base, JointVector& q,
                              IkScratch& scratch, int max_iterations, bool stop_on_stall) const {
  constexpr int kStallWindow = 10;
  constexpr double kStallRatio = 0.9;
  constexpr double kStallCost = 1e-4;  // (1 cm)^2
  const int iterations = max_iterations > 0 ? max_iterations : options_.max_iterations;
  const int n = chain_.dof();
  const double w = options_.orientation_weight;
  const auto converged = [&](const Vector6& e, double angle) {
    return e.head<3>().norm() <= options_.tolerance.position &&
           angle <= options_.tolerance.orientation;
  };
  ChainJacobian& jac = scratch.jacobian;
  Eigen::Isometry3d tip;
  chain_.jacobian(q, jac, &tip);
  double angle = 0.0;
  Vector6 e = frame_residual(tip_in_base, tip, w, angle);
  double cost = e.squaredNorm();
  double lambda = options_.damping;
  double window_cost = cost;
  for (int iteration = 0; iteration < iterations; ++iteration) {
    if (converged(e, angle)) return true;
    if (stop_on_stall && iteration > 0 && iteration % kStallWindow == 0) {
      if (cost > kStallCost && cost > kStallRatio * window_cost) return false;
      window_cost = cost;
    }
    jac.bottomRows<3>() *= w;
    // Joints pressed against a limit by the step are frozen (their column removed) and the
    // step recomputed, so the others still make progress.
    JointVector& step = scratch.step;
    for (int pass = 0; pass < 2; ++pass) {
      Eigen::Matrix<double, 6, 6> normal = jac * jac.transpose();
      normal.diagonal().array() += lambda * lambda;
      step = jac.transpose() * normal.ldlt().solve(e);
      bool froze = false;
      for (int i = 0; i < n; ++i) {
        const bool at_lower = q[i] <= chain_.lower()[i] && step[i] < 0;
        const bool at_upper = q[i] >= chain_.upper()[i] && step[i] > 0;
        if ((at_lower || at_upper) && jac.col(i).squaredNorm() > 0) {
          jac.col(i).setZero();
          froze = true;
        }
      }
      if (!froze) break;
    }
    const double largest = step.cwiseAbs().maxCoeff();
    if (largest > options_.max_step) step *= options_.max_step / largest;
    JointVector& trial = scratch.q;
    trial = chain_.clamp_to_limits(q + step);
    Eigen::Isometry3d trial_tip;
    chain_.jacobian(trial, jac, &trial_tip);
    double trial_angle = 0.0;
    const Vector6 trial_e = frame_residual(tip_in_base, trial_tip, w, trial_angle);
    const double trial_cost = trial_e.squaredNorm();
    if (trial_cost < cost) {
      // Accepted: trust the linear model more (Levenberg-Marquardt damping update).
      q = trial;
      e = trial_e;
      angle = trial_angle;
      cost = trial_cost;
      lambda = std::max(lambda * 0.5, 1e-6);
    } else {
      lambda = std::min(lambda * 4.0, 1e3);
      if (lambda >= 1e3) return false;  // stuck: no descent direction left
      chain_.jacobian(q, jac, &tip);
    }
  }
  return converged(e, angle);
}

bool NumericIkSolver::verified(const Eigen::Isometry3d& tip_in_base, const JointVector& q) const {
  if (!chain_.within_limits(q)) return false;
  const FrameError error = frame_error(chain_.forward(q), tip_in_base);
  return error.position <= options_.tolerance.position &&
         error.angle <= options_.tolerance.orientation;
}

std::optional<JointVector> NumericIkSolver::solve_from(const Eigen::Isometry3d& tip_in_base,
                                                       IkScratch& scratch,
                                                       std::span<const JointVector> starts,
                                                       int random_restarts, int max_iterations,
                                                       bool stop_on_stall) const {
  const int n = chain_.dof();
  JointVector q(n);
  for (const JointVector& start : starts) {
    if (start.size() != n) {
      throw InputError("IK seed of size " + std::to_string(start.size()) + " for a chain of " +
                       std::to_string(n) + " joints");
    }
    q = chain_.clamp_to_limits(start);
    if (descend(tip_in_base, q, scratch, max_iterations, stop_on_stall) && verified(tip_in_base, q))
      return q;
  }
  for (int restart = 0; restart < random_restarts; ++restart) {
    for (int i = 0; i < n; ++i) q[i] = scratch.rng().uniform(sample_lower_[i], sample_upper_[i]);
    if (descend(tip_in_base, q, scratch, max_iterations, stop_on_stall) && verified(tip_in_base, q))
      return q;
  }
  return std::nullopt;
}

std::optional<JointVector> NumericIkSolver::solve(const Eigen::Isometry3d& tip_in_base,
                                                  IkScratch& scratch,
                                                  const JointVector* seed) const {
  const JointVector start =
      seed != nullptr ? *seed : JointVector(0.5 * (sample_lower_ + sample_upper_));
  return solve_from(tip_in_base, scratch, std::span<const JointVector>(&start, 1),
                    options_.restarts);
}

}  // namespace graspmap
