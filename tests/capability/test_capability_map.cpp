#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <numbers>

#include "capability_fixtures.hpp"
#include "graspmap/capability/capability_map.hpp"
#include "graspmap/capability/map_evaluation.hpp"
#include "graspmap/capability/map_file.hpp"
#include "graspmap/capability/sphere_map_builder.hpp"
#include "graspmap/capability/sphere_sampling.hpp"
#include "graspmap/core/error.hpp"
#include "test_support.hpp"

namespace graspmap {
namespace {

MapSettings coarse_settings() {
  MapSettings settings;
  settings.voxel_edge = 0.1;
  settings.points = 100;
  settings.rolls = 4;
  return settings;
}

TEST(SphereMapBuilder, GridEnclosesTheReachAndSkipsOnlyVoxelsOutsideIt) {
  const auto oracle = test::tilted_cone_oracle();
  BuildReport report;
  const ReachabilitySphereMap map = build_sphere_map(oracle, coarse_settings(), {}, &report);
  ASSERT_TRUE(map.complete());
  const VoxelGrid& grid = map.grid();
  // Reach 0.45 + one voxel of margin = 0.55 half-width: 1.1 / 0.1 = 11 voxels per axis.
  EXPECT_EQ(grid.dims(), (std::array<int, 3>{11, 11, 11}));
  EXPECT_NEAR((grid.origin() - (oracle.reach().center - Eigen::Vector3d::Constant(0.55))).norm(),
              0.0, 1e-12);
  std::size_t outside = 0;
  for (std::size_t v = 0; v < grid.size(); ++v) {
    // A voxel's sphere (radius 0.05) misses the reach ball iff |c - centre| - 0.05 > 0.45.
    const bool misses = (grid.center(v) - oracle.reach().center).norm() > 0.5;
    outside += misses;
    EXPECT_EQ(map.status(v) == ReachabilitySphereMap::Status::outside_reach, misses) << v;
    if (misses) {
      EXPECT_EQ(map.reachable_count(v), 0);
    }
  }
  EXPECT_EQ(report.skipped_voxels, outside);
  EXPECT_EQ(report.sampled_voxels + outside, grid.size());
  EXPECT_GT(outside, 0u);
}

TEST(SphereMapBuilder, VoxelsInsideTheReachHoldTheOraclesCone) {
  const auto oracle = test::tilted_cone_oracle();
  const ReachabilitySphereMap map = build_sphere_map(oracle, coarse_settings());
  const Eigen::Vector3d axis = Eigen::Vector3d(0.3, -0.2, 1.0).normalized();
  std::size_t checked = 0;
  for (std::size_t v = 0; v < map.grid().size(); ++v) {
    if ((map.grid().center(v) - oracle.reach().center).norm() + 0.05 > 0.45) continue;
    for (int i = 0; i < map.points(); ++i)
      EXPECT_EQ(map.point_reachable(v, i), map.directions()[static_cast<std::size_t>(i)].dot(
                                               axis) >= std::cos(60.0 * std::numbers::pi / 180))
          << v << " " << i;
    ++checked;
  }
  EXPECT_GT(checked, 100u);
}

TEST(SphereMapBuilder, ResultDoesNotDependOnTheThreadCount) {
  const auto oracle = test::tilted_cone_oracle();
  BuildOptions one;
  one.threads = 1;
  BuildOptions three;
  three.threads = 3;
  EXPECT_TRUE(build_sphere_map(oracle, coarse_settings(), one) ==
              build_sphere_map(oracle, coarse_settings(), three));
}

TEST(SphereMapBuilder, ResumedBuildEqualsUninterruptedBuild) {
  const auto oracle = test::tilted_cone_oracle();
  const auto dir = test::temp_dir("resume");
  BuildReport full_report;
  const ReachabilitySphereMap uninterrupted =
      build_sphere_map(oracle, coarse_settings(), {}, &full_report);

  // First run: stopped after about a third of the voxels, as a killed build would be; it leaves
  // its checkpoint behind.
  BuildOptions options;
  options.threads = 2;
  options.checkpoint = dir / "arm.h5.checkpoint";
  options.stop_requested = [&](std::size_t done) { return done >= full_report.sampled_voxels / 3; };
  BuildReport first;
  const ReachabilitySphereMap partial =
      build_sphere_map(oracle, coarse_settings(), options, &first);
  EXPECT_TRUE(first.interrupted);
  EXPECT_FALSE(partial.complete());
  ASSERT_TRUE(std::filesystem::exists(options.checkpoint));
  EXPECT_THROW(CapabilityMap::fit(partial), InputError);

  // Second run: resumes from the checkpoint and samples only what is left.
  options.stop_requested = nullptr;
  BuildReport second;
  const ReachabilitySphereMap resumed =
      build_sphere_map(oracle, coarse_settings(), options, &second);
  EXPECT_FALSE(second.interrupted);
  EXPECT_GE(second.resumed_voxels, full_report.sampled_voxels / 3);
  EXPECT_EQ(second.resumed_voxels + second.sampled_voxels, full_report.sampled_voxels);
  EXPECT_LT(second.oracle_calls, full_report.oracle_calls);
  EXPECT_TRUE(resumed == uninterrupted);
}

TEST(SphereMapBuilder, CheckpointOfOtherParametersIsNotResumed) {
  const auto oracle = test::tilted_cone_oracle();
  const auto dir = test::temp_dir("stale");
  BuildOptions options;
  options.checkpoint = dir / "arm.h5.checkpoint";
  options.stop_requested = [](std::size_t done) { return done >= 20; };
  build_sphere_map(oracle, coarse_settings(), options);
  MapSettings other = coarse_settings();
  other.points = 64;
  options.stop_requested = nullptr;
  BuildReport report;
  const auto map = build_sphere_map(oracle, other, options, &report);
  EXPECT_EQ(report.resumed_voxels, 0u);
  EXPECT_TRUE(map == build_sphere_map(oracle, other));
}

class CapabilityMapTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    spheres_ =
        new ReachabilitySphereMap(build_sphere_map(test::tilted_cone_oracle(), coarse_settings()));
    map_ = new CapabilityMap(CapabilityMap::fit(*spheres_));
  }
  static void TearDownTestSuite() {
    delete map_;
    delete spheres_;
  }
  static ReachabilitySphereMap* spheres_;
  static CapabilityMap* map_;
};
ReachabilitySphereMap* CapabilityMapTest::spheres_ = nullptr;
CapabilityMap* CapabilityMapTest::map_ = nullptr;

TEST_F(CapabilityMapTest, InnerVoxelsAreTheExactCone) {
  const Eigen::Vector3d axis = Eigen::Vector3d(0.3, -0.2, 1.0).normalized();
  const auto oracle = test::tilted_cone_oracle();
  for (std::size_t v = 0; v < map_->size(); ++v) {
    if ((map_->grid().center(v) - oracle.reach().center).norm() + 0.05 > 0.45) continue;
    EXPECT_EQ(map_->shape(v).kind, ShapeKind::cone);
    EXPECT_EQ(map_->sfe(v), 0.0f);
    EXPECT_LT(std::acos(map_->shape(v).axis.dot(axis)), 6.0 * std::numbers::pi / 180);
    EXPECT_NEAR(map_->reachability_index(v), spheres_->reachability_index(v), 1e-4);
  }
  // Index D = 100 R / n, here for n = 100 the count itself.
  const std::int64_t best = map_->most_reachable_voxel();
  ASSERT_GE(best, 0);
  EXPECT_EQ(map_->reachability_index(static_cast<std::size_t>(best)),
            static_cast<float>(spheres_->reachable_count(static_cast<std::size_t>(best))));
  EXPECT_GE(map_->mean_sfe(), 0.0);
  EXPECT_GT(map_->nonempty_voxels(), 0u);
}

TEST_F(CapabilityMapTest, SampleFramesGetTheirOwnAnswer) {
  // A frame exactly at a sphere point of voxel v (z towards the centre) is looked up in v, so on
  // voxels fitted with SFE 0 the map answers what the sphere map recorded for that point.
  std::size_t checked = 0;
  for (std::size_t v = 0; v < map_->size(); ++v) {
    if (map_->shape(v).kind == ShapeKind::empty || map_->sfe(v) != 0.0f) continue;
    for (int i = 0; i < spheres_->points(); i += 7) {
      const Eigen::Vector3d& z = spheres_->directions()[static_cast<std::size_t>(i)];
      Eigen::Isometry3d tip = Eigen::Isometry3d::Identity();
      tip.linear() = tcp_rotations(z, 4)[1];
      tip.translation() = map_->grid().center(v) - 0.05 * z;
      const CapabilityAnswer answer = map_->query(tip);
      EXPECT_EQ(answer.voxel, static_cast<std::int64_t>(v));
      EXPECT_EQ(answer.reachable, spheres_->point_reachable(v, i));
      ++checked;
    }
  }
  EXPECT_GT(checked, 1000u);
}

/// A frame uniform in the grid's cube grown by half a 10 cm voxel, of uniform orientation.
Eigen::Isometry3d frame_around(const VoxelGrid& grid, Rng& rng) {
  Eigen::Isometry3d tip = Eigen::Isometry3d::Identity();
  for (int c = 0; c < 3; ++c)
    tip.translation()[c] =
        grid.origin()[c] - 0.05 + (grid.dims()[c] * grid.edge() + 0.1) * rng.uniform();
  tip.linear() = random_rotation(rng);
  return tip;
}

TEST_F(CapabilityMapTest, SingleVoxelQueryAgreesWithBruteForce) {
  // Brute force: find the voxel by testing every voxel's bounds, then the shape's own
  // angle-based membership test (acos, in double) instead of the flattened float cells.
  const VoxelGrid& grid = map_->grid();
  Rng rng(5);
  const std::size_t samples = test::scaled_count(5000);
  std::size_t reachable = 0;
  for (std::size_t s = 0; s < samples; ++s) {
    const Eigen::Isometry3d tip = frame_around(grid, rng);
    const Eigen::Vector3d z = tip.linear().col(2);
    const Eigen::Vector3d lookup = tip.translation() + 0.05 * z;
    bool expected = false;
    for (std::size_t v = 0; v < grid.size(); ++v) {
      const Eigen::Vector3d low = grid.center(v) - Eigen::Vector3d::Constant(0.05);
      if ((lookup.array() >= low.array()).all() && (lookup.array() < (low.array() + 0.1)).all()) {
        expected = map_->shape(v).contains(z);
        break;
      }
    }
    EXPECT_EQ(map_->reachable_in_voxel(tip), expected) << s;
    reachable += expected;
  }
  EXPECT_GT(reachable, samples / 20);
}

/// The blended query written out from its definition: the 8 voxel centres nearest q found by
/// distance (|q - c| within one edge per axis), trilinear weights 1 - |q - c| / edge per axis,
/// angular margins from the Shape's axis and angle (acos in double), clamped, their sines.
bool brute_force_blend(const CapabilityMap& map, const Eigen::Isometry3d& tip) {
  const VoxelGrid& grid = map.grid();
  const double edge = grid.edge();
  const double m = CapabilityMap::kInterpolationMargin;
  const Eigen::Vector3d z = tip.linear().col(2);
  const Eigen::Vector3d q = tip.translation() + 0.5 * edge * z;
  double blend = 0.0, total_weight = 0.0;
  for (std::size_t v = 0; v < grid.size(); ++v) {
    const Eigen::Vector3d d = (q - grid.center(v)).cwiseAbs() / edge;
    if ((d.array() >= 1.0).any()) continue;
    const double weight = (1.0 - d.x()) * (1.0 - d.y()) * (1.0 - d.z());
    const Shape& shape = map.shape(v);
    const double angle = std::acos(std::clamp(z.dot(shape.axis), -1.0, 1.0));
    double margin = 0.0;
    switch (shape.kind) {
      case ShapeKind::empty:
        margin = -m;
        break;
      case ShapeKind::sphere:
        margin = m;
        break;
      case ShapeKind::cone:
        margin = shape.angle - angle;
        break;
      case ShapeKind::cylinder:
        margin = shape.angle - std::min(angle, std::numbers::pi - angle);
        break;
      case ShapeKind::band:
        margin = shape.angle - std::abs(std::numbers::pi / 2 - angle);
        break;
    }
    blend += weight * std::sin(std::clamp(margin, -m, m));
    total_weight += weight;
  }
  // Centres missing around q (outside the grid) count as empty.
  blend -= (1.0 - total_weight) * std::sin(m);
  return blend >= 0.0;
}

TEST_F(CapabilityMapTest, BlendedQueryAgreesWithBruteForce) {
  const VoxelGrid& grid = map_->grid();
  Rng rng(6);
  // Not scaled under the sanitizers: a few hundred frames may all fall where the blend and the
  // single voxel agree (the check that they differ somewhere then fails).
  const std::size_t samples = 3000;
  std::size_t reachable = 0, differs_from_voxel = 0;
  for (std::size_t s = 0; s < samples; ++s) {
    const Eigen::Isometry3d tip = frame_around(grid, rng);
    const bool expected = brute_force_blend(*map_, tip);
    EXPECT_EQ(map_->reachable(tip), expected) << s;
    EXPECT_EQ(map_->query(tip).reachable, expected) << s;
    reachable += expected;
    differs_from_voxel += expected != map_->reachable_in_voxel(tip);
  }
  EXPECT_GT(reachable, samples / 20);
  EXPECT_GT(differs_from_voxel, 0u);  // the blend is not the single-voxel test
}

TEST(CapabilityMapBlend, HandComputedTwoVoxels) {
  // Voxel 0 (centre x = 0.5): a cone about +z of 0.5 rad; voxel 1 (centre x = 1.5): empty. A frame
  // whose q = p + z / 2 lies at x = 0.5 + t, y = z = 0.5 (on the centres' line) blends
  // (1 - t) sin(min(0.5 - theta, M)) - t sin M, M = 0.3: reachable iff t <= s / (s + sin M),
  // s = sin(min(0.5 - theta, M)), theta the angle of z from +z.
  MapHeader header;
  header.grid = VoxelGrid(Eigen::Vector3d::Zero(), 1.0, {2, 1, 1});
  header.points = 1;
  header.rolls = 1;
  std::vector<Shape> shapes(2);
  shapes[0] = {ShapeKind::cone, Eigen::Vector3d::UnitZ(), 0.5};
  const CapabilityMap map(header, shapes, {50.0f, 0.0f}, {0.0f, 0.0f});
  ASSERT_DOUBLE_EQ(CapabilityMap::kInterpolationMargin, 0.3);
  const auto frame = [](double t, double theta) {
    Eigen::Isometry3d tip = Eigen::Isometry3d::Identity();
    tip.linear() = Eigen::AngleAxisd(theta, Eigen::Vector3d::UnitY()).toRotationMatrix();
    tip.translation() = Eigen::Vector3d(0.5 + t, 0.5, 0.5) - 0.5 * tip.linear().col(2);
    return tip;
  };
  // theta = 0: margin min(0.5, 0.3) = 0.3, limit t = 0.5.
  EXPECT_TRUE(map.reachable(frame(0.45, 0.0)));
  EXPECT_FALSE(map.reachable(frame(0.55, 0.0)));
  EXPECT_TRUE(map.reachable_in_voxel(frame(0.45, 0.0)));
  // theta = 0.4: s = sin 0.1, limit t = 0.0998 / (0.0998 + 0.2955) = 0.2525.
  EXPECT_TRUE(map.reachable(frame(0.24, 0.4)));
  EXPECT_FALSE(map.reachable(frame(0.27, 0.4)));
  EXPECT_TRUE(map.reachable_in_voxel(frame(0.3, 0.4)));  // the single voxel says yes
  // theta = 0.6: outside the cone everywhere.
  EXPECT_FALSE(map.reachable(frame(0.0, 0.6)));
  // Towards -x, the missing neighbour outside the grid counts as empty: limit t = -0.2525.
  EXPECT_TRUE(map.reachable(frame(-0.2, 0.4)));
  EXPECT_FALSE(map.reachable(frame(-0.3, 0.4)));
  // Beyond the grid's centres by more than a voxel: nothing.
  EXPECT_FALSE(map.reachable(frame(-1.2, 0.0)));
}

TEST_F(CapabilityMapTest, ErrorSourcesAddUpAndMatchTheEvaluation) {
  const auto oracle = test::tilted_cone_oracle();
  const std::uint64_t samples = test::scaled_count(20000);
  const MapEvaluation evaluation = evaluate_map(*map_, oracle, samples, 11, 2);
  const ErrorBreakdown one = evaluate_error_sources(*map_, *spheres_, oracle, samples, 11, 1);
  const ErrorBreakdown two = evaluate_error_sources(*map_, *spheres_, oracle, samples, 11, 2);
  const AgreementCounts& last = one.stage[ErrorBreakdown::kStages - 1];
  // The last stage is the map itself, on the same frames as the evaluation's reach-sphere counts.
  EXPECT_EQ(last.samples, evaluation.reach_sphere.samples);
  EXPECT_EQ(last.agree, evaluation.reach_sphere.agree);
  EXPECT_EQ(last.false_positives, evaluation.reach_sphere.false_positives);
  EXPECT_EQ(last.false_negatives, evaluation.reach_sphere.false_negatives);
  EXPECT_EQ(one.stage[0].agree, one.stage[0].samples);
  // The cone oracle ignores the roll: the rolls stage changes nothing.
  EXPECT_EQ(one.step[1].agree, one.step[1].samples);
  for (std::size_t k = 0; k < ErrorBreakdown::kStages; ++k) {
    EXPECT_EQ(one.stage[k].samples, last.samples);
    EXPECT_EQ(one.stage[k].agree + one.stage[k].false_positives + one.stage[k].false_negatives,
              one.stage[k].samples);
    EXPECT_EQ(one.stage[k].agree, two.stage[k].agree) << k;
    EXPECT_EQ(one.step[k].agree, two.step[k].agree) << k;
    // A stage can differ from the exact answer at most by the steps that led to it.
    if (k > 0) {
      EXPECT_LE(one.stage[k].samples - one.stage[k].agree,
                one.stage[k - 1].samples - one.stage[k - 1].agree + one.step[k].samples -
                    one.step[k].agree);
    }
  }
  // A sphere map of other settings is refused.
  MapSettings other = coarse_settings();
  other.rolls = 2;
  const ReachabilitySphereMap foreign = build_sphere_map(oracle, other);
  EXPECT_THROW(evaluate_error_sources(*map_, foreign, oracle, 10), InputError);
}

TEST_F(CapabilityMapTest, HandQueryAppliesTheMountTransform) {
  Eigen::Isometry3d flange_in_hand = Eigen::Isometry3d::Identity();
  flange_in_hand.translate(Eigen::Vector3d(0.0, 0.02, -0.11));
  flange_in_hand.rotate(Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()));
  const HandReachabilityQuery query(*map_, flange_in_hand);
  Rng rng(9);
  for (int s = 0; s < 2000; ++s) {
    Eigen::Isometry3d hand = Eigen::Isometry3d::Identity();
    hand.translation() =
        test::tilted_cone_oracle().reach().center +
        0.4 * Eigen::Vector3d(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1));
    hand.linear() = random_rotation(rng);
    // The flange frame by explicit composition: R = R_h R_f, p = p_h + R_h p_f.
    Eigen::Isometry3d flange = Eigen::Isometry3d::Identity();
    flange.linear() = hand.linear() * flange_in_hand.linear();
    flange.translation() = hand.translation() + hand.linear() * flange_in_hand.translation();
    EXPECT_EQ(query.reachable(hand), map_->reachable(flange));
  }
}

TEST_F(CapabilityMapTest, EvaluationCountsAreConsistentAndDeterministic) {
  const auto oracle = test::tilted_cone_oracle();
  const MapEvaluation one = evaluate_map(*map_, oracle, test::scaled_count(50000), 42, 1);
  const MapEvaluation two = evaluate_map(*map_, oracle, test::scaled_count(50000), 42, 2);
  EXPECT_EQ(one.cube.samples, test::scaled_count(50000));
  EXPECT_EQ(one.cube.agree + one.cube.false_positives + one.cube.false_negatives, one.cube.samples);
  EXPECT_EQ(one.cube.agree, two.cube.agree);
  EXPECT_EQ(one.cube.false_positives, two.cube.false_positives);
  EXPECT_EQ(one.reach_sphere.samples, two.reach_sphere.samples);
  // The cone oracle is what the map represents: errors only at the ball's rim and at the cone's
  // sampled edge, so agreement is far above chance.
  EXPECT_GT(one.cube.agreement(), 0.9);
  EXPECT_GT(one.cube.ik_reachable, 0u);
  // Ball volume / cube volume = (4/3) pi 0.45^3 / 1.1^3 = 0.287.
  EXPECT_NEAR(static_cast<double>(one.reach_sphere.samples) / static_cast<double>(one.cube.samples),
              0.287, 0.02);
}

// An oracle that misses every other reachable frame on its first look and finds it on the
// second: the evaluation asks the second look where the map says reachable, so the map's false
// positives are the true oracle's, and the oracle's misses show only as the second-look count.
TEST_F(CapabilityMapTest, EvaluationAsksTheSecondLookWhereTheMapSaysReachable) {
  class Forgetful final : public ReachabilityOracle {
   public:
    explicit Forgetful(const ReachabilityOracle& truth) : truth_(truth) {}
    bool reachable(const Eigen::Isometry3d& tip) const override {
      return truth_.reachable(tip) &&
             tip.translation().x() * 1e4 - std::floor(tip.translation().x() * 1e4) < 0.5;
    }
    bool reachable_on_second_look(const Eigen::Isometry3d& tip) const override {
      return truth_.reachable(tip);
    }
    ReachSphere reach() const override { return truth_.reach(); }
    OracleDescription description() const override { return truth_.description(); }

   private:
    const ReachabilityOracle& truth_;
  };
  const auto truth = test::tilted_cone_oracle();
  const Forgetful forgetful(truth);
  const std::uint64_t samples = test::scaled_count(20000);
  const MapEvaluation exact = evaluate_map(*map_, truth, samples, 5, 2);
  const MapEvaluation second = evaluate_map(*map_, forgetful, samples, 5, 2);
  EXPECT_EQ(exact.cube.second_look, 0u);
  EXPECT_EQ(second.cube.false_positives, exact.cube.false_positives);
  EXPECT_EQ(second.reach_sphere.false_positives, exact.reach_sphere.false_positives);
  // Where the map says no, the first look's misses stay (the second look is not asked there).
  EXPECT_LE(second.cube.false_negatives, exact.cube.false_negatives);
  EXPECT_GT(second.cube.second_look, exact.cube.samples / 50);
  EXPECT_GT(second.reach_sphere.second_look, 0u);
  // The default second look finds nothing.
  EXPECT_FALSE(truth.reachable_on_second_look(Eigen::Isometry3d::Identity()));
}

TEST(RandomRotation, UniformOverSO3) {
  // For uniform rotations the z-axis is uniform on the sphere: E[z_z] = 0, E[z_z^2] = 1/3.
  Rng rng(1);
  double sum = 0.0;
  double sum_squares = 0.0;
  const int n = static_cast<int>(test::scaled_count(200000));
  for (int i = 0; i < n; ++i) {
    const Eigen::Matrix3d r = random_rotation(rng);
    ASSERT_NEAR(r.determinant(), 1.0, 1e-9);
    sum += r(2, 2);
    sum_squares += r(2, 2) * r(2, 2);
  }
  EXPECT_NEAR(sum / n, 0.0, 5.0 / std::sqrt(3.0 * n));
  EXPECT_NEAR(sum_squares / n, 1.0 / 3.0, 5.0 * 0.3 / std::sqrt(n));
}

}  // namespace
}  // namespace graspmap
