#pragma once

// Grasp maps learned while planning (the paper's outlook, section 5): the planner draws contact
// faces from a map's sampler, and every round's candidates and grasps are folded into the map,
// whose sampler is rebuilt before the next round.

#include <cstdint>
#include <filesystem>
#include <memory>

#include "graspmap/grasp_map/grasp_map.hpp"
#include "graspmap/grasp_map/grasp_map_sampler.hpp"
#include "graspmap/mesh/face_sampler.hpp"
#include "graspmap/planner/grasp_planner.hpp"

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

}  // namespace graspmap
