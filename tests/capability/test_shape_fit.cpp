#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "graspmap/capability/shape_fit.hpp"
#include "graspmap/capability/sphere_sampling.hpp"
#include "graspmap/core/error.hpp"
#include "graspmap/core/random.hpp"

namespace graspmap {
namespace {

constexpr double kDegree = std::numbers::pi / 180.0;

/// Unit vector at angle `degrees` from +z in the xz-plane.
Eigen::Vector3d at_angle(double degrees) {
  return {std::sin(degrees * kDegree), 0.0, std::cos(degrees * kDegree)};
}

double angle_between(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::acos(std::clamp(a.normalized().dot(b.normalized()), -1.0, 1.0));
}

TEST(ShapeFitError, HandComputedConeSweep) {
  // Reachable at 0, 10, 20, 25, 60 degrees from z; unreachable at 30, 40, 90, 180. R = 5.
  // Cone about z with the angle swept over the sorted angles (errors r + v):
  //   up to 0: r=4 v=0 -> 80; 10: 3 -> 60; 20: 2 -> 40; 25: 1 -> 20; 30: 1+1 -> 40;
  //   40: 1+2 -> 60; 60: 0+2 -> 40; 90: 3 -> 60; 180: 4 -> 80.
  // Best SFE = 100 * 1 / 5 = 20, with the angle midway between 25 (last in) and 30 (first out).
  const std::vector<Eigen::Vector3d> directions = {at_angle(0),  at_angle(10), at_angle(20),
                                                   at_angle(25), at_angle(60), at_angle(30),
                                                   at_angle(40), at_angle(90), at_angle(180)};
  const std::vector<std::uint8_t> reachable = {1, 1, 1, 1, 1, 0, 0, 0, 0};
  const ShapeFit cone =
      fit_about_axis(ShapeKind::cone, Eigen::Vector3d::UnitZ(), directions, reachable);
  EXPECT_EQ(cone.shape.kind, ShapeKind::cone);
  EXPECT_DOUBLE_EQ(cone.sfe, 20.0);
  EXPECT_NEAR(cone.shape.angle, 27.5 * kDegree, 1e-9);
  // The same error by the independent path (membership test per direction).
  EXPECT_DOUBLE_EQ(shape_fit_error(cone.shape, directions, reachable), 20.0);
  // The sphere holds everything: the 4 unreachable directions are errors, 100 * 4 / 5 = 80.
  EXPECT_DOUBLE_EQ(shape_fit_error(Shape{ShapeKind::sphere}, directions, reachable), 80.0);
  // An explicit shape: cone of 22 degrees leaves 25 and 60 outside: 100 * 2 / 5 = 40.
  EXPECT_DOUBLE_EQ(shape_fit_error(Shape{ShapeKind::cone, Eigen::Vector3d::UnitZ(), 22 * kDegree},
                                   directions, reachable),
                   40.0);
}

TEST(ShapeFitError, HandComputedCylinderBeatsCone) {
  // Reachable at 0, 10, 170, 175 degrees (both ends of the z axis), unreachable at 60, 90, 120.
  // Cylinder measure min(a, 180 - a): 0, 10, 10, 5 reachable; 60, 90, 60 unreachable: a
  // cylinder of angle (10 + 60) / 2 = 35 degrees separates them, SFE 0.
  // Cone about +z, sorted 0R 10R 60U 90U 120U 170R 175R: best keeps 0 and 10 (r = 2): SFE 50.
  const std::vector<Eigen::Vector3d> directions = {at_angle(0),   at_angle(10), at_angle(170),
                                                   at_angle(175), at_angle(60), at_angle(90),
                                                   at_angle(120)};
  const std::vector<std::uint8_t> reachable = {1, 1, 1, 1, 0, 0, 0};
  const ShapeFit cylinder =
      fit_about_axis(ShapeKind::cylinder, Eigen::Vector3d::UnitZ(), directions, reachable);
  EXPECT_DOUBLE_EQ(cylinder.sfe, 0.0);
  EXPECT_NEAR(cylinder.shape.angle, 35.0 * kDegree, 1e-9);
  const ShapeFit cone =
      fit_about_axis(ShapeKind::cone, Eigen::Vector3d::UnitZ(), directions, reachable);
  EXPECT_DOUBLE_EQ(cone.sfe, 50.0);
  // Band about z: measure |90 - a| = 90, 80, 80, 85 reachable vs 30, 0, 30: the band must hold
  // all 7 to hold any reachable one: errors 3 -> SFE 75.
  const ShapeFit band =
      fit_about_axis(ShapeKind::band, Eigen::Vector3d::UnitZ(), directions, reachable);
  EXPECT_DOUBLE_EQ(band.sfe, 75.0);
  // With free axes a perfect fit exists: this cylinder, or equally a wide cone about -x (the
  // unreachable directions lie within 30 degrees of +x, the reachable ones at least 80 from it).
  EXPECT_DOUBLE_EQ(fit_shape(directions, reachable).sfe, 0.0);
}

TEST(ShapeFitError, EmptyAndFullSets) {
  const auto directions = golden_spiral_directions(50);
  const std::vector<std::uint8_t> none(50, 0);
  const std::vector<std::uint8_t> all(50, 1);
  EXPECT_EQ(fit_shape(directions, none).shape.kind, ShapeKind::empty);
  const ShapeFit full = fit_shape(directions, all);
  EXPECT_EQ(full.shape.kind, ShapeKind::sphere);
  EXPECT_DOUBLE_EQ(full.sfe, 0.0);
  EXPECT_THROW(fit_shape(directions, std::vector<std::uint8_t>(49, 1)), InputError);
}

/// A direction set reachable inside a known shape: the fit must find that shape with SFE 0 and
/// recover its axis and angle to within the sampling resolution.
void expect_recovers(const Shape& truth, int n) {
  const auto directions = golden_spiral_directions(n);
  std::vector<std::uint8_t> reachable;
  for (const auto& d : directions) reachable.push_back(truth.contains(d));
  const ShapeFit fit = fit_shape(directions, reachable);
  SCOPED_TRACE(std::string(shape_name(truth.kind)) + " angle " +
               std::to_string(truth.angle / kDegree));
  EXPECT_EQ(fit.shape.kind, truth.kind);
  EXPECT_DOUBLE_EQ(fit.sfe, 0.0);
  EXPECT_DOUBLE_EQ(shape_fit_error(fit.shape, directions, reachable), 0.0);
  // Point spacing on the sphere is about sqrt(4 pi / n) rad (6.4 degrees for n = 1000): the axis
  // and the opening angle are determined to a fraction of it.
  double axis_error = angle_between(fit.shape.axis, truth.axis);
  if (truth.kind != ShapeKind::cone)
    axis_error = std::min(axis_error, std::numbers::pi - axis_error);
  EXPECT_LT(axis_error, 3.0 * kDegree);
  EXPECT_NEAR(fit.shape.angle, truth.angle, 4.0 * kDegree);
}

TEST(ShapeFit, RecoversSyntheticCones) {
  Rng rng(7);
  for (double degrees : {25.0, 50.0, 80.0, 110.0, 150.0}) {
    const Eigen::Vector3d axis =
        Eigen::Vector3d(rng.normal(), rng.normal(), rng.normal()).normalized();
    expect_recovers(Shape{ShapeKind::cone, axis, degrees * kDegree}, 1000);
  }
}

TEST(ShapeFit, RecoversSyntheticCylindersAndBands) {
  Rng rng(11);
  for (double degrees : {20.0, 45.0, 70.0}) {
    const Eigen::Vector3d axis =
        Eigen::Vector3d(rng.normal(), rng.normal(), rng.normal()).normalized();
    expect_recovers(Shape{ShapeKind::cylinder, axis, degrees * kDegree}, 1000);
    expect_recovers(Shape{ShapeKind::band, axis, degrees * kDegree}, 1000);
  }
}

TEST(ShapeFit, SweepIsTheBestThresholdAndMatchesTheMembershipTest) {
  // Independent check of the sorted sweep: for random reachability sets and axes, its SFE equals
  // the least SFE found by testing every candidate angle (none inside: SFE 100; each direction's
  // own angle, inclusive) with Shape::contains, and its shape has exactly the SFE it reports.
  const auto directions = golden_spiral_directions(60);
  Rng rng(3);
  for (int trial = 0; trial < 200; ++trial) {
    std::vector<std::uint8_t> reachable;
    for (std::size_t i = 0; i < directions.size(); ++i) reachable.push_back(rng.uniform() < 0.4);
    reachable[0] = 1;
    const Eigen::Vector3d axis =
        Eigen::Vector3d(rng.normal(), rng.normal(), rng.normal()).normalized();
    for (ShapeKind kind : {ShapeKind::cone, ShapeKind::cylinder, ShapeKind::band}) {
      const ShapeFit fit = fit_about_axis(kind, axis, directions, reachable);
      EXPECT_NEAR(shape_fit_error(fit.shape, directions, reachable), fit.sfe, 1e-9);
      double brute = 100.0;
      for (const auto& d : directions) {
        const double theta = angle_between(d, axis);
        const double measure = kind == ShapeKind::cone ? theta
                               : kind == ShapeKind::cylinder
                                   ? std::min(theta, std::numbers::pi - theta)
                                   : std::abs(std::numbers::pi / 2 - theta);
        brute = std::min(brute,
                         shape_fit_error(Shape{kind, axis, measure + 1e-9}, directions, reachable));
      }
      EXPECT_NEAR(fit.sfe, brute, 1e-9) << shape_name(kind) << " trial " << trial;
    }
  }
}

TEST(ShapeFit, CandidateAxesIncludeTheMeanAndPrincipalAxes) {
  // Directions spread in the xy-plane only: the second-moment matrix has eigenvalue 0 along z,
  // so +-z must be among the candidates (the band axis).
  std::vector<Eigen::Vector3d> directions;
  for (int k = 0; k < 12; ++k)
    directions.emplace_back(std::cos(k * std::numbers::pi / 6), std::sin(k * std::numbers::pi / 6),
                            0.0);
  const std::vector<std::uint8_t> reachable(12, 1);
  const auto axes = candidate_axes(directions, reachable);
  bool has_z = false;
  for (const auto& a : axes) has_z |= std::abs(std::abs(a.z()) - 1.0) < 1e-9;
  EXPECT_TRUE(has_z);
  for (const auto& a : axes) EXPECT_NEAR(a.norm(), 1.0, 1e-12);
}

}  // namespace
}  // namespace graspmap
