#pragma once

// `graspmap bench samplers`: the uniform (paper's original) and the hand-aware contact sampler
// on the same objects in one run, speed beside quality and diversity.

#include <functional>
#include <string>
#include <vector>

#include "graspmap/bench/benchmark_options.hpp"
#include "graspmap/mesh/mesh_io.hpp"
#include "graspmap/planner/grasp_diversity.hpp"
#include "graspmap/planner/standard_planner.hpp"

namespace graspmap {

/// An object named on a benchmark's command line: a built-in name or a mesh file, with the
/// file's units or its factor to metres after a colon ("scan.obj:cm", "part.stl:mm",
/// "bunny.obj:0.07"; metres without).
struct ObjectSpec {
  std::string name_or_path;
  double scale = 1.0;
};
/// InputError for a suffix that is neither m, cm, mm nor a factor in [1e-9, 1e9].
ObjectSpec parse_object_spec(const std::string& spec);
LoadedMesh load_object_spec(const ObjectSpec& spec);

/// `objects` are object specs (parse_object_spec); `seed` seeds both samplers' planners;
/// `setup.sampling` is replaced by each of `samplers`.
struct SamplerBenchmarkOptions : BenchmarkOptions {
  std::size_t grasps = 100;  ///< per object and sampler
  int threads = 1;
  std::vector<ContactSampling> samplers = {ContactSampling::Uniform, ContactSampling::Hand};
  std::function<void(const std::string&)> on_row;
};

/// Quartiles of the accepted grasps' quality (0 without grasps).
struct QualityQuartiles {
  double q25 = 0.0, median = 0.0, q75 = 0.0;
};
QualityQuartiles quality_quartiles(const std::vector<Grasp>& grasps);

struct SamplerBenchmarkRow {
  std::string object;
  ContactSampling sampler = ContactSampling::Uniform;
  bool self_collision = false;  ///< whether the finger-finger collision check was on
  double setup_seconds = 0.0;   ///< the planning context (shared by both samplers) and stages
  PlanResult result;
  QualityQuartiles quartiles;
  GraspDiversity diversity;
  /// Configured hands per candidate reaching the hand configuration (its funnel line's out/in).
  double configured_yield = 0.0;
  double attempts_per_grasp() const;
};

std::vector<SamplerBenchmarkRow> run_sampler_benchmark(const SamplerBenchmarkOptions& options);

/// A Markdown table of every row, then per object the hand-aware sampler against the uniform
/// one: speed-up, attempts ratio, quality ratios (mean, median) and palm-pose cluster ratio.
std::string sampler_benchmark_markdown(const std::vector<SamplerBenchmarkRow>& rows);

}  // namespace graspmap
