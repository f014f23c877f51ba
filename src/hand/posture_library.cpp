#include "posture_library.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <utility>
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
        // Continuous joints have infinite limits: one turn covers them.
        const double lo =
            std::isfinite(finger.chain.lower()[v]) ? finger.chain.lower()[v] : -std::numbers::pi;
        const double hi =
            std::isfinite(finger.chain.upper()[v]) ? finger.chain.upper()[v] : std::numbers::pi;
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
  build_index();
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

void PostureLibrary::build_index() {
  // About sqrt(size) clusters from farthest-point sampling (deterministic), refined by two
  // rounds of Lloyd's assignment and mean; any clustering keeps nearest() exact, a tight one
  // lets it skip more.
  const std::size_t dim = signature_dim_;
  const std::size_t count =
      size_ == 0
          ? 0
          : std::clamp<std::size_t>(static_cast<std::size_t>(std::sqrt(double(size_))), 1, 256);
  cluster_centers_.assign(count * dim, 0.0);
  std::vector<double> nearest_center(size_, std::numeric_limits<double>::infinity());
  std::vector<std::uint32_t> assignment(size_, 0);
  std::size_t next = 0;
  for (std::size_t c = 0; c < count; ++c) {
    std::copy_n(signatures_.data() + next * dim, dim, cluster_centers_.data() + c * dim);
    double farthest = -1.0;
    for (std::size_t k = 0; k < size_; ++k) {
      nearest_center[k] = std::min(
          nearest_center[k],
          squared_distance(signatures_.data() + k * dim, cluster_centers_.data() + c * dim, dim));
      if (nearest_center[k] > farthest) farthest = nearest_center[k], next = k;
    }
  }
  auto assign = [&] {
    for (std::size_t k = 0; k < size_; ++k) {
      double best = std::numeric_limits<double>::infinity();
      for (std::size_t c = 0; c < count; ++c) {
        const double d =
            squared_distance(signatures_.data() + k * dim, cluster_centers_.data() + c * dim, dim);
        if (d < best) best = d, assignment[k] = static_cast<std::uint32_t>(c);
      }
    }
  };
  for (int round = 0; round < 2; ++round) {
    assign();
    std::vector<double> sums(count * dim, 0.0);
    std::vector<std::size_t> members(count, 0);
    for (std::size_t k = 0; k < size_; ++k) {
      ++members[assignment[k]];
      for (std::size_t i = 0; i < dim; ++i)
        sums[assignment[k] * dim + i] += signatures_[k * dim + i];
    }
    for (std::size_t c = 0; c < count; ++c)
      if (members[c] > 0)
        for (std::size_t i = 0; i < dim; ++i)
          cluster_centers_[c * dim + i] = sums[c * dim + i] / static_cast<double>(members[c]);
  }
  assign();
  cluster_start_.assign(count + 1, 0);
  for (std::size_t k = 0; k < size_; ++k) ++cluster_start_[assignment[k] + 1];
  for (std::size_t c = 0; c < count; ++c) cluster_start_[c + 1] += cluster_start_[c];
  members_.assign(size_, 0);
  std::vector<std::size_t> fill(cluster_start_.begin(), cluster_start_.end() - 1);
  cluster_radius_.assign(count, 0.0);
  for (std::size_t k = 0; k < size_; ++k) {
    const std::size_t c = assignment[k];
    members_[fill[c]++] = static_cast<std::uint32_t>(k);
    cluster_radius_[c] = std::max(
        cluster_radius_[c], std::sqrt(squared_distance(signatures_.data() + k * dim,
                                                       cluster_centers_.data() + c * dim, dim)));
  }
}

void PostureLibrary::nearest(std::span<const double> query, std::span<std::size_t> best,
                             std::span<double> best_distance) const {
  if (best.empty()) return;
  const std::size_t dim = signature_dim_;
  const std::size_t count = clusters();
  // Clusters nearest first, so the list fills with close postures and the bound tightens early.
  std::array<std::pair<double, std::uint32_t>, 256> order;
  for (std::size_t c = 0; c < count; ++c)
    order[c] = {std::sqrt(squared_distance(query.data(), cluster_centers_.data() + c * dim, dim)),
                static_cast<std::uint32_t>(c)};
  std::sort(order.begin(), order.begin() + static_cast<std::ptrdiff_t>(count));
  NearestList list(best, best_distance);
  for (std::size_t o = 0; o < count; ++o) {
    const auto [center_distance, c] = order[o];
    // Every member is at least center_distance - radius away (triangle inequality); the margin
    // covers rounding, so no posture that could enter the list is ever skipped.
    const double bound = list.bound();
    if (center_distance - cluster_radius_[c] > std::sqrt(bound) * (1.0 + 1e-9) + 1e-12) continue;
    for (std::size_t m = cluster_start_[c]; m < cluster_start_[c + 1]; ++m) {
      const std::size_t k = members_[m];
      const double* s = signatures_.data() + k * dim;
      // Partial sums only grow: abandon a posture once it cannot enter (same summation order
      // as the full distance, so an entering posture's value is the brute-force one).
      const double limit = list.bound();
      double d = 0.0;
      for (std::size_t i = 0; i < dim && d <= limit; i += 4) {
        const std::size_t end = std::min(dim, i + 4);
        for (std::size_t j = i; j < end; ++j) {
          const double e = s[j] - query[j];
          d += e * e;
        }
      }
      if (d <= limit) list.offer(d, k);
    }
  }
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
