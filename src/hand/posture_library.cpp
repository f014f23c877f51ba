#include "posture_library.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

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
}

void PostureLibrary::nearest(std::span<const double> query, std::span<std::size_t> best,
                             std::span<double> best_distance) const {
  const std::size_t wanted = best.size();
  for (std::size_t b = 0; b < wanted; ++b)
    best_distance[b] = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < size_; ++k) {
    const double* s = signatures_.data() + k * signature_dim_;
    // Partial sums only grow: a posture is abandoned as soon as it cannot enter the list (most
    // are after a few terms when only the nearest one or two are wanted). Same result.
    const double bound = best_distance[wanted - 1];
    double d = 0.0;
    for (std::size_t i = 0; i < signature_dim_ && d < bound; i += 4) {
      const std::size_t end = std::min(signature_dim_, i + 4);
      for (std::size_t j = i; j < end; ++j) {
        const double e = s[j] - query[j];
        d += e * e;
      }
    }
    if (d >= bound) continue;
    // Insertion into the short sorted list.
    std::size_t pos = wanted - 1;
    while (pos > 0 && best_distance[pos - 1] > d) {
      best_distance[pos] = best_distance[pos - 1];
      best[pos] = best[pos - 1];
      --pos;
    }
    best_distance[pos] = d;
    best[pos] = k;
  }
  for (std::size_t b = 0; b < wanted; ++b) best_distance[b] = std::sqrt(best_distance[b]);
}

}  // namespace graspmap::hand_detail
