// The friction pyramid and the primitive wrenches follow DESIGN.md's conventions exactly.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "graspmap/core/error.hpp"
#include "graspmap/wrench/contact.hpp"
#include "graspmap/wrench/wrench_set.hpp"

namespace graspmap {
namespace {

// n = (0,0,1): |n.x| < 0.9 so a = (1,0,0); t1 = normalize(a x n) = (1,0,0) x (0,0,1) = (0,-1,0);
// t2 = n x t1 = (0,0,1) x (0,-1,0) = (1,0,0). Edge j = n + mu (cos(2 pi j/m) t1 + sin(2 pi j/m)
// t2).
TEST(FrictionCone, TangentBasisFollowsTheConvention) {
  Eigen::Vector3d t1, t2;
  tangent_basis(Eigen::Vector3d::UnitZ(), t1, t2);
  EXPECT_NEAR((t1 - Eigen::Vector3d(0, -1, 0)).norm(), 0.0, 1e-15);
  EXPECT_NEAR((t2 - Eigen::Vector3d(1, 0, 0)).norm(), 0.0, 1e-15);
  // n = (1,0,0): |n.x| >= 0.9 so a = (0,1,0); t1 = (0,1,0) x (1,0,0) = (0,0,-1);
  // t2 = (1,0,0) x (0,0,-1) = (0,1,0).
  tangent_basis(Eigen::Vector3d::UnitX(), t1, t2);
  EXPECT_NEAR((t1 - Eigen::Vector3d(0, 0, -1)).norm(), 0.0, 1e-15);
  EXPECT_NEAR((t2 - Eigen::Vector3d(0, 1, 0)).norm(), 0.0, 1e-15);
}

TEST(FrictionCone, PyramidEdgesHaveUnitNormalComponentAndSpanTheCone) {
  const FrictionModel friction{.mu = 0.7, .edges = 5};
  const Eigen::Vector3d n = Eigen::Vector3d(0.3, -0.5, 0.8).normalized();
  std::vector<Eigen::Vector3d> edges(5);
  friction_pyramid(n, friction, edges);
  Eigen::Vector3d t1, t2;
  tangent_basis(n, t1, t2);
  for (int j = 0; j < 5; ++j) {
    EXPECT_NEAR(edges[j].dot(n), 1.0, 1e-14);
    // Tangential part mu (cos, sin): length mu, angle 2 pi j / m from t1.
    const Eigen::Vector3d tangential = edges[j] - n;
    EXPECT_NEAR(tangential.norm(), 0.7, 1e-14);
    const double angle = 2.0 * std::numbers::pi * j / 5;
    EXPECT_NEAR(tangential.dot(t1), 0.7 * std::cos(angle), 1e-14);
    EXPECT_NEAR(tangential.dot(t2), 0.7 * std::sin(angle), 1e-14);
  }
}

// w = [f ; (p - c) x f / rho] with f the pyramid edge of the inward normal -outward.
TEST(FrictionCone, PrimitiveWrenchesAreForceAndScaledTorque) {
  const FrictionModel friction{.mu = 0.5, .edges = 8};
  const TorqueReference reference{Eigen::Vector3d(0.1, 0.2, 0.3), 2.0};
  const Contact contact{Eigen::Vector3d(1.0, 0.2, 0.3), Eigen::Vector3d::UnitX(), 0};
  std::vector<Wrench> wrenches;
  primitive_wrenches(std::span(&contact, 1), friction, reference, wrenches);
  ASSERT_EQ(wrenches.size(), 8u);
  std::vector<Eigen::Vector3d> edges(8);
  friction_pyramid(-Eigen::Vector3d::UnitX(), friction, edges);
  for (int j = 0; j < 8; ++j) {
    EXPECT_NEAR((wrenches[j].head<3>() - edges[j]).norm(), 0.0, 1e-15);
    // p - c = (0.9, 0, 0): torque = (0.9,0,0) x f / 2 = (0, -0.9 f_z, 0.9 f_y) / 2.
    const Eigen::Vector3d torque(0.0, -0.45 * edges[j].z(), 0.45 * edges[j].y());
    EXPECT_NEAR((wrenches[j].tail<3>() - torque).norm(), 0.0, 1e-15);
  }
}

TEST(FrictionCone, RejectsBadFrictionModels) {
  EXPECT_THROW((FrictionModel{.mu = -0.1, .edges = 8}.validate()), InputError);
  EXPECT_THROW((FrictionModel{.mu = std::nan(""), .edges = 8}.validate()), InputError);
  EXPECT_THROW((FrictionModel{.mu = 0.5, .edges = 2}.validate()), InputError);
  EXPECT_NO_THROW((FrictionModel{.mu = 0.0, .edges = 3}.validate()));
}

}  // namespace
}  // namespace graspmap
