#include "graspmap/capability/map_evaluation.hpp"

#include <cmath>
#include <numbers>
#include <vector>

#include "graspmap/capability/sphere_map_builder.hpp"
#include "graspmap/capability/sphere_sampling.hpp"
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
  second_look += other.second_look;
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

namespace {

/// The evaluation's frames: positions uniform in the map's cube, orientations uniform.
class FrameDraw {
 public:
  explicit FrameDraw(const VoxelGrid& grid)
      : origin_(grid.origin()),
        extent_(grid.edge() * Eigen::Vector3d(grid.dims()[0], grid.dims()[1], grid.dims()[2])) {}
  Eigen::Isometry3d operator()(Rng& rng) const {
    Eigen::Isometry3d tip = Eigen::Isometry3d::Identity();
    for (int c = 0; c < 3; ++c) tip.translation()[c] = origin_[c] + extent_[c] * rng.uniform();
    tip.linear() = random_rotation(rng);
    return tip;
  }

 private:
  Eigen::Vector3d origin_;
  Eigen::Vector3d extent_;
};

constexpr std::uint64_t kChunk = 4096;

}  // namespace

MapEvaluation evaluate_map(const CapabilityMap& map, const ReachabilityOracle& oracle,
                           std::uint64_t samples, std::uint64_t seed, int threads) {
  if (samples == 0) throw InputError("evaluation needs at least one sample");
  Stopwatch clock;
  const FrameDraw draw(map.grid());
  const ReachSphere reach = map.header().reach;
  const std::uint64_t chunks = (samples + kChunk - 1) / kChunk;
  std::vector<MapEvaluation> partial(static_cast<std::size_t>(chunks));
  parallel_for(chunks, resolve_thread_count(threads), [&](std::size_t chunk, std::size_t) {
    Rng rng = Rng::stream(seed, chunk);
    MapEvaluation& result = partial[chunk];
    const std::uint64_t end = std::min<std::uint64_t>(samples, (chunk + 1) * kChunk);
    for (std::uint64_t s = chunk * kChunk; s < end; ++s) {
      const Eigen::Isometry3d tip = draw(rng);
      const bool map_says = map.reachable(tip);
      // A frame the map calls reachable and the oracle does not gets the oracle's second look:
      // a non-exact oracle's misses there would count as the map's false positives.
      const bool first = oracle.reachable(tip);
      const bool second = !first && map_says && oracle.reachable_on_second_look(tip);
      const bool ik_says = first || second;
      const bool inside = (tip.translation() - reach.center).norm() <= reach.radius;
      result.cube.add(map_says, ik_says);
      result.cube.second_look += second;
      if (inside) {
        result.reach_sphere.add(map_says, ik_says);
        result.reach_sphere.second_look += second;
      }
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

ErrorBreakdown evaluate_error_sources(const CapabilityMap& map,
                                      const ReachabilitySphereMap& spheres,
                                      const ReachabilityOracle& oracle, std::uint64_t samples,
                                      std::uint64_t seed, int threads) {
  if (samples == 0) throw InputError("evaluation needs at least one sample");
  const std::string difference = map.header().difference(spheres.header());
  if (!difference.empty())
    throw InputError("the sphere map is not the one the capability map was fitted from: " +
                     difference);
  Stopwatch clock;
  const FrameDraw draw(map.grid());
  const ReachSphere reach = map.header().reach;
  const double half_edge = 0.5 * map.grid().edge();
  const int rolls = map.header().rolls;
  const std::vector<Eigen::Vector3d>& directions = spheres.directions();
  // Any of the map's rolls about `z` reachable at `position`.
  const auto any_roll = [&](const Eigen::Vector3d& position, const Eigen::Vector3d& z) {
    Eigen::Isometry3d frame = Eigen::Isometry3d::Identity();
    frame.translation() = position;
    for (const Eigen::Matrix3d& rotation : tcp_rotations(z, rolls)) {
      frame.linear() = rotation;
      if (oracle.reachable(frame)) return true;
    }
    return false;
  };
  const std::uint64_t chunks = (samples + kChunk - 1) / kChunk;
  std::vector<ErrorBreakdown> partial(static_cast<std::size_t>(chunks));
  parallel_for(chunks, resolve_thread_count(threads), [&](std::size_t chunk, std::size_t) {
    Rng rng = Rng::stream(seed, chunk);
    ErrorBreakdown& result = partial[chunk];
    const std::uint64_t end = std::min<std::uint64_t>(samples, (chunk + 1) * kChunk);
    for (std::uint64_t s = chunk * kChunk; s < end; ++s) {
      const Eigen::Isometry3d tip = draw(rng);
      const Eigen::Vector3d p = tip.translation();
      if ((p - reach.center).norm() > reach.radius) continue;
      const Eigen::Vector3d z = tip.linear().col(2);
      std::size_t nearest = 0;
      for (std::size_t i = 1; i < directions.size(); ++i)
        if (directions[i].dot(z) > directions[nearest].dot(z)) nearest = i;
      const std::int64_t voxel = map.grid().locate(p + half_edge * z);
      std::array<bool, 6> says{};
      says[0] = oracle.reachable(tip);
      says[1] = any_roll(p, z);
      // As in evaluate_map: where the map says reachable, the oracle's second look.
      if (!says[0] && map.reachable(tip)) says[0] = oracle.reachable_on_second_look(tip);
      says[2] = voxel >= 0 &&
                any_roll(map.grid().center(static_cast<std::size_t>(voxel)) - half_edge * z, z);
      says[3] = voxel >= 0 &&
                spheres.point_reachable(static_cast<std::size_t>(voxel), static_cast<int>(nearest));
      says[4] = map.reachable_in_voxel(tip);
      says[5] = map.reachable(tip);
      for (std::size_t k = 0; k < ErrorBreakdown::kStages; ++k) {
        result.stage[k].add(says[k], says[0]);
        if (k > 0) result.step[k].add(says[k], says[k - 1]);
      }
    }
  });
  ErrorBreakdown total;
  for (const auto& p : partial)
    for (std::size_t k = 0; k < ErrorBreakdown::kStages; ++k) {
      total.stage[k].merge(p.stage[k]);
      total.step[k].merge(p.step[k]);
    }
  total.seconds = clock.seconds();
  return total;
}

}  // namespace graspmap
