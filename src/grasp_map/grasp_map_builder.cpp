#include "graspmap/grasp_map/grasp_map_builder.hpp"

#include <algorithm>
#include <thread>

#include "graspmap/core/error.hpp"
#include "graspmap/core/parallel_for.hpp"
#include "graspmap/grasp_map/grasp_map_file.hpp"

namespace graspmap {

namespace {

constexpr std::uint64_t kAttemptsPerTask = 4096;

std::vector<std::size_t> faces_of(const std::vector<Contact>& contacts) {
  std::vector<std::size_t> faces;
  faces.reserve(contacts.size());
  for (const Contact& contact : contacts) faces.push_back(contact.face);
  return faces;
}

/// The faces in increasing order: later stages may assign the contacts to other fingers, so a
/// grasp's contacts are a permutation of the generated ones.
std::vector<std::size_t> sorted_faces_of(const std::vector<Contact>& contacts) {
  std::vector<std::size_t> faces = faces_of(contacts);
  std::sort(faces.begin(), faces.end());
  return faces;
}

}  // namespace

GraspMapParameters grasp_map_parameters(const PlanningContext& context) {
  GraspMapParameters parameters;
  parameters.hand_name = context.hand->name();
  parameters.hand_fingerprint = context.hand->fingerprint();
  parameters.mu = context.setup.friction.mu;
  parameters.friction_edges = context.setup.friction.edges;
  parameters.metric = to_string(context.setup.metric);
  parameters.gws = to_string(context.setup.gws);
  parameters.ows = to_string(context.setup.ows.forces);
  return parameters;
}

void check_grasp_map_context(const GraspMap& map, const PlanningContext& context) {
  map.check_mesh(*context.mesh);
  if (const std::string why = map.parameters().difference(grasp_map_parameters(context));
      !why.empty())
    throw InputError("the grasp map was built with other planner parameters: " + why);
}

void add_plan_result(GraspMap& map, const PlanResult& result, const GraspPlanner& planner,
                     std::uint64_t seed, int threads) {
  const PlannerStage& generation = *planner.stages().front();
  if (threads <= 0) threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  // Per-thread partial maps of candidates, merged at the end: integer counts, so exact.
  std::vector<GraspMap> partial(static_cast<std::size_t>(threads),
                                GraspMap(map.num_faces(), map.mesh_hash(), map.parameters()));
  std::vector<std::unique_ptr<StageScratch>> scratch;
  std::vector<GraspCandidate> candidates(static_cast<std::size_t>(threads));
  for (int t = 0; t < threads; ++t) scratch.push_back(generation.make_scratch());
  // The accepted attempts, to check the replay against what the planner kept.
  std::vector<std::uint64_t> accepted;
  for (const Grasp& grasp : result.grasps) accepted.push_back(grasp.attempt);

  const std::size_t tasks = (result.attempts + kAttemptsPerTask - 1) / kAttemptsPerTask;
  parallel_for(tasks, threads, [&](std::size_t task, std::size_t thread) {
    GraspCandidate& candidate = candidates[thread];
    const std::uint64_t first = task * kAttemptsPerTask;
    const std::uint64_t last = std::min<std::uint64_t>(result.attempts, first + kAttemptsPerTask);
    for (std::uint64_t attempt = first; attempt < last; ++attempt) {
      Rng rng = Rng::stream(seed, attempt);
      candidate.reset();
      generation.process(candidate, scratch[thread].get(), rng);
      const std::vector<std::size_t> faces = sorted_faces_of(candidate.contacts);
      partial[thread].add_candidate(faces);
      const auto at = std::lower_bound(accepted.begin(), accepted.end(), attempt);
      if (at != accepted.end() && *at == attempt &&
          faces != sorted_faces_of(
                       result.grasps[static_cast<std::size_t>(at - accepted.begin())].contacts))
        throw Error("replaying attempt " + std::to_string(attempt) +
                    " drew other faces than the planner did: the first stage is not a "
                    "deterministic contact generator");
    }
  });
  GraspMap updated = map;
  updated.add_run({seed, result.attempts, result.grasps.size(), false});
  for (const GraspMap& counts : partial) updated.merge(counts);
  for (const Grasp& grasp : result.grasps)
    updated.add_grasp(faces_of(grasp.contacts), grasp.quality);
  map = std::move(updated);
}

GraspMap load_grasp_map_for(const std::filesystem::path& file, const PlanningContext& context) {
  GraspMap loaded = load_grasp_map(file, *context.mesh);
  try {
    check_grasp_map_context(loaded, context);
  } catch (const InputError& e) {
    throw FileError(file.string(), e.what());
  }
  return loaded;
}

GraspMap build_grasp_map(const PlanningContext& context, const GraspMapBuildOptions& options) {
  if (options.grasps == 0) throw InputError("a grasp map needs at least one grasp");
  const GraspPlanner planner(standard_stages(context));
  PlannerOptions plan;
  plan.count = options.grasps;
  plan.seed = options.seed;
  plan.threads = options.threads;
  plan.max_attempts = options.max_attempts;
  plan.on_progress = options.on_progress;
  plan.stop_requested = options.stop_requested;
  const PlanResult result = planner.plan(plan);
  GraspMap map(*context.mesh, grasp_map_parameters(context));
  add_plan_result(map, result, planner, options.seed, options.threads);
  return map;
}

}  // namespace graspmap
