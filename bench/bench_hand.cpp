// Timings of the hand module: HandConfigurator::configure on known-feasible contact sets (from
// FK of random joints) and on random contacts on the 4 cm sphere (mostly infeasible: the cost
// of a rejection), estimate_palm_pose, the posture-library build, and
// HandObjectCollision::in_collision, for the default hand and the Allegro (when ../shared is
// there). Counters: success/collision rates and heap allocations per call.
//
//   build/bin/bench_hand
#include <benchmark/benchmark.h>

#include <atomic>
#include <cstdlib>
#include <new>
#include <numbers>
#include <vector>

#include "graspmap/core/error.hpp"
#include "graspmap/hand/hand_collision.hpp"
#include "graspmap/hand/hand_configurator.hpp"
#include "graspmap/mesh/builtin_objects.hpp"
#include "hand_test_util.hpp"

namespace {
std::atomic<std::uint64_t> allocations{0};
}  // namespace

// Counts heap allocations, to check that the hot paths stay allocation-free.
void* operator new(std::size_t size) {
  allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t) noexcept {
  std::free(p);
}

namespace {

using namespace graspmap;

std::shared_ptr<const HandModel> hand(const char* name) {
  static const auto default_hand = HandModel::load_default();
  if (std::string(name) == "default") return default_hand;
  static std::shared_ptr<const HandModel> allegro = [] {
    try {
      return HandModel::load_named("allegro");
    } catch (const Error&) {
      return std::shared_ptr<const HandModel>();
    }
  }();
  return allegro;
}

const HandConfigurator& configurator(const char* name) {
  static const HandConfigurator default_configurator(hand("default"));
  static const HandConfigurator allegro_configurator =
      hand("allegro") ? HandConfigurator(hand("allegro")) : HandConfigurator(hand("default"));
  return std::string(name) == "default" ? default_configurator : allegro_configurator;
}

std::vector<std::vector<Contact>> feasible_sets(const HandModel& h, std::size_t count) {
  Rng rng(2024);
  std::vector<std::vector<Contact>> sets;
  for (std::size_t k = 0; k < count; ++k)
    sets.push_back(test::synthetic_grasp(h, rng, 0.3).contacts);
  return sets;
}

/// Uniform points on the 4 cm sphere with its outward normals, one per finger.
std::vector<std::vector<Contact>> sphere_sets(std::size_t fingers, std::size_t count) {
  Rng rng(77);
  std::vector<std::vector<Contact>> sets(count);
  for (auto& set : sets)
    for (std::size_t f = 0; f < fingers; ++f) {
      const Eigen::Vector3d n =
          Eigen::Vector3d(rng.normal(), rng.normal(), rng.normal()).normalized();
      set.push_back(Contact{0.04 * n, n, 0});
    }
  return sets;
}

void run_configure(benchmark::State& state, const char* name, bool feasible) {
  if (!hand(name)) {
    state.SkipWithError("Allegro hand not found (../shared missing)");
    return;
  }
  const HandConfigurator& c = configurator(name);
  const auto sets =
      feasible ? feasible_sets(c.hand(), 256) : sphere_sets(c.hand().num_fingers(), 256);
  ConfiguratorScratch scratch;
  Rng rng(1);
  std::size_t calls = 0, found = 0;
  for (const auto& set : sets) (void)c.configure(set, scratch, rng);  // warm the scratch
  const std::uint64_t before = allocations.load();
  for (auto _ : state) {
    const auto result = c.configure(sets[calls % sets.size()], scratch, rng);
    found += result ? 1 : 0;
    ++calls;
    benchmark::DoNotOptimize(result);
  }
  state.counters["success"] = static_cast<double>(found) / static_cast<double>(calls);
  state.counters["allocs_per_call"] =
      static_cast<double>(allocations.load() - before) / static_cast<double>(calls);
}

void BM_ConfigureFeasibleDefault(benchmark::State& s) {
  run_configure(s, "default", true);
}
void BM_ConfigureFeasibleAllegro(benchmark::State& s) {
  run_configure(s, "allegro", true);
}
void BM_ConfigureSphereContactsDefault(benchmark::State& s) {
  run_configure(s, "default", false);
}
void BM_ConfigureSphereContactsAllegro(benchmark::State& s) {
  run_configure(s, "allegro", false);
}
BENCHMARK(BM_ConfigureFeasibleDefault)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_ConfigureFeasibleAllegro)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_ConfigureSphereContactsDefault)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_ConfigureSphereContactsAllegro)->Unit(benchmark::kMicrosecond);

void BM_EstimatePalmPose(benchmark::State& state) {
  const HandConfigurator& c = configurator("default");
  const auto sets = feasible_sets(c.hand(), 256);
  ConfiguratorScratch scratch;
  std::size_t calls = 0, found = 0;
  for (auto _ : state) {
    const auto palm = c.estimate_palm_pose(sets[calls++ % sets.size()], scratch);
    found += palm ? 1 : 0;
    benchmark::DoNotOptimize(palm);
  }
  state.counters["success"] = static_cast<double>(found) / static_cast<double>(calls);
}
BENCHMARK(BM_EstimatePalmPose)->Unit(benchmark::kMicrosecond);

void BM_PostureLibraryBuild(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(HandConfigurator(hand("default")).library_size());
}
BENCHMARK(BM_PostureLibraryBuild)->Unit(benchmark::kMillisecond);

/// Configurations from feasible contact sets, placed so that the fingertips are around the
/// object: a mix of colliding and free hands.
void run_collision(benchmark::State& state, const char* name, const char* object) {
  if (!hand(name)) {
    state.SkipWithError("Allegro hand not found (../shared missing)");
    return;
  }
  const HandConfigurator& c = configurator(name);
  const HandObjectCollision collision(hand(name), make_builtin_object(object));
  std::vector<HandConfiguration> configurations;
  ConfiguratorScratch scratch;
  Rng rng(5);
  for (const auto& set : feasible_sets(c.hand(), 128))
    if (auto found = c.configure(set, scratch, rng)) configurations.push_back(*found);
  CollisionScratch collision_scratch;
  std::size_t calls = 0, hits = 0;
  for (const auto& configuration : configurations)
    (void)collision.in_collision(configuration, collision_scratch);
  const std::uint64_t before = allocations.load();
  for (auto _ : state) {
    const bool hit =
        collision.in_collision(configurations[calls++ % configurations.size()], collision_scratch);
    hits += hit ? 1 : 0;
    benchmark::DoNotOptimize(hit);
  }
  state.counters["collision_rate"] = static_cast<double>(hits) / static_cast<double>(calls);
  state.counters["allocs_per_call"] =
      static_cast<double>(allocations.load() - before) / static_cast<double>(calls);
}

void BM_InCollisionDefaultSphere(benchmark::State& s) {
  run_collision(s, "default", "sphere");
}
void BM_InCollisionDefaultMug(benchmark::State& s) {
  run_collision(s, "default", "mug");
}
void BM_InCollisionAllegroMug(benchmark::State& s) {
  run_collision(s, "allegro", "mug");
}
BENCHMARK(BM_InCollisionDefaultSphere)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_InCollisionDefaultMug)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_InCollisionAllegroMug)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
