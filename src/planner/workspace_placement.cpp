#include "graspmap/planner/workspace_placement.hpp"

#include <array>
#include <cmath>
#include <vector>

#include "graspmap/core/error.hpp"

namespace graspmap {

namespace {

// The voxel offsets whose centres lie within `radius` of a voxel centre.
std::vector<std::array<int, 3>> ball_offsets(double edge, double radius) {
  const int n = static_cast<int>(std::floor(radius / edge));
  std::vector<std::array<int, 3>> offsets;
  for (int i = -n; i <= n; ++i)
    for (int j = -n; j <= n; ++j)
      for (int k = -n; k <= n; ++k)
        if (edge * std::sqrt(static_cast<double>(i * i + j * j + k * k)) <= radius + 1e-12)
          offsets.push_back({i, j, k});
  return offsets;
}

// Mean index over the voxels at `position` + edge * offset (voxel centres when `position` is
// one); points outside the grid count as 0, so every ball has the same size.
double ball_mean(const CapabilityMap& map, const Eigen::Vector3d& position,
                 const std::vector<std::array<int, 3>>& offsets) {
  const double edge = map.grid().edge();
  double sum = 0.0;
  for (const auto& o : offsets) {
    const std::int64_t v = map.voxel_at(position + edge * Eigen::Vector3d(o[0], o[1], o[2]));
    if (v >= 0) sum += map.reachability_index(static_cast<std::size_t>(v));
  }
  return sum / static_cast<double>(offsets.size());
}

}  // namespace

double mean_reachability(const CapabilityMap& map, const Eigen::Vector3d& position,
                         double hand_radius) {
  return ball_mean(map, position, ball_offsets(map.grid().edge(), hand_radius));
}

WorkspacePoint workspace_centre(const CapabilityMap& map, double hand_radius, double min_height) {
  if (!(hand_radius >= 0.0)) throw InputError("the hand's reach must be >= 0");
  const auto offsets = ball_offsets(map.grid().edge(), hand_radius);
  WorkspacePoint best;
  bool found = false;
  for (std::size_t v = 0; v < map.size(); ++v) {
    if (map.reachability_index(v) <= 0.0f) continue;
    const Eigen::Vector3d center = map.grid().center(v);
    if (center.z() < min_height) continue;
    const double mean = ball_mean(map, center, offsets);
    if (!found || mean > best.mean_index) {
      best = {center, mean};
      found = true;
    }
  }
  if (!found)
    throw InputError("the capability map has no reachable voxel above the height " +
                     std::to_string(min_height) + " m");
  return best;
}

Eigen::Vector3d outward_direction(const CapabilityMap& map, const Eigen::Vector3d& centre) {
  Eigen::Vector3d out = centre - map.header().reach.center;
  out.z() = 0.0;
  if (out.norm() < 1e-9) return Eigen::Vector3d::UnitX();
  return out.normalized();
}

WorkspacePoint workspace_border(const CapabilityMap& map, const WorkspacePoint& centre,
                                double hand_radius, double fraction) {
  if (!(fraction > 0.0 && fraction < 1.0))
    throw InputError("the border fraction must be in (0, 1)");
  const Eigen::Vector3d direction = outward_direction(map, centre.position);
  const double step = map.grid().edge();
  const double limit = 2.0 * map.header().reach.radius + hand_radius;
  WorkspacePoint border = centre;
  for (double t = step; t <= limit; t += step) {
    const Eigen::Vector3d p = centre.position + t * direction;
    const double mean = mean_reachability(map, p, hand_radius);
    if (mean < fraction * centre.mean_index) break;
    border = {p, mean};
  }
  return border;
}

Eigen::Isometry3d object_pose_at(const TriangleMesh& mesh, const Eigen::Vector3d& position,
                                 double yaw) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  pose.translation() = position - pose.linear() * mesh.center();
  return pose;
}

}  // namespace graspmap
