#pragma once

// Options of the grasp-map sampler, shared by `map export --attribute probability` and
// `plan --map`.

#include <CLI/CLI.hpp>

#include "graspmap/graspmap/grasp_map_sampler.hpp"

namespace graspmap::cli {

/// --theta-quality, --theta-frequency, --theta-mean, --frequency-feature, --floor, --smoothing.
struct SamplerArgs {
  GraspMapSamplerOptions options;
  std::string frequency_feature = "absolute";
  void add_to(CLI::App& command);
  /// The options with --frequency-feature applied (validated).
  GraspMapSamplerOptions resolved() const;
};

}  // namespace graspmap::cli
