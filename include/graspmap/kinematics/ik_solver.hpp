#pragma once

#include <cstdint>
#include <optional>
#include <string_view>

#include <Eigen/Geometry>

#include "graspmap/core/random.hpp"
#include "graspmap/kinematics/kinematic_chain.hpp"

namespace graspmap {

/// When a joint vector counts as a solution: its forward kinematics matches the target within
/// these tolerances and it lies within the joint limits (no tolerance on limits).
struct IkTolerance {
  double position = 1e-6;     ///< m, distance between the tip origins
  double orientation = 1e-6;  ///< rad, angle of the relative rotation
};

/// Per-thread working state of the IK solvers: the random stream for numeric restarts and
/// inline buffers. Create one per thread (or per task), never share one between threads.
/// For results that do not depend on the thread count, reseed it per task with
/// Rng::stream(seed, task).
class IkScratch {
 public:
  explicit IkScratch(std::uint64_t seed = 0x5eed) : rng_(seed) {}
  explicit IkScratch(const Rng& rng) : rng_(rng) {}
  Rng& rng() { return rng_; }
  void reseed(const Rng& rng) { rng_ = rng; }

  /// Working vectors of the numeric solver (capacity fixed, no heap).
  JointVector q;
  JointVector step;
  ChainJacobian jacobian;

 private:
  Rng rng_;
};

/// An inverse kinematics solver for one chain (base link -> tip link). Implementations are
/// immutable and thread-safe; all mutable state is in the IkScratch passed to each call.
class IkSolver {
 public:
  virtual ~IkSolver() = default;

  /// "srs-analytic" or "numeric-dls"; stored in files computed with the solver.
  virtual std::string_view name() const = 0;
  virtual const KinematicChain& chain() const = 0;

  /// A joint vector within the limits whose tip frame is `tip_in_base` (within tolerance()), or
  /// nothing when the solver finds none. `seed`, if given, is the preferred configuration (the
  /// analytic solver returns the solution closest to it on its arm-angle circle; the numeric
  /// solver starts from it); a seed of the wrong size is an InputError. Does not allocate.
  virtual std::optional<JointVector> solve(const Eigen::Isometry3d& tip_in_base, IkScratch& scratch,
                                           const JointVector* seed = nullptr) const = 0;

  /// Whether solve() would find a solution; may be much faster than solve().
  virtual bool reachable(const Eigen::Isometry3d& tip_in_base, IkScratch& scratch) const {
    return solve(tip_in_base, scratch).has_value();
  }

  /// True when reachable() is exact (decides reachability up to floating-point rounding), false
  /// for solvers that may miss solutions (numeric: false negatives are possible).
  virtual bool exact() const = 0;

  virtual IkTolerance tolerance() const = 0;
};

/// Position distance and rotation angle between two frames (for checks of IK solutions).
struct FrameError {
  double position = 0.0;  ///< m
  double angle = 0.0;     ///< rad
};
FrameError frame_error(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b);

}  // namespace graspmap
