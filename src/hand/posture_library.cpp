#include "posture_library.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

#include "graspmap/core/random.hpp"

namespace graspmap::hand_detail {

void fingertip_signature(std::span<const Eigen::Vector3d> centers,
                         std::span<const Eigen::Vector3d> pad_directions,
                         std::span<double> signature) {
  std::size_t k = 0;
  for (std::size_t i = 0; i < centers.size(); ++i)
    for (std::size_t j = i + 1; j < centers.size(); ++j) {
      signature[k++] = (centers[i] - centers[j]).norm();
      signature[k++] = kSignatureDirectionWeight * pad_directions[i].dot(pad_directions[j]);
    }
}

PostureLibrary::PostureLibrary(const HandModel& hand, std::size_t size, std::uint64_t seed)
    : size_(size),
      fingers_(hand.num_fingers()),
      total_dof_(static_cast<std::size_t>(hand.total_finger_dof())),
      signature_dim_(signature_size(hand.num_fingers())) {
  joints_.resize(size_ * total_dof_);
  centers_.resize(size_ * fingers_);
  pads_.resize(size_ * fingers_);
  signatures_.resize(size_ * signature_dim_);
  Rng rng(seed);
  for (std::size_t k = 0; k < size_; ++k) {
    double* q_all = joints_.data() + k * total_dof_;
    for (std::size_t f = 0; f < fingers_; ++f) {
      const Finger& finger = hand.fingers()[f];
      JointVector q(finger.chain.dof());
      for (int v = 0; v < q.size(); ++v) {
        const auto [lo, hi] = sampling_range(finger.chain, v);
        q[v] = rng.uniform(lo, hi);
        *q_all++ = q[v];
      }
      const Eigen::Isometry3d tip = finger.chain.forward(q);
      centers_[k * fingers_ + f] = tip * finger.tip.center;
      pads_[k * fingers_ + f] = tip.linear() * finger.tip.pointing;
    }
    fingertip_signature(centers(k), pad_directions(k),
                        {signatures_.data() + k * signature_dim_, signature_dim_});
  }
  build_scan_table();
}

namespace {

double squared_distance(const double* a, const double* b, std::size_t dim) {
  double d = 0.0;
  for (std::size_t i = 0; i < dim; ++i) {
    const double e = a[i] - b[i];
    d += e * e;
  }
  return d;
}

/// The short list of the nearest postures, ordered by (squared distance, index): the order of
/// an ascending scan that keeps the first of equal distances, whatever order postures come in.
class NearestList {
 public:
  NearestList(std::span<std::size_t> best, std::span<double> distance)
      : best_(best), distance_(distance) {
    for (double& d : distance_) d = std::numeric_limits<double>::infinity();
    for (std::size_t& b : best_) b = std::numeric_limits<std::size_t>::max();
  }
  /// Squared distance a posture must not exceed to enter (ties may still enter by index).
  double bound() const { return distance_.back(); }
  void offer(double d, std::size_t k) {
    auto before = [&](std::size_t slot) {
      return d < distance_[slot] || (d == distance_[slot] && k < best_[slot]);
    };
    std::size_t pos = best_.size() - 1;
    if (!before(pos)) return;
    while (pos > 0 && before(pos - 1)) {
      distance_[pos] = distance_[pos - 1];
      best_[pos] = best_[pos - 1];
      --pos;
    }
    distance_[pos] = d;
    best_[pos] = k;
  }
  void finish() {
    for (double& d : distance_) d = std::sqrt(d);
  }

 private:
  std::span<std::size_t> best_;
  std::span<double> distance_;
};

}  // namespace

void PostureLibrary::build_scan_table() {
  scan_table_.resize(signature_dim_ * size_);
  for (std::size_t k = 0; k < size_; ++k)
    for (std::size_t i = 0; i < signature_dim_; ++i) {
      const double value = signatures_[k * signature_dim_ + i];
      scan_table_[i * size_ + k] = static_cast<float>(value);
      largest_value_ = std::max(largest_value_, std::abs(value));
    }
}

void PostureLibrary::nearest(std::span<const double> query, std::span<std::size_t> best,
                             std::span<double> best_distance, std::vector<float>& rough) const {
  if (best.empty()) return;
  const std::size_t dim = signature_dim_;
  // Single-precision squared distances of every posture (vectorised over postures).
  rough.assign(size_, 0.0f);
  for (std::size_t i = 0; i < dim; ++i) {
    const float q = static_cast<float>(query[i]);
    const float* column = scan_table_.data() + i * size_;
    float* out = rough.data();
    for (std::size_t k = 0; k < size_; ++k) {
      const float e = column[k] - q;
      out[k] += e * e;
    }
  }
  // The wanted-th smallest rough distance, then every posture within the rounding margin of it:
  // the exact nearest ones are among them. Rounding the signature and query values to float
  // moves each difference by at most ~1.2e-7 (|s| + |q|), so each squared distance by at most
  // a few 1e-6 (|s| + |q|) sqrt(d2) plus 1e-6 d2 over a dozen terms; the margin is well above.
  NearestList rough_list(best, best_distance);
  for (std::size_t k = 0; k < size_; ++k)
    if (rough[k] <= rough_list.bound()) rough_list.offer(rough[k], k);
  const double threshold = rough_list.bound();
  double largest_query = 0.0;
  for (std::size_t i = 0; i < dim; ++i) largest_query = std::max(largest_query, std::abs(query[i]));
  const double scale = largest_value_ + largest_query + 1.0;
  const double margin = 1e-4 * scale * std::sqrt(threshold) + 1e-4 * threshold + 1e-12;
  NearestList list(best, best_distance);
  for (std::size_t k = 0; k < size_; ++k)
    if (static_cast<double>(rough[k]) <= threshold + margin)
      list.offer(squared_distance(signatures_.data() + k * dim, query.data(), dim), k);
  list.finish();
}

void PostureLibrary::nearest_brute_force(std::span<const double> query, std::span<std::size_t> best,
                                         std::span<double> best_distance) const {
  if (best.empty()) return;
  NearestList list(best, best_distance);
  for (std::size_t k = 0; k < size_; ++k)
    list.offer(
        squared_distance(signatures_.data() + k * signature_dim_, query.data(), signature_dim_), k);
  list.finish();
}

}  // namespace graspmap::hand_detail
