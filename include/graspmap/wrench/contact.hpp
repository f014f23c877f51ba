#pragma once

#include <cstddef>
#include <span>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace graspmap {

/// A point contact with friction on the object's surface. Not a SurfacePoint (mesh module): the
/// normal is part of the contact (the direction the finger pushes against, which every wrench
/// needs), and a contact may come from a grasp file whose normal is not the face's.
struct Contact {
  Eigen::Vector3d point;   ///< on the surface, metres, object frame
  Eigen::Vector3d normal;  ///< outward unit surface normal (the finger pushes along -normal)
  std::size_t face = 0;    ///< index of the mesh face the point lies on
};

/// Coulomb friction linearised as an m-edge pyramid inscribed in the cone.
struct FrictionModel {
  double mu = 0.5;  ///< friction coefficient, >= 0
  int edges = 8;    ///< pyramid edges m, 3 to 1024
  /// Throws InputError when mu is negative or not finite or edges is outside [3, 1024].
  void validate() const;
};

/// The project's tangent basis: a = (1,0,0) if |n.x| < 0.9 else (0,1,0), t1 = normalize(a x n),
/// t2 = n x t1, with n the inward unit normal. Every part of the library (and the OWS) must use
/// the same basis so pyramids are comparable.
void tangent_basis(const Eigen::Vector3d& inward_normal, Eigen::Vector3d& t1, Eigen::Vector3d& t2);

/// Edge j of the pyramid, n + mu (cos(2 pi j/m) t1 + sin(2 pi j/m) t2): unit normal component,
/// not unit length. `edges` must hold friction.edges vectors.
void friction_pyramid(const Eigen::Vector3d& inward_normal, const FrictionModel& friction,
                      std::span<Eigen::Vector3d> edges);

}  // namespace graspmap
