#include "graspmap/capability/sphere_map_builder.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <ctime>
#include <exception>
#include <mutex>
#include <thread>

#include "graspmap/capability/map_file.hpp"
#include "graspmap/capability/sphere_sampling.hpp"
#include "graspmap/core/error.hpp"
#include "graspmap/core/parallel_for.hpp"
#include "graspmap/core/progress.hpp"
#include "graspmap/core/random.hpp"
#include "graspmap/core/timing.hpp"

namespace graspmap {

VoxelSampler::VoxelSampler(const MapHeader& header)
    : radius_(0.5 * header.grid.edge()),
      reach_(header.reach),
      rolls_(header.rolls),
      directions_(golden_spiral_directions(header.points)) {
  rotations_.reserve(directions_.size() * static_cast<std::size_t>(rolls_));
  for (const auto& z : directions_)
    for (const auto& rotation : tcp_rotations(z, rolls_)) rotations_.push_back(rotation);
}

bool VoxelSampler::outside_reach(const Eigen::Vector3d& voxel_center) const {
  return (voxel_center - reach_.center).norm() - radius_ > reach_.radius;
}

std::uint64_t VoxelSampler::sample(const ReachabilityOracle& oracle,
                                   const Eigen::Vector3d& voxel_center,
                                   std::span<std::uint64_t> bits) const {
  std::fill(bits.begin(), bits.end(), 0);
  std::uint64_t calls = 0;
  const double reach_squared = reach_.radius * reach_.radius;
  Eigen::Isometry3d tip = Eigen::Isometry3d::Identity();
  // One session per voxel, asked in the voxel's fixed order: warm starts between its points
  // and rolls never depend on other voxels, so neither does the bitset.
  const std::unique_ptr<ReachabilitySession> session = oracle.session();
  for (std::size_t i = 0; i < directions_.size(); ++i) {
    tip.translation() = voxel_center - radius_ * directions_[i];
    if ((tip.translation() - reach_.center).squaredNorm() > reach_squared) continue;
    for (int k = 0; k < rolls_; ++k) {
      tip.linear() = rotations_[i * static_cast<std::size_t>(rolls_) + static_cast<std::size_t>(k)];
      ++calls;
      if (session->reachable(tip)) {
        bits[i / 64] |= std::uint64_t{1} << (i % 64);
        break;
      }
    }
  }
  return calls;
}

int resolve_thread_count(int requested) {
  if (requested < 0) throw InputError("thread count must not be negative");
  if (requested > 0) return std::min(requested, 256);
  return std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
}

namespace {

/// Loads a checkpoint that matches `header`; a missing, broken or mismatched one yields an empty
/// map (the build then starts from zero; the checkpoint is derived data, never precious).
ReachabilitySphereMap resume_or_start(const MapHeader& header, const std::filesystem::path& path) {
  ReachabilitySphereMap fresh(header);
  std::error_code ec;
  if (path.empty() || !std::filesystem::exists(path, ec)) return fresh;
  try {
    ReachabilitySphereMap saved = load_sphere_map(path, /*allow_incomplete=*/true);
    const std::string difference = header.difference(saved.header());
    if (difference.empty()) return saved;
    std::fprintf(stderr, "graspmap: checkpoint %s is for other parameters (%s); starting afresh\n",
                 path.c_str(), difference.c_str());
  } catch (const Error& e) {
    std::fprintf(stderr, "graspmap: cannot resume from checkpoint (%s); starting afresh\n",
                 e.what());
  }
  return fresh;
}

/// The voxels still pending that need IK, in voxel order; marks those wholly outside the reach.
std::vector<std::size_t> voxels_to_sample(ReachabilitySphereMap& map, const VoxelSampler& sampler) {
  std::vector<std::size_t> pending;
  for (std::size_t v = 0; v < map.grid().size(); ++v) {
    if (map.status(v) != ReachabilitySphereMap::Status::pending) continue;
    if (sampler.outside_reach(map.grid().center(v)))
      map.set_outside_reach(v);
    else
      pending.push_back(v);
  }
  return pending;
}

// Batches of consecutive voxels: large enough to amortise the lock, small enough to balance
// the two ends of the cube (cheap, mostly unreachable) against the middle.
constexpr std::size_t kBatch = 8;

}  // namespace

ReachabilitySphereMap build_sphere_map(const ReachabilityOracle& oracle,
                                       const MapSettings& settings, const BuildOptions& options,
                                       BuildReport* report) {
  Stopwatch clock;
  BuildReport local;
  const MapHeader header = MapHeader::for_oracle(oracle, settings);
  ReachabilitySphereMap map = resume_or_start(header, options.checkpoint);
  local.resumed_voxels = map.count(ReachabilitySphereMap::Status::sampled);

  const VoxelSampler sampler(header);
  const std::vector<std::size_t> pending_voxels = voxels_to_sample(map, sampler);
  local.skipped_voxels = map.count(ReachabilitySphereMap::Status::outside_reach);

  const std::size_t batches = (pending_voxels.size() + kBatch - 1) / kBatch;
  const int threads = std::min<int>(resolve_thread_count(options.threads),
                                    static_cast<int>(std::max<std::size_t>(batches, 1)));
  ProgressBar progress("capability map", pending_voxels.size(), options.progress);

  std::atomic<std::size_t> next_batch{0};
  std::atomic<bool> stop{false};
  std::atomic<std::uint64_t> calls{0};
  std::mutex mutex;  // guards map, done and first_error
  std::condition_variable finished;
  std::size_t done = 0;
  int running = threads;
  std::exception_ptr first_error;

  auto worker = [&] {
    const std::size_t words = map.words_per_voxel();
    std::vector<std::uint64_t> bits(kBatch * words);
    try {
      while (!stop.load(std::memory_order_relaxed)) {
        const std::size_t batch = next_batch.fetch_add(1);
        if (batch >= batches) break;
        const std::size_t begin = batch * kBatch;
        const std::size_t end = std::min(begin + kBatch, pending_voxels.size());
        std::uint64_t batch_calls = 0;
        for (std::size_t t = begin; t < end; ++t)
          batch_calls += sampler.sample(oracle, map.grid().center(pending_voxels[t]),
                                        std::span(bits).subspan((t - begin) * words, words));
        calls.fetch_add(batch_calls, std::memory_order_relaxed);
        {
          std::lock_guard<std::mutex> lock(mutex);
          for (std::size_t t = begin; t < end; ++t)
            map.set_sampled(pending_voxels[t], std::span<const std::uint64_t>(bits).subspan(
                                                   (t - begin) * words, words));
          done += end - begin;
          if (options.stop_requested && options.stop_requested(done)) stop = true;
        }
        progress.advance(end - begin);
      }
    } catch (...) {
      std::lock_guard<std::mutex> lock(mutex);
      if (!first_error) first_error = std::current_exception();
      stop = true;
    }
    std::lock_guard<std::mutex> lock(mutex);
    --running;
    finished.notify_all();
  };

  std::vector<std::thread> pool;
  pool.reserve(static_cast<std::size_t>(threads));
  for (int t = 0; t < threads; ++t) pool.emplace_back(worker);

  // The calling thread writes checkpoints: HDF5 is only ever called from here.
  auto write_checkpoint = [&](std::unique_lock<std::mutex>& lock) {
    ReachabilitySphereMap snapshot = map;
    lock.unlock();
    save_checkpoint(options.checkpoint, snapshot);
    ++local.checkpoints_written;
    lock.lock();
  };
  try {
    std::unique_lock<std::mutex> lock(mutex);
    while (running > 0) {
      const auto interval =
          std::chrono::duration<double>(std::max(options.checkpoint_seconds, 0.01));
      if (finished.wait_for(lock, interval, [&] { return running == 0; })) break;
      if (!options.checkpoint.empty()) write_checkpoint(lock);
    }
    if (!first_error && !options.checkpoint.empty() && !map.complete()) write_checkpoint(lock);
  } catch (...) {
    stop = true;
    for (auto& thread : pool) thread.join();
    throw;
  }
  for (auto& thread : pool) thread.join();
  if (first_error) std::rethrow_exception(first_error);
  progress.finish();

  local.sampled_voxels = map.count(ReachabilitySphereMap::Status::sampled) - local.resumed_voxels;
  local.oracle_calls = calls.load();
  local.interrupted = !map.complete();
  local.seconds = clock.seconds();
  if (report) *report = local;
  return map;
}

std::optional<ReachabilitySphereMap> build_sphere_map(const ReachabilityOracle& oracle,
                                                      const MapSettings& settings,
                                                      const BuildOptions& options, WorkGroup& group,
                                                      BuildReport* report) {
  Stopwatch clock;
  BuildReport local;
  const MapHeader header = MapHeader::for_oracle(oracle, settings);
  const VoxelSampler sampler(header);
  const int threads = resolve_thread_count(options.threads);
  // Rank 0 holds the map; the others only sample the voxels it hands out.
  std::optional<ReachabilitySphereMap> map;
  std::vector<std::uint64_t> pending;
  if (group.coordinator()) {
    map.emplace(resume_or_start(header, options.checkpoint));
    local.resumed_voxels = map->count(ReachabilitySphereMap::Status::sampled);
    for (const std::size_t v : voxels_to_sample(*map, sampler)) pending.push_back(v);
    local.skipped_voxels = map->count(ReachabilitySphereMap::Status::outside_reach);
  }
  pending = broadcast_values(group, std::move(pending));
  const std::size_t words = (static_cast<std::size_t>(header.points) + 63) / 64;
  // A round gives every thread of every rank a few batches: enough to balance them, few
  // enough that checkpoints and stop requests come often.
  const std::uint64_t round_voxels =
      4 * kBatch * static_cast<std::uint64_t>(threads) * static_cast<std::uint64_t>(group.size());
  ProgressBar progress("capability map", pending.size(), group.coordinator() && options.progress);
  auto last_checkpoint = std::chrono::steady_clock::now();
  const auto checkpoint = [&] {
    if (options.checkpoint.empty()) return;
    save_checkpoint(options.checkpoint, *map);
    ++local.checkpoints_written;
    last_checkpoint = std::chrono::steady_clock::now();
  };

  std::uint64_t next = 0;
  for (bool stop = false;;) {
    WorkRound round;
    if (group.coordinator()) {
      if (stop)
        round.kind = WorkRound::cancelled;
      else if (next >= pending.size())
        round.kind = WorkRound::finished;
      else
        round = {WorkRound::run, next,
                 std::min<std::uint64_t>(round_voxels, pending.size() - next)};
    }
    round = broadcast_round(group, round);
    if (round.kind != WorkRound::run) {
      local.interrupted = round.kind == WorkRound::cancelled;
      break;
    }
    const WorkShare share = work_share(round.size, group.rank(), group.size());
    const std::uint64_t count = share.last - share.first;
    std::vector<std::uint64_t> bits(count * words);
    std::vector<std::uint64_t> calls(count, 0);
    parallel_for(count, threads, [&](std::size_t t, std::size_t) {
      const auto voxel = static_cast<std::size_t>(pending[round.first + share.first + t]);
      calls[t] = sampler.sample(oracle, header.grid.center(voxel),
                                std::span(bits).subspan(t * words, words));
    });
    ByteWriter out;
    std::uint64_t share_calls = 0;
    for (const std::uint64_t c : calls) share_calls += c;
    out.put(share_calls);
    out.put_all<std::uint64_t>(bits);
    const std::vector<std::vector<std::uint8_t>> shares = group.gather(out.bytes());
    if (!group.coordinator()) continue;
    for (int r = 0; r < group.size(); ++r) {
      ByteReader in(shares[static_cast<std::size_t>(r)]);
      local.oracle_calls += in.get<std::uint64_t>();
      const std::vector<std::uint64_t> rank_bits = in.get_all<std::uint64_t>();
      const WorkShare theirs = work_share(round.size, r, group.size());
      if (rank_bits.size() != (theirs.last - theirs.first) * words)
        throw Error("rank " + std::to_string(r) + " sent the bits of another number of voxels");
      for (std::uint64_t t = 0; t < theirs.last - theirs.first; ++t)
        map->set_sampled(static_cast<std::size_t>(pending[round.first + theirs.first + t]),
                         std::span<const std::uint64_t>(rank_bits).subspan(t * words, words));
    }
    next = round.first + round.size;
    progress.advance(round.size);
    const auto done = static_cast<std::size_t>(next);
    if (options.stop_requested && options.stop_requested(done)) {
      stop = true;
      if (next < pending.size()) checkpoint();
    } else if (next < pending.size() &&
               std::chrono::duration<double>(std::chrono::steady_clock::now() - last_checkpoint)
                       .count() >= options.checkpoint_seconds) {
      checkpoint();
    }
  }
  if (!group.coordinator()) {
    if (report) *report = local;
    return std::nullopt;
  }
  progress.finish();
  local.sampled_voxels = map->count(ReachabilitySphereMap::Status::sampled) - local.resumed_voxels;
  local.interrupted = !map->complete();
  local.seconds = clock.seconds();
  if (report) *report = local;
  return map;
}

double BuildEstimate::extrapolated_seconds() const {
  return voxels_timed == 0
             ? 0.0
             : seconds * static_cast<double>(voxels_to_sample) / static_cast<double>(voxels_timed);
}

double BuildEstimate::extrapolated_cpu_seconds_per_thread() const {
  return voxels_timed == 0 ? 0.0
                           : cpu_seconds / threads * static_cast<double>(voxels_to_sample) /
                                 static_cast<double>(voxels_timed);
}

void SphereBitCounts::add(std::span<const std::uint64_t> first,
                          std::span<const std::uint64_t> second, int points) {
  ++voxels;
  for (int i = 0; i < points; ++i) {
    const auto word = static_cast<std::size_t>(i) / 64;
    const unsigned bit = static_cast<unsigned>(i) % 64;
    const bool a = (first[word] >> bit) & 1u;
    const bool b = (second[word] >> bit) & 1u;
    both += a && b;
    neither += !a && !b;
    only_first += a && !b;
    only_second += !a && b;
  }
}

SphereBitCounts compare_sphere_maps(const ReachabilitySphereMap& first,
                                    const ReachabilitySphereMap& second) {
  const MapHeader& a = first.header();
  const MapHeader& b = second.header();
  if (a.grid.dims() != b.grid.dims() || (a.grid.origin() - b.grid.origin()).norm() > 1e-9 ||
      std::abs(a.grid.edge() - b.grid.edge()) > 1e-12 || a.points != b.points || a.rolls != b.rolls)
    throw InputError("the two maps have different grids, points or rolls: cannot compare them");
  SphereBitCounts counts;
  for (std::size_t v = 0; v < first.grid().size(); ++v) {
    if (first.status(v) != ReachabilitySphereMap::Status::sampled ||
        second.status(v) != ReachabilitySphereMap::Status::sampled)
      continue;
    counts.add(first.bitset(v), second.bitset(v), first.points());
  }
  return counts;
}

BuildEstimate estimate_build(const ReachabilityOracle& oracle, const MapSettings& settings,
                             std::size_t voxels, std::uint64_t seed, int threads,
                             const ReachabilityOracle* reference) {
  if (voxels == 0) throw InputError("a build estimate needs at least one voxel");
  const MapHeader header = MapHeader::for_oracle(oracle, settings);
  const VoxelSampler sampler(header);
  std::vector<std::size_t> inside;
  for (std::size_t v = 0; v < header.grid.size(); ++v)
    if (!sampler.outside_reach(header.grid.center(v))) inside.push_back(v);
  BuildEstimate estimate;
  estimate.voxels_to_sample = inside.size();
  // A seeded partial Fisher-Yates shuffle: the first `voxels` are a uniform sample.
  Rng rng(seed);
  const std::size_t n = std::min(voxels, inside.size());
  for (std::size_t i = 0; i < n; ++i) {
    const auto j =
        i + static_cast<std::size_t>(rng.uniform() * static_cast<double>(inside.size() - i));
    std::swap(inside[i], inside[std::min(j, inside.size() - 1)]);
  }
  estimate.voxels_timed = n;
  estimate.threads = resolve_thread_count(threads);
  const std::size_t words = (static_cast<std::size_t>(header.points) + 63) / 64;
  std::vector<std::uint64_t> calls(n, 0);
  Stopwatch clock;
  const std::clock_t cpu_start = std::clock();
  std::vector<std::uint64_t> bits(n * words);
  parallel_for(n, estimate.threads, [&](std::size_t t, std::size_t) {
    calls[t] = sampler.sample(oracle, header.grid.center(inside[t]),
                              std::span(bits).subspan(t * words, words));
  });
  estimate.cpu_seconds = static_cast<double>(std::clock() - cpu_start) / CLOCKS_PER_SEC;
  estimate.seconds = clock.seconds();
  for (const auto c : calls) estimate.oracle_calls += c;
  if (reference != nullptr) {
    std::vector<std::uint64_t> reference_bits(n * words);
    parallel_for(n, estimate.threads, [&](std::size_t t, std::size_t) {
      sampler.sample(*reference, header.grid.center(inside[t]),
                     std::span(reference_bits).subspan(t * words, words));
    });
    for (std::size_t t = 0; t < n; ++t)
      estimate.against_reference.add(std::span(bits).subspan(t * words, words),
                                     std::span(reference_bits).subspan(t * words, words),
                                     header.points);
  }
  return estimate;
}

}  // namespace graspmap
