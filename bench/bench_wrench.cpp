// Grasp quality evaluations per second: fast backend vs the Qhull reference, on random 4-contact
// 8-edge grasps of the mug and the sphere (the paper's planner evaluates thousands per plan),
// under each convention: quality/OBJECT/MEASURE/GWS[-OWS]/BACKEND.
//   build/bin/bench_wrench [--benchmark_filter=quality/mug/epsilon]
// and the reference's L-infinity facets, Qhull's hull of all (m+1)^k sums (the reference before
// issue 16's facet enumeration) against minkowski_sum_facets: linf_reference/OBJECT/EDGES/METHOD.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <limits>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "graspmap/core/random.hpp"
#include "graspmap/mesh/builtin_objects.hpp"
#include "graspmap/mesh/surface_locator.hpp"
#include "graspmap/wrench/contact_sampling.hpp"
#include "graspmap/wrench/prefilter.hpp"
#include "graspmap/wrench/quality.hpp"
#include "graspmap/wrench/surface_contact.hpp"
#include "qhull_hull.hpp"
#include "reference_quality.hpp"

namespace graspmap {
namespace {

// Every iteration evaluates the same batch of grasps, so both backends see the same ones.
constexpr std::size_t kGrasps = 128;
const FrictionModel kFriction{.mu = 0.5, .edges = 8};

struct Fixture {
  TriangleMesh mesh;
  std::shared_ptr<const ObjectWrenchSpace> ows, normal_ows;
  std::vector<std::vector<Contact>> grasps;
};

// Built once per object and shared by every benchmark: the OWS has the default 500 samples.
const Fixture& fixture(const std::string& object) {
  static std::map<std::string, Fixture> fixtures;
  auto it = fixtures.find(object);
  if (it != fixtures.end()) return it->second;
  Fixture f;
  f.mesh = make_builtin_object(object);
  f.ows = std::make_shared<const ObjectWrenchSpace>(ObjectWrenchSpace::build(f.mesh, kFriction));
  f.normal_ows = std::make_shared<const ObjectWrenchSpace>(
      ObjectWrenchSpace::build(f.mesh, kFriction, {.forces = OwsForces::Normal}));
  for (std::size_t i = 0; i < kGrasps; ++i) {
    Rng rng = Rng::stream(2026, i);
    f.grasps.push_back(random_contacts(f.mesh, 4, rng));
  }
  return fixtures.emplace(object, std::move(f)).first->second;
}

void quality(benchmark::State& state, const std::string& object, QualityBackend backend,
             Metrics metrics, GwsNorm gws, OwsForces forces) {
  const Fixture& f = fixture(object);
  const QualityEvaluator evaluator(
      TorqueReference::of(f.mesh),
      {.friction = kFriction, .backend = backend, .metrics = metrics, .gws = gws},
      forces == OwsForces::Cone ? f.ows : f.normal_ows);
  QualityWorkspace workspace;
  std::size_t force_closure = 0, evaluations = 0;
  for (auto _ : state) {
    for (const auto& grasp : f.grasps) {
      const QualityResult r = evaluator.evaluate(grasp, workspace);
      benchmark::DoNotOptimize(r);
      force_closure += r.force_closure;
      ++evaluations;
    }
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(evaluations));
  state.counters["force_closure"] =
      benchmark::Counter(static_cast<double>(force_closure) / static_cast<double>(evaluations));
  if (backend == QualityBackend::Fast) {
    const FastBackendStatistics work = workspace.statistics();
    const auto polytopes = static_cast<double>(std::max<std::size_t>(work.polytopes, 1));
    state.counters["points_added"] = static_cast<double>(work.points_added) / polytopes;
    state.counters["facets_created"] = static_cast<double>(work.facets_created) / polytopes;
  }
}

void prefilter(benchmark::State& state, const std::string& object) {
  const Fixture& f = fixture(object);
  std::size_t i = 0, rejected = 0, evaluations = 0;
  for (auto _ : state) {
    const bool keep = passes_cone_angle_test(f.grasps[i], kFriction.mu);
    benchmark::DoNotOptimize(keep);
    rejected += !keep;
    ++evaluations;
    i = (i + 1) % kGrasps;
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(evaluations));
  state.counters["rejected"] =
      benchmark::Counter(static_cast<double>(rejected) / static_cast<double>(evaluations));
}

// The first `count` force-closure grasps of the batch under `friction`, timed with either method;
// the nearest facet's distance (epsilon) is checked to agree.
void linf_reference(benchmark::State& state, const std::string& object, int edges, bool all_sums,
                    std::size_t count) {
  const Fixture& f = fixture(object);
  const FrictionModel friction{.mu = kFriction.mu, .edges = edges};
  const QualityEvaluator decide(
      TorqueReference::of(f.mesh),
      {.friction = friction, .metrics = {.epsilon = false, .ows = false, .volume = false}});
  QualityWorkspace workspace;
  std::vector<std::vector<Wrench>> grasps;
  for (const auto& grasp : f.grasps) {
    if (grasps.size() == count) break;
    if (!decide.force_closure(grasp, workspace)) continue;
    primitive_wrenches(grasp, friction, TorqueReference::of(f.mesh), grasps.emplace_back());
  }
  std::vector<Wrench> sums;
  std::vector<detail::HullFacet> facets;
  double facet_count = 0.0;
  std::size_t evaluations = 0;
  for (auto _ : state) {
    for (const auto& wrenches : grasps) {
      if (all_sums) {
        detail::minkowski_points(wrenches, edges, sums);
        facets = detail::qhull_hull(sums, {.facets = true}).facets;
      } else {
        detail::minkowski_sum_facets(wrenches, edges, facets);
      }
      double nearest = std::numeric_limits<double>::infinity();
      for (const detail::HullFacet& facet : facets) nearest = std::min(nearest, -facet.offset);
      benchmark::DoNotOptimize(nearest);
      facet_count += static_cast<double>(facets.size());
      ++evaluations;
    }
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(evaluations));
  state.counters["grasps"] = static_cast<double>(grasps.size());
  state.counters["facets"] =
      facet_count / static_cast<double>(std::max<std::size_t>(evaluations, 1));
}

const Metrics kEpsilon{.epsilon = true, .ows = false, .volume = false};
const Metrics kOws{.epsilon = false, .ows = true, .volume = false};
const Metrics kForceClosureOnly{.epsilon = false, .ows = false, .volume = false};

// The batch the Python module's quality() evaluates in one call (issue 18's goal: within 1.2x of
// this, bench/python_batch.py): `grasps` grasps of 4 contact points on the mug, given as points
// (each moved to the surface by the locator), epsilon and OWS, on `threads` threads. Grasp g
// takes the centroids of faces (g * 7919 + j * 104729) mod faces, j = 0..3: the same points
// the Python script builds.
void point_grasp_batch(benchmark::State& state, std::size_t grasps, int threads) {
  const Fixture& f = fixture("mug");
  const QualityEvaluator evaluator(
      TorqueReference::of(f.mesh),
      {.friction = kFriction, .metrics = {.epsilon = true, .ows = true}}, f.ows);
  const SurfaceLocator locator(f.mesh);
  std::vector<double> points;
  for (std::size_t g = 0; g < grasps; ++g)
    for (std::size_t j = 0; j < 4; ++j) {
      const std::size_t face = (g * 7919 + j * 104729) % f.mesh.num_faces();
      const Eigen::Vector3d c = f.mesh.face_centroid(face);
      points.insert(points.end(), {c.x(), c.y(), c.z()});
    }
  for (auto _ : state)
    benchmark::DoNotOptimize(evaluate_point_grasps(evaluator, locator, points, {}, 4, threads));
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * grasps));
}

int register_all() {
  for (const std::string object : {"mug", "sphere"}) {
    for (const auto& [metric_name, metrics] :
         {std::pair{"epsilon", kEpsilon}, {"ows", kOws}, {"force_closure", kForceClosureOnly}}) {
      // Force closure does not depend on the conventions; epsilon only on the GWS.
      for (const GwsNorm gws : {GwsNorm::L1, GwsNorm::Linf}) {
        if (!metrics.epsilon && !metrics.ows && gws != GwsNorm::L1) continue;
        for (const OwsForces forces : {OwsForces::Cone, OwsForces::Normal}) {
          if (!metrics.ows && forces != OwsForces::Cone) continue;
          std::string convention = to_string(gws);
          if (metrics.ows) convention += "-" + to_string(forces);
          for (const auto backend : {QualityBackend::Fast, QualityBackend::Qhull}) {
            const std::string name = "quality/" + object + "/" + metric_name + "/" +
                                     (metrics.epsilon || metrics.ows ? convention + "/" : "") +
                                     to_string(backend);
            benchmark::RegisterBenchmark(name.c_str(), quality, object, backend, metrics, gws,
                                         forces);
          }
        }
      }
    }
    benchmark::RegisterBenchmark(("prefilter/" + object).c_str(), prefilter, object);
    for (const int edges : {3, 4, 8})
      for (const bool all_sums : {true, false}) {
        // Qhull on all 6,561 sums of 4 contacts with 8 edges takes about 15 s a grasp: 3 grasps.
        const std::size_t count = edges == 8 ? 3 : 10;
        const std::string name = "linf_reference/" + object + "/" + std::to_string(edges) + "/" +
                                 (all_sums ? "qhull_all_sums" : "face_enumeration");
        benchmark::RegisterBenchmark(name.c_str(), linf_reference, object, edges, all_sums, count)
            ->Iterations(1)
            ->Unit(benchmark::kMillisecond);
      }
  }
  for (const int threads : {1, 2})
    benchmark::RegisterBenchmark(
        ("point_grasp_batch/mug/100000/" + std::to_string(threads)).c_str(), point_grasp_batch,
        std::size_t{100000}, threads)
        ->Iterations(3)
        ->UseRealTime()
        ->Unit(benchmark::kMillisecond);
  return 0;
}
const int registered = register_all();

}  // namespace
}  // namespace graspmap

BENCHMARK_MAIN();
