#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

#include "graspmap/core/error.hpp"
#include "graspmap/core/rigid_alignment.hpp"
#include "graspmap/hand/hand_configurator.hpp"
#include "hand_test_util.hpp"
#include "test_support.hpp"

namespace graspmap {
namespace {

/// Checks one configuration by the model's whole-tree FK (KinematicModel::link_frames, not the
/// chains the configurator uses): every sphere centre at contact + radius * normal within the
/// tolerance, the pads inside the friction cone, every joint within limits, fingertip points
/// consistent. Returns the worst centre error.
double verify(const HandModel& hand, const HandConfiguration& c, std::span<const Contact> contacts,
              const ConfiguratorOptions& options) {
  Eigen::VectorXd positions;
  c.model_positions(hand, positions);
  std::vector<Eigen::Isometry3d> frames;
  hand.model().link_frames(positions, frames);
  const Eigen::Isometry3d palm_inverse = frames[hand.palm_link()].inverse();
  double worst = 0.0;
  for (std::size_t f = 0; f < hand.num_fingers(); ++f) {
    const Finger& finger = hand.fingers()[f];
    EXPECT_TRUE(finger.chain.within_limits(c.finger_joints[f], 1e-12)) << finger.name;
    const Eigen::Isometry3d tip =
        c.palm_in_object * palm_inverse * frames[hand.model().link_index(finger.chain.tip_link())];
    const Eigen::Vector3d center = tip * finger.tip.center;
    const double error =
        (center - (contacts[f].point + finger.tip.radius * contacts[f].normal)).norm();
    EXPECT_LE(error, options.position_tolerance) << finger.name;
    // The sphere's point facing the contact is the reported fingertip point.
    EXPECT_LT((c.fingertip_points[f] - (center - finger.tip.radius * contacts[f].normal)).norm(),
              1e-9);
    EXPECT_LE((c.fingertip_points[f] - contacts[f].point).norm(),
              options.position_tolerance + 1e-12);
    const Eigen::Vector3d pad = tip.linear() * finger.tip.pointing;
    const double angle = std::acos(std::clamp(pad.dot(-contacts[f].normal), -1.0, 1.0));
    EXPECT_LE(angle, std::atan(options.mu) + 1e-9) << finger.name;
    worst = std::max(worst, error);
  }
  EXPECT_LE(c.max_position_error, options.position_tolerance);
  EXPECT_NEAR(c.max_position_error, worst, 1e-9);
  EXPECT_DOUBLE_EQ(c.max_direction_error, 0.0);
  return worst;
}

/// Known-feasible contacts (from FK of random joints, pads tilted within the cone) are
/// configured nearly always, and every answer passes the independent check.
void synthetic_round_trip(const std::shared_ptr<const HandModel>& hand, std::size_t trials,
                          double min_rate) {
  const ConfiguratorOptions options;
  const HandConfigurator configurator(hand, options);
  ConfiguratorScratch scratch;
  Rng rng(2024);
  std::size_t found = 0;
  for (std::size_t t = 0; t < trials; ++t) {
    const test::SyntheticGrasp g = test::synthetic_grasp(*hand, rng, 0.6 * std::atan(options.mu));
    Rng solver_rng = Rng::stream(99, t);
    const auto c = configurator.configure(g.contacts, scratch, solver_rng);
    if (!c) continue;
    ++found;
    verify(*hand, *c, g.contacts, options);
  }
  const double rate = static_cast<double>(found) / static_cast<double>(trials);
  EXPECT_GE(rate, min_rate) << found << " of " << trials;
}

TEST(HandConfigurator, DefaultHandConfiguresSyntheticContacts) {
  synthetic_round_trip(HandModel::load_default(), test::scaled_count(400, 10), 0.95);
}

TEST(HandConfigurator, AllegroConfiguresSyntheticContacts) {
  GRASPMAP_REQUIRE_SHARED(
      urdf, "hands/allegro/allegro_hand_description/allegro_hand_description_right.urdf");
  synthetic_round_trip(HandModel::load_named("allegro"), test::scaled_count(200, 10), 0.95);
}

TEST(HandConfigurator, DefaultHandGraspsSpheresBetweenThumbAndFingers) {
  // A thumb contact on a sphere and three finger contacts within 1 rad of the antipode (in
  // random order around it, so some sets would need crossed fingers): the default hand must
  // configure a fair share of these (about 40 % measured for 2-6 cm radii), each verified.
  const auto hand = HandModel::load_default();
  const ConfiguratorOptions options;
  const HandConfigurator configurator(hand, options);
  ConfiguratorScratch scratch;
  Rng rng(7);
  const std::size_t trials = test::scaled_count(100, 10);
  std::size_t found = 0;
  for (std::size_t t = 0; t < trials; ++t) {
    const double radius = 0.02 + 0.04 * rng.uniform();
    const Eigen::Vector3d d =
        Eigen::Vector3d(rng.normal(), rng.normal(), rng.normal()).normalized();
    std::vector<Contact> contacts = {Contact{radius * d, d, 0}};
    for (int f = 1; f < 4; ++f) {
      const Eigen::Vector3d e = test::tilted(-d, rng.uniform(0.0, 1.0), rng);
      contacts.push_back(Contact{radius * e, e, 0});
    }
    if (const auto c = configurator.configure(contacts, scratch, rng)) {
      ++found;
      verify(*hand, *c, contacts, options);
    }
  }
  EXPECT_GE(found, trials / 5) << found << " of " << trials;
}

TEST(HandConfigurator, AcceptCallbackMovesOnToTheNextStart) {
  const auto hand = HandModel::load_default();
  const ConfiguratorOptions options;
  const HandConfigurator configurator(hand, options);
  ConfiguratorScratch scratch;
  Rng rng(21);
  int with_second = 0;
  for (int t = 0; t < 20; ++t) {
    const auto g = test::synthetic_grasp(*hand, rng, 0.2);
    // Refusing everything: nothing comes back, after at most `starts` proposals.
    int calls = 0;
    Rng r1 = Rng::stream(5, static_cast<std::uint64_t>(t));
    EXPECT_FALSE(configurator.configure(g.contacts, scratch, r1, [&](const HandConfiguration&) {
      ++calls;
      return false;
    }));
    EXPECT_LE(calls, options.starts);
    // Refusing only the first proposal: the answer is a later start's, itself verified.
    if (calls < 2) continue;
    ++with_second;
    int seen = 0;
    Rng r2 = Rng::stream(5, static_cast<std::uint64_t>(t));
    const auto second = configurator.configure(
        g.contacts, scratch, r2, [&](const HandConfiguration&) { return ++seen == 2; });
    ASSERT_TRUE(second);
    EXPECT_EQ(seen, 2);
    verify(*hand, *second, g.contacts, options);
  }
  EXPECT_GT(with_second, 5);
}

TEST(HandConfigurator, RejectsContactsTooFarApart) {
  const auto hand = HandModel::load_default();
  const HandConfigurator configurator(hand);
  ConfiguratorScratch scratch;
  Rng rng(5);
  // Contacts 1 m apart: beyond the conservative pair bound (about 0.3 m), rejected at once.
  std::vector<Contact> far;
  for (int f = 0; f < 4; ++f)
    far.push_back(Contact{Eigen::Vector3d(f * 1.0, 0, 0), Eigen::Vector3d::UnitZ(), 0});
  EXPECT_FALSE(configurator.configure(far, scratch, rng));
  EXPECT_FALSE(configurator.estimate_palm_pose(far, scratch));
  // Within the pair bounds but out of reach: thumb and index contacts 22 cm apart. The fingers
  // start 8 cm apart and reach at most 11.4 cm each, so only an almost straight collinear
  // layout could do it, which the opposed pad directions forbid: the refinement must fail.
  const double bound = hand->max_pair_distance(0, 1);
  ASSERT_GT(bound, 0.22);
  std::vector<Contact> wide = {
      Contact{Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(-1, 0, 0), 0},
      Contact{Eigen::Vector3d(0.22, 0, 0), Eigen::Vector3d(1, 0, 0), 0},
      Contact{Eigen::Vector3d(0.20, 0.03, 0), Eigen::Vector3d(1, 0, 0), 0},
      Contact{Eigen::Vector3d(0.20, -0.03, 0), Eigen::Vector3d(1, 0, 0), 0}};
  EXPECT_FALSE(configurator.configure(wide, scratch, rng));
}

TEST(HandConfigurator, RejectsPadsOutsideTheFrictionCone) {
  // Feasible positions, but every contact normal turned 80 degrees away from the pad: with
  // mu = 0.1 (cone 5.7 deg) the pads cannot push inside the cone from the generating pose, and
  // any answer must still pass the cone check.
  const auto hand = HandModel::load_default();
  ConfiguratorOptions options;
  options.mu = 0.1;
  const HandConfigurator configurator(hand, options);
  ConfiguratorScratch scratch;
  Rng rng(77);
  for (std::size_t t = 0; t < test::scaled_count(20, 4); ++t) {
    test::SyntheticGrasp g = test::synthetic_grasp(*hand, rng, 0.0);
    for (std::size_t f = 0; f < g.contacts.size(); ++f) {
      const Eigen::Vector3d center =
          g.contacts[f].point + hand->fingers()[f].tip.radius * g.contacts[f].normal;
      const Eigen::Vector3d normal =
          test::tilted(g.contacts[f].normal, 80.0 * std::numbers::pi / 180.0, rng);
      g.contacts[f] = Contact{center - hand->fingers()[f].tip.radius * normal, normal, 0};
    }
    if (const auto c = configurator.configure(g.contacts, scratch, rng)) {
      verify(*hand, *c, g.contacts, options);
    }
  }
}

TEST(HandConfigurator, WrongContactCountIsAnInputError) {
  const HandConfigurator configurator(HandModel::load_default());
  ConfiguratorScratch scratch;
  Rng rng(1);
  std::vector<Contact> two(2, Contact{Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ(), 0});
  EXPECT_THROW(configurator.configure(two, scratch, rng), InputError);
  std::vector<Contact> bad(4, Contact{Eigen::Vector3d::Zero(), Eigen::Vector3d(0, 0, 2), 0});
  EXPECT_THROW(configurator.configure(bad, scratch, rng), InputError);
  ConfiguratorOptions options;
  options.starts = 0;
  EXPECT_THROW(HandConfigurator(HandModel::load_default(), options), InputError);
  ConfiguratorOptions stall;
  stall.stall_ratio = 1.5;
  EXPECT_THROW(HandConfigurator(HandModel::load_default(), stall), InputError);
  stall.stall_ratio = std::nan("");
  EXPECT_THROW(HandConfigurator(HandModel::load_default(), stall), InputError);
}

TEST(HandConfigurator, DeterministicForTheSameStream) {
  const auto hand = HandModel::load_default();
  const HandConfigurator a(hand);
  const HandConfigurator b(hand);
  ConfiguratorScratch sa, sb;
  Rng rng(8);
  for (int t = 0; t < 10; ++t) {
    const auto g = test::synthetic_grasp(*hand, rng, 0.2);
    Rng ra = Rng::stream(1, t), rb = Rng::stream(1, t);
    const auto ca = a.configure(g.contacts, sa, ra);
    const auto cb = b.configure(g.contacts, sb, rb);
    ASSERT_EQ(ca.has_value(), cb.has_value());
    if (ca) {
      EXPECT_TRUE(ca->palm_in_object.isApprox(cb->palm_in_object, 0.0));
      for (std::size_t f = 0; f < ca->finger_joints.size(); ++f)
        EXPECT_EQ(ca->finger_joints[f], cb->finger_joints[f]);
    }
  }
}

TEST(HandConfigurator, NamedJointsCoverEveryMovableJointWithMimicFollowingItsMaster) {
  const auto hand = HandModel::load_default();
  HandConfiguration c;
  for (const Finger& f : hand->fingers()) {
    JointVector q = f.chain.zero();
    q[2] = 0.7;
    c.finger_joints.push_back(q);
  }
  const auto named = c.named_joints(*hand);
  EXPECT_EQ(named.size(), 16u);  // 4 fingers x 4 joints, the distal ones mimic
  int coupled = 0;
  for (const auto& [name, value] : named) {
    const bool middle_or_distal =
        name.ends_with("_middle_flexion") || name.ends_with("_distal_flexion");
    EXPECT_DOUBLE_EQ(value, middle_or_distal ? 0.7 : 0.0) << name;
    coupled += middle_or_distal ? 1 : 0;
  }
  EXPECT_EQ(coupled, 8);
}

TEST(HandConfigurator, PalmEstimateAlignsTheLibraryPosture) {
  const auto hand = HandModel::load_default();
  const HandConfigurator configurator(hand);
  ConfiguratorScratch scratch;
  Rng rng(31);
  const std::size_t trials = test::scaled_count(100, 10);
  std::size_t estimated = 0;
  std::vector<double> errors;
  for (std::size_t t = 0; t < trials; ++t) {
    const auto g = test::synthetic_grasp(*hand, rng, 0.2);
    const auto palm = configurator.estimate_palm_pose(g.contacts, scratch);
    if (!palm) continue;
    ++estimated;
    // A rigid pose under which every contact's sphere-centre target is within reach: the
    // aligned posture's centres lie in the fingers' reach balls (centre e_f, radius
    // reach_radius - tip radius) and the targets within sqrt(F) * RMS <= 2 * estimate_tolerance
    // of them.
    EXPECT_NEAR(palm->linear().determinant(), 1.0, 1e-9);
    for (std::size_t f = 0; f < hand->num_fingers(); ++f) {
      const Finger& finger = hand->fingers()[f];
      const Eigen::Vector3d target = g.contacts[f].point + finger.tip.radius * g.contacts[f].normal;
      EXPECT_LE((palm->inverse() * target - hand->reach_center(f)).norm(),
                hand->reach_radius(f) - finger.tip.radius +
                    2.0 * configurator.options().estimate_tolerance);
    }
    errors.push_back((palm->translation() - g.palm.translation()).norm());
  }
  EXPECT_GE(estimated, trials * 9 / 10);
  std::sort(errors.begin(), errors.end());
  ASSERT_FALSE(errors.empty());
  EXPECT_LT(errors[errors.size() / 2], 0.06) << "median palm estimate error";
}

TEST(RigidAlignment, MatchesEigenUmeyamaAndRecoversAKnownTransform) {
  Rng rng(4);
  for (int t = 0; t < 50; ++t) {
    const Eigen::Isometry3d truth = test::random_pose(rng);
    std::vector<Eigen::Vector3d> source, target;
    Eigen::Matrix<double, 3, Eigen::Dynamic> src(3, 8), dst(3, 8);
    for (int k = 0; k < 8; ++k) {
      source.emplace_back(rng.normal(), rng.normal(), rng.normal());
      target.push_back(truth * source.back() +
                       0.01 * Eigen::Vector3d(rng.normal(), rng.normal(), rng.normal()));
      src.col(k) = source.back();
      dst.col(k) = target.back();
    }
    const Eigen::Isometry3d ours = rigid_alignment(source, target);
    const Eigen::Matrix4d eigen = Eigen::umeyama(src, dst, false);
    EXPECT_LT((ours.matrix() - eigen).norm(), 1e-9);
    // Noise-free points give the exact transform back.
    for (int k = 0; k < 8; ++k)
      target[static_cast<std::size_t>(k)] = truth * source[static_cast<std::size_t>(k)];
    EXPECT_LT((rigid_alignment(source, target).matrix() - truth.matrix()).norm(), 1e-9);
  }
}

}  // namespace
}  // namespace graspmap
