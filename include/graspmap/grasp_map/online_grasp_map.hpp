#pragma once

// Grasp maps learned while planning (the paper's outlook, section 5): the planner draws contact
// faces from a map's sampler, and every round's candidates and grasps are folded into the map,
// whose sampler is rebuilt before the next round.

#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>

#include "graspmap/grasp_map/grasp_map.hpp"
#include "graspmap/grasp_map/grasp_map_sampler.hpp"
#include "graspmap/mesh/face_sampler.hpp"
#include "graspmap/planner/grasp_planner.hpp"
#include "graspmap/planner/standard_planner.hpp"

namespace graspmap {

/// A FaceSampler that forwards to another, replaceable one. Sampling may run on many threads;
/// set() must not run while anyone samples (the planner's on_round hook is such a moment).
class SwitchableFaceSampler final : public FaceSampler {
 public:
  /// InputError when `initial` is null.
  explicit SwitchableFaceSampler(std::shared_ptr<const FaceSampler> initial);
  /// InputError when `next` is null or has another face count.
  void set(std::shared_ptr<const FaceSampler> next);
  std::size_t sample(Rng& rng) const override { return current_->sample(rng); }
  double probability(std::size_t face) const override { return current_->probability(face); }
  std::size_t num_faces() const override { return current_->num_faces(); }

 private:
  std::shared_ptr<const FaceSampler> current_;
};

struct OnlineGraspMapOptions {
  GraspMapSamplerOptions sampler;
  std::uint64_t seed = 1;                ///< the planner's seed: the learning run the map records
  std::filesystem::path file;            ///< written at checkpoints and by finish(); empty: never
  std::uint64_t checkpoint_grasps = 50;  ///< write after every this many new grasps; 0 = at the end
};

/// A grasp map that learns from the planner that samples from it. Use sampler() in the
/// planner's first stage and learn() as PlannerOptions::on_round: the updates apply between
/// rounds, in attempt order, so the grasps do not depend on the thread count. An empty map
/// samples uniformly (all features zero) and is biased more as it learns.
class OnlineGraspMap {
 public:
  /// InputError when the map is of another mesh, already holds a run with `options.seed` (a
  /// learning run is recorded like a build's) or the sampler options are invalid.
  OnlineGraspMap(GraspMap map, std::shared_ptr<const TriangleMesh> mesh,
                 OnlineGraspMapOptions options);

  std::shared_ptr<const FaceSampler> sampler() const { return sampler_; }
  /// Folds in the round's candidates (attempts whose first stage drew contacts) and grasps,
  /// rebuilds the sampler and writes a checkpoint when checkpoint_grasps new grasps are due.
  void learn(const PlannerRound& round);
  /// The map with this run recorded (seed, attempts and grasps so far, learning).
  GraspMap snapshot() const;
  /// Writes snapshot() to the file (atomically, if a file is set) and returns it.
  GraspMap finish();
  std::uint64_t grasps() const { return grasps_; }
  std::uint64_t attempts() const { return attempts_; }

 private:
  GraspMap map_;
  std::shared_ptr<const TriangleMesh> mesh_;
  OnlineGraspMapOptions options_;
  std::shared_ptr<SwitchableFaceSampler> sampler_;
  std::uint64_t attempts_ = 0;
  std::uint64_t grasps_ = 0;
  std::uint64_t saved_grasps_ = 0;  ///< grasps_ at the last checkpoint
};

/// `plan --map FILE --learn [--checkpoint K]`: the online map of `file` learning as the planner
/// of `context` plans with `seed`: the file's map (checked as load_grasp_map_for) when the file
/// exists, else an empty map of the context's parameters; its sampler parameters are
/// `sampler(the map's tuned parameters)`. Written to `file` every `checkpoint_grasps` new grasps
/// (0: only by finish()), the file untouched until then. FileError naming the file when it
/// cannot be used or already holds a run with `seed` (the message says to learn with another).
std::unique_ptr<OnlineGraspMap> open_online_grasp_map(
    const std::filesystem::path& file, const PlanningContext& context, std::uint64_t seed,
    std::uint64_t checkpoint_grasps,
    const std::function<GraspMapSamplerOptions(const std::optional<GraspMapSamplerOptions>&)>&
        sampler);

}  // namespace graspmap
