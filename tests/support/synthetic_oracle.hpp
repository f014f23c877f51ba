#pragma once

#include <cmath>

#include "graspmap/capability/reachability_oracle.hpp"

namespace graspmap {

/// A stand-in arm with a known capability map, for tests and benchmarks: a tip frame is reachable
/// iff its position lies in the ball `reach` and its z-axis is within `angle` of `axis`
/// (double_cone: of +-axis). Voxels wholly inside the ball are then exact cones (cylinders).
class DirectionConeOracle final : public ReachabilityOracle {
 public:
  DirectionConeOracle(ReachSphere reach, const Eigen::Vector3d& axis, double angle,
                      bool double_cone = false)
      : reach_(reach),
        axis_(axis.normalized()),
        cos_angle_(std::cos(angle)),
        double_cone_(double_cone) {}

  bool reachable(const Eigen::Isometry3d& tip_in_base) const override {
    if ((tip_in_base.translation() - reach_.center).squaredNorm() > reach_.radius * reach_.radius)
      return false;
    const double cosine = tip_in_base.linear().col(2).dot(axis_);
    return (double_cone_ ? std::abs(cosine) : cosine) >= cos_angle_;
  }
  ReachSphere reach() const override { return reach_; }
  OracleDescription description() const override {
    return {"synthetic", "base", "tip", "direction-cone", "synthetic direction cone"};
  }

 private:
  ReachSphere reach_;
  Eigen::Vector3d axis_;
  double cos_angle_;
  bool double_cone_;
};

}  // namespace graspmap
