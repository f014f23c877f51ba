#include "graspmap/planner/grasp_planner.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <thread>

#include "graspmap/core/cancelled.hpp"
#include "graspmap/core/error.hpp"
#include "graspmap/core/parallel_for.hpp"
#include "graspmap/core/timing.hpp"

namespace graspmap {

namespace {

constexpr std::size_t kMaxStages = 16;
constexpr std::size_t kMaxCounters = 16;  ///< event counters of all stages together
constexpr std::uint64_t kAttemptsPerTask = 16;

// What happened to one attempt: how many stages it passed, the time it spent in each and the
// stages' event counts (PlannerStage::counters, at the offsets of counter_offsets).
struct AttemptRecord {
  std::uint8_t passed = 0;
  std::array<float, kMaxStages> seconds{};
  std::array<std::uint32_t, kMaxCounters> counts{};
};

// Per-thread state, reused across rounds.
struct Worker {
  GraspCandidate candidate;
  std::vector<std::unique_ptr<StageScratch>> scratch;
  std::vector<Grasp> accepted;
};

// Attempts in the next round: about half of what the observed acceptance rate says is still
// needed, so a round rarely runs far past the last grasp needed (those attempts cost wall time
// but count nowhere: with 1.1 times the estimate, the last round's surplus was up to 60 % of a
// whole run's time on fast planners), bounded so that progress is reported. A round is also
// never larger than all earlier rounds together: a rate estimated from the first one or two
// grasps can be several times too low (1 grasp in 288 attempts, then 75 in the next 4,176 where
// 29 were needed), and this cap bounds what such an estimate wastes. The rounds shrink
// geometrically towards the end, down to two tasks. It depends only on earlier rounds' results,
// never on the thread count; the output does not depend on the round sizes at all.
std::uint64_t next_round_size(std::uint64_t attempts, std::size_t accepted, std::size_t wanted) {
  constexpr std::uint64_t kMin = 2 * kAttemptsPerTask, kMax = 1 << 15;
  if (attempts == 0) return kMin;
  const std::uint64_t largest = std::clamp(attempts, kMin, kMax);
  if (accepted == 0) return largest;
  const std::size_t missing = wanted - accepted;
  const double rate = static_cast<double>(accepted) / static_cast<double>(attempts);
  const double needed = 0.5 * static_cast<double>(missing) / rate;
  return std::clamp<std::uint64_t>(static_cast<std::uint64_t>(std::ceil(needed)), kMin, largest);
}

void add_to(StageCount& total, const StageCount& part) {
  total.in += part.in;
  total.out += part.out;
  total.seconds += part.seconds;
  for (std::size_t c = 0; c < part.counters.size(); ++c)
    total.counters[c].count += part.counters[c].count;
}

// Runs one attempt through the stages with its own random stream: records how far it got, and
// the grasp when it passed them all.
class AttemptRunner {
 public:
  AttemptRunner(const std::vector<std::shared_ptr<const PlannerStage>>& stages,
                const std::vector<std::size_t>& counter_offsets, std::uint64_t seed)
      : stages_(stages), counter_offsets_(counter_offsets), seed_(seed) {}

  // `faces` (when not null) gets the faces of the contacts the first stage drew.
  void run(std::uint64_t attempt, Worker& worker, AttemptRecord& record,
           std::vector<std::size_t>* faces) const {
    Rng rng = Rng::stream(seed_, attempt);
    GraspCandidate& candidate = worker.candidate;
    candidate.reset();
    auto previous = std::chrono::steady_clock::now();
    std::size_t s = 0;
    for (; s < stages_.size(); ++s) {
      const std::size_t counted = counter_offsets_[s + 1] - counter_offsets_[s];
      if (counted > 0) candidate.stage_counters.fill(0);
      const bool passed = stages_[s]->process(candidate, worker.scratch[s].get(), rng);
      const auto now = std::chrono::steady_clock::now();
      record.seconds[s] = std::chrono::duration<float>(now - previous).count();
      previous = now;
      for (std::size_t c = 0; c < counted; ++c)
        record.counts[counter_offsets_[s] + c] = candidate.stage_counters[c];
      if (s == 0 && faces) {
        faces->clear();
        if (passed)
          for (const Contact& contact : candidate.contacts) faces->push_back(contact.face);
      }
      if (!passed) break;
    }
    record.passed = static_cast<std::uint8_t>(s);
    if (s < stages_.size()) return;
    Grasp grasp;
    grasp.attempt = attempt;
    grasp.contacts = candidate.contacts;
    grasp.quality = candidate.quality;
    grasp.robust_quality = candidate.robust_quality;
    if (candidate.hand) grasp.hand = *candidate.hand;
    grasp.arm_joints = candidate.arm_joints;
    worker.accepted.push_back(std::move(grasp));
  }

 private:
  const std::vector<std::shared_ptr<const PlannerStage>>& stages_;
  const std::vector<std::size_t>& counter_offsets_;
  std::uint64_t seed_;
};

// The funnel's bookkeeping: sums the attempts' records, in attempt order, into the counts since
// the last accepted grasp (each grasp's own funnel) and into the whole plan's funnel.
class FunnelTally {
 public:
  FunnelTally(const std::vector<std::shared_ptr<const PlannerStage>>& stages,
              const std::vector<std::size_t>& counter_offsets)
      : counter_offsets_(counter_offsets) {
    total_.resize(stages.size());
    for (std::size_t s = 0; s < stages.size(); ++s) {
      total_[s].stage = stages[s]->name();
      for (std::string& name : stages[s]->counters())
        total_[s].counters.push_back({std::move(name), 0});
    }
    since_last_ = total_;
  }

  // Counts one attempt; true when it passed every stage (since_last() is then its funnel,
  // until close_grasp()).
  bool count(const AttemptRecord& record) {
    const std::size_t stages = since_last_.size();
    // Stages before `passed` let the attempt through; stage `passed` (if any) rejected it.
    const std::size_t entered = std::min<std::size_t>(record.passed + 1, stages);
    for (std::size_t s = 0; s < entered; ++s) {
      StageCount& stage = since_last_[s];
      ++stage.in;
      stage.seconds += record.seconds[s];
      if (s < record.passed) ++stage.out;
      for (std::size_t c = 0; c < stage.counters.size(); ++c)
        stage.counters[c].count += record.counts[counter_offsets_[s] + c];
    }
    return record.passed == stages;
  }

  const std::vector<StageCount>& since_last() const { return since_last_; }

  // Moves the counts since the last grasp into the total.
  void close_grasp() {
    for (std::size_t s = 0; s < since_last_.size(); ++s) {
      add_to(total_[s], since_last_[s]);
      since_last_[s].in = since_last_[s].out = 0;
      since_last_[s].seconds = 0.0;
      for (StageCounter& counter : since_last_[s].counters) counter.count = 0;
    }
  }

  // The whole funnel, with the attempts after the last accepted grasp.
  std::vector<StageCount> finish() {
    close_grasp();
    return std::move(total_);
  }

 private:
  const std::vector<std::size_t>& counter_offsets_;
  std::vector<StageCount> total_;
  std::vector<StageCount> since_last_;
};

// The accepted grasps of all workers, in attempt order (the workers' lists are emptied).
std::vector<Grasp> collect_accepted(std::vector<Worker>& workers) {
  std::vector<Grasp> round;
  for (Worker& worker : workers) {
    std::move(worker.accepted.begin(), worker.accepted.end(), std::back_inserter(round));
    worker.accepted.clear();
  }
  std::sort(round.begin(), round.end(),
            [](const Grasp& a, const Grasp& b) { return a.attempt < b.attempt; });
  return round;
}

// Runs attempts [begin, begin + size) on `threads` threads: records[i] (and faces[i]) for
// attempt begin + i, the accepted grasps in the workers' lists.
void run_round(const AttemptRunner& runner, std::uint64_t begin, std::uint64_t size, int threads,
               const std::function<bool()>& stop_requested, std::vector<Worker>& workers,
               std::vector<AttemptRecord>& records, std::vector<std::vector<std::size_t>>* faces) {
  const std::size_t tasks = (size + kAttemptsPerTask - 1) / kAttemptsPerTask;
  parallel_for(tasks, threads, [&](std::size_t task, std::size_t thread) {
    if (stop_requested && stop_requested()) throw Cancelled();
    const std::uint64_t first = task * kAttemptsPerTask;
    const std::uint64_t last = std::min(size, first + kAttemptsPerTask);
    for (std::uint64_t local = first; local < last; ++local)
      runner.run(begin + local, workers[thread], records[local],
                 faces ? &(*faces)[local] : nullptr);
  });
}

std::vector<Worker> make_workers(const std::vector<std::shared_ptr<const PlannerStage>>& stages,
                                 int threads) {
  std::vector<Worker> workers(static_cast<std::size_t>(threads));
  for (Worker& worker : workers)
    for (const auto& stage : stages) worker.scratch.push_back(stage->make_scratch());
  return workers;
}

int resolve_threads(int requested) {
  return requested > 0 ? requested
                       : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
}

}  // namespace

std::uint64_t PlannerOptions::attempt_limit() const {
  return max_attempts > 0 ? max_attempts : std::max<std::uint64_t>(200000, 20000 * count);
}

double PlanResult::time_per_grasp_ms() const {
  return grasps.empty() ? std::numeric_limits<double>::infinity()
                        : 1000.0 * seconds / static_cast<double>(grasps.size());
}

double PlanResult::mean_quality() const {
  if (grasps.empty()) return 0.0;
  double sum = 0.0;
  for (const Grasp& g : grasps) sum += g.quality;
  return sum / static_cast<double>(grasps.size());
}

GraspPlanner::GraspPlanner(std::vector<std::shared_ptr<const PlannerStage>> stages)
    : stages_(std::move(stages)) {
  if (stages_.empty()) throw InputError("a planner needs at least a contact-generation stage");
  if (stages_.size() > kMaxStages)
    throw InputError("a planner has at most " + std::to_string(kMaxStages) + " stages");
  std::size_t counters = 0;
  for (const auto& stage : stages_) {
    if (!stage) throw InputError("a planner stage is missing");
    const std::size_t n = stage->counters().size();
    if (n > kMaxStageCounters)
      throw InputError("stage " + stage->name() + " reports more than " +
                       std::to_string(kMaxStageCounters) + " counters");
    counter_offsets_.push_back(counters);
    counters += n;
  }
  if (counters > kMaxCounters)
    throw InputError("a planner's stages report at most " + std::to_string(kMaxCounters) +
                     " counters together");
  counter_offsets_.push_back(counters);
}

PlanResult GraspPlanner::plan(const PlannerOptions& options) const {
  if (options.count == 0) throw InputError("the number of grasps must be at least 1");
  const std::uint64_t max_attempts = options.attempt_limit();
  const int threads = resolve_threads(options.threads);
  const Stopwatch clock;

  std::vector<Worker> workers = make_workers(stages_, threads);

  const AttemptRunner runner(stages_, counter_offsets_, options.seed);
  FunnelTally funnel(stages_, counter_offsets_);
  PlanResult result;
  std::vector<AttemptRecord> records;
  const bool keep_faces = static_cast<bool>(options.on_round);
  std::vector<std::vector<std::size_t>> faces;  // per attempt of the round (with on_round)

  std::uint64_t begin = 0;
  while (result.grasps.size() < options.count && begin < max_attempts) {
    const std::uint64_t size =
        std::min(next_round_size(begin, result.grasps.size(), options.count), max_attempts - begin);
    records.assign(size, AttemptRecord{});
    if (keep_faces && faces.size() < size) faces.resize(size);
    run_round(runner, begin, size, threads, options.stop_requested, workers, records,
              keep_faces ? &faces : nullptr);

    std::vector<Grasp> round = collect_accepted(workers);
    const std::size_t take = std::min(round.size(), options.count - result.grasps.size());
    // Count attempts up to the last grasp taken when the request is complete, else all.
    const std::uint64_t counted =
        result.grasps.size() + take == options.count ? round[take - 1].attempt - begin + 1 : size;
    std::size_t next_grasp = 0;
    const std::size_t grasps_before = result.grasps.size();
    for (std::uint64_t local = 0; local < counted; ++local) {
      if (!funnel.count(records[local])) continue;
      if (next_grasp < take) {
        Grasp& grasp = round[next_grasp++];
        grasp.funnel = funnel.since_last();
        result.grasps.push_back(std::move(grasp));
      }
      funnel.close_grasp();
    }
    result.attempts = begin + counted;
    if (keep_faces) {
      PlannerRound report;
      report.first_attempt = begin;
      report.candidate_faces = std::span(faces).first(counted);
      report.grasps = std::span(result.grasps).subspan(grasps_before);
      options.on_round(report);
    }
    begin += size;
    result.attempts_run = begin;
    if (options.on_progress) options.on_progress(result.grasps.size(), begin);
  }
  result.funnel = funnel.finish();
  result.exhausted = result.grasps.size() < options.count;
  result.seconds = clock.seconds();
  return result;
}

std::vector<Grasp> GraspPlanner::run_attempts(std::uint64_t seed, std::uint64_t first,
                                              std::uint64_t last, int threads,
                                              const std::function<bool()>& stop_requested) const {
  if (last <= first) return {};
  const int workers_wanted = resolve_threads(threads);
  std::vector<Worker> workers = make_workers(stages_, workers_wanted);
  const AttemptRunner runner(stages_, counter_offsets_, seed);
  std::vector<AttemptRecord> records(last - first);
  run_round(runner, first, last - first, workers_wanted, stop_requested, workers, records, nullptr);
  return collect_accepted(workers);
}

}  // namespace graspmap
