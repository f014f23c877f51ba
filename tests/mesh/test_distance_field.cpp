#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "graspmap/core/error.hpp"
#include "graspmap/core/random.hpp"
#include "graspmap/mesh/builtin_objects.hpp"
#include "graspmap/mesh/distance_field.hpp"
#include "graspmap/mesh/surface_locator.hpp"
#include "mesh_fixtures.hpp"

namespace graspmap {
namespace {

/// Exact signed distance to the unit cube [0,1]^3.
double cube_distance(const Eigen::Vector3d& p) {
  const Eigen::Vector3d q =
      (p - Eigen::Vector3d::Constant(0.5)).cwiseAbs() - Eigen::Vector3d::Constant(0.5);
  return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0);
}

/// The former build (before issue 23): every face's exact distance at every node of its box
/// grown by the band, the minimum kept. Exact within the band, and O(faces x band volume): kept
/// here as the reference the propagated field must match.
std::vector<double> band_reference(const TriangleMesh& mesh, const SignedDistanceField& field) {
  const Eigen::Vector3d origin = field.grid_bounds().min();
  const double h = field.spacing(), band = field.band();
  const std::size_t dims[3] = {field.dims(0), field.dims(1), field.dims(2)};
  std::vector<double> nearest(dims[0] * dims[1] * dims[2], band);
  for (std::size_t f = 0; f < mesh.num_faces(); ++f) {
    const Eigen::Vector3d &a = mesh.corner(f, 0), &b = mesh.corner(f, 1), &c = mesh.corner(f, 2);
    std::size_t lo[3], hi[3];
    for (int k = 0; k < 3; ++k) {
      lo[k] = static_cast<std::size_t>(
          std::max(0.0, std::ceil((std::min({a[k], b[k], c[k]}) - band - origin[k]) / h)));
      hi[k] = static_cast<std::size_t>(
          std::min(static_cast<double>(dims[k] - 1),
                   std::floor((std::max({a[k], b[k], c[k]}) + band - origin[k]) / h)));
    }
    for (std::size_t z = lo[2]; z <= hi[2]; ++z)
      for (std::size_t y = lo[1]; y <= hi[1]; ++y)
        for (std::size_t x = lo[0]; x <= hi[0]; ++x) {
          const Eigen::Vector3d p =
              origin + h * Eigen::Vector3d(static_cast<double>(x), static_cast<double>(y),
                                           static_cast<double>(z));
          double& value = nearest[(z * dims[1] + y) * dims[0] + x];
          value = std::min(value, (closest_point_on_triangle(p, a, b, c) - p).norm());
        }
  }
  return nearest;
}

/// Largest |stored| - reference over the nodes, and the count of nodes that differ by more than
/// float rounding.
std::pair<double, std::size_t> compare_with_reference(const TriangleMesh& mesh,
                                                      const SignedDistanceField& field) {
  const std::vector<double> reference = band_reference(mesh, field);
  double worst = 0.0;
  std::size_t differing = 0;
  for (std::size_t z = 0; z < field.dims(2); ++z)
    for (std::size_t y = 0; y < field.dims(1); ++y)
      for (std::size_t x = 0; x < field.dims(0); ++x) {
        const double expected = reference[(z * field.dims(1) + y) * field.dims(0) + x];
        const double error = std::abs(std::abs(field.node_value(x, y, z)) -
                                      static_cast<double>(static_cast<float>(expected)));
        worst = std::max(worst, error);
        if (error > 0.0) ++differing;
      }
  return {worst, differing};
}

// The per-node build (issue 23) against the former per-face band build, node by node: both
// take the minimum of the same exact distances, so every value is bit-identical, on every
// built-in object (the mug's thin walls and handle, the martini's stem) and the cube.
TEST(DistanceField, PerNodeBuildEqualsTheFormerBandBuild) {
#if defined(GRASPMAP_SANITIZED_BUILD)
  // The reference build costs faces x band volume: minutes under the sanitizers for all five.
  const std::vector<std::string> objects = {"mug"};
  const int resolution = 24;
#else
  const std::vector<std::string> objects = {"sphere", "primitive", "mug", "martini", "banana"};
  const int resolution = 0;
#endif
  for (const std::string& object : objects) {
    const TriangleMesh mesh = make_builtin_object(object, resolution);
    const SignedDistanceField field(mesh);
    const auto [worst, differing] = compare_with_reference(mesh, field);
    EXPECT_EQ(worst, 0.0) << object << ": " << differing << " of " << field.num_nodes()
                          << " nodes differ";
  }
  const TriangleMesh cube = test::unit_cube();
  const SignedDistanceField field(cube, {0.02, 0.2, 2'000'000});
  EXPECT_EQ(compare_with_reference(cube, field).first, 0.0);
}

TEST(DistanceField, CubeMatchesTheExactSignedDistance) {
  const TriangleMesh cube = test::unit_cube();
  DistanceFieldOptions options;
  options.spacing = 0.02;
  options.band = 0.2;
  const SignedDistanceField field(cube, options);
  EXPECT_TRUE(field.is_signed());
  Rng rng(3);
  int inside = 0;
  for (int i = 0; i < 2000; ++i) {
    const Eigen::Vector3d p(rng.uniform(-0.15, 1.15), rng.uniform(-0.15, 1.15),
                            rng.uniform(-0.15, 1.15));
    const double exact = cube_distance(p);
    if (exact < -0.05) {
      ++inside;
      EXPECT_LT(field.distance(p), 0.0);
    }
    // The signed distance is 1-Lipschitz, so trilinear interpolation is within sqrt(3) h.
    if (std::abs(exact) > field.band() - 2.0 * field.spacing()) continue;  // clamped
    EXPECT_NEAR(field.distance(p), exact, std::sqrt(3.0) * field.spacing()) << p.transpose();
  }
  EXPECT_GT(inside, 500);
}

TEST(DistanceField, SphereGradientPointsOutward) {
  const TriangleMesh sphere = make_builtin_object("sphere");  // radius 0.04 m
  const SignedDistanceField field(sphere);
  Rng rng(5);
  for (int i = 0; i < 500; ++i) {
    Eigen::Vector3d direction(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1));
    if (direction.norm() < 0.1) continue;
    direction.normalize();
    const double radius = rng.uniform(0.04 - field.band(), 0.04 + field.band());
    const Eigen::Vector3d p = radius * direction;
    Eigen::Vector3d gradient;
    const double d = field.distance(p, gradient);
    // Tessellation (under 0.1 mm at this resolution) plus interpolation error.
    if (std::abs(radius - 0.04) > field.band() - 2.0 * field.spacing()) continue;  // clamped
    EXPECT_NEAR(d, radius - 0.04, std::sqrt(3.0) * field.spacing() + 1e-4);
    if (std::abs(radius - 0.04) > 2.0 * field.spacing()) {
      EXPECT_GT(gradient.normalized().dot(direction), 0.9) << p.transpose();
      EXPECT_NEAR(gradient.norm(), 1.0, 0.2);
    }
  }
}

TEST(DistanceField, ThinWallsOfTheMugAreSeen) {
  const TriangleMesh mug = make_builtin_object("mug");
  const SignedDistanceField field(mug);
  const SurfaceLocator locator(mug);
  Rng rng(11);
  const Eigen::AlignedBox3d box = field.grid_bounds();
  for (int i = 0; i < 1000; ++i) {
    Eigen::Vector3d p;
    for (int k = 0; k < 3; ++k) p[k] = rng.uniform(box.min()[k], box.max()[k]);
    const double exact = locator.closest(p).distance;
    if (exact > field.band() - 2.0 * field.spacing()) continue;  // clamped region
    EXPECT_NEAR(std::abs(field.distance(p)), exact, std::sqrt(3.0) * field.spacing());
  }
}

TEST(DistanceField, BuiltInTheLocatorsHierarchyEqualsItsOwnBuild) {
  for (const char* name : {"mug", "martini"}) {
    SCOPED_TRACE(name);
    const TriangleMesh mesh = make_builtin_object(name);
    const SurfaceLocator locator(mesh);
    const SignedDistanceField own(mesh);
    const SignedDistanceField shared(locator);
    ASSERT_EQ(own.spacing(), shared.spacing());
    ASSERT_TRUE(own.grid_bounds().isApprox(shared.grid_bounds(), 0.0));
    Rng rng(5);
    const Eigen::AlignedBox3d box = own.grid_bounds();
    for (int i = 0; i < 2000; ++i) {
      Eigen::Vector3d p;
      for (int k = 0; k < 3; ++k) p[k] = rng.uniform(box.min()[k], box.max()[k]);
      ASSERT_EQ(own.node_distance(p), shared.node_distance(p));
      ASSERT_EQ(own.distance(p), shared.distance(p));
    }
  }
}

TEST(DistanceField, OpenMeshIsUnsigned) {
  // One square in the plane z = 0 (two triangles): no inside.
  std::vector<Eigen::Vector3d> v = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  std::vector<Face> f = {{0, 1, 2}, {0, 2, 3}};
  const TriangleMesh square(std::move(v), std::move(f));
  DistanceFieldOptions options;
  options.spacing = 0.05;
  options.band = 0.3;
  const SignedDistanceField field(square, options);
  EXPECT_FALSE(field.is_signed());
  EXPECT_NEAR(field.distance({0.5, 0.5, 0.1}), 0.1, 1e-6);
  EXPECT_NEAR(field.distance({0.5, 0.5, -0.1}), 0.1, 1e-6);
}

// The nearest node's value, a screen for callers: within h sqrt(3) / 2 of the exact signed
// distance inside the band (the node itself holds the exact distance, and the distance is
// 1-Lipschitz), the band outside the grid or for NaN.
TEST(DistanceField, NodeDistanceIsWithinHalfADiagonalOfTheExactDistance) {
  const TriangleMesh cube = test::unit_cube();
  DistanceFieldOptions options;
  options.spacing = 0.02;
  options.band = 0.2;
  const SignedDistanceField field(cube, options);
  Rng rng(4);
  for (int i = 0; i < 2000; ++i) {
    const Eigen::Vector3d p(rng.uniform(-0.15, 1.15), rng.uniform(-0.15, 1.15),
                            rng.uniform(-0.15, 1.15));
    const double exact = cube_distance(p);
    if (std::abs(exact) > field.band() - field.spacing()) continue;  // nodes may be clamped
    EXPECT_NEAR(field.node_distance(p), exact, 0.5 * std::sqrt(3.0) * field.spacing() + 1e-6)
        << p.transpose();
  }
  // A node itself: exact (to float precision). The grid starts a band below the cube's corner.
  const Eigen::Vector3d node = Eigen::Vector3d::Constant(-0.2 + 5 * 0.02);
  EXPECT_NEAR(field.node_distance(node), cube_distance(node), 1e-6);
  EXPECT_EQ(field.node_distance({5, 5, 5}), field.band());
  EXPECT_EQ(field.node_distance({std::nan(""), 0.5, 0.5}), field.band());
}

TEST(DistanceField, OutsideTheGridAndNanReportTheBand) {
  const SignedDistanceField field(test::unit_cube(), {0.05, 0.1, 2'000'000});
  Eigen::Vector3d gradient(1, 1, 1);
  EXPECT_EQ(field.distance({5, 5, 5}, gradient), field.band());
  EXPECT_EQ(gradient, Eigen::Vector3d::Zero());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(field.distance({nan, 0.5, 0.5}), field.band());
}

TEST(DistanceField, LargeObjectsGetACoarserGrid) {
  DistanceFieldOptions options;
  options.spacing = 0.001;
  options.band = 0.1;
  options.max_nodes = 20'000;
  const SignedDistanceField field(test::unit_cube(), options);
  EXPECT_LE(field.num_nodes(), options.max_nodes);
  EXPECT_GT(field.spacing(), 0.04);
  EXPECT_NEAR(field.distance({0.5, 0.5, 0.95}), -0.05, std::sqrt(3.0) * field.spacing());
  EXPECT_NEAR(field.distance({0.5, 0.5, 0.5}), -field.band(), 1e-6);  // deep inside: clamped
}

TEST(DistanceField, RejectsBadOptions) {
  const TriangleMesh cube = test::unit_cube();
  EXPECT_THROW(SignedDistanceField(cube, {0.0, 0.1, 1000}), InputError);
  EXPECT_THROW(SignedDistanceField(cube, {0.01, -1.0, 1000}), InputError);
  EXPECT_THROW(SignedDistanceField(cube, {std::nan(""), 0.1, 1000}), InputError);
  EXPECT_THROW(SignedDistanceField(cube, {0.01, 0.1, 2}), InputError);
}

}  // namespace
}  // namespace graspmap
