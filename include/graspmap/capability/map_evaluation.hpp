#pragma once

#include <cstdint>

#include "graspmap/capability/capability_map.hpp"
#include "graspmap/capability/reachability_oracle.hpp"
#include "graspmap/core/random.hpp"

namespace graspmap {

/// Agreement counts of the capability map with the exact oracle over random frames.
struct AgreementCounts {
  std::uint64_t samples = 0;
  std::uint64_t agree = 0;
  std::uint64_t false_positives = 0;  ///< map says reachable, IK says no
  std::uint64_t false_negatives = 0;  ///< map says unreachable, IK says yes
  std::uint64_t ik_reachable = 0;
  double agreement() const { return fraction(agree); }
  double false_positive_rate() const { return fraction(false_positives); }
  double false_negative_rate() const { return fraction(false_negatives); }
  double fraction(std::uint64_t count) const {
    return samples ? static_cast<double>(count) / static_cast<double>(samples) : 0.0;
  }
  void add(bool map_says, bool ik_says);
  void merge(const AgreementCounts& other);
};

struct MapEvaluation {
  AgreementCounts cube;          ///< all samples (uniform in the map's cube)
  AgreementCounts reach_sphere;  ///< the samples inside the reach sphere only
  double seconds = 0.0;
};

/// Compares the map with `oracle` on `samples` tip frames: positions uniform in the map's cube,
/// orientations uniform over SO(3). Deterministic for a seed, whatever the thread count.
MapEvaluation evaluate_map(const CapabilityMap& map, const ReachabilityOracle& oracle,
                           std::uint64_t samples, std::uint64_t seed = 1, int threads = 0);

/// A uniformly random rotation (Shoemake's method) from three uniforms of `rng`.
Eigen::Matrix3d random_rotation(Rng& rng);

}  // namespace graspmap
