// The quality measure's conventions (issue 16): the L1 and L-infinity grasp wrench spaces and the
// friction-cone and normal-force object wrench spaces, against values derived from theory (each
// derivation in the comment above its test), on both backends.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "graspmap/core/error.hpp"
#include "graspmap/core/random.hpp"
#include "graspmap/mesh/builtin_objects.hpp"
#include "graspmap/wrench/contact_sampling.hpp"
#include "graspmap/wrench/quality.hpp"
#include "test_support.hpp"
#include "wrench_test_helpers.hpp"

namespace graspmap {
namespace {

using test::kBackends;
using test::sphere_contacts;

constexpr GwsNorm kNorms[] = {GwsNorm::L1, GwsNorm::Linf};
const Metrics kMeasures{.epsilon = true, .ows = true, .volume = false};

const std::vector<Eigen::Vector3d> kOctahedron = {{1, 0, 0},  {-1, 0, 0}, {0, 1, 0},
                                                  {0, -1, 0}, {0, 0, 1},  {0, 0, -1}};
const std::vector<Eigen::Vector3d> kTetrahedron = {
    {1, 1, 1}, {1, -1, -1}, {-1, 1, -1}, {-1, -1, 1}};

QualityResult evaluate(const std::vector<Contact>& contacts, const TorqueReference& reference,
                       const FrictionModel& friction, QualityBackend backend, GwsNorm gws,
                       std::shared_ptr<const ObjectWrenchSpace> ows, Metrics metrics = kMeasures) {
  const QualityEvaluator evaluator(
      reference, {.friction = friction, .backend = backend, .metrics = metrics, .gws = gws},
      std::move(ows));
  QualityWorkspace workspace;
  return evaluator.evaluate(contacts, workspace);
}

std::shared_ptr<const ObjectWrenchSpace> normal_ows(const std::vector<Contact>& samples,
                                                    const TorqueReference& reference) {
  std::vector<Wrench> wrenches;
  normal_wrenches(samples, reference, wrenches);
  return std::make_shared<const ObjectWrenchSpace>(std::move(wrenches), OwsForces::Normal);
}

std::shared_ptr<const ObjectWrenchSpace> cone_ows(const std::vector<Contact>& samples,
                                                  const FrictionModel& friction,
                                                  const TorqueReference& reference) {
  std::vector<Wrench> wrenches;
  primitive_wrenches(samples, friction, reference, wrenches);
  return std::make_shared<const ObjectWrenchSpace>(std::move(wrenches), OwsForces::Cone);
}

TEST(Conventions, NamesParseAndPrint) {
  EXPECT_EQ(parse_gws("l1"), GwsNorm::L1);
  EXPECT_EQ(parse_gws("linf"), GwsNorm::Linf);
  EXPECT_EQ(to_string(GwsNorm::Linf), "linf");
  EXPECT_EQ(parse_ows_forces("cone"), OwsForces::Cone);
  EXPECT_EQ(parse_ows_forces("normal"), OwsForces::Normal);
  EXPECT_EQ(to_string(OwsForces::Normal), "normal");
  EXPECT_THROW(parse_gws("L2"), InputError);
  EXPECT_THROW(parse_gws(""), InputError);
  EXPECT_THROW(parse_ows_forces("ball"), InputError);
}

// Six contacts at the octahedron's vertices on a sphere (c = 0, rho = r), 4-edge pyramids: contact
// u = +-e_i has the edges f = -u + mu s, s in {+-e_j : j != i} (axis-aligned, see test_theory),
// and the torques u x f = mu u x s. The OWS: the unit inward normal forces at the same six points,
// [-u ; 0] (a normal has no torque about a sphere's centre), so k = max{s : s [+-e_i ; 0] in G}
// is the smallest, over the six axis directions, of the largest pure force along it that G holds
// with zero torque; by the configuration's symmetry all six are alike; take e_y.
// L1: h_1([e_y ; 0]) = max over wrenches of e_y . f = 1 (contact -e_y; the others give mu < 1 or
//   -1), and the mean of contact -e_y's four wrenches is [e_y ; 0] (torques -mu e_y x s cancel),
//   so [e_y ; 0] is in G_1 and k_1 = 1 for mu <= 1.
// Linf: h_inf([e_y ; 0]) = sum over contacts of max(0, max_s e_y . f) = 1 (contact -e_y) + 0
//   (contact +e_y) + 4 mu (each side contact has the edge s = e_y) = 1 + 4 mu, and that is
//   attained with zero torque: contact -e_y's mean [e_y ; 0] plus, at +-e_x and +-e_z, the edge
//   s = e_y, whose torques +-mu e_z and -+mu e_x cancel in pairs. So k_inf = 1 + 4 mu.
// With the friction-cone OWS at the same six points the OWS is G_1 itself: k_1 = 1.
TEST(Conventions, OctahedronGraspWithNormalForceOwsHasDerivedMeasures) {
  const double r = 0.04;
  const auto contacts = sphere_contacts(kOctahedron, r);
  const TorqueReference reference{Eigen::Vector3d::Zero(), r};
  for (const double mu : {0.2, 0.5, 0.9}) {
    const FrictionModel friction{.mu = mu, .edges = 4};
    const auto normal = normal_ows(contacts, reference);
    const auto cone = cone_ows(contacts, friction, reference);
    for (const QualityBackend backend : kBackends) {
      const std::string where = "mu " + std::to_string(mu) + ", " + to_string(backend);
      const QualityResult l1 =
          evaluate(contacts, reference, friction, backend, GwsNorm::L1, normal);
      ASSERT_TRUE(l1.force_closure) << where;
      EXPECT_NEAR(l1.ows, 1.0, 1e-9) << where;
      // A highly degenerate G_inf (axis-aligned faces of six contacts, many facets found from
      // several choices of faces): the reference's facet enumeration must still find them all.
      const QualityResult linf =
          evaluate(contacts, reference, friction, backend, GwsNorm::Linf, normal);
      ASSERT_TRUE(linf.force_closure) << where;
      EXPECT_NEAR(linf.ows, 1.0 + 4.0 * mu, 1e-9) << where;
      EXPECT_NEAR(l1.epsilon, mu / std::sqrt(3.0), 1e-9) << where;  // test_theory's derivation
      EXPECT_NEAR(evaluate(contacts, reference, friction, backend, GwsNorm::L1, cone).ows, 1.0,
                  1e-9)
          << where;
    }
  }
}

// The reference enumerates choices of pyramid faces with dimensions summing to 5, one polynomial
// coefficient: for k contacts with m edges, each contact offers 1 + 2m x + (m + 1) x^2 + x^3
// (no face; m lateral and m base edges; m lateral triangles and the base; the pyramid), so 10
// contacts with 8 edges have [x^5] (1 + 16x + 9x^2 + x^3)^10 = 295,766,442 > 1e8 and the reference
// refuses, where 6 contacts with 4 edges (366,198, the octahedron test) do not. The fast backend
// takes any count.
TEST(Conventions, ReferenceRefusesTooManyLinfFaceChoices) {
  const double r = 0.04;
  std::vector<Eigen::Vector3d> directions = kOctahedron;
  directions.insert(directions.end(), kTetrahedron.begin(), kTetrahedron.end());
  const auto contacts = sphere_contacts(directions, r);
  const TorqueReference reference{Eigen::Vector3d::Zero(), r};
  const FrictionModel friction{.mu = 0.5, .edges = 8};
  const auto ows = normal_ows(contacts, reference);
  const QualityResult fast =
      evaluate(contacts, reference, friction, QualityBackend::Fast, GwsNorm::Linf, ows);
  ASSERT_TRUE(fast.force_closure);
  EXPECT_GT(fast.epsilon, 0.0);
  try {
    evaluate(contacts, reference, friction, QualityBackend::Qhull, GwsNorm::Linf, ows);
    ADD_FAILURE() << "the reference did not refuse";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("295766442 choices"), std::string::npos) << e.what();
  }
}

// Minkowski sums of convex sets satisfy P + P = 2P, so listing every contact twice doubles G_inf
// (epsilon and the OWS measure double) and leaves G_1 (the same union of wrenches) unchanged.
// The reference's choices of faces grow fast with the contacts listed (4 contacts listed twice
// with 8 edges: 69 million), so it takes 3 contacts (6 listed) with 4 edges (366,198).
TEST(Conventions, DuplicatingEveryContactDoublesTheLinfMeasures) {
  const TriangleMesh mug = make_builtin_object("mug");
  const TorqueReference reference = TorqueReference::of(mug);
  const auto ows = std::make_shared<const ObjectWrenchSpace>(ObjectWrenchSpace::build(
      mug, {.mu = 0.5, .edges = 8}, {.samples = 100, .forces = OwsForces::Normal}));
  int compared = 0;
  for (int trial = 0; trial < 60; ++trial) {
    Rng rng = Rng::stream(16, trial);
    const bool reference_too = trial % 3 == 0;
    const std::size_t n = reference_too ? 3 : 4;
    const FrictionModel friction{.mu = 0.6, .edges = reference_too ? 4 : 8};
    const std::vector<Contact> once = random_contacts(mug, n, rng);
    std::vector<Contact> twice = once;
    twice.insert(twice.end(), once.begin(), once.end());
    for (const QualityBackend backend : kBackends) {
      if (backend == QualityBackend::Qhull && !reference_too) continue;
      const QualityResult a = evaluate(once, reference, friction, backend, GwsNorm::Linf, ows);
      const QualityResult b = evaluate(twice, reference, friction, backend, GwsNorm::Linf, ows);
      const QualityResult c = evaluate(once, reference, friction, backend, GwsNorm::L1, ows);
      const QualityResult d = evaluate(twice, reference, friction, backend, GwsNorm::L1, ows);
      ASSERT_EQ(a.force_closure, b.force_closure);
      if (!a.force_closure) continue;
      ++compared;
      EXPECT_NEAR(b.epsilon, 2.0 * a.epsilon, 1e-9 * b.epsilon) << trial;
      EXPECT_NEAR(b.ows, 2.0 * a.ows, 1e-9 * b.ows) << trial;
      EXPECT_NEAR(d.epsilon, c.epsilon, 1e-9 * c.epsilon) << trial;
      EXPECT_NEAR(d.ows, c.ows, 1e-9 * c.ows) << trial;
    }
  }
  EXPECT_GE(compared, 10);
}

// Four contacts at a regular tetrahedron's vertices on a sphere of radius r (c = 0, rho = r),
// mu 0.5, 8 edges, against the independently computed values in ALGORITHMS.md: epsilon 0.3430
// (L1) and 1.1154 (Linf). Their normal-force OWS measures (0.7337 and 1.3377) are for the sphere's
// exact normal-force OWS, the unit ball B of force space (torque 0): here the OWS O holds the
// normals at the 2,562 vertices of the built-in icosphere, a polytope with B(r_in) inside O
// inside B, r_in its smallest face-plane distance from the centre. k is antitone in the OWS and
// k(s O) = k(O) / s, so k(B) lies in [r_in k(O), k(O)].
TEST(Conventions, TetrahedronGraspMatchesIndependentValues) {
  const TriangleMesh sphere = make_builtin_object("sphere");
  const double r = sphere.rho();
  const TorqueReference reference{Eigen::Vector3d::Zero(), r};
  std::vector<Contact> samples;
  for (const Eigen::Vector3d& v : sphere.vertices()) samples.push_back({v, v.normalized(), 0});
  double r_in = 1.0;
  for (std::size_t f = 0; f < sphere.num_faces(); ++f)
    r_in = std::min(r_in, sphere.normal(f).dot(sphere.vertices()[sphere.faces()[f][0]]) / r);
  ASSERT_GT(r_in, 0.998);  // 0.99886: the bracket is 0.11 % wide
  const auto ows = normal_ows(samples, reference);
  const auto contacts = sphere_contacts(kTetrahedron, r);
  const FrictionModel friction{.mu = 0.5, .edges = 8};
  for (const QualityBackend backend : kBackends) {
    const QualityResult l1 = evaluate(contacts, reference, friction, backend, GwsNorm::L1, ows);
    const QualityResult linf = evaluate(contacts, reference, friction, backend, GwsNorm::Linf, ows);
    std::printf(
        "%s: epsilon %.6f / %.6f, normal-force OWS measure (ball) in [%.6f, %.6f] / "
        "[%.6f, %.6f]\n",
        to_string(backend).c_str(), l1.epsilon, linf.epsilon, r_in * l1.ows, l1.ows,
        r_in * linf.ows, linf.ows);
    EXPECT_NEAR(l1.epsilon, 0.3430, 5e-5);
    EXPECT_NEAR(linf.epsilon, 1.1154, 5e-5);
    EXPECT_GE(0.7337 + 5e-5, r_in * l1.ows);
    EXPECT_LE(0.7337 - 5e-5, l1.ows);
    EXPECT_GE(1.3377 + 5e-5, r_in * linf.ows);
    EXPECT_LE(1.3377 - 5e-5, linf.ows);
  }
}

// The orders that must hold for every grasp (both backends):
// - G_1 is inside G_inf: every w_ij is w_ij plus the origin of every other contact's set. So
//   epsilon and the OWS measure (for either OWS) under Linf are at least their L1 values.
// - The normal-force OWS is inside the friction-cone OWS of the same samples (same seed and
//   count): the pyramid's edges n + mu (cos a_j t1 + sin a_j t2), a_j = 2 pi j / m, average to n
//   (the cosines and sines of m >= 3 equally spaced angles sum to 0), and the wrench map is
//   linear, so each normal wrench is the mean of its sample's pyramid wrenches. A smaller OWS fits
//   a larger scale: k(normal) >= k(cone) under either GWS.
// - Force closure is the same under every convention.
TEST(Conventions, LinfAndNormalForceMeasuresAreAtLeastTheL1AndConeOnes) {
  int compared = 0;
  for (const std::string name : {"mug", "sphere", "banana", "martini"}) {
    const TriangleMesh mesh = make_builtin_object(name);
    const TorqueReference reference = TorqueReference::of(mesh);
    for (const int edges : {4, 8}) {
      const FrictionModel friction{.mu = 0.5, .edges = edges};
      const auto cone = std::make_shared<const ObjectWrenchSpace>(
          ObjectWrenchSpace::build(mesh, friction, {.samples = 80, .seed = 5}));
      const auto normal = std::make_shared<const ObjectWrenchSpace>(ObjectWrenchSpace::build(
          mesh, friction, {.samples = 80, .seed = 5, .forces = OwsForces::Normal}));
      for (int trial = 0; trial < 40; ++trial) {
        Rng rng = Rng::stream(160 + edges, trial);
        const auto contacts = random_contacts(mesh, edges == 4 ? 3 + trial % 2 : 4, rng);
        for (const QualityBackend backend : kBackends) {
          if (backend == QualityBackend::Qhull && (edges == 8 || trial % 4 != 0)) continue;
          QualityResult r[2][2];
          for (int g = 0; g < 2; ++g)
            for (int o = 0; o < 2; ++o)
              r[g][o] = evaluate(contacts, reference, friction, backend, kNorms[g],
                                 o == 0 ? cone : normal);
          const std::string where = name + " trial " + std::to_string(trial) + ", " +
                                    std::to_string(edges) + " edges, " + to_string(backend);
          for (int g = 0; g < 2; ++g)
            for (int o = 0; o < 2; ++o) ASSERT_EQ(r[g][o].force_closure, r[0][0].force_closure);
          if (!r[0][0].force_closure) continue;
          ++compared;
          const double slack = 1e-9;
          for (int o = 0; o < 2; ++o) {
            EXPECT_GE(r[1][o].epsilon, r[0][o].epsilon * (1 - slack)) << where;
            EXPECT_GE(r[1][o].ows, r[0][o].ows * (1 - slack)) << where;
          }
          for (int g = 0; g < 2; ++g) EXPECT_GE(r[g][1].ows, r[g][0].ows * (1 - slack)) << where;
        }
      }
    }
  }
  EXPECT_GE(compared, 100);
}

// Invariances under every convention (both backends):
// - scaling object and grasp by lambda scales p - c and rho alike: the wrenches, hence every
//   measure, are unchanged;
// - rotating them by R about e_x maps every wrench by diag(R, R), an isometry, when the pyramids
//   rotate too: the tangent basis is covariant for normals with |n.x| < 0.9 (test_theory), and a
//   normal force has no pyramid, so the normal-force OWS rotates exactly (the cone OWS's samples
//   include normals with |n.x| >= 0.9, so it is compared under scaling and reordering only);
// - reordering the contacts permutes the union (L1) and the summands (Linf).
TEST(Conventions, MeasuresAreInvariantUnderScalingRotationAndContactOrder) {
  const TriangleMesh mug = make_builtin_object("mug");
  const TorqueReference reference = TorqueReference::of(mug);
  const FrictionModel friction{.mu = 0.5, .edges = 4};
  Rng sample_rng = Rng::stream(3, 0);
  const std::vector<Contact> samples = random_contacts(mug, 60, sample_rng);
  const double lambda = 2.5;
  const Eigen::Isometry3d rotation(Eigen::AngleAxisd(1.1, Eigen::Vector3d::UnitX()));
  auto moved = [](std::vector<Contact> contacts, const Eigen::Isometry3d& pose, double scale) {
    for (Contact& c : contacts) {
      c.point = scale * (pose * c.point);
      c.normal = pose.linear() * c.normal;
    }
    return contacts;
  };
  const Eigen::Isometry3d identity = Eigen::Isometry3d::Identity();
  const TorqueReference scaled{lambda * reference.center, lambda * reference.rho};
  const TorqueReference turned{rotation * reference.center, reference.rho};
  int compared = 0, rotated = 0;
  for (int trial = 0; trial < 120; ++trial) {
    Rng rng = Rng::stream(61, trial);
    const std::vector<Contact> contacts = random_contacts(mug, 3 + trial % 2, rng);
    bool covariant = true;
    for (const Contact& c : contacts) covariant = covariant && std::abs(c.normal.x()) < 0.9;
    std::vector<Contact> reordered(contacts.rbegin(), contacts.rend());
    std::swap(reordered.front(), reordered[1]);
    for (const OwsForces forces : {OwsForces::Cone, OwsForces::Normal}) {
      auto ows_of = [&](const std::vector<Contact>& points, const TorqueReference& ref) {
        return forces == OwsForces::Cone ? cone_ows(points, friction, ref)
                                         : normal_ows(points, ref);
      };
      const auto ows = ows_of(samples, reference);
      const auto ows_scaled = ows_of(moved(samples, identity, lambda), scaled);
      const auto ows_rotated = ows_of(moved(samples, rotation, 1.0), turned);
      for (const GwsNorm gws : kNorms)
        for (const QualityBackend backend : kBackends) {
          if (backend == QualityBackend::Qhull && trial % 6 != 0) continue;
          const QualityResult a = evaluate(contacts, reference, friction, backend, gws, ows);
          std::vector<QualityResult> same = {
              evaluate(moved(contacts, identity, lambda), scaled, friction, backend, gws,
                       ows_scaled),
              evaluate(reordered, reference, friction, backend, gws, ows)};
          if (covariant && forces == OwsForces::Normal)
            same.push_back(evaluate(moved(contacts, rotation, 1.0), turned, friction, backend, gws,
                                    ows_rotated));
          for (const QualityResult& b : same) {
            ASSERT_EQ(a.force_closure, b.force_closure) << trial;
            EXPECT_NEAR(a.epsilon, b.epsilon, 1e-9 * (1 + a.epsilon)) << trial << to_string(gws);
            EXPECT_NEAR(a.ows, b.ows, 1e-9 * (1 + a.ows)) << trial << to_string(gws);
          }
          if (a.force_closure && gws == GwsNorm::Linf && backend == QualityBackend::Fast &&
              forces == OwsForces::Normal) {
            ++compared;
            rotated += covariant;
          }
        }
    }
  }
  std::printf("%d force-closure grasps compared, %d of them rotated\n", compared, rotated);
  EXPECT_GE(compared, 12);
  EXPECT_GE(rotated, 3);
}

}  // namespace
}  // namespace graspmap
