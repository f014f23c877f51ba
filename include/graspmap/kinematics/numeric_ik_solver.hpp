#pragma once

#include <optional>
#include <span>

#include <Eigen/Geometry>

#include "graspmap/kinematics/ik_solver.hpp"
#include "graspmap/kinematics/kinematic_chain.hpp"

namespace graspmap {

struct NumericIkOptions {
  int max_iterations = 150;  ///< per start
  int restarts = 30;         ///< random starts after the seed (or the mid-range start) fails
  double damping = 0.05;     ///< lambda of the damped least-squares step (1/m scale)
  double max_step = 0.5;     ///< rad (or m): largest joint change per iteration
  /// Length that converts rotation error to position error in the residual (m/rad); about the
  /// arm's size balances the two.
  double orientation_weight = 0.3;
  IkTolerance tolerance{};
};

/// General inverse kinematics for any chain: damped least squares (Levenberg-Marquardt with an
/// adaptive damping) on the 6-D frame error, joint limits by clamping every step, random
/// restarts drawn uniformly within the limits from the scratch's Rng. May miss solutions (it is
/// not exact), never returns a wrong one: a result is returned only after its forward kinematics
/// matched the target within the tolerance. Does not allocate.
class NumericIkSolver final : public IkSolver {
 public:
  explicit NumericIkSolver(const KinematicChain& chain, NumericIkOptions options = {});

  std::string_view name() const override { return "numeric-dls"; }
  const KinematicChain& chain() const override { return chain_; }
  const NumericIkOptions& options() const { return options_; }
  bool exact() const override { return false; }
  IkTolerance tolerance() const override { return options_.tolerance; }

  std::optional<JointVector> solve(const Eigen::Isometry3d& tip_in_base, IkScratch& scratch,
                                   const JointVector* seed = nullptr) const override;

  /// Descents from each of `starts` in order, then from `random_restarts` joint vectors drawn
  /// from the scratch's Rng, each of at most `max_iterations` (0: the options' count); the first
  /// FK-verified solution within the limits is returned. solve() is this with the seed (or the
  /// mid-range vector) as the one start and the options' restarts. With `stop_on_stall`, a
  /// descent also gives up when 10 iterations cut its cost by less than 10 % while it is still
  /// above (1 cm)^2 (where many starts are tried, a creeping descent is cheaper to drop than to
  /// finish). Starts of the wrong size are an InputError.
  std::optional<JointVector> solve_from(const Eigen::Isometry3d& tip_in_base, IkScratch& scratch,
                                        std::span<const JointVector> starts, int random_restarts,
                                        int max_iterations = 0, bool stop_on_stall = false) const;

  /// One damped least-squares descent from `start`; true when it converged (result in `q`).
  bool descend(const Eigen::Isometry3d& tip_in_base, JointVector& q, IkScratch& scratch,
               int max_iterations = 0, bool stop_on_stall = false) const;

 private:
  /// A converged descent's result, checked again by forward kinematics and the limits.
  bool verified(const Eigen::Isometry3d& tip_in_base, const JointVector& q) const;

  KinematicChain chain_;
  NumericIkOptions options_;
  JointVector sample_lower_;  ///< finite sampling range for restarts
  JointVector sample_upper_;
};

}  // namespace graspmap
