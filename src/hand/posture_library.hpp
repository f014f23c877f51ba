#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "graspmap/hand/hand_model.hpp"

namespace graspmap::hand_detail {

/// Weight (m per unit of cosine) of the pad-direction part of a signature against its distances.
inline constexpr double kSignatureDirectionWeight = 0.03;
/// Lever (m) of the extra alignment point along each pad direction, so the rigid fit also
/// matches the directions, not only the sphere centres.
inline constexpr double kAlignmentLever = 0.02;

/// Pose-invariant signature of a fingertip set: the pairwise centre distances and the weighted
/// cosines between the pad directions, pairs (i < j) in lexicographic order.
void fingertip_signature(std::span<const Eigen::Vector3d> centers,
                         std::span<const Eigen::Vector3d> pad_directions,
                         std::span<double> signature);

inline std::size_t signature_size(std::size_t fingers) {
  return fingers * (fingers - 1);
}

/// Finger postures sampled uniformly within the joint limits (deterministically, from a seed),
/// each with its fingertip sphere centres and pad directions in the palm frame and its signature.
class PostureLibrary {
 public:
  PostureLibrary(const HandModel& hand, std::size_t size, std::uint64_t seed);

  std::size_t size() const { return size_; }
  std::size_t fingers() const { return fingers_; }
  std::size_t signature_dim() const { return signature_dim_; }
  /// All finger variables of posture k, fingers concatenated in order.
  std::span<const double> joints(std::size_t k) const {
    return {joints_.data() + k * total_dof_, total_dof_};
  }
  std::span<const Eigen::Vector3d> centers(std::size_t k) const {
    return {centers_.data() + k * fingers_, fingers_};
  }
  std::span<const Eigen::Vector3d> pad_directions(std::size_t k) const {
    return {pads_.data() + k * fingers_, fingers_};
  }
  std::span<const double> signature(std::size_t k) const {
    return {signatures_.data() + k * signature_dim_, signature_dim_};
  }

  /// The `best.size()` postures whose signatures are nearest (Euclidean) to `query`, nearest
  /// first; ties go to the lower index. Exact: clusters of signatures are skipped only when the
  /// triangle inequality puts all of them out of the list.
  void nearest(std::span<const double> query, std::span<std::size_t> best,
               std::span<double> best_distance) const;
  /// The same answer by scanning every posture (the reference for tests).
  void nearest_brute_force(std::span<const double> query, std::span<std::size_t> best,
                           std::span<double> best_distance) const;
  std::size_t clusters() const { return cluster_start_.size() - 1; }

 private:
  std::size_t size_ = 0;
  std::size_t fingers_ = 0;
  std::size_t total_dof_ = 0;
  std::size_t signature_dim_ = 0;
  std::vector<double> joints_;
  std::vector<Eigen::Vector3d> centers_;
  std::vector<Eigen::Vector3d> pads_;
  std::vector<double> signatures_;
  // The index: postures grouped by their nearest cluster centre (members_ lists them cluster by
  // cluster, in ascending index within a cluster), each centre's signature and the largest
  // distance of a member from it.
  std::vector<std::uint32_t> members_;
  std::vector<std::size_t> cluster_start_;  ///< clusters + 1 offsets into members_
  std::vector<double> cluster_centers_;     ///< clusters x signature_dim
  std::vector<double> cluster_radius_;

  void build_index();
};

}  // namespace graspmap::hand_detail
