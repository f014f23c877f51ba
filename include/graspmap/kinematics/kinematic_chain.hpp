#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "graspmap/kinematics/kinematic_model.hpp"

namespace graspmap {

/// Largest number of independent joint variables in one chain. Joint vectors and Jacobians have
/// this as fixed capacity, so evaluating a chain never allocates.
inline constexpr int kMaxChainDof = 16;

/// Joint variables of a chain (size = dof()), stored inline (no heap).
using JointVector = Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, kMaxChainDof, 1>;
/// Geometric Jacobian (6 x dof): rows 0-2 the tip origin's linear velocity, rows 3-5 the angular
/// velocity, both in the base frame.
using ChainJacobian = Eigen::Matrix<double, 6, Eigen::Dynamic, Eigen::ColMajor, 6, kMaxChainDof>;
/// Linear velocity Jacobian (3 x dof) of one point, in the base frame.
using PointJacobian = Eigen::Matrix<double, 3, Eigen::Dynamic, Eigen::ColMajor, 3, kMaxChainDof>;

/// A serial chain of a KinematicModel from a base link to a tip link (e.g. an arm's flange or a
/// finger's tip). Its variables are the movable joints on the path that are not mimic joints;
/// a mimic joint on the path follows its master, which must be on the path too.
///
/// Immutable after construction; forward() and jacobian() are const, thread-safe and do not
/// allocate. Per-thread state (joint vectors, outputs) belongs to the caller.
class KinematicChain {
 public:
  /// InputError for unknown links, a tip that is not below the base, more than kMaxChainDof
  /// variables, or a mimic joint whose master is not on the chain.
  KinematicChain(std::shared_ptr<const KinematicModel> model, std::string_view base_link,
                 std::string_view tip_link);

  const KinematicModel& model() const { return *model_; }
  const std::shared_ptr<const KinematicModel>& shared_model() const { return model_; }
  const std::string& base_link() const { return base_name_; }
  const std::string& tip_link() const { return tip_name_; }

  int dof() const { return static_cast<int>(variable_joints_.size()); }
  /// Model joint indices of the variables, in chain order.
  const std::vector<std::size_t>& variable_joints() const { return variable_joints_; }
  std::vector<std::string> variable_names() const;
  JointType variable_type(int i) const;
  /// Limits per variable; continuous joints are -inf/+inf.
  const JointVector& lower() const { return lower_; }
  const JointVector& upper() const { return upper_; }
  bool within_limits(const JointVector& q, double tolerance = 0.0) const;
  JointVector clamp_to_limits(const JointVector& q) const;

  /// Tip frame in the base frame. forward, forward_links and jacobian throw InputError for a
  /// joint vector whose size is not dof().
  Eigen::Isometry3d forward(const JointVector& q) const;
  /// Frames of every link on the path in the base frame: [0] = base link, back() = tip link;
  /// `frames` is resized and overwritten (reuse it to avoid allocation).
  void forward_links(const JointVector& q, std::vector<Eigen::Isometry3d>& frames) const;
  /// Names of the links returned by forward_links, in the same order.
  const std::vector<std::string>& path_links() const { return path_link_names_; }

  /// d point / d q of a point rigidly attached to path link `link` (an index into path_links()),
  /// given `frames` = forward_links(q) and the point in the base frame: the joints between the
  /// base and that link move it, mimic multipliers included. InputError for a bad link index or
  /// frames of the wrong size.
  void point_jacobian(const std::vector<Eigen::Isometry3d>& frames, std::size_t link,
                      const Eigen::Vector3d& point, PointJacobian& jac) const;
  /// Geometric Jacobian of the tip frame; also returns the tip frame through `tip`.
  void jacobian(const JointVector& q, ChainJacobian& jac, Eigen::Isometry3d* tip = nullptr) const;

  /// Upper bound on the distance from the base origin to the tip origin over all q: the sum of
  /// the fixed translations plus the prismatic travel (triangle inequality).
  double reach_bound() const { return reach_bound_; }

  /// A 64-bit hash of everything forward() depends on (joint types, axes, origins, limits,
  /// mimic coefficients), to tag files computed from this chain.
  std::uint64_t fingerprint() const { return fingerprint_; }

  /// A zero joint vector of size dof().
  JointVector zero() const { return JointVector::Zero(dof()); }

 private:
  /// One movable joint with the fixed transform before it (fixed joints and its own origin).
  struct Segment {
    Eigen::Isometry3d before = Eigen::Isometry3d::Identity();
    Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();
    JointType type = JointType::Revolute;
    int variable = 0;  ///< index into q
    double multiplier = 1.0;
    double offset = 0.0;
    int principal_axis = -1;            ///< 0, 1, 2 when axis is +-x, +-y, +-z; else -1
    double principal_sign = 1.0;        ///< the sign of that axis
    bool before_is_translation = true;  ///< `before` has no rotation
  };
  /// t = t * segment.before, and t = t * motion(value): the FK steps, specialised for the
  /// common cases (pure translations, rotations about a principal axis).
  static void apply_before(Eigen::Isometry3d& t, const Segment& s);
  static void apply_motion(Eigen::Isometry3d& t, const Segment& s, double value);
  /// One joint of the path (fixed ones included), for forward_links.
  struct PathJoint {
    std::size_t joint = 0;
    int variable = -1;  ///< -1 for fixed joints
    double multiplier = 1.0;
    double offset = 0.0;
  };
  static constexpr int kMaxSegments = 2 * kMaxChainDof;

  std::shared_ptr<const KinematicModel> model_;
  std::string base_name_;
  std::string tip_name_;
  std::vector<std::size_t> variable_joints_;
  std::vector<Segment> segments_;
  Eigen::Isometry3d after_ = Eigen::Isometry3d::Identity();  ///< last movable joint -> tip
  std::vector<PathJoint> path_joints_;                       ///< all joints, base to tip
  std::vector<std::string> path_link_names_;
  JointVector lower_;
  JointVector upper_;
  double reach_bound_ = 0.0;
  std::uint64_t fingerprint_ = 0;
};

}  // namespace graspmap
