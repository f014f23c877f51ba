// Quality measures against values derived from theory; each derivation is in the comment above
// its test. Every case runs on both backends.
#include <gtest/gtest.h>

#include <Eigen/LU>
#include <cmath>
#include <memory>
#include <numbers>
#include <vector>

#include "graspmap/core/random.hpp"
#include "graspmap/mesh/builtin_objects.hpp"
#include "graspmap/wrench/contact_sampling.hpp"
#include "graspmap/wrench/quality.hpp"
#include "test_support.hpp"
#include "wrench_test_helpers.hpp"

namespace graspmap {
namespace {

using test::evaluate;
using test::kBackends;
using test::sphere_contacts;

const std::vector<Eigen::Vector3d> kOctahedron = {{1, 0, 0},  {-1, 0, 0}, {0, 1, 0},
                                                  {0, -1, 0}, {0, 0, 1},  {0, 0, -1}};
const std::vector<Eigen::Vector3d> kTetrahedron = {
    {1, 1, 1}, {1, -1, -1}, {-1, 1, -1}, {-1, -1, 1}};
const Metrics kAll{.epsilon = true, .ows = false, .volume = true};

// A third, independent code path: the minimum over every hyperplane through 6 affinely
// independent wrenches that supports the whole set (these are exactly the facet planes).
double brute_force_epsilon(const std::vector<Wrench>& w) {
  const int n = static_cast<int>(w.size());
  double best = std::numeric_limits<double>::infinity();
  std::vector<int> pick(6);
  for (int i = 0; i < 6; ++i) pick[i] = i;
  for (;;) {
    Eigen::Matrix<double, 5, 6> m;
    for (int r = 0; r < 5; ++r) m.row(r) = (w[pick[r + 1]] - w[pick[0]]).transpose();
    Eigen::FullPivLU<Eigen::Matrix<double, 5, 6>> lu(m);
    lu.setThreshold(1e-10);
    if (lu.rank() == 5) {
      const Wrench normal = lu.kernel().col(0).normalized();
      const double d = normal.dot(w[pick[0]]);
      double high = -1e300, low = 1e300;
      for (const Wrench& p : w) {
        high = std::max(high, normal.dot(p) - d);
        low = std::min(low, normal.dot(p) - d);
      }
      if (high <= 1e-12) best = std::min(best, d);
      if (low >= -1e-12) best = std::min(best, -d);
    }
    int k = 5;
    while (k >= 0 && pick[k] == n - 6 + k) --k;
    if (k < 0) break;
    ++pick[k];
    for (int j = k + 1; j < 6; ++j) pick[j] = pick[j - 1] + 1;
  }
  return best;
}

// Six contacts at the octahedron's vertices on a sphere (c = 0, rho = r), 4-edge pyramids.
// The tangent convention gives axis-aligned edges here: for n = -e_x, a = e_y, t1 = e_z, t2 = e_y;
// for n = -+e_y or -+e_z, a = e_x and t1, t2 are again +-axes. So contact u = +-e_i has the
// wrenches w = [-u + mu s ; (r u) x (-u + mu s) / r] = [-u + mu s ; mu u x s] for the four axis
// directions s orthogonal to u. For v = [a ; b], v . w = -a.u + mu s.a + mu b.(u x s).
// Upper bound: the pure torque v = [0 ; (1,1,1)/sqrt 3] gives v . w = mu b.(u x s) and u x s is
// an axis vector, so h_G(v) = mu max_k |b_k| = mu / sqrt 3; epsilon <= mu / sqrt 3.
// That direction is a facet normal (the brute-force enumeration of all C(24,6) hyperplanes,
// below, finds no closer facet), so epsilon = mu / sqrt 3 = 0.288675... for mu = 0.5.
TEST(Theory, OctahedronGraspOnSphereHasEpsilonMuOverSqrt3) {
  const double mu = 0.5;
  const auto contacts = sphere_contacts(kOctahedron, 0.04);
  const TorqueReference reference{Eigen::Vector3d::Zero(), 0.04};
  const FrictionModel friction{.mu = mu, .edges = 4};
  std::vector<Wrench> wrenches;
  primitive_wrenches(contacts, friction, reference, wrenches);
  EXPECT_NEAR(brute_force_epsilon(wrenches), mu / std::sqrt(3.0), 1e-12);
  for (const QualityBackend backend : kBackends) {
    const QualityResult r = evaluate(contacts, reference, friction, backend, kAll);
    EXPECT_TRUE(r.force_closure) << to_string(backend);
    EXPECT_NEAR(r.epsilon, mu / std::sqrt(3.0), 1e-12) << to_string(backend);
  }
}

// Four contacts at tetrahedron vertices: force closure (each inward normal is within the cone
// angle of -mean of the others; and the brute-force facet enumeration gives a positive
// distance). The exact epsilon of all three code paths must agree.
TEST(Theory, TetrahedronGraspOnSphereMatchesBruteForce) {
  const auto contacts = sphere_contacts(kTetrahedron, 0.04);
  const TorqueReference reference{Eigen::Vector3d::Zero(), 0.04};
  for (const int edges : {3, 4, 6}) {
    const FrictionModel friction{.mu = 0.5, .edges = edges};
    std::vector<Wrench> wrenches;
    primitive_wrenches(contacts, friction, reference, wrenches);
    const double expected = brute_force_epsilon(wrenches);
    EXPECT_GT(expected, 0.1);
    for (const QualityBackend backend : kBackends) {
      const QualityResult r = evaluate(contacts, reference, friction, backend, kAll);
      EXPECT_TRUE(r.force_closure);
      EXPECT_NEAR(r.epsilon, expected, 1e-12) << edges << " edges, " << to_string(backend);
    }
  }
}

// Two contacts are never 6-D force closure. With e = (p2 - p1)/|p2 - p1| and
// u = [-e x (p1 - c) / rho ; e]: u . w = g_i . f with g_i = u_f + (e x (p_i - c)) / rho, so
// g_1 = 0 and g_2 = e x (p2 - p1) / rho = 0: every wrench is orthogonal to u, the set is flat
// (rank 5), epsilon = 0. Checked for antipodal pairs and random pairs, any friction.
TEST(Theory, TwoContactsAreNeverForceClosure) {
  const TriangleMesh mug = make_builtin_object("mug");
  const TorqueReference reference = TorqueReference::of(mug);
  for (int trial = 0; trial < 50; ++trial) {
    Rng rng = Rng::stream(77, trial);
    std::vector<Contact> contacts = random_contacts(mug, 2, rng);
    if (trial % 2 == 0) contacts = sphere_contacts({{0, 0, 1}, {0, 0, -1}}, 0.04);
    const TorqueReference ref =
        trial % 2 == 0 ? TorqueReference{Eigen::Vector3d::Zero(), 0.04} : reference;
    const FrictionModel friction{.mu = 0.2 + trial * 0.2, .edges = 8};
    std::vector<Wrench> wrenches;
    primitive_wrenches(contacts, friction, ref, wrenches);
    const Eigen::Vector3d e = (contacts[1].point - contacts[0].point).normalized();
    Wrench u;
    u << -e.cross(contacts[0].point - ref.center) / ref.rho, e;
    for (const Wrench& w : wrenches) EXPECT_NEAR(u.dot(w), 0.0, 1e-12);
    for (const QualityBackend backend : kBackends) {
      const QualityResult r = evaluate(contacts, ref, friction, backend, kAll);
      EXPECT_FALSE(r.force_closure);
      EXPECT_EQ(r.epsilon, 0.0);
      EXPECT_EQ(r.volume, 0.0);
    }
  }
}

// Frictionless contacts (mu = 0): every edge of a pyramid is the normal itself, so n contacts
// give n distinct wrenches; the origin can be interior to the hull of n points in 6-D only if
// n >= 7. So no grasp of up to 6 frictionless contacts is force closure.
TEST(Theory, FrictionlessGraspsNeedSevenContacts) {
  for (const std::string object : {"mug", "primitive", "banana"}) {
    const TriangleMesh mesh = make_builtin_object(object);
    for (int trial = 0; trial < 100; ++trial) {
      Rng rng = Rng::stream(5, trial);
      const auto contacts = random_contacts(mesh, 2 + trial % 5, rng);
      for (const QualityBackend backend : kBackends) {
        const QualityResult r =
            evaluate(contacts, TorqueReference::of(mesh), {.mu = 0.0, .edges = 8}, backend, kAll);
        EXPECT_FALSE(r.force_closure) << object << " " << trial;
        EXPECT_EQ(r.epsilon, 0.0);
      }
    }
  }
  // The octahedron grasp, force closure with friction, loses it without.
  const auto contacts = sphere_contacts(kOctahedron, 0.04);
  const TorqueReference reference{Eigen::Vector3d::Zero(), 0.04};
  for (const QualityBackend backend : kBackends)
    EXPECT_FALSE(evaluate(contacts, reference, {.mu = 0.0, .edges = 4}, backend).force_closure);
}

// Rotating grasp and object together by R maps every wrench by diag(R, R), an isometry, provided
// the pyramids rotate too. The tangent convention is covariant for rotations about e_x: a = e_x
// is fixed by R, so t1' = normalize(e_x x R n) = R t1 and t2' = R t2, for every normal with
// |n.x| < 0.9 (|n.x| is itself invariant). So epsilon and the volume are unchanged.
TEST(Theory, EpsilonIsInvariantUnderRotatingGraspAndObject) {
  const TriangleMesh mug = make_builtin_object("mug");
  int compared = 0;
  for (int trial = 0; trial < 200 && compared < 40; ++trial) {
    Rng rng = Rng::stream(11, trial);
    std::vector<Contact> contacts = random_contacts(mug, 4, rng);
    bool covariant = true;
    for (const Contact& c : contacts) covariant = covariant && std::abs(c.normal.x()) < 0.9;
    if (!covariant) continue;
    const Eigen::Isometry3d pose(
        Eigen::AngleAxisd(rng.uniform(0.0, 6.28), Eigen::Vector3d::UnitX()) *
        Eigen::Translation3d(0.0, 0.01, -0.02));
    const TriangleMesh moved = mug.transformed(pose);
    std::vector<Contact> moved_contacts = contacts;
    for (Contact& c : moved_contacts) {
      c.point = pose * c.point;
      c.normal = pose.linear() * c.normal;
    }
    for (const QualityBackend backend : kBackends) {
      const FrictionModel friction{.mu = 0.5, .edges = 8};
      const QualityResult a = evaluate(contacts, TorqueReference::of(mug), friction, backend, kAll);
      const QualityResult b =
          evaluate(moved_contacts, TorqueReference::of(moved), friction, backend, kAll);
      EXPECT_EQ(a.force_closure, b.force_closure);
      EXPECT_NEAR(a.epsilon, b.epsilon, 1e-9 * (1.0 + a.epsilon));
      EXPECT_NEAR(a.volume, b.volume, 1e-9 * (1.0 + a.volume));
      compared += a.force_closure;
    }
  }
  EXPECT_GE(compared, 10);
}

// Monotonicity in mu: the pyramid's cross-section at unit normal force is the regular m-gon of
// radius mu about n; for mu1 < mu2 the smaller polygon lies inside the larger, so every edge at
// mu1 is a convex combination of edges at mu2. The wrench map f -> [f ; r x f / rho] is linear,
// so G(mu1) is inside G(mu2): epsilon and the OWS measure cannot decrease with mu.
// Monotonicity in contacts: adding a contact adds wrenches, so G only grows.
TEST(Theory, MeasuresGrowWithFrictionAndWithContacts) {
  const TriangleMesh sphere = make_builtin_object("sphere");
  const FrictionModel base{.mu = 0.5, .edges = 8};
  auto ows = std::make_shared<const ObjectWrenchSpace>(
      ObjectWrenchSpace::build(sphere, base, {.samples = 100}));
  const Metrics metrics{.epsilon = true, .ows = true, .volume = false};
  for (int trial = 0; trial < 60; ++trial) {
    Rng rng = Rng::stream(3, trial);
    const auto contacts = random_contacts(sphere, 5, rng);
    for (const QualityBackend backend : kBackends) {
      double previous = 0.0, previous_k = 0.0;
      for (const double mu : {0.1, 0.3, 0.5, 0.8}) {
        const QualityResult r = evaluate(contacts, TorqueReference::of(sphere),
                                         {.mu = mu, .edges = 8}, backend, metrics, ows);
        EXPECT_GE(r.epsilon, previous - 1e-12) << trial << " mu " << mu;
        EXPECT_GE(r.ows, previous_k - 1e-12) << trial << " mu " << mu;
        previous = r.epsilon;
        previous_k = r.ows;
      }
      previous = 0.0;
      previous_k = 0.0;
      for (std::size_t n = 2; n <= contacts.size(); ++n) {
        const std::vector<Contact> subset(contacts.begin(), contacts.begin() + n);
        const QualityResult r =
            evaluate(subset, TorqueReference::of(sphere), base, backend, metrics, ows);
        EXPECT_GE(r.epsilon, previous - 1e-12) << trial << " contacts " << n;
        EXPECT_GE(r.ows, previous_k - 1e-12) << trial << " contacts " << n;
        previous = r.epsilon;
        previous_k = r.ows;
      }
    }
  }
}

// The OWS measure k = max{s : s OWS in GWS} is invariant under any invertible linear map A of
// wrench space (s A O in A G iff s O in G); changing the torque scale rho -> rho / lambda is
// A = diag(1,1,1, lambda,lambda,lambda). Epsilon is not invariant (it is a Euclidean distance),
// and the volume scales by det A = lambda^3.
TEST(Theory, OwsMeasureIsInvariantUnderTorqueScaling) {
  const TriangleMesh mug = make_builtin_object("mug");
  const FrictionModel friction{.mu = 0.5, .edges = 8};
  const Metrics metrics{.epsilon = true, .ows = true, .volume = true};
  const double lambda = 3.0;
  const TorqueReference original = TorqueReference::of(mug);
  const TorqueReference scaled{original.center, original.rho / lambda};
  // The same OWS samples, with torques under each scale.
  Rng samples_rng = Rng::stream(1, 0);
  const auto samples = random_contacts(mug, 150, samples_rng);
  std::vector<Wrench> w_original, w_scaled;
  primitive_wrenches(samples, friction, original, w_original);
  primitive_wrenches(samples, friction, scaled, w_scaled);
  auto ows_original = std::make_shared<const ObjectWrenchSpace>(w_original);
  auto ows_scaled = std::make_shared<const ObjectWrenchSpace>(w_scaled);
  int compared = 0, epsilon_changed = 0;
  for (int trial = 0; trial < 100; ++trial) {
    Rng rng = Rng::stream(21, trial);
    const auto contacts = random_contacts(mug, 4, rng);
    for (const QualityBackend backend : kBackends) {
      const QualityResult a =
          evaluate(contacts, original, friction, backend, metrics, ows_original);
      const QualityResult b = evaluate(contacts, scaled, friction, backend, metrics, ows_scaled);
      ASSERT_EQ(a.force_closure, b.force_closure);
      EXPECT_NEAR(b.volume, a.volume * lambda * lambda * lambda, 1e-9 * b.volume);
      if (!a.force_closure) continue;
      ++compared;
      EXPECT_NEAR(a.ows, b.ows, 1e-9 * a.ows) << trial;
      epsilon_changed += std::abs(a.epsilon - b.epsilon) > 1e-3 * a.epsilon;
    }
  }
  EXPECT_GE(compared, 20);
  EXPECT_GE(epsilon_changed, compared / 2);
}

// Near the boundary of force closure: the octahedron grasp with 4 edges has epsilon = mu / sqrt 3
// exactly (above), so it is force closure iff mu / sqrt 3 > kInteriorTolerance, i.e.
// mu > 1.7320508e-9. Tiny epsilons (down to 1e-13) must get that decision from both backends.
TEST(Theory, NearDegenerateGraspsGetTheDocumentedDecision) {
  const auto contacts = sphere_contacts(kOctahedron, 0.04);
  const TorqueReference reference{Eigen::Vector3d::Zero(), 0.04};
  for (const double mu : {1e-13, 1e-12, 1e-10, 1.6e-9, 1.9e-9, 1e-8, 1e-6}) {
    const bool expected = mu / std::sqrt(3.0) > kInteriorTolerance;
    for (const QualityBackend backend : kBackends) {
      const QualityResult r = evaluate(contacts, reference, {.mu = mu, .edges = 4}, backend);
      EXPECT_EQ(r.force_closure, expected) << "mu " << mu << " " << to_string(backend);
      if (expected) {
        EXPECT_NEAR(r.epsilon, mu / std::sqrt(3.0), 1e-6 * mu);
      }
    }
  }
  // A third contact a distance delta from one of an antipodal pair makes the wrench set barely
  // 6-D (the pair alone is flat, see TwoContactsAreNeverForceClosure): only friction at the
  // third contact, with lever arm delta, resists a torque about the pair's axis: with u the
  // pair's null direction, u . w = g_3 . f, |g_3| = |e x (p_3 - p_1)| / rho = delta / rho and
  // |f| = sqrt(1 + mu^2), so epsilon <= h_G(u / |u|) <= sqrt(1 + mu^2) delta / rho. Such thin sets
  // must not crash either backend, and both must decide alike.
  for (const double delta : {1e-13, 1e-10, 1e-8, 1e-6, 1e-4}) {
    const std::vector<Contact> thin = {
        {Eigen::Vector3d(0, 0, 0.04), Eigen::Vector3d::UnitZ(), 0},
        {Eigen::Vector3d(0, 0, -0.04), -Eigen::Vector3d::UnitZ(), 0},
        {Eigen::Vector3d(delta, 0, 0.04), Eigen::Vector3d::UnitZ(), 0}};
    const FrictionModel friction{.mu = 0.5, .edges = 8};
    const QualityResult a = evaluate(thin, reference, friction, QualityBackend::Fast, kAll);
    const QualityResult b = evaluate(thin, reference, friction, QualityBackend::Qhull, kAll);
    EXPECT_EQ(a.force_closure, b.force_closure) << delta;
    EXPECT_NEAR(a.epsilon, b.epsilon, 1e-6 * b.epsilon) << delta;
    EXPECT_LE(b.epsilon, std::sqrt(1.25) * delta / reference.rho * (1 + 1e-9)) << delta;
    if (delta < kInteriorTolerance) {
      EXPECT_FALSE(b.force_closure) << delta;
    }
    if (delta >= 1e-6) {
      EXPECT_TRUE(b.force_closure) << delta;
    }
  }
}

// Degenerate input: no contact, one contact, repeated contacts.
TEST(Theory, DegenerateWrenchSetsAreNotForceClosure) {
  const TorqueReference reference{Eigen::Vector3d::Zero(), 0.04};
  const auto one = sphere_contacts({{0, 0, 1}}, 0.04);
  const auto repeated = sphere_contacts({{0, 0, 1}, {0, 0, 1}, {0, 0, 1}, {0, 0, 1}}, 0.04);
  for (const QualityBackend backend : kBackends)
    for (const auto* contacts : {&one, &repeated}) {
      const QualityResult r = evaluate(*contacts, reference, {}, backend, kAll);
      EXPECT_FALSE(r.force_closure);
      EXPECT_EQ(r.epsilon, 0.0);
      EXPECT_EQ(r.volume, 0.0);
    }
  const QualityEvaluator evaluator(reference, {});
  QualityWorkspace workspace;
  EXPECT_FALSE(evaluator.evaluate({}, workspace).force_closure);
}

// support() prunes by clusters; it must equal the brute-force maximum in every direction.
TEST(Theory, OwsSupportMatchesBruteForce) {
  const TriangleMesh martini = make_builtin_object("martini");
  const ObjectWrenchSpace ows = ObjectWrenchSpace::build(martini, {.mu = 0.5, .edges = 8});
  EXPECT_EQ(ows.wrenches().size(), 500u * 8u);
  Rng rng(9);
  for (int i = 0; i < 2000; ++i) {
    Wrench u;
    for (int k = 0; k < 6; ++k) u[k] = rng.normal();
    EXPECT_DOUBLE_EQ(ows.support(u), ows.support_brute_force(u));
    EXPECT_LE(ows.support(u), ows.support_bound(u) * (1 + 1e-12));
    EXPECT_GT(ows.support(u), 0.0);  // the origin is inside the OWS
  }
}

}  // namespace
}  // namespace graspmap
