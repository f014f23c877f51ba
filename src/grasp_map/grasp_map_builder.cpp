#include "graspmap/grasp_map/grasp_map_builder.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <thread>

#include "graspmap/core/atomic_file.hpp"
#include "graspmap/core/cancelled.hpp"
#include "graspmap/core/error.hpp"
#include "graspmap/core/fnv1a.hpp"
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

namespace {

/// An accepted grasp's attempt and the faces of its contacts in increasing order, for checking
/// the replay of the contact generation.
struct AcceptedFaces {
  std::uint64_t attempt = 0;
  std::vector<std::size_t> faces;
};

/// The candidates drawn by attempts [first, last) of `seed`, counted per face in a map like
/// `like` with no grasps: the planner's first stage replayed on each attempt's stream. Integer
/// counts, so the partial maps of any split add up exactly. Error when a replayed attempt of
/// `accepted` (sorted by attempt) drew other faces than its grasp has.
GraspMap drawn_candidates(const GraspMap& like, const PlannerStage& generation, std::uint64_t seed,
                          std::uint64_t first, std::uint64_t last,
                          const std::vector<AcceptedFaces>& accepted, int threads) {
  if (threads <= 0) threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  // Per-thread partial maps of candidates, merged at the end.
  std::vector<GraspMap> partial(static_cast<std::size_t>(threads),
                                GraspMap(like.num_faces(), like.mesh_hash(), like.parameters()));
  std::vector<std::unique_ptr<StageScratch>> scratch;
  std::vector<GraspCandidate> candidates(static_cast<std::size_t>(threads));
  for (int t = 0; t < threads; ++t) scratch.push_back(generation.make_scratch());
  const auto by_attempt = [](const AcceptedFaces& a, std::uint64_t attempt) {
    return a.attempt < attempt;
  };

  const std::uint64_t count = last > first ? last - first : 0;
  const std::size_t tasks = (count + kAttemptsPerTask - 1) / kAttemptsPerTask;
  parallel_for(tasks, threads, [&](std::size_t task, std::size_t thread) {
    GraspCandidate& candidate = candidates[thread];
    const std::uint64_t begin = first + task * kAttemptsPerTask;
    const std::uint64_t end = std::min<std::uint64_t>(last, begin + kAttemptsPerTask);
    for (std::uint64_t attempt = begin; attempt < end; ++attempt) {
      Rng rng = Rng::stream(seed, attempt);
      candidate.reset();
      generation.process(candidate, scratch[thread].get(), rng);
      const std::vector<std::size_t> faces = sorted_faces_of(candidate.contacts);
      partial[thread].add_candidate(faces);
      const auto at = std::lower_bound(accepted.begin(), accepted.end(), attempt, by_attempt);
      if (at != accepted.end() && at->attempt == attempt && faces != at->faces)
        throw Error("replaying attempt " + std::to_string(attempt) +
                    " drew other faces than the planner did: the first stage is not a "
                    "deterministic contact generator");
    }
  });
  GraspMap counts = std::move(partial.front());
  for (std::size_t t = 1; t < partial.size(); ++t) counts.merge(partial[t]);
  return counts;
}

std::vector<AcceptedFaces> accepted_faces(const std::vector<Grasp>& grasps) {
  std::vector<AcceptedFaces> accepted;
  accepted.reserve(grasps.size());
  for (const Grasp& grasp : grasps)
    accepted.push_back({grasp.attempt, sorted_faces_of(grasp.contacts)});
  return accepted;
}

}  // namespace

void add_plan_result(GraspMap& map, const PlanResult& result, const GraspPlanner& planner,
                     std::uint64_t seed, int threads) {
  const GraspMap candidates =
      drawn_candidates(map, *planner.stages().front(), seed, 0, result.attempts,
                       accepted_faces(result.grasps), threads);
  GraspMap updated = map;
  updated.add_run({seed, result.attempts, result.grasps.size(), false});
  updated.merge(candidates);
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

namespace {

/// An accepted grasp as a build keeps it: what GraspMap::add_grasp needs and where it came from.
struct FoundGrasp {
  std::uint64_t attempt = 0;
  double quality = 0.0;
  std::vector<std::size_t> faces;  ///< of its contacts, in contact order
};

void put_grasp(ByteWriter& out, std::uint64_t attempt, double quality,
               std::span<const std::size_t> faces) {
  out.put(attempt);
  out.put(quality);
  std::vector<std::uint64_t> wide(faces.begin(), faces.end());
  out.put_all<std::uint64_t>(wide);
}

FoundGrasp get_grasp(ByteReader& in) {
  FoundGrasp grasp;
  grasp.attempt = in.get<std::uint64_t>();
  grasp.quality = in.get<double>();
  for (const std::uint64_t face : in.get_all<std::uint64_t>())
    grasp.faces.push_back(static_cast<std::size_t>(face));
  return grasp;
}

/// The build's progress: attempts [0, next_attempt) are done and `found` holds the grasps they
/// accepted, in attempt order. Everything a resumption needs: the rest is replayed.
struct BuildProgress {
  std::uint64_t next_attempt = 0;
  std::vector<FoundGrasp> found;
};

constexpr std::string_view kCheckpointMagic = "graspmap map build checkpoint 1\n";

/// What ties a checkpoint to its build.
std::uint64_t build_identity(const GraspMap& empty, std::uint64_t seed, const std::string& key) {
  Fnv1a hash;
  const GraspMapParameters& p = empty.parameters();
  hash.add(empty.mesh_hash());
  hash.add(static_cast<std::uint64_t>(empty.num_faces()));
  hash.add(p.hand_name);
  hash.add(p.hand_fingerprint);
  hash.add(p.mu);
  hash.add(static_cast<std::uint64_t>(p.friction_edges));
  hash.add(p.metric);
  hash.add(p.gws);
  hash.add(p.ows);
  hash.add(seed);
  hash.add(key);
  return hash.value();
}

/// The checkpoint: magic line, identity, next attempt, the grasps, and an FNV-1a seal of all
/// that (a torn or edited file is not resumed). Written atomically.
void save_build_checkpoint(const std::filesystem::path& file, std::uint64_t identity,
                           const BuildProgress& progress) {
  ByteWriter out;
  for (const char c : kCheckpointMagic) out.put(c);
  out.put(identity);
  out.put(progress.next_attempt);
  out.put<std::uint64_t>(progress.found.size());
  for (const FoundGrasp& grasp : progress.found)
    put_grasp(out, grasp.attempt, grasp.quality, grasp.faces);
  const std::vector<std::uint8_t>& bytes = out.bytes();
  const std::uint64_t seal =
      fnv1a(std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
  out.put(seal);
  write_text_atomically(file, std::string_view(reinterpret_cast<const char*>(out.bytes().data()),
                                               out.bytes().size()));
}

/// The progress saved in `file` for this build; a missing file starts from zero, a broken one
/// or one of another build too (with a note on stderr): the checkpoint is derived data.
BuildProgress resume_build(const std::filesystem::path& file, std::uint64_t identity) {
  std::error_code ec;
  if (file.empty() || !std::filesystem::exists(file, ec)) return {};
  try {
    const std::string text = read_file(file);
    if (text.size() < kCheckpointMagic.size() + 8 || !text.starts_with(kCheckpointMagic))
      throw Error("not a map build checkpoint");
    const std::string_view body(text.data(), text.size() - 8);
    std::uint64_t seal = 0;
    std::memcpy(&seal, text.data() + body.size(), 8);
    if (fnv1a(body) != seal) throw Error("its seal does not match (torn or edited)");
    ByteReader in(std::span(reinterpret_cast<const std::uint8_t*>(body.data()), body.size()));
    for (std::size_t i = 0; i < kCheckpointMagic.size(); ++i) in.get<char>();
    if (in.get<std::uint64_t>() != identity) {
      std::fprintf(stderr,
                   "graspmap: checkpoint %s is for another build (object, hand, planner "
                   "set-up or seed); starting afresh\n",
                   file.c_str());
      return {};
    }
    BuildProgress progress;
    progress.next_attempt = in.get<std::uint64_t>();
    const auto count = in.get<std::uint64_t>();
    for (std::uint64_t g = 0; g < count; ++g) progress.found.push_back(get_grasp(in));
    return progress;
  } catch (const Error& e) {
    std::fprintf(stderr, "graspmap: cannot resume from checkpoint %s (%s); starting afresh\n",
                 file.c_str(), e.what());
    return {};
  }
}

/// Attempts in the next round of a build over `ranks` ranks: as the planner sizes its rounds
/// (about half of what the acceptance rate says is still needed, never more than all earlier
/// rounds together), with bounds scaled by the ranks. The map does not depend on it.
std::uint64_t round_attempts(std::uint64_t attempts, std::size_t found, std::size_t wanted,
                             int ranks) {
  const auto n = static_cast<std::uint64_t>(ranks);
  const std::uint64_t least = 64 * n, most = (std::uint64_t{1} << 15) * n;
  if (attempts == 0) return least;
  const std::uint64_t largest = std::clamp(attempts, least, most);
  if (found == 0) return largest;
  const double rate = static_cast<double>(found) / static_cast<double>(attempts);
  const double needed = 0.5 * static_cast<double>(wanted - found) / rate;
  return std::clamp<std::uint64_t>(static_cast<std::uint64_t>(std::ceil(needed)), least, largest);
}

}  // namespace

std::optional<GraspMap> build_grasp_map(const PlanningContext& context,
                                        const GraspMapBuildOptions& options, WorkGroup& group,
                                        GraspMapBuildReport* report) {
  if (options.grasps == 0) throw InputError("a grasp map needs at least one grasp");
  const GraspPlanner planner(standard_stages(context));
  PlannerOptions limits;
  limits.count = options.grasps;
  limits.max_attempts = options.max_attempts;
  const std::uint64_t max_attempts = limits.attempt_limit();
  const GraspMap empty(*context.mesh, grasp_map_parameters(context));
  const std::uint64_t identity = build_identity(empty, options.seed, options.checkpoint_key);
  GraspMapBuildReport local;
  local.ranks = group.size();

  // Rank 0 holds the progress; the others only run the attempts it hands out.
  BuildProgress progress;
  if (group.coordinator()) {
    progress = resume_build(options.checkpoint, identity);
    // A checkpoint of a build with a larger --max-attempts: what lies beyond this limit goes.
    std::erase_if(progress.found,
                  [&](const FoundGrasp& grasp) { return grasp.attempt >= max_attempts; });
    progress.next_attempt = std::min(progress.next_attempt, max_attempts);
    local.resumed_attempts = progress.next_attempt;
    local.resumed_grasps = progress.found.size();
  }
  auto last_checkpoint = std::chrono::steady_clock::now();
  const auto checkpoint = [&] {
    if (options.checkpoint.empty()) return;
    save_build_checkpoint(options.checkpoint, identity, progress);
    ++local.checkpoints_written;
    last_checkpoint = std::chrono::steady_clock::now();
  };

  for (bool cancel = false;;) {
    WorkRound order;
    if (group.coordinator()) {
      if (cancel) {
        order.kind = WorkRound::cancelled;
      } else if (progress.found.size() >= options.grasps || progress.next_attempt >= max_attempts) {
        order.kind = WorkRound::finished;
      } else {
        order.first = progress.next_attempt;
        order.size = std::min(round_attempts(progress.next_attempt, progress.found.size(),
                                             options.grasps, group.size()),
                              max_attempts - progress.next_attempt);
      }
    }
    order = broadcast_round(group, order);
    if (order.kind == WorkRound::cancelled) throw Cancelled();
    if (order.kind == WorkRound::finished) break;

    const WorkShare share = work_share(order.size, group.rank(), group.size());
    ByteWriter out;
    try {
      const std::vector<Grasp> mine =
          planner.run_attempts(options.seed, order.first + share.first, order.first + share.last,
                               options.threads, options.stop_requested);
      out.put<std::uint8_t>(0);
      out.put<std::uint64_t>(mine.size());
      for (const Grasp& grasp : mine)
        put_grasp(out, grasp.attempt, grasp.quality, faces_of(grasp.contacts));
    } catch (const Cancelled&) {
      out.bytes().clear();
      out.put<std::uint8_t>(1);
    }
    const std::vector<std::vector<std::uint8_t>> shares = group.gather(out.bytes());
    if (!group.coordinator()) continue;
    // Contiguous shares in rank order: the concatenation is in attempt order.
    std::vector<FoundGrasp> round;
    for (const std::vector<std::uint8_t>& bytes : shares) {
      ByteReader in(bytes);
      if (in.get<std::uint8_t>() != 0) cancel = true;
      if (cancel) continue;
      const auto count = in.get<std::uint64_t>();
      for (std::uint64_t g = 0; g < count; ++g) round.push_back(get_grasp(in));
    }
    if (cancel) {
      checkpoint();  // the progress before this round
      continue;
    }
    std::move(round.begin(), round.end(), std::back_inserter(progress.found));
    progress.next_attempt = order.first + order.size;
    local.attempts_run += order.size;
    ++local.rounds;
    if (options.on_progress)
      options.on_progress(std::min(progress.found.size(), options.grasps), progress.next_attempt);
    const bool done =
        progress.found.size() >= options.grasps || progress.next_attempt >= max_attempts;
    if (!done &&
        std::chrono::duration<double>(std::chrono::steady_clock::now() - last_checkpoint).count() >=
            options.checkpoint_seconds)
      checkpoint();
  }

  // The grasps taken and the attempts counted, as the planner counts them: up to the last grasp
  // taken when the map is complete, else every attempt made.
  ByteWriter taken;
  if (group.coordinator()) {
    if (progress.found.size() > options.grasps) progress.found.resize(options.grasps);
    const std::uint64_t attempts = progress.found.size() == options.grasps
                                       ? progress.found.back().attempt + 1
                                       : progress.next_attempt;
    taken.put(attempts);
    taken.put<std::uint64_t>(progress.found.size());
    for (const FoundGrasp& grasp : progress.found) {
      std::vector<std::size_t> sorted = grasp.faces;
      std::sort(sorted.begin(), sorted.end());
      put_grasp(taken, grasp.attempt, grasp.quality, sorted);
    }
  }
  group.broadcast(taken.bytes());
  ByteReader in(taken.bytes());
  const auto attempts = in.get<std::uint64_t>();
  std::vector<AcceptedFaces> accepted;
  for (auto count = in.get<std::uint64_t>(); count > 0; --count) {
    FoundGrasp grasp = get_grasp(in);
    accepted.push_back({grasp.attempt, std::move(grasp.faces)});
  }

  // Every rank replays its share of the counted attempts' contact generation.
  const WorkShare share = work_share(attempts, group.rank(), group.size());
  const GraspMap candidates = drawn_candidates(empty, *planner.stages().front(), options.seed,
                                               share.first, share.last, accepted, options.threads);
  ByteWriter counts;
  counts.put(candidates.candidates());
  counts.put_all<std::uint64_t>(candidates.face_candidates());
  const std::vector<std::vector<std::uint8_t>> partials = group.gather(counts.bytes());
  local.traffic = group.traffic();
  if (report) *report = local;
  if (!group.coordinator()) return std::nullopt;

  GraspMap map = empty;
  map.add_run({options.seed, attempts, progress.found.size(), false});
  const std::size_t faces = empty.num_faces();
  for (const std::vector<std::uint8_t>& bytes : partials) {
    ByteReader part(bytes);
    const auto total = part.get<std::uint64_t>();
    GraspMap counted(faces, empty.mesh_hash(), empty.parameters());
    counted.restore(0, total, {}, std::vector<std::uint64_t>(faces), part.get_all<std::uint64_t>(),
                    std::vector<double>(faces), std::vector<double>(faces),
                    std::vector<std::int64_t>(faces));
    map.merge(counted);
  }
  for (const FoundGrasp& grasp : progress.found) map.add_grasp(grasp.faces, grasp.quality);
  return map;
}

GraspMap build_grasp_map(const PlanningContext& context, const GraspMapBuildOptions& options) {
  SingleProcess alone;
  return *build_grasp_map(context, options, alone);
}

}  // namespace graspmap
