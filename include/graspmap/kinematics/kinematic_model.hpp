#pragma once

#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace graspmap {

/// One geometric primitive of a link, in the link frame (a URDF <collision> or <visual>).
struct LinkShape {
  enum class Kind { Box, Cylinder, Sphere, Mesh };
  Kind kind = Kind::Box;
  Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();  ///< shape frame in the link frame
  Eigen::Vector3d box_size = Eigen::Vector3d::Zero();        ///< Box: full edge lengths
  double radius = 0.0;                                       ///< Cylinder, Sphere
  double length = 0.0;              ///< Cylinder: along the shape's z axis, centred
  std::filesystem::path mesh_file;  ///< Mesh: resolved path, checked to exist (the URI as written
                                    ///< if require_meshes is off)
  Eigen::Vector3d mesh_scale = Eigen::Vector3d::Ones();  ///< Mesh: per-axis scale
};

enum class JointType { Revolute, Continuous, Prismatic, Fixed };

/// URDF <mimic>: position = multiplier * position(master) + offset.
struct JointMimic {
  std::size_t master = 0;  ///< index into KinematicModel::joints()
  double multiplier = 1.0;
  double offset = 0.0;
};

/// One joint: the child link frame is parent * origin * motion(q), motion about/along `axis`.
struct Joint {
  std::string name;
  JointType type = JointType::Fixed;
  std::size_t parent_link = 0;
  std::size_t child_link = 0;
  Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();  ///< joint frame in the parent link
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();           ///< unit vector, joint frame
  /// Limits in rad (revolute) or m (prismatic); continuous joints have -inf/+inf.
  double lower = 0.0;
  double upper = 0.0;
  std::optional<JointMimic> mimic;
  bool movable() const { return type != JointType::Fixed; }
};

struct Link {
  std::string name;
  std::optional<std::size_t> parent_joint;  ///< empty for the root
  std::vector<std::size_t> child_joints;
  std::vector<LinkShape> collision;
  std::vector<LinkShape> visual;
};

/// What the URDF loader checks beyond the XML itself.
struct UrdfOptions {
  /// Every collision and visual mesh must resolve to an existing file (else FileError). Off only
  /// for callers that never touch geometry (arm kinematics): mesh URIs are then not resolved at
  /// all and LinkShape::mesh_file keeps the URI as written, so a URDF whose meshes or packages
  /// are missing still loads.
  bool require_meshes = true;
  /// With require_meshes off: mesh URIs are resolved all the same where they can be (the file
  /// need not exist), and kept as written where they cannot (an unknown package). Arms load so:
  /// reachability needs no mesh, and the viewer draws the meshes it finds.
  bool resolve_meshes = false;
};

/// An immutable robot description from URDF (parsed with urdfdom): links, joints, their tree and
/// collision geometry. Shared read-only between threads; all evaluation state lives elsewhere.
///
/// Mesh file names are resolved as follows: `package://NAME/rest` relative to the folder of the
/// package NAME, found by walking up from the URDF's folder to the first folder that either is
/// NAME's package (holds a package.xml whose <name> is NAME, or is named NAME and holds a
/// package.xml or manifest.xml) or has such a child folder NAME. When no folder is that package
/// (URDFs exported with `package://meshes/...` and no package.xml), the path is guessed as the
/// first existing file F/NAME/rest for F the URDF's folder, then its parents, and a warning
/// naming the guess is recorded (warnings()). `file://path` and plain paths are relative to the
/// URDF's folder.
class KinematicModel {
 public:
  /// Loads a URDF file. Throws FileError for a missing or unreadable file, malformed XML, an
  /// invalid tree (several roots, a loop, a joint naming an unknown link), unresolvable
  /// package:// paths or missing mesh files; the message names the file and problem.
  static KinematicModel load(const std::filesystem::path& urdf_file,
                             const UrdfOptions& options = {});

  /// Parses URDF text; `source_name` names it in errors, relative mesh paths and package
  /// searches start from `base_dir`.
  static KinematicModel from_urdf_string(const std::string& xml, const std::string& source_name,
                                         const std::filesystem::path& base_dir,
                                         const UrdfOptions& options = {});

  const std::string& name() const { return name_; }
  /// The file (or source name) the model came from.
  const std::string& source() const { return source_; }
  const std::vector<Link>& links() const { return links_; }
  const std::vector<Joint>& joints() const { return joints_; }
  std::size_t root_link() const { return root_link_; }
  /// What loading guessed (package:// paths resolved without a package.xml), one line each, for
  /// the caller to show as warnings.
  const std::vector<std::string>& warnings() const { return warnings_; }

  std::optional<std::size_t> find_link(std::string_view name) const;
  std::optional<std::size_t> find_joint(std::string_view name) const;
  /// Like find_link, but an unknown name is an InputError that lists the model's links.
  std::size_t link_index(std::string_view name) const;
  std::size_t joint_index(std::string_view name) const;

  /// The joints on the path from `base_link` down to `tip_link`, in order. InputError unless
  /// tip_link is base_link or one of its descendants.
  std::vector<std::size_t> joint_path(std::size_t base_link, std::size_t tip_link) const;

  /// Forward kinematics of the whole tree: every link's frame in the root link's frame.
  /// `positions` is indexed like joints() (fixed joints' entries are ignored, mimic joints
  /// follow their master); `link_in_root` is resized to links().size() and overwritten.
  void link_frames(const Eigen::VectorXd& positions,
                   std::vector<Eigen::Isometry3d>& link_in_root) const;

 private:
  KinematicModel() = default;

  std::string name_;
  std::string source_;
  std::vector<Link> links_;
  std::vector<Joint> joints_;
  std::size_t root_link_ = 0;
  std::vector<std::size_t> topological_joints_;  ///< parents before children
  std::vector<std::string> warnings_;
};

/// The motion of one joint at position q: rotation about (revolute) or translation along
/// (prismatic) the unit axis; identity for fixed joints.
Eigen::Isometry3d joint_motion(JointType type, const Eigen::Vector3d& axis, double q);

}  // namespace graspmap
