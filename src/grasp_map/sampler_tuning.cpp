#include "graspmap/grasp_map/sampler_tuning.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <numbers>
#include <numeric>

#include "graspmap/core/error.hpp"
#include "graspmap/core/random.hpp"
#include "graspmap/grasp_map/grasp_map_sampler.hpp"
#include "graspmap/planner/grasp_diversity.hpp"

namespace graspmap {

namespace {

/// The searched parameters as a point, with their ranges: theta_max_quality, theta_frequency,
/// theta_mean_quality, floor, min_perplexity, smoothing_rings.
constexpr std::size_t kDims = 6;
using Point = std::array<double, kDims>;
constexpr Point kLower = {0.0, 0.0, 0.0, 0.0, 0.0, 0.0};
constexpr Point kUpper = {24.0, 24.0, 24.0, 0.5, 0.9, 3.0};
/// Spreads never shrink below this fraction of the range: noise in attempts per grasp would
/// otherwise freeze the search on an early lucky draw.
constexpr double kMinSpread = 0.03;
/// Weight of the new elite statistics against the old ones per iteration (smoothed CEM).
constexpr double kSmoothing = 0.7;

Point to_point(const GraspMapSamplerOptions& o) {
  return {o.theta_max_quality,  o.theta_frequency,
          o.theta_mean_quality, o.floor,
          o.min_perplexity,     static_cast<double>(o.smoothing_rings)};
}

GraspMapSamplerOptions to_options(const Point& x, const GraspMapSamplerOptions& base) {
  GraspMapSamplerOptions o = base;
  o.theta_max_quality = x[0];
  o.theta_frequency = x[1];
  o.theta_mean_quality = x[2];
  o.floor = x[3];
  o.min_perplexity = x[4];
  o.smoothing_rings = static_cast<int>(std::lround(x[5]));
  return o;
}

/// A normal draw by Box-Muller (the project's Rng has uniforms only).
double normal(Rng& rng) {
  const double u = 1.0 - rng.uniform();  // (0, 1]
  return std::sqrt(-2.0 * std::log(u)) * std::cos(2.0 * std::numbers::pi * rng.uniform());
}

class TrialRunner {
 public:
  TrialRunner(const PlanningContext& context, const GraspMap& map,
              const SamplerTuningOptions& options)
      : context_(context), map_(map), options_(options) {}

  SamplerTrial run(const GraspMapSamplerOptions* sampler, std::uint64_t seed) const {
    SamplerTrial trial;
    if (sampler) trial.options = *sampler;
    trial.seed = seed;
    std::shared_ptr<const FaceSampler> faces;
    if (sampler) faces = std::make_shared<const GraspMapSampler>(map_, *context_.mesh, *sampler);
    const GraspPlanner planner(standard_stages(context_, std::move(faces)));
    PlannerOptions plan;
    plan.count = options_.grasps;
    plan.seed = seed;
    plan.threads = options_.threads;
    plan.max_attempts = options_.max_attempts;
    const PlanResult result = planner.plan(plan);
    trial.grasps = result.grasps.size();
    trial.attempts = result.attempts;
    trial.palm_pose_clusters = grasp_diversity(result.grasps).palm_pose_clusters;
    trial.mean_quality = result.mean_quality();
    trial.complete = !result.exhausted && trial.grasps == options_.grasps;
    return trial;
  }

 private:
  const PlanningContext& context_;
  const GraspMap& map_;
  const SamplerTuningOptions& options_;
};

std::size_t cluster_floor(double ratio, const SamplerTrial& uniform) {
  return static_cast<std::size_t>(
      std::ceil(std::min(ratio, 1.0) * static_cast<double>(uniform.palm_pose_clusters) - 1e-9));
}

/// Total attempts over total grasps of `runs` (infinity when they found none).
template <typename Runs, typename Pick>
double pooled_attempts_per_grasp(const Runs& runs, Pick pick) {
  std::uint64_t attempts = 0, grasps = 0;
  for (const auto& run : runs) {
    const SamplerTrial trial = pick(run);
    attempts += trial.attempts;
    grasps += trial.grasps;
  }
  return grasps == 0 ? std::numeric_limits<double>::infinity()
                     : static_cast<double>(attempts) / static_cast<double>(grasps);
}

/// Sets ordered by feasibility (every training run complete and diverse enough), then pooled
/// attempts per grasp.
bool better(const SamplerCandidate& a, const SamplerCandidate& b) {
  if (a.feasible != b.feasible) return a.feasible;
  return a.attempts_per_grasp() < b.attempts_per_grasp();
}

}  // namespace

void SamplerTuningOptions::validate() const {
  if (evaluations < 1 || evaluations > 100000)
    throw InputError("sampler tuning: the budget must be 1 to 100000 parameter sets");
  if (population < 2 || population > 1000)
    throw InputError("sampler tuning: the population must be 2 to 1000");
  if (!std::isfinite(elite_fraction) || elite_fraction <= 0.0 || elite_fraction > 1.0)
    throw InputError("sampler tuning: the elite fraction must be in (0, 1]");
  if (grasps < 1 || grasps > 100000)
    throw InputError("sampler tuning: grasps per run must be 1 to 100000");
  if (!std::isfinite(min_cluster_ratio) || min_cluster_ratio < 0.0 || min_cluster_ratio > 1.0)
    throw InputError("sampler tuning: the cluster ratio must be in [0, 1]");
  if (threads < 0) throw InputError("sampler tuning: threads must be >= 0");
  if (held_out_runs < 1 || held_out_runs > 1000)
    throw InputError("sampler tuning: held-apart runs must be 1 to 1000");
  if (training_seeds < 1 || training_seeds > 1000)
    throw InputError("sampler tuning: training seeds must be 1 to 1000");
  if (!std::isfinite(cluster_margin) || cluster_margin < 0.0 || cluster_margin > 1.0)
    throw InputError("sampler tuning: the cluster margin must be in [0, 1]");
}

double SamplerTrial::attempts_per_grasp() const {
  return grasps == 0 ? std::numeric_limits<double>::infinity()
                     : static_cast<double>(attempts) / static_cast<double>(grasps);
}

std::size_t SamplerTuningOptions::planner_runs() const {
  return training_seeds * (evaluations + 1) + 3 * held_out_runs;
}

double SamplerCandidate::attempts_per_grasp() const {
  return pooled_attempts_per_grasp(runs, [](const SamplerTrial& run) { return run; });
}

double SamplerTuningResult::start_held_out_attempts_per_grasp() const {
  return pooled_attempts_per_grasp(held_out, [](const HeldOut& run) { return run.start; });
}

double SamplerTuningResult::best_held_out_attempts_per_grasp() const {
  return pooled_attempts_per_grasp(held_out, [](const HeldOut& run) { return run.best; });
}

std::string SamplerTuningResult::why_not_improved() const {
  if (improved) return {};
  for (const HeldOut& run : held_out) {
    if (!run.best.complete)
      return "its run on held-apart seed " + std::to_string(run.best.seed) + " found only " +
             std::to_string(run.best.grasps) + " grasps within the attempt limit";
    if (run.best.palm_pose_clusters < run.min_clusters)
      return "its grasps on held-apart seed " + std::to_string(run.best.seed) + " made " +
             std::to_string(run.best.palm_pose_clusters) +
             " palm-pose clusters, under the diversity floor of " +
             std::to_string(run.min_clusters) + " (--min-cluster-ratio)";
  }
  char figures[128];
  std::snprintf(figures, sizeof figures, "%.2f attempts per grasp against the start's %.2f",
                best_held_out_attempts_per_grasp(), start_held_out_attempts_per_grasp());
  return std::string("it needed ") + figures + " on the held-apart seeds";
}

SamplerTuningResult tune_grasp_map_sampler(const PlanningContext& context, const GraspMap& map,
                                           const GraspMapSamplerOptions& start,
                                           const SamplerTuningOptions& options) {
  options.validate();
  start.validate();
  if (!context.mesh) throw InputError("sampler tuning: the planning context has no mesh");
  map.check_mesh(*context.mesh);
  const TrialRunner runner(context, map, options);
  const std::size_t total = options.planner_runs();
  std::size_t done = 0;
  auto progress = [&] {
    ++done;
    if (options.on_progress) options.on_progress(done, total);
  };

  SamplerTuningResult result;
  result.start = start;
  for (std::size_t k = 0; k < options.training_seeds; ++k) {
    result.without_map_training.push_back(runner.run(nullptr, options.seed + k));
    progress();
    result.min_clusters_training.push_back(cluster_floor(
        options.min_cluster_ratio + options.cluster_margin, result.without_map_training.back()));
  }
  const auto evaluate = [&](const GraspMapSamplerOptions& sampler) {
    SamplerCandidate candidate;
    candidate.options = sampler;
    candidate.feasible = true;
    for (std::size_t k = 0; k < options.training_seeds; ++k) {
      candidate.runs.push_back(runner.run(&sampler, options.seed + k));
      progress();
      const SamplerTrial& run = candidate.runs.back();
      candidate.feasible = candidate.feasible && run.complete &&
                           run.palm_pose_clusters >= result.min_clusters_training[k];
    }
    return candidate;
  };

  Rng rng(Rng::stream(options.seed, 0x74756e65).next());  // "tune"
  Point mean = to_point(start);
  Point spread;
  for (std::size_t d = 0; d < kDims; ++d) spread[d] = 0.25 * (kUpper[d] - kLower[d]);
  const auto elites = std::max<std::size_t>(
      1, static_cast<std::size_t>(
             std::ceil(options.elite_fraction * static_cast<double>(options.population))));
  std::size_t best = 0;
  while (result.candidates.size() < options.evaluations) {
    std::vector<std::pair<Point, SamplerCandidate>> generation;
    for (std::size_t i = 0;
         i < options.population && result.candidates.size() < options.evaluations; ++i) {
      Point x = mean;
      // The start itself opens the search, so the best is never worse on the training seeds.
      if (!result.candidates.empty())
        for (std::size_t d = 0; d < kDims; ++d)
          x[d] = std::clamp(mean[d] + spread[d] * normal(rng), kLower[d], kUpper[d]);
      generation.emplace_back(x, evaluate(to_options(x, start)));
      result.candidates.push_back(generation.back().second);
      if (better(result.candidates.back(), result.candidates[best]))
        best = result.candidates.size() - 1;
    }
    std::stable_sort(generation.begin(), generation.end(),
                     [](const auto& a, const auto& b) { return better(a.second, b.second); });
    const std::size_t keep = std::min(elites, generation.size());
    for (std::size_t d = 0; d < kDims; ++d) {
      double m = 0.0;
      for (std::size_t i = 0; i < keep; ++i) m += generation[i].first[d];
      m /= static_cast<double>(keep);
      double v = 0.0;
      for (std::size_t i = 0; i < keep; ++i) v += std::pow(generation[i].first[d] - m, 2);
      const double s = std::sqrt(v / static_cast<double>(keep));
      mean[d] = kSmoothing * m + (1.0 - kSmoothing) * mean[d];
      spread[d] = std::max(kSmoothing * s + (1.0 - kSmoothing) * spread[d],
                           kMinSpread * (kUpper[d] - kLower[d]));
    }
  }
  // No feasible set (none kept the floor with its margin on every training seed): the start
  // stays, and the held-apart comparison of the start with itself stores nothing.
  result.best = result.candidates[best].feasible ? result.candidates[best].options : start;

  bool every_run_fine = true;
  for (std::size_t r = 0; r < options.held_out_runs; ++r) {
    SamplerTuningResult::HeldOut run;
    const std::uint64_t seed = options.seed + options.training_seeds + r;
    run.without_map = runner.run(nullptr, seed);
    progress();
    run.min_clusters = cluster_floor(options.min_cluster_ratio, run.without_map);
    run.start = runner.run(&result.start, seed);
    progress();
    run.best = runner.run(&result.best, seed);
    progress();
    every_run_fine =
        every_run_fine && run.best.complete && run.best.palm_pose_clusters >= run.min_clusters;
    result.held_out.push_back(run);
  }
  result.improved = every_run_fine && result.best_held_out_attempts_per_grasp() <
                                          result.start_held_out_attempts_per_grasp();
  return result;
}

}  // namespace graspmap
