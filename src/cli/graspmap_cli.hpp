#pragma once

// Options of the grasp-map sampler, shared by `map export --attribute probability` and
// `plan --map`.

#include <CLI/CLI.hpp>

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "graspmap/grasp_map/grasp_map_sampler.hpp"
#include "graspmap/grasp_map/online_grasp_map.hpp"
#include "graspmap/planner/standard_planner.hpp"

namespace graspmap::cli {

/// --theta-quality, --theta-frequency, --theta-mean, --frequency-feature, --floor, --smoothing.
struct SamplerArgs {
  GraspMapSamplerOptions options;
  std::string frequency_feature = "absolute";
  void add_to(CLI::App& command);
  /// The options with --frequency-feature applied (validated). With `stored` (a map's tuned
  /// parameters), those, with only the options given on the command line applied over them.
  GraspMapSamplerOptions resolved(
      const std::optional<GraspMapSamplerOptions>& stored = std::nullopt) const;

 private:
  std::vector<CLI::Option*> given_;  ///< in the order of the fields they set, as add_to adds them
};

/// `plan --map MAP.h5 [--learn [--checkpoint K]]` and the sampler options that shape the map's
/// distribution.
struct PlanMapArgs {
  std::string map;
  SamplerArgs sampler;
  bool learn = false;
  std::uint64_t checkpoint = 50;
  void add_to(CLI::App& command);
  /// With --learn: the map of --map (empty when the file does not exist yet) learning as the
  /// planner of `context` with `seed` plans; null without --learn. FileError naming the map as
  /// face_sampler() does, or when it already holds a run with `seed`; the file is untouched
  /// until the first checkpoint.
  std::unique_ptr<OnlineGraspMap> online_map(const PlanningContext& context,
                                             std::uint64_t seed) const;
  /// The grasp-map sampler of --map for the planner of `context`, null without --map.
  /// FileError naming the map when it is unreadable or was built for another mesh or other
  /// planner parameters (hand, friction, metric): its statistics would mislead the planner.
  std::shared_ptr<const FaceSampler> face_sampler(const PlanningContext& context) const;
};

/// `bench table1` (src/cli/bench_table1_command.cpp), added to the `bench` command.
void register_bench_table1_command(CLI::App& bench);

}  // namespace graspmap::cli
