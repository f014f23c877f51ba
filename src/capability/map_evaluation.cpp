#include "graspmap/capability/map_evaluation.hpp"

#include <cmath>
#include <numbers>
#include <vector>

#include "graspmap/capability/sphere_map_builder.hpp"
#include "graspmap/core/error.hpp"
#include "graspmap/core/parallel_for.hpp"
#include "graspmap/core/timing.hpp"

namespace graspmap {

void AgreementCounts::add(bool map_says, bool ik_says) {
  ++samples;
  agree += map_says == ik_says;
  false_positives += map_says && !ik_says;
  false_negatives += !map_says && ik_says;
  ik_reachable += ik_says;
}

void AgreementCounts::merge(const AgreementCounts& other) {
  samples += other.samples;
  agree += other.agree;
  false_positives += other.false_positives;
  false_negatives += other.false_negatives;
  ik_reachable += other.ik_reachable;
}

Eigen::Matrix3d random_rotation(Rng& rng) {
  const double u1 = rng.uniform();
  const double u2 = 2.0 * std::numbers::pi * rng.uniform();
  const double u3 = 2.0 * std::numbers::pi * rng.uniform();
  const double a = std::sqrt(1.0 - u1);
  const double b = std::sqrt(u1);
  return Eigen::Quaterniond(b * std::cos(u3), a * std::sin(u2), a * std::cos(u2), b * std::sin(u3))
      .normalized()
      .toRotationMatrix();
}

MapEvaluation evaluate_map(const CapabilityMap& map, const ReachabilityOracle& oracle,
                           std::uint64_t samples, std::uint64_t seed, int threads) {
  if (samples == 0) throw InputError("evaluation needs at least one sample");
  Stopwatch clock;
  const VoxelGrid& grid = map.grid();
  const Eigen::Vector3d extent =
      grid.edge() * Eigen::Vector3d(grid.dims()[0], grid.dims()[1], grid.dims()[2]);
  const ReachSphere reach = map.header().reach;
  constexpr std::uint64_t kChunk = 4096;
  const std::uint64_t chunks = (samples + kChunk - 1) / kChunk;
  std::vector<MapEvaluation> partial(static_cast<std::size_t>(chunks));
  parallel_for(chunks, resolve_thread_count(threads), [&](std::size_t chunk, std::size_t) {
    Rng rng = Rng::stream(seed, chunk);
    MapEvaluation& result = partial[chunk];
    const std::uint64_t end = std::min<std::uint64_t>(samples, (chunk + 1) * kChunk);
    Eigen::Isometry3d tip = Eigen::Isometry3d::Identity();
    for (std::uint64_t s = chunk * kChunk; s < end; ++s) {
      for (int c = 0; c < 3; ++c)
        tip.translation()[c] = grid.origin()[c] + extent[c] * rng.uniform();
      tip.linear() = random_rotation(rng);
      const bool map_says = map.reachable(tip);
      const bool ik_says = oracle.reachable(tip);
      result.cube.add(map_says, ik_says);
      if ((tip.translation() - reach.center).norm() <= reach.radius)
        result.reach_sphere.add(map_says, ik_says);
    }
  });
  MapEvaluation total;
  for (const auto& p : partial) {
    total.cube.merge(p.cube);
    total.reach_sphere.merge(p.reach_sphere);
  }
  total.seconds = clock.seconds();
  return total;
}

}  // namespace graspmap
