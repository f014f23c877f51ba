#pragma once

#include <span>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace graspmap {

/// Rigid transform T minimising sum_k |T * source_k - target_k|^2 over the first
/// min(source.size(), target.size()) pairs (Kabsch; no scaling, never a reflection).
/// Fixed-size and allocation-free.
Eigen::Isometry3d rigid_alignment(std::span<const Eigen::Vector3d> source,
                                  std::span<const Eigen::Vector3d> target);

}  // namespace graspmap
