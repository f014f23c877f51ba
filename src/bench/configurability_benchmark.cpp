#include "graspmap/bench/configurability_benchmark.hpp"

#include <cstdio>
#include <sstream>

#include "graspmap/core/error.hpp"
#include "graspmap/core/timing.hpp"
#include "graspmap/mesh/mesh_io.hpp"

namespace graspmap {

void ConfigurabilityOptions::validate() const {
  if (candidates < 1 || candidates > 1'000'000)
    throw InputError("configurability: candidates must be in [1, 1000000]");
  if (starts < 1 || starts > 4096) throw InputError("configurability: starts must be in [1, 4096]");
  if (max_attempts < 1) throw InputError("configurability: max_attempts must be at least 1");
}

namespace {

struct Candidate {
  std::vector<Contact> drawn;  ///< in the order the contact generation drew them
  bool configured = false;     ///< by the planner's hand configuration
};

/// Runs the standard pipeline attempt by attempt (the planner's random streams) and keeps the
/// candidates that reach the hand configuration, with the configuration's verdict.
std::vector<Candidate> collect_candidates(const PlanningContext& context,
                                          const ConfigurabilityOptions& options,
                                          ConfigurabilityResult& result) {
  // The stages up to the hand configuration: the pipeline's slots before and at Configure.
  const PlannerPipeline pipeline = standard_pipeline(context);
  std::vector<std::shared_ptr<const PlannerStage>> stages;
  for (const StageSlot slot : {StageSlot::Generate, StageSlot::Prefilter, StageSlot::Filter})
    stages.insert(stages.end(), pipeline.slot(slot).begin(), pipeline.slot(slot).end());
  const std::size_t configuration = stages.size();
  if (pipeline.slot(StageSlot::Configure).size() != 1)
    throw Error("configurability: the standard pipeline has no single hand configuration stage");
  stages.push_back(pipeline.slot(StageSlot::Configure).front());
  std::vector<std::unique_ptr<StageScratch>> scratch;
  for (const auto& stage : stages) scratch.push_back(stage->make_scratch());

  std::vector<Candidate> candidates;
  GraspCandidate candidate;
  Stopwatch configuration_clock;
  double configuration_seconds = 0.0;
  for (std::uint64_t attempt = 0;
       candidates.size() < options.candidates && attempt < options.max_attempts; ++attempt) {
    Rng rng = Rng::stream(options.seed, attempt);
    result.attempts = attempt + 1;
    candidate.reset();
    bool passed = true;
    for (std::size_t k = 0; k < configuration && passed; ++k)
      passed = stages[k]->process(candidate, scratch[k].get(), rng);
    if (!passed) continue;
    Candidate kept;
    kept.drawn = candidate.contacts;
    configuration_clock.restart();
    kept.configured = stages[configuration]->process(candidate, scratch[configuration].get(), rng);
    configuration_seconds += configuration_clock.seconds();
    candidates.push_back(std::move(kept));
    if (options.on_progress && candidates.size() % 100 == 0)
      options.on_progress(options.object + ": " + std::to_string(candidates.size()) +
                          " candidates after " + std::to_string(attempt + 1) + " attempts");
  }
  result.planner_seconds = configuration_seconds;
  return candidates;
}

}  // namespace

ConfigurabilityResult run_configurability_benchmark(const ConfigurabilityOptions& options) {
  options.validate();
  const auto hand = HandModel::load_named(options.hand);
  auto mesh = std::make_shared<const TriangleMesh>(load_object(options.object).mesh);
  const PlanningContext context = PlanningContext::create(mesh, hand, options.setup);

  ConfigurabilityResult result;
  result.object = options.object;
  result.hand = options.hand;
  result.starts = options.starts;
  const std::vector<Candidate> candidates = collect_candidates(context, options, result);
  result.candidates = candidates.size();

  // The exhaustive search: the planner's configurator, but every assignment and more starts.
  // The nearest-signature starts come first, so the planner's own start is among them.
  ConfiguratorOptions configurator = options.setup.configurator;
  configurator.starts = options.starts;
  configurator.mu = options.setup.friction.mu;
  const HandConfigurator exhaustive(hand, configurator, context.distance_field);
  const auto assignments = finger_assignments(hand->num_fingers(), FingerAssignment{});
  result.assignments = assignments.size();

  FingerPairFilterOptions strict_options = options.setup.finger_pairs;
  strict_options.mu = 0.0;  // no friction-cone slack: the pads push exactly along the normals
  strict_options.gap_cells = 0;
  strict_options.postures_per_finger = 1024;
  strict_options.position_tolerance = configurator.position_tolerance;
  const FingerPairFilter strict(*hand, strict_options);

  ConfiguratorScratch configurator_scratch;
  CollisionScratch collision_scratch;
  Rng rng = Rng::stream(options.seed, 0x636f6e66);  // "conf": the random starts
  std::vector<Contact> assigned(hand->num_fingers());
  std::vector<std::uint16_t> admitted;
  const Stopwatch exhaustive_clock;
  for (std::size_t c = 0; c < candidates.size(); ++c) {
    const Candidate& candidate = candidates[c];
    admitted.clear();
    strict.admitted_orders(candidate.drawn, assignments, admitted);
    bool configured = false;
    for (const auto& order : assignments) {
      for (std::size_t f = 0; f < order.size(); ++f) assigned[f] = candidate.drawn[order[f]];
      ++result.exhaustive_calls;
      auto configuration = exhaustive.configure(
          assigned, configurator_scratch, rng, [&](const HandConfiguration& hand_configuration) {
            return !context.collision ||
                   !context.collision->in_collision(hand_configuration, collision_scratch);
          });
      if (!configuration) continue;
      ++result.exhaustive_successes;
      if (!configured) {
        result.configured_contacts.push_back(assigned);
        result.configured_hands.push_back(std::move(*configuration));
      }
      configured = true;
    }
    result.exhaustive_configured += configured;
    result.planner_configured += candidate.configured;
    result.planner_only += candidate.configured && !configured;
    result.strict_pairs_admitted += !admitted.empty();
    result.strict_pairs_lost += configured && admitted.empty();
    if (options.on_progress && (c + 1) % 50 == 0)
      options.on_progress(options.object + ": exhaustive search " + std::to_string(c + 1) + "/" +
                          std::to_string(candidates.size()));
  }
  result.exhaustive_seconds = exhaustive_clock.seconds();
  return result;
}

std::string configurability_markdown(const std::vector<ConfigurabilityResult>& results) {
  std::ostringstream out;
  out << "| object | hand | attempts | candidates | planner configured | exhaustive configured "
         "(assignments x starts) | strict pair tables admit | ms per candidate: planner / "
         "exhaustive |\n|---|---|---|---|---|---|---|---|\n";
  char line[512];
  for (const auto& r : results) {
    const double n = static_cast<double>(r.candidates > 0 ? r.candidates : 1);
    auto percent = [n](std::size_t count) { return 100.0 * static_cast<double>(count) / n; };
    std::snprintf(
        line, sizeof line,
        "| %s | %s | %llu | %zu | %zu (%.1f %%) | %zu (%.1f %%; %zu x %d) | %zu (%.1f %%; "
        "%zu configurable lost) | %.3f / %.3f |\n",
        r.object.c_str(), r.hand.c_str(), static_cast<unsigned long long>(r.attempts), r.candidates,
        r.planner_configured, percent(r.planner_configured), r.exhaustive_configured,
        percent(r.exhaustive_configured), r.assignments, r.starts, r.strict_pairs_admitted,
        percent(r.strict_pairs_admitted), r.strict_pairs_lost, 1e3 * r.planner_seconds / n,
        1e3 * r.exhaustive_seconds / n);
    out << line;
  }
  return out.str();
}

}  // namespace graspmap
