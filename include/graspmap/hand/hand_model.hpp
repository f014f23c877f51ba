#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "graspmap/kinematics/kinematic_chain.hpp"
#include "graspmap/kinematics/kinematic_model.hpp"
#include "graspmap/mesh/triangle_mesh.hpp"

namespace graspmap {

/// The contact geometry of one fingertip: a sphere fixed to the tip link whose pad pushes along
/// `pointing`. A finger touches a contact (point p, outward normal n) when the sphere centre sits
/// at p + radius * n; the pad pushes within the friction cone when the angle between the pointing
/// direction and -n is at most atan(mu).
struct FingertipGeometry {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();  ///< fingertip sphere centre, tip-link frame
  double radius = 0.0;                               ///< contact sphere radius (m)
  Eigen::Vector3d pointing =
      Eigen::Vector3d::UnitZ();  ///< unit direction the pad pushes, tip frame
};

struct Finger {
  std::string name;
  KinematicChain chain;  ///< palm link -> fingertip link
  FingertipGeometry tip;
  bool thumb = false;
};

/// The range postures of chain variable `v` are drawn from: its limits, or one turn
/// [-pi, pi] for a continuous joint (infinite limits).
std::pair<double, double> sampling_range(const KinematicChain& chain, int v);

/// Which URDF geometry the collision check uses for the hand's links.
enum class HandGeometrySource { Collision, Visual };

/// A robotic hand: a URDF model, one kinematic chain per finger from the palm link to the finger's
/// tip link, fingertip contact geometry and the mounting frame an arm's flange carries.
///
/// Immutable after load and shared between threads (std::shared_ptr<const HandModel>); every
/// evaluation state lives in the caller's scratch objects. See load() for the descriptor format.
class HandModel {
 public:
  /// Loads a JSON hand descriptor (format in docs and in the README):
  /// {"name", "urdf" (relative to the descriptor), "palm_link", "mount_in_palm": {"position",
  /// "orientation" [qx,qy,qz,qw]}, "collision_geometry": "collision"|"visual",
  /// "fingers": [{"name", "tip_link", "thumb", "tip": {"center", "radius", "pointing"}}],
  /// "coupled_joints": [{"joint", "master", "multiplier", "offset"}]}.
  /// Throws FileError for a missing or malformed descriptor, URDF or mesh file, InputError for
  /// unknown link names, a descriptor without fingers, bad fingertip geometry or coupling.
  static std::shared_ptr<const HandModel> load(const std::filesystem::path& descriptor_json);
  /// The shipped default hand (hands/default/hand.json of the data folder, core/data_dir.hpp).
  static std::shared_ptr<const HandModel> load_default();
  /// "default", "allegro" (the shipped descriptor of the third-party Allegro URDF, which is not
  /// in the repository) or a descriptor path.
  static std::shared_ptr<const HandModel> load_named(const std::string& name_or_path);
  /// The folder holding the shipped hand descriptors: `$GRASPMAP_HANDS_DIR` if set, else
  /// data_dir() / "hands".
  static std::filesystem::path shipped_hands_dir();

  const std::string& name() const { return name_; }
  const std::filesystem::path& descriptor_path() const { return descriptor_path_; }
  const KinematicModel& model() const { return *model_; }
  const std::shared_ptr<const KinematicModel>& shared_model() const { return model_; }
  std::size_t palm_link() const { return palm_link_; }
  const std::vector<Finger>& fingers() const { return fingers_; }
  std::size_t num_fingers() const { return fingers_.size(); }
  /// Sum of the fingers' chain variables.
  int total_finger_dof() const { return total_finger_dof_; }
  /// The arm flange's mounting frame in the palm frame.
  const Eigen::Isometry3d& mount_in_palm() const { return mount_in_palm_; }
  HandGeometrySource geometry_source() const { return geometry_source_; }

  /// Conservative bounds for prefilters, computed at load time. For fingers i != j, every
  /// reachable pair of fingertip contact points is at most max_pair_distance(i, j) apart and at
  /// least min_pair_distance(i, j). Derivation: the origin e_k of finger k's first movable joint
  /// is fixed in the palm frame; by the triangle inequality the sphere centre stays within
  /// rho_k = (sum of the translations after that joint + prismatic travel + |centre|) of e_k,
  /// and the contact point within rho_k + radius_k. So the pair distance is in
  /// [max(0, |e_i - e_j| - s), |e_i - e_j| + s] with s = rho_i + r_i + rho_j + r_j. No sampling
  /// is used, so both are true bounds (the lower one is usually 0).
  double max_pair_distance(std::size_t i, std::size_t j) const;
  double min_pair_distance(std::size_t i, std::size_t j) const;
  /// The largest max_pair_distance over all pairs of fingers: no two contacts are farther apart.
  double max_contact_span() const;
  /// Centre e_k and radius rho_k + r_k of the ball holding every contact point of finger k.
  const Eigen::Vector3d& reach_center(std::size_t finger) const { return reach_center_[finger]; }
  double reach_radius(std::size_t finger) const { return reach_radius_[finger]; }

  /// Hash of the finger chains, fingertip geometry, palm and mount frames and link geometry, to
  /// tag grasp maps with the hand that made them.
  std::uint64_t fingerprint() const { return fingerprint_; }

  /// Index of finger `name`, InputError when unknown.
  std::size_t finger_index(const std::string& name) const;

 private:
  HandModel() = default;

  std::string name_;
  std::filesystem::path descriptor_path_;
  std::shared_ptr<const KinematicModel> model_;
  std::size_t palm_link_ = 0;
  std::vector<Finger> fingers_;
  int total_finger_dof_ = 0;
  Eigen::Isometry3d mount_in_palm_ = Eigen::Isometry3d::Identity();
  HandGeometrySource geometry_source_ = HandGeometrySource::Collision;
  std::vector<Eigen::Vector3d> reach_center_;
  std::vector<double> reach_radius_;
  std::uint64_t fingerprint_ = 0;

  friend class HandModelLoader;
};

/// Why `hand` likely cannot grasp `mesh` at all because of its size, or empty: an object thicker
/// everywhere (its smallest principal extent) than the hand's widest contact span, or shorter
/// than a fingertip's radius. A hint for a planner that ran out of attempts: a mesh read in the
/// wrong units (a model in millimetres read as metres is 1000 times too large).
std::string object_size_mismatch(const HandModel& hand, const TriangleMesh& mesh);

}  // namespace graspmap
