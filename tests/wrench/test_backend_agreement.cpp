// The fast backend against the Qhull reference on random grasps of every built-in object.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "graspmap/core/random.hpp"
#include "graspmap/mesh/builtin_objects.hpp"
#include "graspmap/wrench/contact_sampling.hpp"
#include "graspmap/wrench/quality.hpp"
#include "test_support.hpp"

namespace graspmap {
namespace {

double relative_difference(double a, double b) {
  const double scale = std::max(std::abs(a), std::abs(b));
  return scale == 0.0 ? 0.0 : std::abs(a - b) / scale;
}

struct Tally {
  std::size_t grasps = 0, force_closure = 0, prefilter_rejected = 0, fallbacks = 0;
  double worst_epsilon = 0.0, worst_ows = 0.0, smallest_epsilon = 1.0;
  std::vector<std::string> mismatches;
  void merge(const Tally& other) {
    grasps += other.grasps;
    force_closure += other.force_closure;
    prefilter_rejected += other.prefilter_rejected;
    fallbacks += other.fallbacks;
    worst_epsilon = std::max(worst_epsilon, other.worst_epsilon);
    worst_ows = std::max(worst_ows, other.worst_ows);
    smallest_epsilon = std::min(smallest_epsilon, other.smallest_epsilon);
    mismatches.insert(mismatches.end(), other.mismatches.begin(), other.mismatches.end());
  }
};

struct ObjectModels {
  std::string name;
  TriangleMesh mesh;
  std::shared_ptr<const ObjectWrenchSpace> ows;  ///< the convention under test
};

// Compares both backends on grasps `first, first + stride, ...` of `count` per object: grasp i
// on object o has 2 + (i mod max_extra) contacts drawn from Rng::stream(seed + o, i).
Tally compare(const std::vector<ObjectModels>& objects, const FrictionModel& friction, GwsNorm gws,
              std::size_t max_extra, std::size_t count, std::size_t first, std::size_t stride,
              std::uint64_t seed) {
  Tally tally;
  const Metrics metrics{.epsilon = true, .ows = true, .volume = false};
  for (std::size_t o = 0; o < objects.size(); ++o) {
    const ObjectModels& object = objects[o];
    const QualityEvaluator fast(
        TorqueReference::of(object.mesh),
        {.friction = friction, .backend = QualityBackend::Fast, .metrics = metrics, .gws = gws},
        object.ows);
    const QualityEvaluator reference(TorqueReference::of(object.mesh),
                                     {.friction = friction,
                                      .backend = QualityBackend::Qhull,
                                      .metrics = metrics,
                                      .gws = gws,
                                      .prefilter = false},
                                     object.ows);
    QualityWorkspace fast_workspace, reference_workspace;
    for (std::size_t i = first; i < count; i += stride) {
      Rng rng = Rng::stream(seed + o, i);
      const std::size_t n = 2 + i % max_extra;
      const std::vector<Contact> contacts = random_contacts(object.mesh, n, rng);
      const QualityResult a = fast.evaluate(contacts, fast_workspace);
      const QualityResult b = reference.evaluate(contacts, reference_workspace);
      ++tally.grasps;
      if (a.prefilter_rejected) ++tally.prefilter_rejected;
      std::ostringstream where;
      where << object.name << " grasp " << i << " (" << n << " contacts, " << friction.edges
            << " edges, " << to_string(gws) << " GWS, " << to_string(object.ows->forces())
            << " OWS): ";
      if (a.force_closure != b.force_closure) {
        where << "force closure " << a.force_closure << " vs reference " << b.force_closure
              << " (reference epsilon " << b.epsilon << ")";
        tally.mismatches.push_back(where.str());
        continue;
      }
      // The decision without the measures (the planner's force-closure and robustness stages)
      // must be the same: the fast backend on every grasp, the reference (a second Qhull hull)
      // on every 16th.
      if (fast.force_closure(contacts, fast_workspace) != b.force_closure ||
          (i % 16 == 0 &&
           reference.force_closure(contacts, reference_workspace) != b.force_closure)) {
        where << "force_closure() differs from the measured decision " << b.force_closure;
        tally.mismatches.push_back(where.str());
        continue;
      }
      if (!b.force_closure) {
        if (a.epsilon != 0.0 || a.ows != 0.0 || b.epsilon != 0.0 || b.ows != 0.0) {
          where << "not force closure but epsilon/ows nonzero";
          tally.mismatches.push_back(where.str());
        }
        continue;
      }
      ++tally.force_closure;
      const double de = relative_difference(a.epsilon, b.epsilon);
      const double dk = relative_difference(a.ows, b.ows);
      tally.worst_epsilon = std::max(tally.worst_epsilon, de);
      tally.worst_ows = std::max(tally.worst_ows, dk);
      tally.smallest_epsilon = std::min(tally.smallest_epsilon, b.epsilon);
      if (de > 1e-6 || dk > 1e-6 || !(a.epsilon > 0.0) || !(a.ows > 0.0)) {
        where << "epsilon " << a.epsilon << " vs " << b.epsilon << ", ows " << a.ows << " vs "
              << b.ows;
        tally.mismatches.push_back(where.str());
      }
    }
    tally.fallbacks += fast_workspace.statistics().fallbacks;
  }
  return tally;
}

// `total` grasps of 2 to 1 + max_extra contacts spread over the built-in objects, on two threads
// (each with its own workspaces, sharing the immutable evaluators' models).
void check_agreement(const FrictionModel& friction, GwsNorm gws, OwsForces forces,
                     std::size_t max_extra, std::size_t total, std::uint64_t seed) {
  // The OWS has fewer samples than the default so that the reference's scan of every hull facet
  // against every OWS vertex stays fast; neither algorithm depends on the sample count.
  std::vector<ObjectModels> objects;
  for (const std::string& name : builtin_object_names()) {
    TriangleMesh mesh = make_builtin_object(name);
    auto ows = std::make_shared<const ObjectWrenchSpace>(
        ObjectWrenchSpace::build(mesh, friction, {.samples = 60, .seed = seed, .forces = forces}));
    objects.push_back({name, std::move(mesh), std::move(ows)});
  }
  const std::size_t per_object = total / objects.size();
  constexpr std::size_t kThreads = 2;
  std::vector<Tally> tallies(kThreads);
  std::vector<std::thread> threads;
  for (std::size_t t = 0; t < kThreads; ++t)
    threads.emplace_back([&, t] {
      tallies[t] = compare(objects, friction, gws, max_extra, per_object, t, kThreads, seed);
    });
  for (auto& thread : threads) thread.join();
  Tally tally;
  for (const Tally& t : tallies) tally.merge(t);

  std::printf(
      "%s GWS, %s OWS, %zu edges: %zu grasps, %zu force closure, %zu rejected by the prefilter, "
      "%zu fast-backend "
      "fallbacks; worst relative difference: epsilon %.3g, ows %.3g; smallest epsilon %.3g\n",
      to_string(gws).c_str(), to_string(forces).c_str(), static_cast<std::size_t>(friction.edges),
      tally.grasps, tally.force_closure, tally.prefilter_rejected, tally.fallbacks,
      tally.worst_epsilon, tally.worst_ows, tally.smallest_epsilon);
  EXPECT_EQ(tally.grasps, per_object * objects.size());
  for (std::size_t i = 0; i < std::min<std::size_t>(tally.mismatches.size(), 20); ++i)
    ADD_FAILURE() << tally.mismatches[i];
  EXPECT_TRUE(tally.mismatches.empty()) << tally.mismatches.size() << " mismatches";
  EXPECT_GT(tally.force_closure, tally.grasps / 20) << "too few force-closure grasps to compare";
  EXPECT_EQ(tally.fallbacks, 0u);
}

// 100,000 grasps of 2-5 contacts with 4-edge pyramids (a Qhull hull of at most 20 wrenches costs
// about 1 ms here, so the reference stays affordable)...
TEST(BackendAgreement, FastMatchesQhullOn100kRandomGraspsWith4Edges) {
  check_agreement({.mu = 0.5, .edges = 4}, GwsNorm::L1, OwsForces::Cone, 4,
                  test::scaled_count(100000, 50), 1234);
}

// ...and 10,000 with the default 8-edge pyramids (about 4 ms per reference hull).
TEST(BackendAgreement, FastMatchesQhullOn10kRandomGraspsWith8Edges) {
  check_agreement({.mu = 0.5, .edges = 8}, GwsNorm::L1, OwsForces::Cone, 4,
                  test::scaled_count(10000, 50), 4321);
}

// The other conventions. The normal-force OWS changes only the OWS the facets are scanned
// against, so it costs what the cone OWS costs.
TEST(BackendAgreement, FastMatchesQhullOn100kRandomGraspsWithNormalForceOws) {
  check_agreement({.mu = 0.5, .edges = 4}, GwsNorm::L1, OwsForces::Normal, 4,
                  test::scaled_count(100000, 50), 5678);
}

// The reference's L-infinity GWS is enumerated facet by facet from the contacts' pyramid faces
// (minkowski_sum_facets: about 2, 5 and 53 ms CPU for a force-closure 4-contact grasp with 3, 4
// and 8 edges, where Qhull's hull of all (m+1)^k sums took 0.1, 0.4 and 8 s; bench_wrench's
// linf_reference rows). CI compares, per OWS,
// 1,000 grasps of 2-4 contacts with 3 edges, 2,000 with 4 and 200 with 8;
// GRASPMAP_LINF_AGREEMENT_GRASPS=N makes that N, N and N / 10 (docs/BENCHMARKS.md records a run
// with N = 100,000, next to the L1 tests' 100,000 and 10,000).
std::size_t linf_grasps(std::size_t default_count, std::size_t divisor) {
  const char* value = std::getenv("GRASPMAP_LINF_AGREEMENT_GRASPS");
  return value != nullptr ? std::stoul(value) / divisor : default_count;
}

TEST(BackendAgreement, FastMatchesQhullOnRandomGraspsWithLinfGws) {
  for (const OwsForces forces : {OwsForces::Cone, OwsForces::Normal}) {
    const std::uint64_t seed = forces == OwsForces::Cone ? 8765 : 9876;
    // Under the sanitizers a tenth: a fiftieth left too few force-closure grasps to compare.
    check_agreement({.mu = 0.5, .edges = 3}, GwsNorm::Linf, forces, 3,
                    test::scaled_count(linf_grasps(1000, 1), 10), seed);
    check_agreement({.mu = 0.7, .edges = 4}, GwsNorm::Linf, forces, 3,
                    test::scaled_count(linf_grasps(2000, 1), 10), seed + 1);
    check_agreement({.mu = 0.5, .edges = 8}, GwsNorm::Linf, forces, 3,
                    test::scaled_count(linf_grasps(200, 10), 4), seed + 2);
  }
}

}  // namespace
}  // namespace graspmap
