#pragma once

// Learned sampler weights (the paper's section 5 and its ref. [14], Zucker et al.): the
// grasp-map sampler's parameters searched per map for the fewest attempts per grasp, with a
// floor on the grasps' diversity.

#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "graspmap/grasp_map/grasp_map.hpp"
#include "graspmap/grasp_map/grasp_map_sampler_options.hpp"
#include "graspmap/planner/standard_planner.hpp"

namespace graspmap {

struct SamplerTuningOptions {
  /// Parameter sets the search evaluates (its budget), each on `training_seeds` planner runs of
  /// `grasps` grasps.
  std::size_t evaluations = 40;
  /// Parameter sets drawn per cross-entropy iteration; the best `elite_fraction` of them set
  /// the next iteration's mean and spread.
  std::size_t population = 8;
  double elite_fraction = 0.25;
  std::size_t grasps = 50;  ///< grasps per planner run
  /// The search's draws and its first training seed; every set runs on the training seeds
  /// seed .. seed + training_seeds - 1 (attempts per grasp pooled over them: one seed's runs
  /// vary by tens of percent, and a search on one seed learns that seed's luck), the held-apart
  /// runs on the next held_out_runs seeds.
  std::uint64_t seed = 1;
  std::size_t training_seeds = 3;
  std::size_t held_out_runs = 2;
  /// The diversity floor: palm-pose clusters at least this fraction of those of the planner
  /// without the map in the same number of grasps (on the same seed).
  double min_cluster_ratio = 0.8;
  /// Inside the search the floor is (min_cluster_ratio + cluster_margin) of the planner without
  /// the map's clusters (at most all of them), so that a set just at the floor on the training
  /// seeds does not fall below it on the held-apart ones.
  double cluster_margin = 0.05;
  int threads = 0;                 ///< per planner run, 0 = all cores
  std::uint64_t max_attempts = 0;  ///< per planner run, 0 = the planner's default
  /// Called after each planner run with (runs done, runs in all).
  std::function<void(std::size_t, std::size_t)> on_progress;
  /// Planner runs the search makes in all (the planner without the map and every set on each
  /// training seed, then the planner without the map, the start and the best on each held-apart
  /// seed): what `on_progress` counts to.
  std::size_t planner_runs() const;
  /// InputError for values out of range.
  void validate() const;
};

/// One planner run with a parameter set.
struct SamplerTrial {
  GraspMapSamplerOptions options;
  std::uint64_t seed = 0;
  std::size_t grasps = 0;
  std::uint64_t attempts = 0;
  std::size_t palm_pose_clusters = 0;
  double mean_quality = 0.0;
  bool complete = false;  ///< found every grasp asked for within max_attempts
  /// Attempts per grasp (infinity for a run that found none).
  double attempts_per_grasp() const;
};

/// One parameter set of the search, run on every training seed.
struct SamplerCandidate {
  GraspMapSamplerOptions options;
  std::vector<SamplerTrial> runs;  ///< one per training seed, in seed order
  /// Every run complete and at or above its seed's search floor (the margin included).
  bool feasible = false;
  /// Total attempts over total grasps of the runs (infinity when none found a grasp).
  double attempts_per_grasp() const;
};

struct SamplerTuningResult {
  GraspMapSamplerOptions start;  ///< where the search began (the map's or the given options)
  /// The feasible set with the fewest attempts per grasp over the training seeds (the start
  /// when no set is feasible).
  GraspMapSamplerOptions best;
  std::vector<SamplerCandidate> candidates;  ///< the search's sets, in order
  /// Per training seed: the planner without the map, and the clusters a run of a set needs
  /// there (the search floor: min_cluster_ratio + cluster_margin of its clusters).
  std::vector<SamplerTrial> without_map_training;
  std::vector<std::size_t> min_clusters_training;
  /// Per held-apart seed: the planner without the map, the start and the best.
  struct HeldOut {
    SamplerTrial without_map, start, best;
    std::size_t min_clusters = 0;  ///< the diversity floor on this seed
  };
  std::vector<HeldOut> held_out;
  /// Attempts per grasp over all held-apart runs (total attempts / total grasps).
  double start_held_out_attempts_per_grasp() const;
  double best_held_out_attempts_per_grasp() const;
  /// The best set beat the start over the held-apart seeds (fewer attempts per grasp, every run
  /// complete and above its diversity floor): only then should it replace the start.
  bool improved = false;
  /// Why the best set did not replace the start, in words, as `improved` decides it: a
  /// held-apart run incomplete or under its diversity floor, else no fewer attempts per grasp.
  /// Empty when it did.
  std::string why_not_improved() const;
};

/// Cross-entropy search over the sampler's three thetas, floor, perplexity bound and smoothing
/// rings (the frequency feature and the support bound stay `start`'s), minimising attempts per
/// grasp of the planner of `context` biased by `map`, pooled over the training seeds, subject to
/// the diversity floor with its margin on each of them; every set is run on the same training
/// seeds (common random numbers), and the start and the best are compared again on held-apart
/// seeds with the floor itself. Deterministic for any thread count. InputError for bad options or
/// a map of another mesh.
SamplerTuningResult tune_grasp_map_sampler(const PlanningContext& context, const GraspMap& map,
                                           const GraspMapSamplerOptions& start,
                                           const SamplerTuningOptions& options = {});

}  // namespace graspmap
