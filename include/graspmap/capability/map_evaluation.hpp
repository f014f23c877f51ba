#pragma once

#include <array>
#include <cstdint>

#include "graspmap/capability/capability_map.hpp"
#include "graspmap/capability/reachability_oracle.hpp"
#include "graspmap/capability/reachability_sphere_map.hpp"
#include "graspmap/core/random.hpp"

namespace graspmap {

/// Agreement counts of the capability map with the exact oracle over random frames.
struct AgreementCounts {
  std::uint64_t samples = 0;
  std::uint64_t agree = 0;
  std::uint64_t false_positives = 0;  ///< map says reachable, IK says no
  std::uint64_t false_negatives = 0;  ///< map says unreachable, IK says yes
  std::uint64_t ik_reachable = 0;
  /// Frames the map calls reachable that the oracle found reachable only on its second look
  /// (evaluate_map; without it they would be false positives).
  std::uint64_t second_look = 0;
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

/// Where the map's disagreements with the oracle come from, on the frames inside the reach sphere
/// (the same frames as evaluate_map's reach_sphere counts for the same seed). Each frame (p, R)
/// with TCP z-axis z is answered by five stages, each one discretisation more than the last:
///   0 exact: the oracle at (p, R);
///   1 rolls: any of the map's rolls about z (tcp_rotations(z, rolls)) at p;
///   2 position: the same at c_v - (edge / 2) z instead of p, v the voxel holding p + (edge / 2) z
///     (where the map looks the frame up): the TCP position its sphere samples for z (0 outside
///     the grid);
///   3 directions: the sphere map's bit (v, i), d_i the sphere direction nearest z;
///   4 fit: v's fitted shape at z (CapabilityMap::reachable_in_voxel);
///   5 blend: the capability map's answer (CapabilityMap::reachable: the 8 voxels around
///     p + (edge / 2) z blended).
/// stage[k] compares stage k with stage 0 (stage[5] is evaluate_map's reach_sphere counts);
/// step[k] (k = 1..5) counts the frames whose answer changes from stage k - 1 to stage k
/// (false_positives: turned reachable, false_negatives: turned unreachable).
struct ErrorBreakdown {
  static constexpr std::size_t kStages = 6;
  std::array<AgreementCounts, kStages> stage;
  std::array<AgreementCounts, kStages> step;  ///< step[0] unused
  double seconds = 0.0;
};

/// The breakdown above. `spheres` is the sphere map `map` was fitted from (same header: else
/// InputError). Calls the oracle up to 2 * rolls + 1 times per frame. Deterministic for a seed,
/// whatever the thread count.
ErrorBreakdown evaluate_error_sources(const CapabilityMap& map,
                                      const ReachabilitySphereMap& spheres,
                                      const ReachabilityOracle& oracle, std::uint64_t samples,
                                      std::uint64_t seed = 1, int threads = 0);

/// A uniformly random rotation (Shoemake's method) from three uniforms of `rng`.
Eigen::Matrix3d random_rotation(Rng& rng);

}  // namespace graspmap
