// The hand-aware contact generator: its proposals, the grasps planned from them (re-verified by
// the independent checks of grasp_verifier.hpp), determinism and spread over the object.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <functional>
#include <limits>
#include <numbers>
#include <set>
#include <string>
#include <tuple>
#include <utility>

#include <Eigen/Eigenvalues>
#include <nlohmann/json.hpp>

#include "grasp_json.hpp"
#include "grasp_verifier.hpp"
#include "graspmap/core/error.hpp"
#include "graspmap/hand/clearance_proxies.hpp"
#include "graspmap/mesh/builtin_objects.hpp"
#include "graspmap/mesh/mesh_io.hpp"
#include "graspmap/mesh/surface_locator.hpp"
#include "graspmap/planner/grasp_diversity.hpp"
#include "graspmap/planner/hand_aware_generation.hpp"
#include "graspmap/planner/standard_planner.hpp"
#include "test_support.hpp"

namespace graspmap {
namespace {

PlannerSetup hand_setup() {
  PlannerSetup setup;
  setup.sampling = ContactSampling::Hand;
  return setup;
}

PlanResult plan(const PlanningContext& context, std::size_t count, std::uint64_t seed, int threads,
                std::uint64_t max_attempts = 0) {
  const GraspPlanner planner(standard_stages(context));
  PlannerOptions options;
  options.count = count;
  options.seed = seed;
  options.threads = threads;
  options.max_attempts = max_attempts;
  return planner.plan(options);
}

void plan_and_verify(std::shared_ptr<const TriangleMesh> mesh, const std::string& hand_name,
                     std::size_t count, bool self_collision = false,
                     std::uint64_t max_attempts = 0) {
  const auto hand = HandModel::load_named(hand_name);
  PlannerSetup setup = hand_setup();
  setup.self_collision_check = self_collision;
  const PlanningContext context = PlanningContext::create(mesh, hand, setup);
  const PlanResult result = plan(context, count, 5, 2, max_attempts);
  ASSERT_EQ(result.grasps.size(), count) << "attempts " << result.attempts;
  const QualityEvaluator reference = test::reference_evaluator(context);
  test::VerificationOptions verification;
  verification.check_fingers_apart = self_collision;
  for (const Grasp& grasp : result.grasps) {
    SCOPED_TRACE("attempt " + std::to_string(grasp.attempt));
    test::verify_grasp(grasp, *mesh, *hand, reference, *context.locator, verification);
  }
  // The funnel is a chain from the generator on, and every attempt enters the generator.
  ASSERT_EQ(result.funnel.front().stage, "hand_aware_generation");
  EXPECT_EQ(result.funnel.front().in, result.attempts);
  for (std::size_t s = 0; s + 1 < result.funnel.size(); ++s)
    EXPECT_EQ(result.funnel[s].out, result.funnel[s + 1].in) << result.funnel[s].stage;
  // The generator's own rejections are counted by reason and add up to what it rejected.
  std::uint64_t rejected = 0;
  for (const StageCounter& counter : result.funnel.front().counters) rejected += counter.count;
  EXPECT_EQ(rejected, result.funnel.front().in - result.funnel.front().out);
}

std::shared_ptr<const TriangleMesh> builtin(const std::string& name) {
  return std::make_shared<const TriangleMesh>(make_builtin_object(name));
}

TEST(HandAware, MugSphereMartiniGraspsPassReverification) {
  plan_and_verify(builtin("mug"), "default", test::scaled_count(10, 5));
  plan_and_verify(builtin("sphere"), "default", test::scaled_count(5, 5));
  plan_and_verify(builtin("martini"), "default", test::scaled_count(5, 5));
}

TEST(HandAware, WithTheSelfCollisionCheckNoFingerIsInsideAnother) {
  plan_and_verify(builtin("mug"), "default", test::scaled_count(10, 5), true);
  plan_and_verify(builtin("martini"), "default", test::scaled_count(5, 5), true);
  // The 8 cm ball, large for this hand: four fingertips on it, apart from each other, are few
  // samples of the library (2 grasps in 100,000 attempts when each finger scanned one window
  // of it and the fingers' proxies could touch; now 5 in 16,005 with this seed).
  plan_and_verify(builtin("sphere"), "default", test::scaled_count(5, 3), true, 50'000);
}

TEST(HandAware, WithoutTheSelfCollisionCheckFingersDoIntersect) {
  // The reason the check exists: on the sphere nearly every unchecked grasp has two fingers in
  // one place. Counted by the verifier's own test (fingertip spheres deeper than 0.5 mm into
  // each other, from the hand model's tree kinematics).
  const auto mesh = builtin("sphere");
  const auto hand = HandModel::load_default();
  const PlanningContext context = PlanningContext::create(mesh, hand, hand_setup());
  const PlanResult result = plan(context, test::scaled_count(10, 5), 5, 2);
  std::size_t intersecting = 0;
  for (const Grasp& grasp : result.grasps) {
    Eigen::VectorXd positions;
    grasp.hand.model_positions(*hand, positions);
    std::vector<Eigen::Isometry3d> frames;
    hand->model().link_frames(positions, frames);
    std::vector<Eigen::Vector3d> tips;
    for (const Finger& finger : hand->fingers())
      tips.push_back(frames[hand->model().link_index(finger.chain.tip_link())] * finger.tip.center);
    bool any = false;
    for (std::size_t a = 0; a < tips.size(); ++a)
      for (std::size_t b = a + 1; b < tips.size(); ++b)
        any |= (tips[a] - tips[b]).norm() <
               hand->fingers()[a].tip.radius + hand->fingers()[b].tip.radius - 5e-4;
    intersecting += any ? 1 : 0;
  }
  EXPECT_GE(2 * intersecting, result.grasps.size()) << "of " << result.grasps.size();
}

TEST(HandAware, AllegroOnTheMugPassesReverification) {
  GRASPMAP_REQUIRE_SHARED(
      urdf, "hands/allegro/allegro_hand_description/allegro_hand_description_right.urdf");
  plan_and_verify(builtin("mug"), "allegro", test::scaled_count(10, 5));
}

TEST(HandAware, RealBananaScanInCentimetresPassesReverification) {
  GRASPMAP_REQUIRE_SHARED(scan, "objects/ycb_011_banana/textured.obj");
  LoadOptions options;
  options.scale = 0.01;
  const auto mesh = std::make_shared<const TriangleMesh>(load_mesh(scan, options).mesh);
  plan_and_verify(mesh, "default", test::scaled_count(10, 5));
  GRASPMAP_REQUIRE_SHARED(
      urdf, "hands/allegro/allegro_hand_description/allegro_hand_description_right.urdf");
  plan_and_verify(mesh, "allegro", test::scaled_count(5, 5));
}

TEST(HandAware, SameSeedSameGraspsForAnyThreadCount) {
  const auto mesh = builtin("mug");
  const auto hand = HandModel::load_default();
  const PlanningContext context = PlanningContext::create(mesh, hand, hand_setup());
  std::vector<std::string> outputs;
  for (int threads : {1, 2}) {
    const PlanResult result = plan(context, test::scaled_count(10, 5), 3, threads);
    std::string lines;
    for (const Grasp& g : result.grasps) {
      nlohmann::json json = grasp_to_json(g, *hand);
      for (auto& stage : json["funnel"]) stage.erase("seconds");
      lines += json.dump() + "\n";
    }
    outputs.push_back(lines);
  }
  EXPECT_FALSE(outputs[0].empty());
  EXPECT_EQ(outputs[0], outputs[1]);
}

/// The nearest surface point by scanning every face (not the locator's grid).
SurfacePoint nearest_by_scan(const TriangleMesh& mesh, const Eigen::Vector3d& p) {
  SurfacePoint best{p, 0, std::numeric_limits<double>::infinity()};
  for (std::size_t f = 0; f < mesh.num_faces(); ++f) {
    const Eigen::Vector3d q =
        closest_point_on_triangle(p, mesh.corner(f, 0), mesh.corner(f, 1), mesh.corner(f, 2));
    if ((q - p).norm() < best.distance) best = {q, f, (q - p).norm()};
  }
  return best;
}

// Every proposal, checked by forward kinematics of its start through the finger chains: the
// anchor finger's sphere sits exactly on its contact with the pad along the inward normal
// tilted within HandAwareOptions::anchor_tilt of the friction cone (some tilted, exactly along
// it with a tilt of 0); every
// other finger's sphere nearly touches its contact from outside, no surface is much nearer to
// it, and the pad pushes within the friction cone widened by HandAwareOptions::pad_cone_factor
// (some beyond mu's own cone when the factor widens it, none with a factor of 1).
// With the fallback a finger's gap is within the fallback tolerance, without it within the touch
// tolerance. Parameters: the fallback tolerance, HandAwareOptions::fallback_min_share and the
// cone factor. On the
// mug the default share drops the fallback after the pilot (14 % of its proposals needed it,
// docs/BENCHMARKS.md "Session 18"); a share of 0 keeps it.
struct GapCase {
  double fallback;
  double min_share;
  double cone_factor = HandAwareOptions{}.pad_cone_factor;
  double anchor_tilt = HandAwareOptions{}.anchor_tilt;
};
class ProposalGaps : public ::testing::TestWithParam<GapCase> {};

TEST_P(ProposalGaps, ProposalsAreContactsTheStartNearlyTakes) {
  const auto mesh = builtin("mug");
  const auto hand = HandModel::load_default();
  const PlanningContext context = PlanningContext::create(mesh, hand, hand_setup());
  HandAwareOptions options;
  options.fallback_touch_tolerance = GetParam().fallback;
  options.fallback_min_share = GetParam().min_share;
  options.pad_cone_factor = GetParam().cone_factor;
  options.anchor_tilt = GetParam().anchor_tilt;
  const HandAwareGenerationStage stage(context.mesh, context.locator, context.distance_field,
                                       std::make_shared<const UniformFaceSampler>(*mesh),
                                       context.configurator, *context.evaluator, options);
  const bool dropped = options.fallback_touch_tolerance > 0.0 && options.fallback_min_share > 0.0;
  EXPECT_EQ(stage.fallback_touch_tolerance(), dropped ? 0.0 : options.fallback_touch_tolerance);
  const auto scratch = stage.make_scratch();
  const double tolerance = std::max(options.touch_tolerance, stage.fallback_touch_tolerance());
  std::size_t beyond_touch_tolerance = 0;
  std::size_t beyond_friction_cone = 0;  // pads outside mu's own cone (inside the widened one)
  std::size_t tilted_anchors = 0;        // anchor pads off the inward normal
  const double cos_tilt = std::cos(options.anchor_tilt * std::atan(0.5));
  // The pads' cone: the friction cone (mu 0.5) widened by the sampler's factor.
  const double cos_cone = std::cos(std::atan(0.5 * options.pad_cone_factor));
  GraspCandidate candidate;
  std::size_t accepted = 0;
  const std::uint64_t attempts = test::scaled_count(600, 6);
  for (std::uint64_t attempt = 0; attempt < attempts; ++attempt) {
    Rng rng = Rng::stream(11, attempt);
    candidate.reset();  // as the planner does before each attempt
    if (!stage.process(candidate, scratch.get(), rng)) {
      EXPECT_TRUE(candidate.contacts.empty());
      EXPECT_FALSE(candidate.hand_start.has_value());
      // One reason: palm_in_object, anchor_finger_in_object or no_contact.
      EXPECT_EQ(
          candidate.stage_counters[0] + candidate.stage_counters[1] + candidate.stage_counters[2],
          1u);
      continue;
    }
    ++accepted;
    ASSERT_TRUE(candidate.hand_start.has_value());
    ASSERT_EQ(candidate.contacts.size(), hand->num_fingers());
    const HandStart& start = *candidate.hand_start;
    ASSERT_EQ(start.joints.size(), static_cast<std::size_t>(hand->total_finger_dof()));
    std::size_t offset = 0;
    std::size_t anchors = 0;
    for (std::size_t f = 0; f < hand->num_fingers(); ++f) {
      SCOPED_TRACE("attempt " + std::to_string(attempt) + " finger " + std::to_string(f));
      const Finger& finger = hand->fingers()[f];
      const JointVector q = Eigen::Map<const JointVector>(
          start.joints.data() + offset, static_cast<Eigen::Index>(finger.chain.dof()));
      offset += static_cast<std::size_t>(finger.chain.dof());
      for (int v = 0; v < q.size(); ++v) {
        EXPECT_GE(q[v], finger.chain.lower()[v] - 1e-12);
        EXPECT_LE(q[v], finger.chain.upper()[v] + 1e-12);
      }
      const Eigen::Isometry3d tip = start.palm_in_object * finger.chain.forward(q);
      const Eigen::Vector3d center = tip * finger.tip.center;
      const Eigen::Vector3d push = (tip.linear() * finger.tip.pointing).normalized();
      const Contact& contact = candidate.contacts[f];
      EXPECT_LT((contact.normal - mesh->normal(contact.face)).norm(), 1e-12);
      EXPECT_GE(push.dot(-contact.normal), cos_cone - 1e-9);
      if (push.dot(-contact.normal) < std::cos(std::atan(0.5)) - 1e-9) ++beyond_friction_cone;
      const double gap = (center - contact.point).norm() - finger.tip.radius;
      if (std::abs(gap) < 1e-9 && push.dot(-contact.normal) >= cos_tilt - 1e-9) {
        ++anchors;
        if (push.dot(-contact.normal) < 1.0 - 1e-9) ++tilted_anchors;
        EXPECT_LT(context.locator->closest(contact.point).distance, 1e-9);
        continue;
      }
      EXPECT_LE(std::abs(gap), tolerance + 1e-9);
      if (std::abs(gap) > options.touch_tolerance) ++beyond_touch_tolerance;
      EXPECT_GT((center - contact.point).dot(contact.normal), 0.0);
      // On the surface (by a scan of every face, not the locator's grid), and no other part
      // of the surface much nearer to the sphere: it touches there, not elsewhere first.
      const SurfacePoint on = nearest_by_scan(*mesh, contact.point);
      EXPECT_LT(on.distance, 1e-9);
      EXPECT_GE(nearest_by_scan(*mesh, center).distance, finger.tip.radius - tolerance - 1e-9);
    }
    EXPECT_GE(anchors, 1u);
  }
  EXPECT_GT(accepted, attempts / 100);
  // The fallback is used, and only when there is one in effect.
  if (stage.fallback_touch_tolerance() == 0.0) {
    EXPECT_EQ(beyond_touch_tolerance, 0u);
  }
  if (stage.fallback_touch_tolerance() > 0.0 && !test::kSanitized) {
    EXPECT_GT(beyond_touch_tolerance, 0u);
  }
  // The anchors' pads are tilted, and only when the tilt asks for it.
  if (options.anchor_tilt == 0.0) {
    EXPECT_EQ(tilted_anchors, 0u);
  } else {
    EXPECT_GT(tilted_anchors, accepted / 2);
  }
  // The widened cone is used, and only when the factor widens it.
  if (options.pad_cone_factor == 1.0) {
    EXPECT_EQ(beyond_friction_cone, 0u);
  }
  if (options.pad_cone_factor > 1.0 && !test::kSanitized) {
    EXPECT_GT(beyond_friction_cone, 0u);
  }
}

INSTANTIATE_TEST_SUITE_P(HandAware, ProposalGaps,
                         ::testing::Values(GapCase{0.0, HandAwareOptions{}.fallback_min_share},
                                           GapCase{HandAwareOptions{}.fallback_touch_tolerance,
                                                   0.0},
                                           GapCase{HandAwareOptions{}.fallback_touch_tolerance,
                                                   HandAwareOptions{}.fallback_min_share},
                                           GapCase{HandAwareOptions{}.fallback_touch_tolerance,
                                                   HandAwareOptions{}.fallback_min_share, 1.0},
                                           GapCase{0.0, HandAwareOptions{}.fallback_min_share,
                                                   HandAwareOptions{}.pad_cone_factor, 0.0}));

// Every finger's links clear the object in every proposal, the anchor finger's too, by forward
// kinematics of the proposal's start through each finger chain and the clearance proxies in their
// link frames (not the stage's precomputed library frames), each proxy sphere cutting into the
// object by no more than the clearance slack on the distance field. The Allegro on the martini:
// before the anchor finger was checked, its links cut into the object in most proposals there.
TEST(HandAware, EveryFingersLinksClearTheObjectInEveryProposal) {
  const auto mesh = builtin("martini");
  const auto hand = HandModel::load_named("allegro");
  const PlanningContext context = PlanningContext::create(mesh, hand, hand_setup());
  const HandAwareGenerationStage stage(context.mesh, context.locator, context.distance_field,
                                       std::make_shared<const UniformFaceSampler>(*mesh),
                                       context.configurator, *context.evaluator);
  const double slack = stage.options().clearance_slack;
  const std::vector<ClearanceProxy> proxies = clearance_proxies(*hand);
  const auto scratch = stage.make_scratch();
  GraspCandidate candidate;
  std::size_t proposals = 0, anchor_rejections = 0, checked = 0;
  std::vector<Eigen::Isometry3d> frames;
  const std::uint64_t attempts = test::scaled_count(1500, 5);
  for (std::uint64_t attempt = 0; attempt < attempts; ++attempt) {
    Rng rng = Rng::stream(23, attempt);
    candidate.reset();
    if (!stage.process(candidate, scratch.get(), rng)) {
      anchor_rejections += candidate.stage_counters[1];
      continue;
    }
    ++proposals;
    const HandStart& start = *candidate.hand_start;
    std::size_t offset = 0;
    for (std::size_t f = 0; f < hand->num_fingers(); ++f) {
      const Finger& finger = hand->fingers()[f];
      const JointVector q = Eigen::Map<const JointVector>(
          start.joints.data() + offset, static_cast<Eigen::Index>(finger.chain.dof()));
      offset += static_cast<std::size_t>(finger.chain.dof());
      finger.chain.forward_links(q, frames);
      for (const ClearanceProxy& proxy : proxies) {
        if (proxy.finger != static_cast<int>(f)) continue;
        const Eigen::Vector3d center =
            start.palm_in_object * frames[proxy.path_link] * proxy.center;
        EXPECT_GE(context.distance_field->distance(center), proxy.radius - slack - 1e-12)
            << "attempt " << attempt << " finger " << f << " link " << proxy.path_link;
        ++checked;
      }
    }
  }
  EXPECT_GT(proposals, 0u);
  EXPECT_GT(checked, proposals * hand->num_fingers());
  EXPECT_GT(anchor_rejections, 0u) << "the martini's stem makes anchor fingers cut into it";
}

// The ball tree over the library rules out only samples the per-sample screen rejects: with it
// and without it (every sample of every window tested) the stage proposes the same contacts,
// starts and rejection reasons, attempt by attempt, on objects where most samples are far from
// the surface (the martini's stem), near it (the ball) and for the Allegro hand.
void expect_same_proposals_with_and_without_the_tree(const std::string& object,
                                                     const std::string& hand_name,
                                                     bool fingers_apart) {
  SCOPED_TRACE(object + " " + hand_name);
  const auto mesh = builtin(object);
  const auto hand = HandModel::load_named(hand_name);
  // With the fingers kept apart, as `graspmap plan` does, more fingers scan past their first
  // window, where the tree is used (on the sphere then too few proposals come through).
  PlannerSetup setup = hand_setup();
  setup.self_collision_check = fingers_apart;
  const PlanningContext context = PlanningContext::create(mesh, hand, setup);
  const auto sampler = std::make_shared<const UniformFaceSampler>(*mesh);
  HandAwareOptions scan_all;
  scan_all.library_tree = false;
  const HandAwareGenerationStage with_tree(context.mesh, context.locator, context.distance_field,
                                           sampler, context.configurator, *context.evaluator);
  const HandAwareGenerationStage without_tree(context.mesh, context.locator, context.distance_field,
                                              sampler, context.configurator, *context.evaluator,
                                              scan_all);
  ASSERT_TRUE(with_tree.options().library_tree);
  const auto scratch_a = with_tree.make_scratch();
  const auto scratch_b = without_tree.make_scratch();
  GraspCandidate a, b;
  // Until enough proposals were compared (one attempt in 10 to 15 is kept on these objects),
  // within a bound on the attempts.
  std::size_t accepted = 0;
  const std::size_t wanted = test::scaled_count(20, 3);
  std::uint64_t attempt = 0;
  for (; attempt < 20'000 && accepted < wanted; ++attempt) {
    SCOPED_TRACE("attempt " + std::to_string(attempt));
    Rng rng_a = Rng::stream(17, attempt), rng_b = Rng::stream(17, attempt);
    a.reset();
    b.reset();
    const bool kept = with_tree.process(a, scratch_a.get(), rng_a);
    ASSERT_EQ(kept, without_tree.process(b, scratch_b.get(), rng_b));
    ASSERT_EQ(a.stage_counters, b.stage_counters);
    ASSERT_EQ(rng_a.below(1u << 30), rng_b.below(1u << 30)) << "the same draws were made";
    if (!kept) continue;
    ++accepted;
    ASSERT_EQ(a.contacts.size(), b.contacts.size());
    for (std::size_t f = 0; f < a.contacts.size(); ++f) {
      EXPECT_EQ(a.contacts[f].face, b.contacts[f].face);
      EXPECT_EQ(a.contacts[f].point, b.contacts[f].point);
    }
    ASSERT_TRUE(a.hand_start && b.hand_start);
    EXPECT_EQ(a.hand_start->joints, b.hand_start->joints);
    EXPECT_TRUE(a.hand_start->palm_in_object.isApprox(b.hand_start->palm_in_object, 0.0));
  }
  EXPECT_EQ(accepted, wanted) << "in " << attempt << " attempts";
}

TEST(HandAware, TheLibraryTreeChangesNoProposal) {
  expect_same_proposals_with_and_without_the_tree("martini", "default", true);
  expect_same_proposals_with_and_without_the_tree("sphere", "default", false);
}

TEST(HandAware, TheLibraryTreeChangesNoAllegroProposal) {
  GRASPMAP_REQUIRE_SHARED(
      urdf, "hands/allegro/allegro_hand_description/allegro_hand_description_right.urdf");
  expect_same_proposals_with_and_without_the_tree("mug", "allegro", true);
  // The Allegro on the martini: most of its fingers find no contact and scan the whole library
  // through the tree's bits, windows wrapping past the library's end (session 27).
  expect_same_proposals_with_and_without_the_tree("martini", "allegro", true);
}

// With the fingers kept apart, every proposal's fingers clear each other as the stage's
// options ask, checked here independently of the stage's bounding-sphere shortcut: every pair
// of link proxies and fingertip spheres of two fingers, from forward kinematics of the
// proposal's start, is at least their radii plus finger_gap - clearance_slack apart, unless
// the pair overlaps already with every joint at zero (part of the hand's build).
void expect_proposals_keep_fingers_apart(const std::string& object, const std::string& hand_name) {
  SCOPED_TRACE(object + " " + hand_name);
  const auto hand = HandModel::load_named(hand_name);
  PlannerSetup setup = hand_setup();
  setup.self_collision_check = true;
  const PlanningContext context = PlanningContext::create(builtin(object), hand, setup);
  const auto sampler = std::make_shared<const UniformFaceSampler>(*context.mesh);
  const HandAwareGenerationStage stage(context.mesh, context.locator, context.distance_field,
                                       sampler, context.configurator, *context.evaluator);
  const double margin = stage.options().finger_gap - stage.options().clearance_slack;
  const std::vector<ClearanceProxy> proxies = clearance_proxies(*hand);
  // Each finger's spheres (its link proxies, then its fingertip) with radii, palm frame.
  auto spheres = [&](const std::vector<double>& joints, bool at_zero) {
    std::vector<std::vector<std::pair<Eigen::Vector3d, double>>> out(hand->num_fingers());
    std::size_t offset = 0;
    std::vector<Eigen::Isometry3d> frames;
    for (std::size_t f = 0; f < hand->num_fingers(); ++f) {
      const Finger& finger = hand->fingers()[f];
      const int dof = finger.chain.dof();
      JointVector q = Eigen::Map<const JointVector>(joints.data() + offset, dof);
      if (at_zero) q = finger.chain.clamp_to_limits(finger.chain.zero());
      offset += static_cast<std::size_t>(dof);
      finger.chain.forward_links(q, frames);
      for (const ClearanceProxy& proxy : proxies)
        if (proxy.finger == static_cast<int>(f))
          out[f].emplace_back(frames[proxy.path_link] * proxy.center, proxy.radius);
      out[f].emplace_back(frames.back() * finger.tip.center, finger.tip.radius);
    }
    return out;
  };
  const auto zero =
      spheres(std::vector<double>(static_cast<std::size_t>(hand->total_finger_dof())), true);
  const auto scratch = stage.make_scratch();
  GraspCandidate candidate;
  std::size_t proposals = 0, pairs = 0;
  const std::size_t wanted = test::scaled_count(30, 5);
  for (std::uint64_t attempt = 0; attempt < 40'000 && proposals < wanted; ++attempt) {
    Rng rng = Rng::stream(23, attempt);
    candidate.reset();
    if (!stage.process(candidate, scratch.get(), rng)) continue;
    ++proposals;
    const auto chosen = spheres(candidate.hand_start->joints, false);
    for (std::size_t f = 0; f < chosen.size(); ++f)
      for (std::size_t g = f + 1; g < chosen.size(); ++g)
        for (std::size_t i = 0; i < chosen[f].size(); ++i)
          for (std::size_t j = 0; j < chosen[g].size(); ++j) {
            const double radii = chosen[f][i].second + chosen[g][j].second;
            if ((zero[f][i].first - zero[g][j].first).norm() < radii) continue;
            ++pairs;
            EXPECT_GE((chosen[f][i].first - chosen[g][j].first).norm(), radii + margin - 1e-9)
                << "attempt " << attempt << ", fingers " << f << " and " << g << ", spheres " << i
                << " and " << j;
          }
  }
  EXPECT_EQ(proposals, wanted);
  EXPECT_GT(pairs, proposals) << "sphere pairs were checked";
}

TEST(HandAware, ProposalsKeepTheFingersApart) {
  expect_proposals_keep_fingers_apart("martini", "default");
  expect_proposals_keep_fingers_apart("mug", "default");
}

TEST(HandAware, AllegroProposalsKeepTheFingersApart) {
  GRASPMAP_REQUIRE_SHARED(
      urdf, "hands/allegro/allegro_hand_description/allegro_hand_description_right.urdf");
  expect_proposals_keep_fingers_apart("mug", "allegro");
}

/// Coarse surface regions: 2 cm cells of the contact points.
std::tuple<int, int, int> region(const Eigen::Vector3d& p) {
  const Eigen::Vector3d cell = (p / 0.02).array().floor();
  return {static_cast<int>(cell.x()), static_cast<int>(cell.y()), static_cast<int>(cell.z())};
}

// No part of the object that the uniform planner's grasps reach is left out by the hand-aware
// planner's grasps: every 2 cm region the uniform grasps touch is touched by hand-aware grasps
// too (the hand-aware run is larger, as its grasps are many times cheaper).
void expect_coverage(const std::string& object, std::size_t uniform_count, std::size_t hand_count) {
  SCOPED_TRACE(object);
  const auto mesh = builtin(object);
  const auto hand = HandModel::load_default();
  PlanningContext context = PlanningContext::create(mesh, hand, PlannerSetup{});
  const PlanResult uniform = plan(context, uniform_count, 21, 2);
  context.setup.sampling = ContactSampling::Hand;
  const PlanResult aware = plan(context, hand_count, 22, 2);
  ASSERT_EQ(uniform.grasps.size(), uniform_count);
  ASSERT_EQ(aware.grasps.size(), hand_count);
  std::set<std::tuple<int, int, int>> reached;
  for (const Grasp& grasp : aware.grasps)
    for (const Contact& c : grasp.contacts) reached.insert(region(c.point));
  std::size_t missing = 0;
  std::size_t total = 0;
  for (const Grasp& grasp : uniform.grasps)
    for (const Contact& c : grasp.contacts) {
      ++total;
      missing += reached.count(region(c.point)) == 0 ? 1 : 0;
    }
  EXPECT_EQ(missing, 0u) << "of " << total << " uniform contacts";
}

TEST(HandAware, GraspsCoverEveryRegionTheUniformPlannerReaches) {
  // A statistical check that needs its full counts (a sixth of them missed regions by chance),
  // which take minutes under the sanitizers: the normal build runs it, the sanitizer build every
  // other hand-aware test.
  if (test::kSanitized) GTEST_SKIP() << "statistical coverage: run in the normal build";
  // 300 grasps on the mug left one region of the uniform grasps' 80 contacts untouched once the
  // fingers were drawn over the surface (the region is reached at 600: rare, not unreachable).
  expect_coverage("sphere", 30, 300);
  expect_coverage("mug", 20, 600);
}

TEST(HandAware, ObjectFarLargerThanTheHandEndsAfterMaxAttempts) {
  const TriangleMesh small = make_builtin_object("sphere");
  std::vector<Eigen::Vector3d> v = small.vertices();
  for (auto& p : v) p *= 25.0;
  const auto mesh = std::make_shared<const TriangleMesh>(v, small.faces());
  const PlanningContext context =
      PlanningContext::create(mesh, HandModel::load_default(), hand_setup());
  const GraspPlanner planner(standard_stages(context));
  PlannerOptions options;
  options.count = 3;
  options.max_attempts = 5000;
  const PlanResult result = planner.plan(options);
  EXPECT_TRUE(result.grasps.empty());
  EXPECT_TRUE(result.exhausted);
  EXPECT_EQ(result.attempts, 5000u);
}

nlohmann::json read_json(const std::string& path) {
  std::ifstream in(path);
  return nlohmann::json::parse(in);
}

TEST(HandAware, CliDefaultsToTheHandSamplerAndNamesItsFunnelStage) {
  const std::string stats = (test::temp_dir("hand-aware-cli") / "stats.json").string();
  const auto run = test::run_cli({"plan", "--object", "mug", "--count", "3", "--seed", "2",
                                  "--threads", "2", "--out", "-", "--stats", stats});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const nlohmann::json json = read_json(stats);
  EXPECT_EQ(json["funnel"][0]["stage"], "hand_aware_generation");
  EXPECT_EQ(json["grasps"], 3);
  EXPECT_GE(json["diversity"]["palm_pose_clusters"].get<int>(), 1);
  EXPECT_LE(json["diversity"]["palm_pose_clusters"].get<int>(), 3);
  EXPECT_GE(json["diversity"]["distinct_faces"].get<int>(), 4);
  // The finger-finger check is on by default (its counters are on the configuration's line)
  // and --no-self-collision drops it.
  const auto configuration_counters = [](const nlohmann::json& stats_json) {
    for (const auto& line : stats_json["funnel"])
      if (line["stage"] == "hand_configuration") return line.value("counters", nlohmann::json{});
    return nlohmann::json{};
  };
  EXPECT_TRUE(configuration_counters(json).contains("self_collision_rejected")) << json.dump();
  const auto uniform =
      test::run_cli({"plan", "--object", "mug", "--count", "1", "--sampler", "uniform",
                     "--no-self-collision", "--out", "-", "--stats", stats});
  ASSERT_EQ(uniform.exit_code, 0) << uniform.err;
  EXPECT_EQ(read_json(stats)["funnel"][0]["stage"], "contact_generation");
  EXPECT_FALSE(configuration_counters(read_json(stats)).contains("self_collision_rejected"));
  const auto bad = test::run_cli({"plan", "--object", "mug", "--sampler", "eigengrasp"});
  EXPECT_EQ(bad.exit_code, 1);
  EXPECT_NE(bad.err.find("--sampler"), std::string::npos) << bad.err;
  const auto tolerance = test::run_cli({"plan", "--object", "mug", "--touch-tolerance", "nan"});
  EXPECT_EQ(tolerance.exit_code, 1);
  EXPECT_NE(tolerance.err.find("--touch-tolerance"), std::string::npos) << tolerance.err;
}

TEST(HandAware, RejectsBadOptions) {
  const auto mesh = builtin("sphere");
  PlannerSetup setup = hand_setup();
  setup.hand_aware.touch_tolerance = 0.0;
  EXPECT_THROW(PlanningContext::create(mesh, HandModel::load_default(), setup), InputError);
  setup.hand_aware.touch_tolerance = std::nan("");
  EXPECT_THROW(PlanningContext::create(mesh, HandModel::load_default(), setup), InputError);
  setup.hand_aware.touch_tolerance = 0.003;
  setup.hand_aware.finger_samples = 0;
  EXPECT_THROW(PlanningContext::create(mesh, HandModel::load_default(), setup), InputError);
  setup.hand_aware.finger_samples = 512;
  setup.hand_aware.max_finger_samples = 0;
  EXPECT_THROW(PlanningContext::create(mesh, HandModel::load_default(), setup), InputError);
  setup.hand_aware.max_finger_samples = 4096;
  for (const double gap : {-0.001, 0.1, std::nan("")}) {
    setup.hand_aware.finger_gap = gap;
    EXPECT_THROW(PlanningContext::create(mesh, HandModel::load_default(), setup), InputError)
        << gap;
  }
  setup.hand_aware.finger_gap = 0.003;
  // The fallback is 0 (none) or at least the touch tolerance, at most 5 cm.
  for (const double fallback : {-0.001, 0.002, 0.06, std::nan("")}) {
    setup.hand_aware.fallback_touch_tolerance = fallback;
    EXPECT_THROW(PlanningContext::create(mesh, HandModel::load_default(), setup), InputError)
        << fallback;
  }
  setup.hand_aware.fallback_touch_tolerance = 0.0;
  EXPECT_NO_THROW(PlanningContext::create(mesh, HandModel::load_default(), setup));
  setup.hand_aware.fallback_touch_tolerance = 0.008;
  for (const double fraction : {0.0, -0.5, 1.5, std::nan("")}) {
    setup.hand_aware.anchor_fraction = fraction;
    EXPECT_THROW(PlanningContext::create(mesh, HandModel::load_default(), setup), InputError)
        << fraction;
  }
  setup.hand_aware.anchor_fraction = 0.5;
  for (const double factor : {0.99, 4.01, std::nan("")}) {
    setup.hand_aware.pad_cone_factor = factor;
    EXPECT_THROW(PlanningContext::create(mesh, HandModel::load_default(), setup), InputError)
        << factor;
  }
  setup.hand_aware.pad_cone_factor = 1.0;
  EXPECT_NO_THROW(PlanningContext::create(mesh, HandModel::load_default(), setup));
  setup.hand_aware.pad_cone_factor = HandAwareOptions{}.pad_cone_factor;
  for (const double tilt : {-0.01, 1.01, std::nan("")}) {
    setup.hand_aware.anchor_tilt = tilt;
    EXPECT_THROW(PlanningContext::create(mesh, HandModel::load_default(), setup), InputError)
        << tilt;
  }
  setup.hand_aware.anchor_tilt = 0.0;
  EXPECT_NO_THROW(PlanningContext::create(mesh, HandModel::load_default(), setup));
  setup.hand_aware.anchor_tilt = HandAwareOptions{}.anchor_tilt;
  setup.hand_aware.roll_bins = 361;
  EXPECT_THROW(PlanningContext::create(mesh, HandModel::load_default(), setup), InputError);
  setup.hand_aware.roll_bins = 0;
  EXPECT_NO_THROW(PlanningContext::create(mesh, HandModel::load_default(), setup));
  setup.hand_aware.roll_bins = HandAwareOptions{}.roll_bins;
  setup.hand_aware.anchor_pilot_trials = 1001;
  EXPECT_THROW(PlanningContext::create(mesh, HandModel::load_default(), setup), InputError);
  setup.hand_aware.anchor_pilot_trials = 0;
  EXPECT_NO_THROW(PlanningContext::create(mesh, HandModel::load_default(), setup));
  EXPECT_THROW(parse_contact_sampling("blind"), InputError);
  EXPECT_EQ(parse_contact_sampling(to_string(ContactSampling::Hand)), ContactSampling::Hand);
}

/// The hand-aware stage of `context` with `options` and the uniform face sampler `sampler`.
HandAwareGenerationStage hand_aware_stage(const PlanningContext& context,
                                          const std::shared_ptr<const FaceSampler>& sampler,
                                          const HandAwareOptions& options) {
  return HandAwareGenerationStage(context.mesh, context.locator, context.distance_field, sampler,
                                  context.configurator, *context.evaluator, options);
}

/// The stage with `trials` pilot trials per anchor and the default options but what `change`
/// sets.
template <typename Change>
HandAwareGenerationStage piloted_stage(const PlanningContext& context,
                                       const std::shared_ptr<const FaceSampler>& sampler,
                                       std::size_t trials, Change change) {
  HandAwareOptions options;
  options.anchor_pilot_trials = trials;
  change(options);
  return hand_aware_stage(context, sampler, options);
}

/// Proposals (attempts the generator passes on) of `attempts` attempts of stream `seed`.
std::size_t proposals(const HandAwareGenerationStage& stage, std::uint64_t seed,
                      std::uint64_t attempts) {
  const auto scratch = stage.make_scratch();
  GraspCandidate candidate;
  std::size_t kept = 0;
  for (std::uint64_t attempt = 0; attempt < attempts; ++attempt) {
    Rng rng = Rng::stream(seed, attempt);
    candidate.reset();
    if (stage.process(candidate, scratch.get(), rng)) ++kept;
  }
  return kept;
}

/// Proposals on built-in `object` (default hand, uniform face sampler) in `attempts` attempts of
/// stream `seed`: with the options `without` sets, then with the defaults; `both` changes both.
std::pair<std::size_t, std::size_t> proposals_without_and_with(
    const std::string& object, const std::function<void(HandAwareOptions&)>& without,
    std::uint64_t seed, std::uint64_t attempts,
    const std::function<void(HandAwareOptions&)>& both = [](HandAwareOptions&) {}) {
  const auto mesh = builtin(object);
  const PlanningContext context =
      PlanningContext::create(mesh, HandModel::load_default(), hand_setup());
  const auto sampler = std::make_shared<const UniformFaceSampler>(*mesh);
  HandAwareOptions defaults;
  both(defaults);
  HandAwareOptions changed = defaults;
  without(changed);
  return {proposals(hand_aware_stage(context, sampler, changed), seed, attempts),
          proposals(hand_aware_stage(context, sampler, defaults), seed, attempts)};
}

// The anchor pilot weighs the anchor postures by their trial placements on this object: on the
// 8 cm ball, large for the hand, most grasp postures (sized for smaller objects) never give a
// proposal there, and weighting them down raises the proposals per attempt several-fold
// (`graspmap plan --object sphere --count 20 --seed 1`: 0.2 % of the attempts without it, 2.2 %
// with 8 trials, before the workspace-density anchors). Since revision 7, on these streams,
// 2.1-2.2x the proposals (1.9-2.2x in the sanitizers' quarter of the attempts, with or without
// the roll bins). The weights come from fixed streams, so two stages built alike propose alike.
TEST(HandAware, TheAnchorPilotRaisesTheProposalRateOnTheBall) {
  const auto mesh = builtin("sphere");
  const PlanningContext context =
      PlanningContext::create(mesh, HandModel::load_default(), hand_setup());
  const auto sampler = std::make_shared<const UniformFaceSampler>(*mesh);
  HandAwareOptions uniform;
  uniform.anchor_pilot_trials = 0;
  const HandAwareOptions piloted;
  ASSERT_GT(piloted.anchor_pilot_trials, 0u);
  auto stage = [&](const HandAwareOptions& options) {
    return hand_aware_stage(context, sampler, options);
  };
  const std::uint64_t attempts = test::scaled_count(2000, 4);
  const std::size_t without = proposals(stage(uniform), 23, attempts);
  const std::size_t with = proposals(stage(piloted), 23, attempts);
  EXPECT_GT(static_cast<double>(with), 1.6 * static_cast<double>(without))
      << with << " proposals with the pilot, " << without << " without, in " << attempts
      << " attempts";
  EXPECT_EQ(proposals(stage(piloted), 29, attempts / 4),
            proposals(stage(piloted), 29, attempts / 4));
}

/// Mean quality (the context's OWS measure, 0 when not force closure) of the proposals of
/// `attempts` attempts of stream `seed`, and how many there were.
std::pair<double, std::size_t> proposal_quality(const HandAwareGenerationStage& stage,
                                                const QualityEvaluator& evaluator,
                                                std::uint64_t seed, std::uint64_t attempts) {
  const auto scratch = stage.make_scratch();
  QualityWorkspace workspace;
  GraspCandidate candidate;
  double sum = 0.0;
  std::size_t kept = 0;
  for (std::uint64_t attempt = 0; attempt < attempts; ++attempt) {
    Rng rng = Rng::stream(seed, attempt);
    candidate.reset();
    if (!stage.process(candidate, scratch.get(), rng)) continue;
    const QualityResult result = evaluator.evaluate(candidate.contacts, workspace);
    sum += result.force_closure ? result.ows : 0.0;
    ++kept;
  }
  return {kept > 0 ? sum / static_cast<double>(kept) : 0.0, kept};
}

// The pilot's quality weighting favours the anchors whose trial proposals grasp well: on the
// mug the proposals' mean quality rises (plan --count 100, seeds 1-3: the grasps' mean quality
// 0.0329 -> 0.0392, docs/BENCHMARKS.md "Session 17"), on streams other than the pilot's own.
TEST(HandAware, ThePilotsQualityWeightingRaisesTheProposalsQualityOnTheMug) {
  const auto mesh = builtin("mug");
  const PlanningContext context =
      PlanningContext::create(mesh, HandModel::load_default(), hand_setup());
  const auto sampler = std::make_shared<const UniformFaceSampler>(*mesh);
  // The pilot's weighting alone: with the workspace-density weights as well the gain on these
  // streams is smaller (1.45x in 3,000 attempts, 1.14x in the sanitizers' 750) against 1.8-2.4x
  // without them.
  HandAwareOptions by_quality;
  by_quality.anchor_workspace_density = false;
  ASSERT_GT(by_quality.anchor_pilot_quality, 0.0);
  HandAwareOptions share_only = by_quality;
  share_only.anchor_pilot_quality = 0.0;
  auto stage = [&](const HandAwareOptions& options) {
    return hand_aware_stage(context, sampler, options);
  };
  const std::uint64_t attempts = test::scaled_count(3000, 4);
  const auto [without, without_count] =
      proposal_quality(stage(share_only), *context.evaluator, 31, attempts);
  const auto [with, with_count] =
      proposal_quality(stage(by_quality), *context.evaluator, 31, attempts);
  ASSERT_GT(without_count, 50u);
  ASSERT_GT(with_count, 50u);
  EXPECT_GT(with, 1.2 * without) << with << " (" << with_count << " proposals) against " << without
                                 << " (" << without_count << ") in " << attempts << " attempts";
  // Out of range: negative, above 8, NaN.
  for (const double exponent : {-1.0, 8.5, std::nan("")}) {
    HandAwareOptions bad;
    bad.anchor_pilot_quality = exponent;
    EXPECT_THROW(stage(bad), InputError) << exponent;
  }
}

// The pilot drops the fallback tolerance when fewer than fallback_min_share of its proposals
// needed it: on the mug between 9 and 10 % of them did (the pilot's fixed streams; 12 % before
// the pads' cone was widened), so a share of 0.2 drops it and 0.05 keeps it. It stays when the
// pilot is off, when the share is 0, and where the pilot
// gave too few proposals to tell (the 8 cm ball with the fingers kept apart: 6). A share outside
// [0, 1] is refused.
TEST(HandAware, ThePilotKeepsTheFallbackWhereItsProposalsNeedIt) {
  const auto mug = builtin("mug");
  const PlanningContext context =
      PlanningContext::create(mug, HandModel::load_default(), hand_setup());
  const auto sampler = std::make_shared<const UniformFaceSampler>(*mug);
  const HandAwareOptions defaults;
  ASSERT_GT(defaults.fallback_touch_tolerance, 0.0);
  auto fallback_with = [&](const PlanningContext& on, const std::shared_ptr<const FaceSampler>& s,
                           double share, std::size_t trials) {
    return piloted_stage(on, s, trials, [&](HandAwareOptions& o) { o.fallback_min_share = share; })
        .fallback_touch_tolerance();
  };
  const std::size_t trials = defaults.anchor_pilot_trials;
  EXPECT_EQ(fallback_with(context, sampler, 0.2, trials), 0.0);
  EXPECT_EQ(fallback_with(context, sampler, 0.05, trials), defaults.fallback_touch_tolerance);
  EXPECT_EQ(fallback_with(context, sampler, 0.0, trials), defaults.fallback_touch_tolerance);
  EXPECT_EQ(fallback_with(context, sampler, 0.2, 0), defaults.fallback_touch_tolerance);
  const auto ball = builtin("sphere");
  PlannerSetup apart = hand_setup();
  apart.self_collision_check = true;
  const PlanningContext ball_context =
      PlanningContext::create(ball, HandModel::load_default(), apart);
  EXPECT_EQ(fallback_with(ball_context, std::make_shared<const UniformFaceSampler>(*ball),
                          defaults.fallback_min_share, trials),
            defaults.fallback_touch_tolerance);
  for (const double share : {-0.1, 1.5, std::nan("")}) {
    HandAwareOptions bad;
    bad.fallback_min_share = share;
    EXPECT_THROW(hand_aware_stage(context, sampler, bad), InputError) << share;
  }
}

// With a gain (off by default) the pilot cuts a finger's search where its replay gives more
// proposals per screened window with fewer windows: on the banana the finds come early (1 window
// of 512 samples replays at twice the whole search's rate), on the 8 cm ball with the fingers
// kept apart the pilot gives too few proposals to tell and the search stays whole, as it does
// with the gain 0 (the default) or without the pilot. The cut stage's grasps pass the
// independent re-verification. Gains other than 0 or in [1, 10] are refused.
TEST(HandAware, ThePilotCutsTheSearchWhereItsLateFindsAreRare) {
  const auto banana = builtin("banana");
  const auto hand = HandModel::load_default();
  const PlanningContext context = PlanningContext::create(banana, hand, hand_setup());
  const auto sampler = std::make_shared<const UniformFaceSampler>(*banana);
  const HandAwareOptions defaults;
  EXPECT_EQ(defaults.search_budget_gain, 0.0);
  const double cut_gain = 1.1;
  auto budget_with = [&](const PlanningContext& on, const std::shared_ptr<const FaceSampler>& s,
                         double gain, std::size_t trials) {
    return piloted_stage(on, s, trials, [&](HandAwareOptions& o) { o.search_budget_gain = gain; })
        .max_finger_samples();
  };
  const std::size_t trials = defaults.anchor_pilot_trials;
  const std::size_t cut = budget_with(context, sampler, cut_gain, trials);
  EXPECT_LT(cut, defaults.max_finger_samples);
  EXPECT_GE(cut, defaults.finger_samples);
  EXPECT_EQ(cut % defaults.finger_samples, 0u);
  EXPECT_EQ(budget_with(context, sampler, 0.0, trials), defaults.max_finger_samples);
  EXPECT_EQ(budget_with(context, sampler, cut_gain, 0), defaults.max_finger_samples);
  // A gain no budget reaches keeps the whole search.
  EXPECT_EQ(budget_with(context, sampler, 10.0, trials), defaults.max_finger_samples);
  const auto ball = builtin("sphere");
  PlannerSetup apart = hand_setup();
  apart.self_collision_check = true;
  const PlanningContext ball_context = PlanningContext::create(ball, hand, apart);
  EXPECT_EQ(budget_with(ball_context, std::make_shared<const UniformFaceSampler>(*ball), cut_gain,
                        trials),
            defaults.max_finger_samples);
  // The planner with the cut search returns grasps that pass the re-verification.
  PlannerSetup cut_setup = hand_setup();
  cut_setup.hand_aware.search_budget_gain = cut_gain;
  const PlanningContext cut_context = PlanningContext::create(banana, hand, cut_setup);
  const PlanResult result = plan(cut_context, 10, 3, 2);
  ASSERT_EQ(result.grasps.size(), 10u);
  const QualityEvaluator reference = test::reference_evaluator(cut_context);
  for (const Grasp& grasp : result.grasps)
    test::verify_grasp(grasp, *banana, *hand, reference, *cut_context.locator, {});
  for (const double gain : {-1.0, 0.5, 10.5, std::nan("")}) {
    HandAwareOptions bad;
    bad.search_budget_gain = gain;
    EXPECT_THROW(hand_aware_stage(context, sampler, bad), InputError) << gain;
  }
}

}  // namespace
}  // namespace graspmap

namespace graspmap {
namespace {

// `--sampler uniform` is the paper's original planner, unchanged: these grasps (attempt,
// faces, quality) were planned by the planner before the hand-aware sampler existed (commit
// e49d275, `plan --object mug --count 3 --seed 11 --threads 2`).
TEST(UniformSampler, PlansExactlyTheGraspsItPlannedBeforeTheHandAwareSampler) {
  const auto mesh = std::make_shared<const TriangleMesh>(make_builtin_object("mug"));
  const PlanningContext context =
      PlanningContext::create(mesh, HandModel::load_default(), PlannerSetup{});
  const GraspPlanner planner(standard_stages(context));
  PlannerOptions options;
  options.count = 3;
  options.seed = 11;
  options.threads = 2;
  const PlanResult result = planner.plan(options);
  ASSERT_EQ(result.grasps.size(), 3u);
  const std::uint64_t attempts[] = {414, 2514, 2631};
  const std::vector<std::size_t> faces[] = {
      {1235, 1561, 1176, 1091}, {898, 1607, 1232, 844}, {1512, 1168, 791, 5250}};
  const double qualities[] = {0.023300496418690454, 0.029738193716368606, 0.015979092324464816};
  for (std::size_t g = 0; g < 3; ++g) {
    EXPECT_EQ(result.grasps[g].attempt, attempts[g]);
    std::vector<std::size_t> drawn;
    for (const Contact& c : result.grasps[g].contacts) drawn.push_back(c.face);
    EXPECT_EQ(drawn, faces[g]);
    EXPECT_NEAR(result.grasps[g].quality, qualities[g], 1e-12);
  }
  EXPECT_EQ(result.attempts, 2632u);
}

}  // namespace
}  // namespace graspmap

namespace graspmap {
namespace {

Grasp grasp_at(const Eigen::Vector3d& position, double angle_deg, std::vector<std::size_t> faces) {
  Grasp grasp;
  grasp.hand.palm_in_object.translation() = position;
  grasp.hand.palm_in_object.linear() =
      Eigen::AngleAxisd(angle_deg * std::numbers::pi / 180.0, Eigen::Vector3d::UnitZ())
          .toRotationMatrix();
  for (std::size_t face : faces)
    grasp.contacts.push_back({position, Eigen::Vector3d::UnitZ(), face});
  return grasp;
}

// Worked by hand: clusters are opened in grasp order by grasps more than 2 cm or 30 degrees
// from every cluster's first grasp.
TEST(GraspDiversity, GreedyPalmPoseClustersAndDistinctFacesByHand) {
  const std::vector<Grasp> grasps = {
      grasp_at({0, 0, 0}, 0, {1, 2, 3}),        // opens cluster A
      grasp_at({0.015, 0, 0}, 10, {2, 3, 4}),   // 1.5 cm, 10 deg from A: joins A
      grasp_at({0, 0, 0}, 40, {5}),             // 40 deg from A: opens B
      grasp_at({0.01, 0, 0}, 60, {5, 6}),       // 60 deg from A, 1 cm and 20 deg from B: B
      grasp_at({0.025, 0, 0}, 0, {7, 7}),       // 2.5 cm from A and B: opens C
      grasp_at({0.0, 0.0199, 0.0}, 29.9, {1}),  // inside both limits of A: A
  };
  const GraspDiversity diversity = grasp_diversity(grasps);
  EXPECT_EQ(diversity.palm_pose_clusters, 3u);
  EXPECT_EQ(diversity.distinct_faces, 7u);  // faces 1..7
  EXPECT_EQ(grasp_diversity({}).palm_pose_clusters, 0u);
  // Tighter limits split what the defaults joined: with 1 cm and 5 degrees every grasp is its
  // own cluster (the nearest pair, grasps 0 and 2, are 40 degrees apart; 0 and 5 are 2 cm).
  DiversityOptions tight;
  tight.position = 0.01;
  tight.angle = 5.0 * std::numbers::pi / 180.0;
  EXPECT_EQ(grasp_diversity(grasps, tight).palm_pose_clusters, 6u);
  EXPECT_NEAR(
      rotation_angle_between(Eigen::Matrix3d::Identity(), grasps[2].hand.palm_in_object.linear()),
      40.0 * std::numbers::pi / 180.0, 1e-12);
}

// The fingers other than the anchor search in the pilot's order: a permutation of them, which
// on the Allegro martini (whose fingers fail at very different rates there) differs from the
// hand's order for some anchor finger; the hand's order without the pilot or with
// pilot_finger_order off, in which the planner's grasps pass the re-verification too.
TEST(HandAware, FingersSearchInThePilotsOrder) {
  GRASPMAP_REQUIRE_SHARED(
      urdf, "hands/allegro/allegro_hand_description/allegro_hand_description_right.urdf");
  const auto hand = HandModel::load_named("allegro");
  PlannerSetup setup = hand_setup();
  setup.self_collision_check = true;
  const PlanningContext context = PlanningContext::create(builtin("martini"), hand, setup);
  const auto sampler = std::make_shared<const UniformFaceSampler>(*context.mesh);
  auto stage_with = [&](bool pilot_order, std::size_t trials) {
    HandAwareOptions options;
    options.pilot_finger_order = pilot_order;
    options.anchor_pilot_trials = trials;
    return hand_aware_stage(context, sampler, options);
  };
  const std::size_t fingers = hand->num_fingers();
  auto hand_order = [&](std::size_t anchor) {
    std::vector<std::uint32_t> order;
    for (std::size_t f = 0; f < fingers; ++f)
      if (f != anchor) order.push_back(static_cast<std::uint32_t>(f));
    return order;
  };
  const HandAwareGenerationStage ordered = stage_with(true, 8);
  const HandAwareGenerationStage fixed = stage_with(false, 8);
  const HandAwareGenerationStage no_pilot = stage_with(true, 0);
  bool some_differ = false;
  for (std::size_t anchor = 0; anchor < fingers; ++anchor) {
    std::vector<std::uint32_t> sorted = ordered.finger_order(anchor);
    std::sort(sorted.begin(), sorted.end());
    EXPECT_EQ(sorted, hand_order(anchor)) << "a permutation of the other fingers";
    some_differ = some_differ || ordered.finger_order(anchor) != hand_order(anchor);
    EXPECT_EQ(fixed.finger_order(anchor), hand_order(anchor));
    EXPECT_EQ(no_pilot.finger_order(anchor), hand_order(anchor));
  }
  EXPECT_TRUE(some_differ);
  EXPECT_THROW((void)ordered.finger_order(fingers), std::out_of_range);
  // The hand's order still plans re-verified grasps (every other test plans in the pilot's).
  PlanningContext run = PlanningContext::create(builtin("mug"), hand, setup);
  run.setup.hand_aware.pilot_finger_order = false;
  const std::size_t count = test::scaled_count(4, 2);
  const PlanResult result = plan(run, count, 3, 2);
  ASSERT_EQ(result.grasps.size(), count);
  test::VerificationOptions verification;
  verification.check_fingers_apart = true;
  const QualityEvaluator reference = test::reference_evaluator(run);
  for (const Grasp& grasp : result.grasps)
    test::verify_grasp(grasp, *run.mesh, *hand, reference, *run.locator, verification);
}

// Without the pilot, an anchor's draw weight is the cube of its fingertip's distance to the
// kAnchorDensityNeighbours-th nearest other fingertip of its finger in the library (palm
// frame): recomputed here by a full sort of the library's fingertips from the configurator.
// The weights vary (the library crowds where a fingertip moves little per joint angle), and
// with the option off and no pilot the draw is uniform (no weights).
TEST(HandAware, AnchorsAreWeighedByTheirFingertipsWorkspaceDensity) {
  const auto mesh = builtin("mug");
  const PlanningContext context =
      PlanningContext::create(mesh, HandModel::load_default(), hand_setup());
  const auto sampler = std::make_shared<const UniformFaceSampler>(*mesh);
  HandAwareOptions options;
  options.anchor_pilot_trials = 0;
  ASSERT_TRUE(options.anchor_workspace_density);
  const HandAwareGenerationStage stage = hand_aware_stage(context, sampler, options);
  const auto& anchors = stage.anchors();
  const auto& weights = stage.anchor_weights();
  ASSERT_EQ(weights.size(), anchors.size());
  ASSERT_GT(anchors.size(), 100u);
  const HandConfigurator& configurator = *context.configurator;
  double lightest = std::numeric_limits<double>::infinity(), heaviest = 0.0;
  for (std::size_t i = 0; i < anchors.size(); i += anchors.size() / 40) {
    const auto [sample, finger] = anchors[i];
    const Eigen::Vector3d own = configurator.library_posture(sample).centers[finger];
    std::vector<double> distances;
    for (std::size_t k = 0; k < configurator.library_size(); ++k)
      distances.push_back((configurator.library_posture(k).centers[finger] - own).norm());
    std::sort(distances.begin(), distances.end());
    ASSERT_EQ(distances[0], 0.0);
    const double radius = distances[kAnchorDensityNeighbours];
    EXPECT_NEAR(weights[i], radius * radius * radius, 1e-9 * radius * radius * radius) << i;
    lightest = std::min(lightest, weights[i]);
    heaviest = std::max(heaviest, weights[i]);
  }
  EXPECT_GT(heaviest, 4.0 * lightest);
  options.anchor_workspace_density = false;
  EXPECT_TRUE(hand_aware_stage(context, sampler, options).anchor_weights().empty());
}

// Drawn by their workspace density, the anchors spare the curled fingers' pinches and more of
// them give a whole proposal: on the martini 2.35x fewer attempts per grasp than per posture
// (plan --count 300 --seed 5, docs/BENCHMARKS.md "Session 23"); on these streams, other than
// the pilot's, with the roll uniform on both sides (the roll bins trade the martini's proposal
// rate for quality, 1.44-1.54x with them), 1.7x the proposals (1.4-1.8x in the sanitizers'
// quarter of the attempts).
TEST(HandAware, WorkspaceDensityAnchorsRaiseTheProposalRateOnTheMartini) {
  const std::uint64_t attempts = test::scaled_count(3000, 4);
  const auto [without, with] = proposals_without_and_with(
      "martini", [](HandAwareOptions& o) { o.anchor_workspace_density = false; }, 37, attempts,
      [](HandAwareOptions& o) { o.roll_bins = 0; });
  ASSERT_GT(without, 20u);
  EXPECT_GT(static_cast<double>(with), 1.35 * static_cast<double>(without))
      << with << " proposals by density, " << without << " per posture, in " << attempts
      << " attempts";
}

// The roll's origin lines the hand's finger row up with the object's long axis in the anchor's
// tangent plane: recomputed here from the configurator's library (the fingers' mean fingertips
// but the thumb's, their major axis) and the mesh's principal axes, for anchors along the whole
// banana, the turn that reference_roll() gives must bring the row onto the axis (up to its
// sign). Then the pilot's bins: on the banana, long and thin, rolls with the row along it give
// more and better proposals than rolls across it, where the fingers wrap the thin section.
TEST(HandAware, TheRollBinsStartAtTheObjectsLongAxis) {
  const auto mesh = builtin("banana");
  const PlanningContext context =
      PlanningContext::create(mesh, HandModel::load_default(), hand_setup());
  const auto sampler = std::make_shared<const UniformFaceSampler>(*mesh);
  const HandAwareOptions options;
  ASSERT_EQ(options.roll_bins, 12u);
  const HandAwareGenerationStage stage = hand_aware_stage(context, sampler, options);
  const HandConfigurator& configurator = *context.configurator;
  const HandModel& hand = configurator.hand();
  std::vector<Eigen::Vector3d> tips;
  for (std::size_t f = 0; f < hand.num_fingers(); ++f) {
    if (hand.fingers()[f].thumb) continue;
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    for (std::size_t k = 0; k < configurator.library_size(); ++k)
      sum += configurator.library_posture(k).centers[f];
    tips.push_back(sum / static_cast<double>(configurator.library_size()));
  }
  ASSERT_GE(tips.size(), 2u);
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& t : tips) mean += t;
  mean /= static_cast<double>(tips.size());
  Eigen::Matrix3d spread = Eigen::Matrix3d::Zero();
  for (const Eigen::Vector3d& t : tips) spread += (t - mean) * (t - mean).transpose();
  const Eigen::Vector3d row =
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(spread).eigenvectors().col(2);
  const Eigen::Vector3d axis = principal_axes(*mesh).col(0);
  // The banana's long axis: the mesh's extent along it is its length.
  ASSERT_GT(principal_extents(*mesh)[0], 2.0 * principal_extents(*mesh)[1]);
  Rng rng = Rng::stream(3, 0);
  std::size_t checked = 0;
  for (int i = 0; i < 200; ++i) {
    const std::size_t face = sampler->sample(rng);
    const Eigen::Vector3d& normal = mesh->normal(face);
    if (std::abs(axis.dot(normal)) > 0.9) continue;  // the ends: the second axis serves there
    const std::size_t anchor = rng.below(stage.anchors().size());
    const auto [sample, finger] = stage.anchors()[anchor];
    const Eigen::Vector3d pad = configurator.library_posture(sample).pads[finger];
    const Eigen::Vector3d pad_normal = (normal + 0.2 * normal.unitOrthogonal()).normalized();
    const double roll = stage.reference_roll(anchor, normal, pad_normal);
    const Eigen::Vector3d turned = Eigen::AngleAxisd(roll, normal) *
                                   (Eigen::Quaterniond::FromTwoVectors(pad, -pad_normal) * row);
    const Eigen::Vector3d in_plane = (turned - turned.dot(normal) * normal).normalized();
    const Eigen::Vector3d axis_in_plane = (axis - axis.dot(normal) * normal).normalized();
    EXPECT_NEAR(in_plane.dot(axis_in_plane), 1.0, 1e-9) << i;
    ++checked;
  }
  EXPECT_GT(checked, 150u);
  // Bins of 30 degrees from the axis: 0 and 5-6 hold the row along the banana (either way),
  // 2-3 and 8-9 across it.
  const std::vector<double>& weights = stage.roll_weights();
  ASSERT_EQ(weights.size(), 12u);
  const double along = weights[0] + weights[5] + weights[6] + weights[11];
  const double across = weights[2] + weights[3] + weights[8] + weights[9];
  EXPECT_GT(along, 2.0 * across) << along << " along, " << across << " across";
  HandAwareOptions uniform_roll;
  uniform_roll.roll_bins = 0;
  EXPECT_TRUE(hand_aware_stage(context, sampler, uniform_roll).roll_weights().empty());
}

// Drawn from the pilot's roll bins, more of the banana's attempts give a proposal: 1.7x fewer
// attempts per grasp (300 grasps, seed 5, four pilot streams, docs/BENCHMARKS.md "Session 24");
// on these streams 1.7x the proposals (1.8x in the sanitizers' quarter of the attempts).
TEST(HandAware, RollBinsRaiseTheProposalRateOnTheBanana) {
  const std::uint64_t attempts = test::scaled_count(2000, 4);
  const auto [without, with] = proposals_without_and_with(
      "banana", [](HandAwareOptions& o) { o.roll_bins = 0; }, 41, attempts);
  ASSERT_GT(without, 20u);
  EXPECT_GT(static_cast<double>(with), 1.3 * static_cast<double>(without))
      << with << " proposals from the roll bins, " << without << " with a uniform roll, in "
      << attempts << " attempts";
}

}  // namespace
// Worked by hand: the uniform run has clusters A (2 grasps), B and C; the planner hits A (with
// a grasp 1.5 cm from A's first grasp) and C, the second uniform run only B: shares 2/3 and 1/3,
// recall 2.
TEST(GraspDiversity, FamilyRecallByHand) {
  const std::vector<Grasp> uniform = {
      grasp_at({0, 0, 0}, 0, {1}),     // A
      grasp_at({0.01, 0, 0}, 0, {1}),  // joins A
      grasp_at({0.1, 0, 0}, 0, {2}),   // B
      grasp_at({0, 0.1, 0}, 90, {3}),  // C
  };
  const std::vector<Grasp> planner = {
      grasp_at({0.015, 0, 0}, 10, {1}),  // hits A
      grasp_at({0.015, 0, 0}, 10, {1}),  // A again: counts once
      grasp_at({0, 0.1, 0}, 115, {3}),   // 25 degrees from C: hits C
      grasp_at({0.03, 0, 0}, 0, {1}),    // 3 cm from A's first grasp (2 cm from its second): none
  };
  const std::vector<Grasp> second = {grasp_at({0.1, 0.0199, 0}, 0, {2}),  // hits B
                                     grasp_at({0, 0.1, 0}, 125, {3})};    // 35 degrees: misses C
  EXPECT_DOUBLE_EQ(cluster_hit_share(uniform, planner), 2.0 / 3.0);
  EXPECT_DOUBLE_EQ(cluster_hit_share(uniform, second), 1.0 / 3.0);
  const FamilyRecall recall = family_recall(uniform, planner, second);
  EXPECT_DOUBLE_EQ(recall.planner_share, 2.0 / 3.0);
  EXPECT_DOUBLE_EQ(recall.reference_share, 1.0 / 3.0);
  EXPECT_DOUBLE_EQ(recall.recall(), 2.0);
  // Undefined without a hit of the second run, and without a uniform grasp at all.
  EXPECT_EQ(family_recall(uniform, planner, {}).recall(), 0.0);
  EXPECT_EQ(cluster_hit_share({}, planner), 0.0);
  EXPECT_EQ(family_recall({}, planner, second).recall(), 0.0);
}

}  // namespace graspmap
