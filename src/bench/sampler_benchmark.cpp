#include "graspmap/bench/sampler_benchmark.hpp"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <sstream>

#include "graspmap/core/error.hpp"
#include "graspmap/core/timing.hpp"
#include "graspmap/planner/grasp_io.hpp"

namespace graspmap {

ObjectSpec parse_object_spec(const std::string& spec) {
  ObjectSpec parsed{spec, 1.0};
  const std::size_t colon = spec.rfind(':');
  if (colon == std::string::npos || colon == 0) return parsed;
  parsed.name_or_path = spec.substr(0, colon);
  const std::string suffix = spec.substr(colon + 1);
  // A number is the factor to metres, as --scale takes it (bunny.obj:0.07); anything else is a
  // unit. The range is --scale's: NaN, 0, negatives and absurd factors are refused.
  char* end = nullptr;
  const double factor = std::strtod(suffix.c_str(), &end);
  if (!suffix.empty() && end == suffix.c_str() + suffix.size()) {
    if (!(factor >= 1e-9 && factor <= 1e9))
      throw InputError("object '" + spec + "': the scale after the colon must be in [1e-9, 1e9]");
    parsed.scale = factor;
    return parsed;
  }
  try {
    parsed.scale = unit_scale(suffix);
  } catch (const InputError&) {
    throw InputError("object '" + spec + "': after the colon give m, cm, mm or a scale factor");
  }
  return parsed;
}

LoadedMesh load_object_spec(const ObjectSpec& spec) {
  LoadOptions options;
  options.scale = spec.scale;
  return load_object(spec.name_or_path, options);
}

QualityQuartiles quality_quartiles(const std::vector<Grasp>& grasps) {
  if (grasps.empty()) return {};
  std::vector<double> values;
  for (const Grasp& grasp : grasps) values.push_back(grasp.quality);
  std::sort(values.begin(), values.end());
  // Linear interpolation between order statistics (numpy's default).
  auto at = [&](double p) {
    const double position = p * static_cast<double>(values.size() - 1);
    const auto low = static_cast<std::size_t>(position);
    const std::size_t high = std::min(low + 1, values.size() - 1);
    const double fraction = position - static_cast<double>(low);
    return values[low] + fraction * (values[high] - values[low]);
  };
  return {at(0.25), at(0.5), at(0.75)};
}

double SamplerBenchmarkRow::attempts_per_grasp() const {
  return result.grasps.empty()
             ? 0.0
             : static_cast<double>(result.attempts) / static_cast<double>(result.grasps.size());
}

namespace {
double configured_yield(const std::vector<StageCount>& funnel) {
  for (const StageCount& stage : funnel)
    if (stage.stage == "hand_configuration")
      return stage.in > 0 ? static_cast<double>(stage.out) / static_cast<double>(stage.in) : 0.0;
  return 0.0;
}
}  // namespace

std::vector<SamplerBenchmarkRow> run_sampler_benchmark(const SamplerBenchmarkOptions& options) {
  const auto hand = HandModel::load_named(options.hand);
  std::vector<SamplerBenchmarkRow> rows;
  for (const std::string& spec : options.objects) {
    const Stopwatch setup_clock;
    auto mesh =
        std::make_shared<const TriangleMesh>(load_object_spec(parse_object_spec(spec)).mesh);
    PlannerSetup setup = options.setup;
    // The hand-aware sampler needs the distance field: a context made for it serves both.
    if (std::find(options.samplers.begin(), options.samplers.end(), ContactSampling::Hand) !=
        options.samplers.end())
      setup.sampling = ContactSampling::Hand;
    const PlanningContext shared = PlanningContext::create(mesh, hand, setup);
    const double context_seconds = setup_clock.seconds();
    for (const ContactSampling sampler : options.samplers) {
      // Same models, other sampler: the stages read the sampling from the context's setup.
      PlanningContext context = shared;
      context.setup.sampling = sampler;
      const Stopwatch stage_clock;
      const GraspPlanner planner(standard_stages(context));
      PlannerOptions plan;
      plan.count = options.grasps;
      plan.seed = options.seed;
      plan.threads = options.threads;
      SamplerBenchmarkRow row;
      row.object = spec;
      row.sampler = sampler;
      row.self_collision = setup.self_collision_check;
      row.setup_seconds = context_seconds + stage_clock.seconds();
      row.result = planner.plan(plan);
      row.quartiles = quality_quartiles(row.result.grasps);
      row.diversity = grasp_diversity(row.result.grasps);
      row.configured_yield = configured_yield(row.result.funnel);
      if (options.on_row) {
        char line[300];
        std::snprintf(line, sizeof line,
                      "%s, %s sampler: %zu grasps, %.3f ms per grasp, %.1f attempts per grasp, "
                      "mean quality %.4f, %zu palm-pose clusters",
                      spec.c_str(), to_string(sampler).c_str(), row.result.grasps.size(),
                      row.result.time_per_grasp_ms(), row.attempts_per_grasp(),
                      row.result.mean_quality(), row.diversity.palm_pose_clusters);
        options.on_row(line);
      }
      rows.push_back(std::move(row));
    }
  }
  return rows;
}

namespace {
const SamplerBenchmarkRow* find_row(const std::vector<SamplerBenchmarkRow>& rows,
                                    const std::string& object, ContactSampling sampler) {
  for (const auto& row : rows)
    if (row.object == object && row.sampler == sampler) return &row;
  return nullptr;
}
double ratio(double a, double b) {
  return b > 0.0 ? a / b : 0.0;
}
/// Clusters per 100 grasps, so runs that found different counts compare.
double clusters_per_100(const SamplerBenchmarkRow& row) {
  return row.result.grasps.empty() ? 0.0
                                   : 100.0 * static_cast<double>(row.diversity.palm_pose_clusters) /
                                         static_cast<double>(row.result.grasps.size());
}
}  // namespace

std::string sampler_benchmark_markdown(const std::vector<SamplerBenchmarkRow>& rows) {
  std::ostringstream out;
  char line[500];
  if (!rows.empty())
    out << "Finger-finger collision check: " << (rows.front().self_collision ? "on" : "off")
        << " (both samplers).\n\n";
  out << "| object | sampler | grasps | ms per grasp | attempts per grasp | configured yield | "
         "mean quality | q25 | median | q75 | palm-pose clusters | distinct faces | setup s |\n"
      << "|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& row : rows) {
    std::snprintf(line, sizeof line,
                  "| %s | %s | %zu | %.3f | %.1f | %.3f | %.4f | %.4f | %.4f | %.4f | %zu | %zu | "
                  "%.2f |\n",
                  row.object.c_str(), to_string(row.sampler).c_str(), row.result.grasps.size(),
                  row.result.time_per_grasp_ms(), row.attempts_per_grasp(), row.configured_yield,
                  row.result.mean_quality(), row.quartiles.q25, row.quartiles.median,
                  row.quartiles.q75, row.diversity.palm_pose_clusters, row.diversity.distinct_faces,
                  row.setup_seconds);
    out << line;
  }
  out << "\n| object | hand-aware speed-up | attempts ratio (uniform / hand) | mean quality "
         "ratio | median quality ratio | palm-pose clusters per 100 grasps ratio |\n"
      << "|---|---|---|---|---|---|\n";
  std::vector<std::string> seen;
  for (const auto& row : rows) {
    if (std::find(seen.begin(), seen.end(), row.object) != seen.end()) continue;
    seen.push_back(row.object);
    const auto* uniform = find_row(rows, row.object, ContactSampling::Uniform);
    const auto* hand = find_row(rows, row.object, ContactSampling::Hand);
    if (!uniform || !hand) continue;
    std::snprintf(line, sizeof line, "| %s | %.1fx | %.1fx | %.3f | %.3f | %.3f |\n",
                  row.object.c_str(),
                  ratio(uniform->result.time_per_grasp_ms(), hand->result.time_per_grasp_ms()),
                  ratio(uniform->attempts_per_grasp(), hand->attempts_per_grasp()),
                  ratio(hand->result.mean_quality(), uniform->result.mean_quality()),
                  ratio(hand->quartiles.median, uniform->quartiles.median),
                  ratio(clusters_per_100(*hand), clusters_per_100(*uniform)));
    out << line;
  }
  for (const auto& row : rows)
    out << "\nFunnel, " << row.object << ", " << to_string(row.sampler) << " sampler:\n\n"
        << funnel_to_markdown(row.result.funnel);
  return out.str();
}

}  // namespace graspmap
