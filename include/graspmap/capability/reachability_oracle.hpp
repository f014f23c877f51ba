#pragma once

#include <memory>
#include <string>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace graspmap {

/// A ball that contains every position the arm's tip can reach.
struct ReachSphere {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  double radius = 0.0;
};

/// What a capability map records about the arm and solver it was built from.
struct OracleDescription {
  std::string arm;         ///< "default" or the URDF path
  std::string base_link;   ///< chain start
  std::string tip_link;    ///< chain end (the flange, where the hand mounts)
  std::string model_hash;  ///< identifies the kinematic model (joint frames, axes, limits)
  std::string solver;      ///< the IK that decided reachability
};

/// One thread's run of related queries (a voxel's sphere points and rolls, in their fixed order).
/// An answer may use the earlier queries of the same session (warm starts from their solutions)
/// but nothing else, so it depends only on the sequence of queries, never on threads.
class ReachabilitySession {
 public:
  virtual ~ReachabilitySession() = default;
  virtual bool reachable(const Eigen::Isometry3d& tip_in_base) = 0;
};

/// Decides whether the arm's tip (flange) frame, given in the arm's base frame, is reachable.
///
/// The capability map is built from, and evaluated against, this interface only, so it does not
/// depend on which IK is behind it. Implementations are immutable and reachable() is safe to call
/// from many threads at once (per-thread scratch, if any, lives inside the implementation).
class ReachabilityOracle {
 public:
  virtual ~ReachabilityOracle() = default;
  virtual bool reachable(const Eigen::Isometry3d& tip_in_base) const = 0;
  /// For a frame reachable() called unreachable: whether a slower search finds it reachable after
  /// all (a solver that is not exact can miss frames; evaluations ask it where the map disagrees,
  /// so the oracle's own misses are not counted as the map's false positives). Default: false.
  virtual bool reachable_on_second_look(const Eigen::Isometry3d& tip_in_base) const;
  /// A ball containing every reachable tip position (used to skip voxels without IK).
  virtual ReachSphere reach() const = 0;
  virtual OracleDescription description() const = 0;
  /// A session for one voxel's queries; the default answers each by reachable().
  virtual std::unique_ptr<ReachabilitySession> session() const;
};

}  // namespace graspmap
