// Timings of forward kinematics and both IK solvers on the default arm (or another arm with an
// analytic solver), and (with --agreement N) the agreement of analytic and numeric reachability
// over N random frames.
//
//   build/bin/bench_kinematics                         Google Benchmark timings
//   build/bin/bench_kinematics --agreement 100000      agreement table as JSON on stdout
//   build/bin/bench_kinematics --arm URDF BASE TIP ... the same for that arm
#include <benchmark/benchmark.h>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <numbers>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "graspmap/core/random.hpp"
#include "graspmap/core/timing.hpp"
#include "graspmap/kinematics/arm_model.hpp"

namespace {

using graspmap::ArmModel;
using graspmap::IkScratch;
using graspmap::JointVector;
using graspmap::Rng;

/// The arm measured: the default one unless main() was given --arm URDF BASE TIP.
std::optional<ArmModel>& chosen_arm() {
  static std::optional<ArmModel> model;
  return model;
}

const ArmModel& arm() {
  if (!chosen_arm()) chosen_arm().emplace(ArmModel::default_arm());
  return *chosen_arm();
}

/// Joints uniform within the limits; a continuous joint (infinite limits) over one turn.
JointVector random_joints(Rng& rng) {
  const auto& chain = arm().chain();
  JointVector q(chain.dof());
  for (int i = 0; i < chain.dof(); ++i) {
    const double lo = std::isfinite(chain.lower()[i]) ? chain.lower()[i] : -std::numbers::pi;
    const double hi = std::isfinite(chain.upper()[i]) ? chain.upper()[i] : std::numbers::pi;
    q[i] = rng.uniform(lo, hi);
  }
  return q;
}

/// A frame with its origin uniform in the arm's reach ball and a uniform random orientation:
/// the kind of query the capability map makes.
Eigen::Isometry3d random_frame(Rng& rng) {
  Eigen::Vector3d p;
  do {
    p = Eigen::Vector3d(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1));
  } while (p.squaredNorm() > 1.0);
  Eigen::Isometry3d frame = Eigen::Isometry3d::Identity();
  frame.translation() = arm().reach_center() + arm().reach_radius() * p;
  frame.linear() = Eigen::Quaterniond(rng.normal(), rng.normal(), rng.normal(), rng.normal())
                       .normalized()
                       .toRotationMatrix();
  return frame;
}

std::vector<Eigen::Isometry3d> reachable_frames(std::size_t n) {
  Rng rng(1);
  std::vector<Eigen::Isometry3d> frames;
  for (std::size_t i = 0; i < n; ++i) frames.push_back(arm().chain().forward(random_joints(rng)));
  return frames;
}

std::vector<Eigen::Isometry3d> ball_frames(std::size_t n) {
  Rng rng(2);
  std::vector<Eigen::Isometry3d> frames;
  for (std::size_t i = 0; i < n; ++i) frames.push_back(random_frame(rng));
  return frames;
}

void BM_ForwardKinematics(benchmark::State& state) {
  Rng rng(3);
  std::vector<JointVector> qs;
  for (int i = 0; i < 1024; ++i) qs.push_back(random_joints(rng));
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(arm().chain().forward(qs[i++ & 1023]));
  }
}
BENCHMARK(BM_ForwardKinematics);

void BM_Jacobian(benchmark::State& state) {
  Rng rng(3);
  std::vector<JointVector> qs;
  for (int i = 0; i < 1024; ++i) qs.push_back(random_joints(rng));
  graspmap::ChainJacobian jac;
  std::size_t i = 0;
  for (auto _ : state) {
    arm().chain().jacobian(qs[i++ & 1023], jac);
    benchmark::DoNotOptimize(jac.data());
  }
}
BENCHMARK(BM_Jacobian);

/// Analytic reachability: range(0) = 0 for frames reachable by construction (FK of random
/// joints), 1 for frames uniform in the reach ball (about 30 % reachable).
void BM_AnalyticReachable(benchmark::State& state) {
  const auto frames = state.range(0) == 0 ? reachable_frames(4096) : ball_frames(4096);
  const auto& solver = *arm().analytic_solver();
  IkScratch scratch;
  std::size_t i = 0, yes = 0;
  for (auto _ : state) yes += solver.reachable(frames[i++ & 4095], scratch);
  state.counters["reachable_fraction"] =
      static_cast<double>(yes) / static_cast<double>(state.iterations());
}
BENCHMARK(BM_AnalyticReachable)->Arg(0)->Arg(1);

void BM_AnalyticSolve(benchmark::State& state) {
  const auto frames = state.range(0) == 0 ? reachable_frames(4096) : ball_frames(4096);
  const auto& solver = *arm().analytic_solver();
  IkScratch scratch;
  std::size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(solver.solve(frames[i++ & 4095], scratch));
}
BENCHMARK(BM_AnalyticSolve)->Arg(0)->Arg(1);

void BM_NumericSolve(benchmark::State& state) {
  const auto frames = state.range(0) == 0 ? reachable_frames(256) : ball_frames(256);
  const auto& solver = arm().numeric_solver();
  IkScratch scratch;
  std::size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(solver.solve(frames[i++ & 255], scratch));
}
BENCHMARK(BM_NumericSolve)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

/// An FK check through the whole-tree code path (KinematicModel::link_frames), independent of
/// the chain's forward() that both solvers use internally.
bool verified_by_tree_fk(const JointVector& q, const Eigen::Isometry3d& target,
                         std::vector<Eigen::Isometry3d>& frames) {
  const auto& chain = arm().chain();
  const auto& model = chain.model();
  if (!chain.within_limits(q)) return false;
  Eigen::VectorXd all = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(model.joints().size()));
  for (int i = 0; i < chain.dof(); ++i) {
    all[static_cast<Eigen::Index>(chain.variable_joints()[static_cast<std::size_t>(i)])] = q[i];
  }
  model.link_frames(all, frames);
  const auto error = graspmap::frame_error(frames[model.link_index(chain.tip_link())], target);
  return error.position <= 1e-6 && error.angle <= 1e-6;
}

struct Tally {
  std::atomic<long> both{0}, analytic_only{0}, numeric_only{0}, neither{0};
  std::atomic<long> analytic_unverified{0}, numeric_unverified{0};
};

/// Analytic vs numeric on `count` frames from `make(rng)`; frame i uses Rng::stream(seed, i).
template <class MakeFrame>
void agreement(const char* name, long count, std::uint64_t seed, const MakeFrame& make,
               unsigned threads) {
  Tally tally;
  std::atomic<long> next{0};
  graspmap::Stopwatch clock;
  auto work = [&] {
    IkScratch scratch;
    std::vector<Eigen::Isometry3d> frames;
    for (long i; (i = next.fetch_add(1)) < count;) {
      Rng rng = Rng::stream(seed, static_cast<std::uint64_t>(i));
      const Eigen::Isometry3d target = make(rng);
      scratch.reseed(Rng::stream(seed + 1, static_cast<std::uint64_t>(i)));
      const bool analytic = arm().analytic_solver()->reachable(target, scratch);
      if (analytic) {
        const auto q = arm().analytic_solver()->solve(target, scratch);
        if (!q || !verified_by_tree_fk(*q, target, frames)) ++tally.analytic_unverified;
      }
      const auto numeric = arm().numeric_solver().solve(target, scratch);
      if (numeric && !verified_by_tree_fk(*numeric, target, frames)) ++tally.numeric_unverified;
      if (analytic && numeric) ++tally.both;
      if (analytic && !numeric) ++tally.analytic_only;
      if (!analytic && numeric) ++tally.numeric_only;
      if (!analytic && !numeric) ++tally.neither;
    }
  };
  std::vector<std::thread> pool;
  for (unsigned t = 0; t < threads; ++t) pool.emplace_back(work);
  for (auto& t : pool) t.join();
  const double n = static_cast<double>(count);
  const long agree = tally.both + tally.neither;
  std::printf(
      "{\"frames\": \"%s\", \"count\": %ld, \"both_reachable\": %ld, \"neither\": %ld, "
      "\"analytic_only\": %ld, \"numeric_only\": %ld, \"agreement_percent\": %.4f, "
      "\"numeric_false_negative_percent\": %.4f, \"analytic_false_negative_percent\": %.4f, "
      "\"analytic_solutions_failing_fk\": %ld, \"numeric_solutions_failing_fk\": %ld, "
      "\"seconds\": %.1f, \"threads\": %u}\n",
      name, count, tally.both.load(), tally.neither.load(), tally.analytic_only.load(),
      tally.numeric_only.load(), 100.0 * static_cast<double>(agree) / n,
      100.0 * static_cast<double>(tally.analytic_only) / n,
      100.0 * static_cast<double>(tally.numeric_only) / n, tally.analytic_unverified.load(),
      tally.numeric_unverified.load(), clock.seconds(), threads);
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  for (int i = 1; i + 3 < argc; ++i) {
    if (std::strcmp(argv[i], "--arm") != 0) continue;
    chosen_arm().emplace(ArmModel::load(argv[i + 1], argv[i + 2], argv[i + 3]));
    if (arm().analytic_solver() == nullptr) {
      std::fprintf(stderr, "bench_kinematics: %s has no analytic solver (%s)\n", argv[i + 1],
                   arm().analytic_unavailable_reason().c_str());
      return 1;
    }
    for (int j = i; j + 4 <= argc; ++j) argv[j] = argv[j + 4];  // hide it from Google Benchmark
    argc -= 4;
    break;
  }
  for (int i = 1; i + 1 < argc; ++i) {
    if (std::strcmp(argv[i], "--agreement") == 0) {
      const long count = std::stol(argv[i + 1]);
      const unsigned threads = std::max(1u, std::thread::hardware_concurrency());
      agreement("uniform position in the reach ball, uniform orientation", count, 100, random_frame,
                threads);
      agreement(
          "forward kinematics of uniform joints within limits", count, 200,
          [](Rng& rng) { return arm().chain().forward(random_joints(rng)); }, threads);
      return 0;
    }
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
