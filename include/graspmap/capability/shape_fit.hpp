#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace graspmap {

/// The shapes that summarise a voxel's reachable TCP z-axes (directions d, unit vectors):
/// - empty: nothing reachable;
/// - sphere: every direction;
/// - cone: angle(d, axis) <= angle;
/// - cylinder (double cone): min(angle(d, axis), pi - angle(d, axis)) <= angle;
/// - band (around the axis' equator): |pi/2 - angle(d, axis)| <= angle.
enum class ShapeKind : std::uint8_t { empty = 0, sphere = 1, cone = 2, cylinder = 3, band = 4 };

const char* shape_name(ShapeKind kind);

struct Shape {
  ShapeKind kind = ShapeKind::empty;
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();  ///< unit
  double angle = 0.0;                               ///< opening angle, radians

  bool contains(const Eigen::Vector3d& direction) const;
};

/// Shape fit error SFE = 100 * (reachable directions outside the shape + unreachable directions
/// inside it) / reachable directions. 0 when nothing is reachable.
double shape_fit_error(const Shape& shape, std::span<const Eigen::Vector3d> directions,
                       std::span<const std::uint8_t> reachable);

struct ShapeFit {
  Shape shape;
  double sfe = 0.0;
};

/// The best opening angle of a cone, cylinder or band about a fixed `axis`: sweeps the angle over
/// the sorted angles of all directions and keeps the one of least SFE (the first on ties), placed
/// midway between the last direction inside and the first outside.
ShapeFit fit_about_axis(ShapeKind kind, const Eigen::Vector3d& axis,
                        std::span<const Eigen::Vector3d> directions,
                        std::span<const std::uint8_t> reachable);

/// Candidate axes of the reachable directions: their mean and the principal axes (eigenvectors)
/// of their second-moment and covariance matrices, each with both signs.
std::vector<Eigen::Vector3d> candidate_axes(std::span<const Eigen::Vector3d> directions,
                                            std::span<const std::uint8_t> reachable);

/// The best shape for one voxel: sphere, and cone, cylinder and band about each candidate axis,
/// the best axis of each kind that starts within 10 SFE points of the best then refined by a local
/// search on the sphere; lowest SFE wins.
ShapeFit fit_shape(std::span<const Eigen::Vector3d> directions,
                   std::span<const std::uint8_t> reachable);

}  // namespace graspmap
