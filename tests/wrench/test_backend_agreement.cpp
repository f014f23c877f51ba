// The fast backend against the Qhull reference on random grasps of every built-in object.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>

#include "graspmap/core/random.hpp"
#include "graspmap/mesh/builtin_objects.hpp"
#include "graspmap/wrench/contact_sampling.hpp"
#include "graspmap/wrench/prefilter.hpp"
#include "graspmap/wrench/quality.hpp"
#include "test_support.hpp"

namespace graspmap {
namespace {

double relative_difference(double a, double b) {
  const double scale = std::max(std::abs(a), std::abs(b));
  return scale == 0.0 ? 0.0 : std::abs(a - b) / scale;
}

struct Tally {
  std::size_t grasps = 0, force_closure = 0, prefilter_rejected = 0;
  double worst_epsilon = 0.0, worst_ows = 0.0, smallest_epsilon = 1.0;
};

// 100,000 grasps of 2 to 5 contacts (a fifth on each object). The OWS has fewer samples than the
// default so that the reference's scan of every hull facet against every OWS vertex stays fast;
// the algorithms do not depend on the sample count.
TEST(BackendAgreement, FastMatchesQhullOnRandomGrasps) {
  const std::size_t total = test::scaled_count(100000, 50);
  const auto& names = builtin_object_names();
  const FrictionModel friction{.mu = 0.5, .edges = 8};
  Tally tally;
  std::size_t fallbacks = 0;
  for (std::size_t object = 0; object < names.size(); ++object) {
    const TriangleMesh mesh = make_builtin_object(names[object]);
    auto ows = std::make_shared<const ObjectWrenchSpace>(
        ObjectWrenchSpace::build(mesh, friction, {.samples = 60, .seed = 7}));
    const Metrics metrics{.epsilon = true, .ows = true, .volume = false};
    const QualityEvaluator fast(TorqueReference::of(mesh),
                                {.friction = friction,
                                 .backend = QualityBackend::Fast,
                                 .metrics = metrics,
                                 .prefilter = true},
                                ows);
    const QualityEvaluator reference(TorqueReference::of(mesh),
                                     {.friction = friction,
                                      .backend = QualityBackend::Qhull,
                                      .metrics = metrics,
                                      .prefilter = false},
                                     ows);
    QualityWorkspace fast_workspace, reference_workspace;
    const std::size_t count = total / names.size();
    for (std::size_t i = 0; i < count; ++i) {
      Rng rng = Rng::stream(1234 + object, i);
      const std::size_t n = 2 + rng.below(4);
      const std::vector<Contact> contacts = random_contacts(mesh, n, rng);
      const QualityResult a = fast.evaluate(contacts, fast_workspace);
      const QualityResult b = reference.evaluate(contacts, reference_workspace);
      ++tally.grasps;
      ASSERT_EQ(a.force_closure, b.force_closure) << names[object] << " grasp " << i << " (" << n
                                                  << " contacts): reference epsilon " << b.epsilon;
      if (a.prefilter_rejected) ++tally.prefilter_rejected;
      if (!b.force_closure) {
        EXPECT_EQ(a.epsilon, 0.0);
        EXPECT_EQ(a.ows, 0.0);
        continue;
      }
      ++tally.force_closure;
      const double de = relative_difference(a.epsilon, b.epsilon);
      const double dk = relative_difference(a.ows, b.ows);
      tally.worst_epsilon = std::max(tally.worst_epsilon, de);
      tally.worst_ows = std::max(tally.worst_ows, dk);
      tally.smallest_epsilon = std::min(tally.smallest_epsilon, b.epsilon);
      EXPECT_LE(de, 1e-6) << names[object] << " grasp " << i << ": epsilon " << a.epsilon << " vs "
                          << b.epsilon;
      EXPECT_LE(dk, 1e-6) << names[object] << " grasp " << i << ": ows " << a.ows << " vs "
                          << b.ows;
    }
    fallbacks += fast_workspace.fast_backend_fallbacks();
  }
  std::printf(
      "%zu grasps, %zu force closure, %zu rejected by the prefilter, %zu fast-backend fallbacks;"
      " worst relative difference: epsilon %.3g, ows %.3g; smallest epsilon %.3g\n",
      tally.grasps, tally.force_closure, tally.prefilter_rejected, fallbacks, tally.worst_epsilon,
      tally.worst_ows, tally.smallest_epsilon);
  EXPECT_GT(tally.force_closure, tally.grasps / 50) << "too few force-closure grasps to compare";
  EXPECT_EQ(fallbacks, 0u);
}

}  // namespace
}  // namespace graspmap
