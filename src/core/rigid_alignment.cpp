#include "graspmap/core/rigid_alignment.hpp"

#include <algorithm>

#include <Eigen/SVD>

namespace graspmap {

Eigen::Isometry3d rigid_alignment(std::span<const Eigen::Vector3d> source,
                                  std::span<const Eigen::Vector3d> target) {
  const std::size_t n = std::min(source.size(), target.size());
  if (n == 0) return Eigen::Isometry3d::Identity();
  Eigen::Vector3d source_mean = Eigen::Vector3d::Zero();
  Eigen::Vector3d target_mean = Eigen::Vector3d::Zero();
  for (std::size_t k = 0; k < n; ++k) {
    source_mean += source[k];
    target_mean += target[k];
  }
  source_mean /= static_cast<double>(n);
  target_mean /= static_cast<double>(n);
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  for (std::size_t k = 0; k < n; ++k)
    covariance += (target[k] - target_mean) * (source[k] - source_mean).transpose();
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(covariance,
                                              Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Vector3d signs = Eigen::Vector3d::Ones();
  // A reflection would fit better for degenerate sets; a hand cannot mirror itself.
  if ((svd.matrixU() * svd.matrixV().transpose()).determinant() < 0.0) signs[2] = -1.0;
  Eigen::Isometry3d result = Eigen::Isometry3d::Identity();
  result.linear() = svd.matrixU() * signs.asDiagonal() * svd.matrixV().transpose();
  result.translation() = target_mean - result.linear() * source_mean;
  return result;
}

}  // namespace graspmap
