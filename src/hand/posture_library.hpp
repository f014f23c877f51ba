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
  /// first; ties go to the lower index. Exact: a single-precision scan of every posture (laid
  /// out for vectorisation) picks the candidates, with a margin above its rounding error, and
  /// their double-precision distances decide. `scratch` is the caller's per-thread buffer
  /// (size() floats once warm).
  void nearest(std::span<const double> query, std::span<std::size_t> best,
               std::span<double> best_distance, std::vector<float>& scratch) const;
  /// The same answer by scanning every posture (the reference for tests).
  void nearest_brute_force(std::span<const double> query, std::span<std::size_t> best,
                           std::span<double> best_distance) const;

 private:
  std::size_t size_ = 0;
  std::size_t fingers_ = 0;
  std::size_t total_dof_ = 0;
  std::size_t signature_dim_ = 0;
  std::vector<double> joints_;
  std::vector<Eigen::Vector3d> centers_;
  std::vector<Eigen::Vector3d> pads_;
  std::vector<double> signatures_;
  /// The signatures in single precision, dimension by dimension (signature_dim x size): the
  /// scan runs over postures in the inner loop, four or eight at a time.
  std::vector<float> scan_table_;
  double largest_value_ = 0.0;  ///< largest |signature value|, for the scan's error bound

  void build_scan_table();
};

}  // namespace graspmap::hand_detail
