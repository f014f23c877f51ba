#pragma once

// Contacts from points a user gives (graspmap quality's --contacts file, the Python quality()):
// checked to lie on the object, with the surface normal when none is given.

#include <optional>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "graspmap/mesh/surface_locator.hpp"
#include "graspmap/wrench/contact.hpp"
#include "graspmap/wrench/quality.hpp"

namespace graspmap {

/// How far a given contact point may lie from the mesh, as a fraction of the object's radius rho:
/// enough for points rounded in a file or picked on a finer model of the same object, small
/// enough to catch points in the wrong units or frame.
inline constexpr double kSurfaceContactTolerance = 0.01;

/// The contact at `point` (object frame, metres) on the locator's mesh. Without `normal`: the
/// nearest surface point and its face's outward normal. With `normal` (outward, any non-zero
/// length): `point` itself and the normalised `normal`, on the nearest face. InputError
/// prefixed by `context` (e.g. "grasp 3, point 1") when the point is farther than
/// kSurfaceContactTolerance * rho from the surface, or the normal is zero, not finite or
/// points into the object (more than 90 degrees from the nearest face's outward normal).
Contact surface_contact(const SurfaceLocator& locator, const Eigen::Vector3d& point,
                        const std::optional<Eigen::Vector3d>& normal, const std::string& context);

/// Quality of a batch of grasps given as points: `points` holds g grasps of `fingers` contact
/// points each, as x, y, z, grasp after grasp (a row-major g x fingers x 3 array), and `normals`
/// is empty or shaped the same (outward normals). Each point becomes a contact by
/// surface_contact; the grasps are evaluated on `threads` threads (0 = all cores), each with its
/// own workspace, and the results do not depend on the thread count. InputError for the first
/// bad point by grasp index (not the first found: that would depend on the threads), prefixed
/// "grasp G, point I", or "point I" when `single` (one grasp given alone).
std::vector<QualityResult> evaluate_point_grasps(const QualityEvaluator& evaluator,
                                                 const SurfaceLocator& locator,
                                                 std::span<const double> points,
                                                 std::span<const double> normals,
                                                 std::size_t fingers, int threads,
                                                 bool single = false);

}  // namespace graspmap
