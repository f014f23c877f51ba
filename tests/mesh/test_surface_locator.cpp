#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include <Eigen/Geometry>

#include "graspmap/mesh/builtin_objects.hpp"
#include "graspmap/mesh/surface_locator.hpp"
#include "mesh_fixtures.hpp"
#include "test_support.hpp"

namespace graspmap {
namespace {

/// The nearest surface point by a scan of every face (ascending: ties keep the lower index).
SurfacePoint brute_force_nearest(const TriangleMesh& mesh, const Eigen::Vector3d& p) {
  SurfacePoint best;
  best.distance = std::numeric_limits<double>::infinity();
  for (std::size_t f = 0; f < mesh.num_faces(); ++f) {
    const Eigen::Vector3d q =
        closest_point_on_triangle(p, mesh.corner(f, 0), mesh.corner(f, 1), mesh.corner(f, 2));
    const double d = (q - p).norm();
    if (d < best.distance) best = {q, f, d};
  }
  return best;
}

TEST(ClosestPoint, TriangleRegions) {
  const Eigen::Vector3d a(0, 0, 0), b(1, 0, 0), c(0, 1, 0);
  // Above the interior: the orthogonal projection.
  EXPECT_TRUE(
      closest_point_on_triangle({0.2, 0.3, 5}, a, b, c).isApprox(Eigen::Vector3d(0.2, 0.3, 0)));
  // Beyond a vertex: the vertex.
  EXPECT_TRUE(closest_point_on_triangle({-1, -1, 1}, a, b, c).isApprox(a));
  EXPECT_TRUE(closest_point_on_triangle({3, -0.5, 0}, a, b, c).isApprox(b));
  // Beyond the hypotenuse x + y = 1: the foot on it, (1,1,0) -> (0.5, 0.5, 0).
  EXPECT_TRUE(closest_point_on_triangle({1, 1, 0}, a, b, c).isApprox(Eigen::Vector3d(0.5, 0.5, 0)));
  // Beyond edge ab (y < 0, 0 < x < 1): the foot (x, 0, 0).
  EXPECT_TRUE(
      closest_point_on_triangle({0.4, -2, 1}, a, b, c).isApprox(Eigen::Vector3d(0.4, 0, 0)));
}

TEST(ClosestPoint, LocatorAgreesWithBruteForce) {
  for (const char* name : {"mug", "banana"}) {
    SCOPED_TRACE(name);
    const TriangleMesh mesh = make_builtin_object(name);
    const SurfaceLocator locator(mesh);
    Rng rng(17);
    const Eigen::AlignedBox3d box = mesh.bounds();
    for (int i = 0; i < 300; ++i) {
      // Points in a box 50 % larger than the object's, so some lie far outside.
      Eigen::Vector3d p;
      for (int k = 0; k < 3; ++k)
        p[k] =
            rng.uniform(box.min()[k] - 0.5 * box.sizes()[k], box.max()[k] + 0.5 * box.sizes()[k]);
      double best = std::numeric_limits<double>::infinity();
      for (std::size_t f = 0; f < mesh.num_faces(); ++f)
        best = std::min(best, (closest_point_on_triangle(p, mesh.corner(f, 0), mesh.corner(f, 1),
                                                         mesh.corner(f, 2)) -
                               p)
                                  .norm());
      const SurfacePoint found = locator.closest(p);
      ASSERT_NEAR(found.distance, best, 1e-15);
      EXPECT_NEAR((found.point - p).norm(), best, 1e-15);
      const auto within = locator.closest_within(p, 0.01);
      EXPECT_EQ(within.has_value(), best <= 0.01);
    }
  }
}

TEST(ClosestPoint, NearSurfacePointsAgreeWithBruteForceIncludingTheFace) {
  // The robustness test's queries: a surface point moved up to 3 mm along its tangent plane.
  for (const char* name : {"mug", "martini", "sphere"}) {
    SCOPED_TRACE(name);
    const TriangleMesh mesh = make_builtin_object(name);
    const SurfaceLocator locator(mesh);
    Rng rng(29);
    for (int i = 0; i < 400; ++i) {
      const std::size_t face = rng.below(mesh.num_faces());
      const Eigen::Vector3d n = mesh.normal(face);
      const Eigen::Vector3d t = n.unitOrthogonal();
      const double angle = 2.0 * std::numbers::pi * rng.uniform();
      const Eigen::Vector3d p =
          mesh.sample_point(face, rng) +
          0.003 * rng.uniform() * (std::cos(angle) * t + std::sin(angle) * n.cross(t));
      const SurfacePoint best = brute_force_nearest(mesh, p);
      const SurfacePoint found = locator.closest(p);
      ASSERT_EQ(found.distance, best.distance);
      EXPECT_EQ(found.face, best.face);
      EXPECT_EQ(found.point, best.point);
      const auto within = locator.closest_within(p, 0.003);
      ASSERT_TRUE(within.has_value());
      EXPECT_EQ(within->face, best.face);
    }
  }
}

// A fine mesh, whose grid cells are a fraction of a millimetre: queries a few millimetres off the
// surface and outside the grid go to the face hierarchy, and must give the brute force's answer
// to the bit (point, face, and the lower face index on ties).
TEST(ClosestPoint, FineMeshQueriesOffTheSurfaceAgreeWithBruteForce) {
  const TriangleMesh mesh = make_builtin_object("mug", 256);
  ASSERT_GT(mesh.num_faces(), 100'000u);
  const SurfaceLocator locator(mesh);
  Rng rng(41);
  const std::size_t queries = test::scaled_count(120, 4);
  for (std::size_t i = 0; i < queries; ++i) {
    const std::size_t face = rng.below(mesh.num_faces());
    // Off the surface along the normal, by up to 2 cm either way (inside the mug's wall too).
    const Eigen::Vector3d p =
        mesh.sample_point(face, rng) + rng.uniform(-0.02, 0.02) * mesh.normal(face);
    const SurfacePoint best = brute_force_nearest(mesh, p);
    const SurfacePoint found = locator.closest(p);
    ASSERT_EQ(found.distance, best.distance);
    EXPECT_EQ(found.face, best.face);
    EXPECT_EQ(found.point, best.point);
    const auto within = locator.closest_within(p, 0.004);
    EXPECT_EQ(within.has_value(), best.distance <= 0.004);
    if (within) {
      EXPECT_EQ(within->face, best.face);
    }
  }
  // Outside the grid, where the grid used to scan every face.
  const Eigen::Vector3d far = mesh.bounds().max() + Eigen::Vector3d(0.05, 0.02, 0.01);
  const double nearest = brute_force_nearest(mesh, far).distance;
  EXPECT_EQ(locator.closest(far).distance, nearest);
  EXPECT_FALSE(locator.closest_within(far, 0.5 * nearest).has_value());
}

// The faces near a box (the hand-object collision's candidates): exactly those whose corners'
// bounding box meets it, each once, against a scan of every face; boxes from a fraction of a
// millimetre (a few faces) to wider than the mug (every face), and boxes touching a face's
// bounding box at one coordinate only (closed boxes).
TEST(FacesOverlapping, AreExactlyTheFacesWhoseBoxesMeetTheQuery) {
  const TriangleMesh mesh = make_builtin_object("mug", 96);
  const SurfaceLocator locator(mesh);
  Rng rng(29);
  std::vector<std::uint32_t> found;
  std::size_t nonempty = 0;
  for (int i = 0; i < 300; ++i) {
    const std::size_t face = rng.below(mesh.num_faces());
    Eigen::AlignedBox3d box;
    if (i % 10 == 9) {
      // A box that starts exactly where this face's box ends along one axis.
      Eigen::AlignedBox3d face_box;
      for (int c = 0; c < 3; ++c) face_box.extend(mesh.corner(face, c));
      const int axis = i % 3;
      Eigen::Vector3d low = face_box.min();
      low[axis] = face_box.max()[axis];
      box = Eigen::AlignedBox3d(low, low + Eigen::Vector3d::Constant(0.001));
    } else {
      const double half = std::pow(10.0, rng.uniform(-4.0, -0.5));
      const Eigen::Vector3d centre =
          mesh.sample_point(face, rng) + rng.uniform(-0.01, 0.01) * mesh.normal(face);
      box = Eigen::AlignedBox3d(centre - Eigen::Vector3d(half, 0.5 * half, 2.0 * half),
                                centre + Eigen::Vector3d(half, 0.5 * half, 2.0 * half));
    }
    std::vector<std::uint32_t> expected;
    for (std::size_t f = 0; f < mesh.num_faces(); ++f) {
      Eigen::AlignedBox3d face_box;
      for (int c = 0; c < 3; ++c) face_box.extend(mesh.corner(f, c));
      if (face_box.intersects(box)) expected.push_back(static_cast<std::uint32_t>(f));
    }
    found.assign(1, 7u);  // appends: what was there stays
    locator.faces_overlapping(box, found);
    ASSERT_EQ(found.front(), 7u);
    found.erase(found.begin());
    std::sort(found.begin(), found.end());
    ASSERT_EQ(found, expected) << "query " << i;
    if (!expected.empty()) ++nonempty;
  }
  EXPECT_GT(nonempty, 150u);  // 216 of 300 with this seed
  found.clear();
  locator.faces_overlapping(mesh.bounds(), found);
  EXPECT_EQ(found.size(), mesh.num_faces());
  found.clear();
  const Eigen::Vector3d far = mesh.bounds().max() + Eigen::Vector3d::Constant(0.01);
  locator.faces_overlapping(Eigen::AlignedBox3d(far, far + Eigen::Vector3d::Constant(1.0)), found);
  EXPECT_TRUE(found.empty());
}

// An oriented box: the faces whose boxes meet its world box and whose corners are not all beyond
// one of its faces (a scan of every face with the same six axes), and every face that has a
// point inside the box among them; the same less the faces wholly inside a ball; a search that
// stops at its first accepted face.
TEST(FacesOverlapping, AnOrientedBoxKeepsTheFacesAlongItsOwnAxesToo) {
  const TriangleMesh mesh = make_builtin_object("mug", 96);
  const SurfaceLocator locator(mesh);
  Rng rng(31);
  std::size_t kept = 0, world_box = 0, skipped = 0;
  for (int i = 0; i < 200; ++i) {
    OrientedBox box;
    box.axes = Eigen::Quaterniond(rng.normal(), rng.normal(), rng.normal(), rng.normal())
                   .normalized()
                   .toRotationMatrix();
    box.half = Eigen::Vector3d(rng.uniform(0.001, 0.03), rng.uniform(0.001, 0.01), 0.002);
    const std::size_t face = rng.below(mesh.num_faces());
    box.center = mesh.sample_point(face, rng) + rng.uniform(-0.005, 0.005) * mesh.normal(face);
    const Eigen::Vector3d reach = box.axes.cwiseAbs() * box.half;
    const Eigen::AlignedBox3d world(box.center - reach, box.center + reach);
    std::vector<std::uint32_t> expected, inside;
    for (std::size_t f = 0; f < mesh.num_faces(); ++f) {
      Eigen::AlignedBox3d face_box, local;
      for (int c = 0; c < 3; ++c) {
        face_box.extend(mesh.corner(f, c));
        local.extend(box.axes.transpose() * (mesh.corner(f, c) - box.center));
      }
      if (!face_box.intersects(world)) continue;
      world_box += 1;
      if (local.intersects(Eigen::AlignedBox3d(-box.half, box.half)))
        expected.push_back(static_cast<std::uint32_t>(f));
      // A face with a corner or its centroid inside the box must be kept.
      for (const Eigen::Vector3d& p :
           {mesh.corner(f, 0), mesh.corner(f, 1), mesh.corner(f, 2), mesh.face_centroid(f)})
        if (((box.axes.transpose() * (p - box.center)).cwiseAbs() - box.half).maxCoeff() < 0) {
          inside.push_back(static_cast<std::uint32_t>(f));
          break;
        }
    }
    std::vector<std::uint32_t> found;
    EXPECT_FALSE(locator.find_face_overlapping(box, [&](std::uint32_t f) {
      found.push_back(f);
      return false;
    }));
    std::sort(found.begin(), found.end());
    ASSERT_EQ(found, expected) << "query " << i;
    EXPECT_TRUE(std::includes(found.begin(), found.end(), inside.begin(), inside.end()));
    kept += found.size();
    if (found.empty()) continue;
    // Leaving out the faces wholly inside a ball around the box's centre: exactly those.
    const Ball ball{box.center, 0.8 * box.half.maxCoeff()};
    std::vector<std::uint32_t> outside;
    for (const std::uint32_t f : expected) {
      bool all_inside = true;
      for (int c = 0; c < 3; ++c)
        all_inside &= (mesh.corner(f, c) - ball.center).squaredNorm() <= ball.radius * ball.radius;
      if (!all_inside) outside.push_back(f);
    }
    skipped += expected.size() - outside.size();
    found.clear();
    locator.find_face_overlapping(box, ball, [&](std::uint32_t f) {
      found.push_back(f);
      return false;
    });
    std::sort(found.begin(), found.end());
    ASSERT_EQ(found, outside) << "query " << i;
    // Stopping at the first face accepted: one call, and true.
    int calls = 0;
    EXPECT_TRUE(locator.find_face_overlapping(box, [&](std::uint32_t) { return ++calls > 0; }));
    EXPECT_EQ(calls, 1);
  }
  EXPECT_GT(kept, 200u);
  EXPECT_LT(kept, world_box);  // the box's own axes leave faces out
  EXPECT_GT(skipped, 100u);    // and the balls hold faces
}

TEST(ClosestPoint, PointOnSurfaceFindsItsFace) {
  const TriangleMesh mesh = make_builtin_object("sphere");
  const SurfaceLocator locator(mesh);
  Rng rng(3);
  for (int i = 0; i < 100; ++i) {
    const std::size_t f = rng.below(mesh.num_faces());
    const Eigen::Vector3d p = mesh.sample_point(f, rng);
    const SurfacePoint found = locator.closest(p);
    EXPECT_LT(found.distance, 1e-15);
  }
}

}  // namespace
}  // namespace graspmap
