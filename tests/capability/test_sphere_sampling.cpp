#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "graspmap/capability/sphere_sampling.hpp"
#include "graspmap/core/error.hpp"

namespace graspmap {
namespace {

TEST(GoldenSpiral, UnitVectorsWithZUniformlySpaced) {
  const auto directions = golden_spiral_directions(200);
  ASSERT_EQ(directions.size(), 200u);
  for (std::size_t i = 0; i < directions.size(); ++i) {
    EXPECT_NEAR(directions[i].norm(), 1.0, 1e-12);
    // z_i = 1 - dz/2 - i dz with dz = 2/200 (ALGORITHMS.md).
    EXPECT_NEAR(directions[i].z(), 1.0 - 0.005 - 0.01 * static_cast<double>(i), 1e-12);
  }
  // z is symmetric about 0, so the z components cancel exactly.
  double z_sum = 0.0;
  for (const auto& d : directions) z_sum += d.z();
  EXPECT_NEAR(z_sum, 0.0, 1e-9);
}

TEST(GoldenSpiral, EveryPointHasANeighbourAtTheExpectedSpacing) {
  // n points on the unit sphere leave 4 pi / n of area each; a hexagonal packing with that area
  // per point has spacing d = sqrt(8 pi / (sqrt(3) n)) (area per point sqrt(3)/2 d^2). The spiral's
  // cells are irregular hexagons of that area, so each nearest neighbour is a bit closer than d
  // (0.81 d to 0.92 d for these n), never farther: no gaps, no clumps.
  for (int n : {50, 200, 1000}) {
    const auto directions = golden_spiral_directions(n);
    const double expected = std::sqrt(8.0 * std::numbers::pi / (std::sqrt(3.0) * n));
    double sum = 0.0;
    for (std::size_t i = 0; i < directions.size(); ++i) {
      double nearest = 1e9;
      for (std::size_t j = 0; j < directions.size(); ++j)
        if (i != j) nearest = std::min(nearest, (directions[i] - directions[j]).norm());
      EXPECT_GT(nearest, 0.75 * expected) << "n " << n << " point " << i;
      EXPECT_LT(nearest, 1.0 * expected) << "n " << n << " point " << i;
      sum += nearest;
    }
    EXPECT_GT(sum / n, 0.8 * expected) << "n " << n;
    EXPECT_LT(sum / n, 0.95 * expected) << "n " << n;
  }
}

TEST(GoldenSpiral, CapsHoldPointsInProportionToTheirArea) {
  // Archimedes: a cap of height h holds the fraction h / 2 of the sphere's area; the spiral's z
  // values are uniform, so a cap z >= 1 - h with h = 2k/n holds exactly k points.
  const int n = 300;
  const auto directions = golden_spiral_directions(n);
  for (int k : {1, 10, 75, 150, 299}) {
    const double h = 2.0 * k / n;
    int inside = 0;
    for (const auto& d : directions) inside += d.z() >= 1.0 - h;
    EXPECT_EQ(inside, k);
  }
}

TEST(GoldenSpiral, RefusesEmptySphere) {
  EXPECT_THROW(golden_spiral_directions(0), InputError);
}

TEST(TcpRotations, RightHandedFramesAboutTheApproachAxis) {
  for (const Eigen::Vector3d& approach :
       {Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0.95, 0.3, 0.1),
        Eigen::Vector3d(-0.3, 0.2, -0.93)}) {
    const auto rotations = tcp_rotations(approach, 8);
    ASSERT_EQ(rotations.size(), 8u);
    const Eigen::Vector3d z = approach.normalized();
    for (int k = 0; k < 8; ++k) {
      const Eigen::Matrix3d& r = rotations[static_cast<std::size_t>(k)];
      EXPECT_NEAR((r.transpose() * r - Eigen::Matrix3d::Identity()).norm(), 0.0, 1e-12);
      EXPECT_NEAR(r.determinant(), 1.0, 1e-12);
      EXPECT_NEAR((r.col(2) - z).norm(), 0.0, 1e-12);
      // Roll k is roll 0 turned about its own z by 2 pi k / 8.
      const Eigen::Matrix3d expected =
          rotations[0] *
          Eigen::AngleAxisd(2.0 * std::numbers::pi * k / 8.0, Eigen::Vector3d::UnitZ())
              .toRotationMatrix();
      EXPECT_NEAR((r - expected).norm(), 0.0, 1e-12);
    }
    // x0 is perpendicular to the helper axis: (1,0,0) unless the approach is nearly along x.
    const Eigen::Vector3d helper =
        std::abs(z.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
    EXPECT_NEAR(rotations[0].col(0).dot(helper), 0.0, 1e-12);
  }
  EXPECT_THROW(tcp_rotations(Eigen::Vector3d::UnitZ(), 0), InputError);
}

}  // namespace
}  // namespace graspmap
