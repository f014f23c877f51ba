#include "graspmap/bench/pooled_placements.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

#include "graspmap/core/error.hpp"
#include "graspmap/core/random.hpp"

namespace graspmap {

namespace {

/// Resamples of the runs for the interval; the stream is fixed so that the interval is a
/// function of the runs only.
constexpr int kResamples = 4000;
constexpr std::uint64_t kResampleSeed = 0x5eed0f5eed0f5eedull;

/// The sums one placement's ratios are made of, over some runs.
struct Sums {
  double original_quality = 0.0, improved_quality = 0.0;  ///< sum over grasps
  double original_grasps = 0.0, improved_grasps = 0.0;
  double original_attempts = 0.0, improved_attempts = 0.0;
  double original_seconds = 0.0, improved_seconds = 0.0;

  void add(const ReachabilityRow& row) {
    original_grasps += static_cast<double>(row.original.grasps.size());
    improved_grasps += static_cast<double>(row.improved.grasps.size());
    original_quality +=
        row.original.mean_quality() * static_cast<double>(row.original.grasps.size());
    improved_quality +=
        row.improved.mean_quality() * static_cast<double>(row.improved.grasps.size());
    original_attempts += static_cast<double>(row.original.attempts);
    improved_attempts += static_cast<double>(row.improved.attempts);
    original_seconds += row.original.seconds;
    improved_seconds += row.improved.seconds;
  }
  void add(const Sums& other) {
    original_quality += other.original_quality;
    improved_quality += other.improved_quality;
    original_grasps += other.original_grasps;
    improved_grasps += other.improved_grasps;
    original_attempts += other.original_attempts;
    improved_attempts += other.improved_attempts;
    original_seconds += other.original_seconds;
    improved_seconds += other.improved_seconds;
  }
  bool defined() const { return original_grasps > 0.0 && improved_grasps > 0.0; }
  double quality_ratio() const {
    if (!defined() || original_quality <= 0.0) return 0.0;
    return (improved_quality / improved_grasps) / (original_quality / original_grasps);
  }
  double per_grasp_ratio(double original, double improved) const {
    if (!defined() || improved <= 0.0) return 0.0;
    return (original / original_grasps) / (improved / improved_grasps);
  }
};

bool same_placement(const ReachabilityRow& a, const ReachabilityRow& b) {
  return a.object == b.object && a.position == b.position && a.yaw == b.yaw &&
         a.distance_from_centre == b.distance_from_centre;
}

/// The q-quantile of sorted values (linear between neighbours).
double quantile(const std::vector<double>& sorted, double q) {
  const double at = q * static_cast<double>(sorted.size() - 1);
  const auto below = static_cast<std::size_t>(std::floor(at));
  const std::size_t above = std::min(below + 1, sorted.size() - 1);
  return sorted[below] + (at - static_cast<double>(below)) * (sorted[above] - sorted[below]);
}

}  // namespace

std::vector<PooledPlacement> pool_placements(
    const std::vector<std::vector<ReachabilityRow>>& runs) {
  if (runs.empty()) throw InputError("pooling needs at least one run");
  for (const auto& run : runs) {
    if (run.size() != runs.front().size())
      throw InputError("the runs to pool have different numbers of placements");
    for (std::size_t i = 0; i < run.size(); ++i)
      if (!same_placement(run[i], runs.front()[i]))
        throw InputError("the runs to pool have different placements (placement " +
                         std::to_string(i) + ")");
  }
  std::vector<PooledPlacement> pooled;
  for (std::size_t i = 0; i < runs.front().size(); ++i) {
    const ReachabilityRow& first = runs.front()[i];
    PooledPlacement p;
    p.object = first.object;
    p.position = first.position;
    p.yaw = first.yaw;
    p.distance_from_centre = first.distance_from_centre;
    p.runs = runs.size();
    // Each run's sums once: the resamples below add them up instead of rereading the grasps.
    std::vector<Sums> per_run(runs.size());
    Sums all;
    double clusters = 0.0;
    p.min_run_quality_ratio = p.min_run_speedup = INFINITY;
    for (std::size_t k = 0; k < runs.size(); ++k) {
      const ReachabilityRow& row = runs[k][i];
      per_run[k].add(row);
      all.add(per_run[k]);
      clusters += row.diversity().cluster_ratio();
      p.min_run_quality_ratio = std::min(p.min_run_quality_ratio, row.quality_ratio());
      p.min_run_speedup = std::min(p.min_run_speedup, row.speedup());
    }
    p.original_grasps = static_cast<std::uint64_t>(all.original_grasps);
    p.improved_grasps = static_cast<std::uint64_t>(all.improved_grasps);
    p.original_mean_quality =
        all.original_grasps > 0 ? all.original_quality / all.original_grasps : 0.0;
    p.improved_mean_quality =
        all.improved_grasps > 0 ? all.improved_quality / all.improved_grasps : 0.0;
    p.quality_ratio = all.quality_ratio();
    p.attempt_ratio = all.per_grasp_ratio(all.original_attempts, all.improved_attempts);
    p.speedup = all.per_grasp_ratio(all.original_seconds, all.improved_seconds);
    p.cluster_ratio = clusters / static_cast<double>(runs.size());
    p.quality_ratio_low = p.quality_ratio_high = p.quality_ratio;
    if (runs.size() > 1) {
      Rng rng(kResampleSeed);
      std::vector<double> ratios;
      ratios.reserve(kResamples);
      for (int r = 0; r < kResamples; ++r) {
        Sums resample;
        for (std::size_t k = 0; k < runs.size(); ++k) resample.add(per_run[rng.below(runs.size())]);
        ratios.push_back(resample.quality_ratio());
      }
      std::sort(ratios.begin(), ratios.end());
      p.quality_ratio_low = quantile(ratios, 0.05);
      p.quality_ratio_high = quantile(ratios, 0.95);
    }
    pooled.push_back(p);
  }
  return pooled;
}

std::string pooled_markdown(const std::vector<PooledPlacement>& pooled) {
  std::ostringstream out;
  out << "| object | distance from centre (m) | yaw (deg) | runs | grasps, original / improved | "
         "quality ratio | 90 % interval over runs | lowest run | attempt ratio | speed-up | "
         "lowest run's speed-up | cluster ratio |\n"
      << "|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  char line[400];
  for (const PooledPlacement& p : pooled) {
    std::snprintf(line, sizeof line,
                  "| %s | %.3f | %.0f | %zu | %llu / %llu | %.3f | %.3f - %.3f | %.3f | %.2fx | "
                  "%.2fx | %.2fx | %.2f |\n",
                  p.object.c_str(), p.distance_from_centre, p.yaw * 180.0 / std::numbers::pi,
                  p.runs, static_cast<unsigned long long>(p.original_grasps),
                  static_cast<unsigned long long>(p.improved_grasps), p.quality_ratio,
                  p.quality_ratio_low, p.quality_ratio_high, p.min_run_quality_ratio,
                  p.attempt_ratio, p.speedup, p.min_run_speedup, p.cluster_ratio);
    out << line;
  }
  out << "\n(Pooled over the runs: each ratio is of all the runs' grasps, attempts and seconds "
         "together; the interval resamples the runs with replacement.)\n";
  return out.str();
}

}  // namespace graspmap
