#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <set>
#include <span>
#include <utility>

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

/// `count` triangles of separate corners, each within 0.15 of a centre drawn in the unit cube.
TriangleMesh triangle_soup(std::size_t count, Rng& rng) {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<Face> faces;
  for (std::size_t i = 0; i < count; ++i) {
    const Eigen::Vector3d centre(rng.uniform(0, 1), rng.uniform(0, 1), rng.uniform(0, 1));
    const auto first = static_cast<std::uint32_t>(vertices.size());
    for (int c = 0; c < 3; ++c)
      vertices.push_back(centre + Eigen::Vector3d(rng.uniform(-0.15, 0.15),
                                                  rng.uniform(-0.15, 0.15),
                                                  rng.uniform(-0.15, 0.15)));
    faces.push_back({first, first + 1, first + 2});
  }
  return TriangleMesh(std::move(vertices), std::move(faces));
}

/// Whether segment (p, q) crosses triangle (a, b, c): its ends strictly on either side of the
/// triangle's plane and its crossing point within `tolerance` of the triangle.
bool segment_crosses(const Eigen::Vector3d& p, const Eigen::Vector3d& q, const Eigen::Vector3d& a,
                     const Eigen::Vector3d& b, const Eigen::Vector3d& c, double tolerance) {
  const Eigen::Vector3d n = (b - a).cross(c - a);
  const double sp = n.dot(p - a), sq = n.dot(q - a);
  if (!((sp < 0 && sq > 0) || (sp > 0 && sq < 0))) return false;
  const Eigen::Vector3d x = p + (sp / (sp - sq)) * (q - p);
  return (closest_point_on_triangle(x, a, b, c) - x).norm() <= tolerance;
}

/// Pairs that must be found within `margin`: a corner of one triangle within half the margin of
/// the other, or an edge of one through the other (an intersection), found by a scan of every
/// pair; a subset of the pairs within the margin.
bool near_by_scan(const std::array<Eigen::Vector3d, 3>& t, const std::array<Eigen::Vector3d, 3>& u,
                  double margin) {
  for (int k = 0; k < 3; ++k) {
    if ((closest_point_on_triangle(t[k], u[0], u[1], u[2]) - t[k]).norm() <= 0.5 * margin)
      return true;
    if ((closest_point_on_triangle(u[k], t[0], t[1], t[2]) - u[k]).norm() <= 0.5 * margin)
      return true;
    if (segment_crosses(t[k], t[(k + 1) % 3], u[0], u[1], u[2], 0.5 * margin)) return true;
    if (segment_crosses(u[k], u[(k + 1) % 3], t[0], t[1], t[2], 0.5 * margin)) return true;
  }
  return false;
}

// Two triangle soups, the second placed by a random rigid motion: the pairs the descent of both
// hierarchies finds hold every pair a scan finds touching or within the margin, none whose boxes
// in the second soup's frame are further apart than the margin, and none twice; with a ball to
// skip, exactly the same pairs less those with all six corners inside it; stopping at the first
// pair accepted.
// An oriented box and balls (a fingertip sphere pressed onto the surface, its box reaching
// into the object; a cylinder held by balls along its axis): exactly the faces of the box's
// scan whose boxes come within a ball's radius of its centre, less those wholly inside the
// skip ball. The balls prune whole subtrees of the box (far fewer faces than the box's), a face
// straddling the skip ball is still visited, and a face whose box only just reaches a ball is
// kept.
TEST(FacesOverlapping, BallsInsideTheBoxKeepOnlyTheFacesNearThem) {
  const TriangleMesh mesh = make_builtin_object("sphere", 256);
  const SurfaceLocator locator(mesh);
  Rng rng(47);
  const auto box_distance = [](const Eigen::Vector3d& p, const Eigen::AlignedBox3d& box) {
    return (box.min() - p).cwiseMax(p - box.max()).cwiseMax(0.0).norm();
  };
  std::size_t in_box = 0, near_total = 0, straddling = 0, pruned_inside = 0;
  for (int i = 0; i < 200; ++i) {
    const std::size_t face = rng.below(mesh.num_faces());
    const Eigen::Vector3d contact = mesh.sample_point(face, rng);
    const double radius = rng.uniform(0.004, 0.012);
    const double depth = rng.uniform(0.0, 0.002);
    // A sphere pressed `depth` into the surface at `contact`, its box turned at random.
    const Eigen::Vector3d center = contact + (radius - depth) * mesh.normal(face);
    OrientedBox box;
    box.axes = Eigen::Quaterniond(rng.normal(), rng.normal(), rng.normal(), rng.normal())
                   .normalized()
                   .toRotationMatrix();
    box.center = center;
    box.half = Eigen::Vector3d::Constant(radius);
    std::vector<Ball> balls{{center, radius}};
    if (i % 2 == 1) {  // two balls, the second along one of the box's axes
      balls[0].radius = 0.6 * radius;
      balls.push_back({center + 0.4 * radius * box.axes.col(i % 3), 0.6 * radius});
    }
    // The patch: the ball of the radius around the contact, or a smaller one that the
    // sphere's faces cross.
    const Ball skip{contact, i % 4 < 2 ? radius : rng.uniform(0.05, 0.5) * radius};
    const Eigen::Vector3d reach = box.axes.cwiseAbs() * box.half;
    const Eigen::AlignedBox3d world(box.center - reach, box.center + reach);
    std::vector<std::uint32_t> expected, expected_skipped;
    for (std::size_t f = 0; f < mesh.num_faces(); ++f) {
      Eigen::AlignedBox3d face_box, local;
      for (int c = 0; c < 3; ++c) {
        face_box.extend(mesh.corner(f, c));
        local.extend(box.axes.transpose() * (mesh.corner(f, c) - box.center));
      }
      if (!face_box.intersects(world) ||
          !local.intersects(Eigen::AlignedBox3d(-box.half, box.half)))
        continue;
      ++in_box;
      bool near = false;
      for (const Ball& ball : balls) near |= box_distance(ball.center, face_box) <= ball.radius;
      if (!near) continue;
      expected.push_back(static_cast<std::uint32_t>(f));
      int corners_inside = 0;
      for (int c = 0; c < 3; ++c)
        corners_inside +=
            (mesh.corner(f, c) - skip.center).squaredNorm() <= skip.radius * skip.radius;
      if (corners_inside < 3) expected_skipped.push_back(static_cast<std::uint32_t>(f));
      if (corners_inside > 0 && corners_inside < 3) ++straddling;
    }
    std::vector<std::uint32_t> found;
    EXPECT_FALSE(locator.find_face_overlapping(box, std::span<const Ball>(balls), nullptr,
                                               [&](std::uint32_t f) {
                                                 found.push_back(f);
                                                 return false;
                                               }));
    std::sort(found.begin(), found.end());
    ASSERT_EQ(found, expected) << "query " << i;
    near_total += found.size();
    found.clear();
    locator.find_face_overlapping(box, std::span<const Ball>(balls), &skip, [&](std::uint32_t f) {
      found.push_back(f);
      return false;
    });
    std::sort(found.begin(), found.end());
    ASSERT_EQ(found, expected_skipped) << "query " << i;
    pruned_inside += expected.size() - expected_skipped.size();
  }
  std::printf(
      "[ balls    ] %zu faces in the boxes, %zu near the balls, %zu straddling, %zu "
      "skipped\n",
      in_box, near_total, straddling, pruned_inside);
  EXPECT_LT(4 * near_total, in_box);  // the balls leave most of the box's faces out
  EXPECT_GT(near_total, 200u);
  EXPECT_GT(straddling, 20u);      // faces across the skip ball's boundary are visited
  EXPECT_GT(pruned_inside, 200u);  // and those wholly inside it are not
  // A ball outside the box: nothing, and a box far from every ball: nothing.
  OrientedBox box;
  box.center = mesh.bounds().max();
  box.half = Eigen::Vector3d::Constant(0.01);
  const Ball far{mesh.bounds().max() + Eigen::Vector3d::Constant(0.1), 0.01};
  EXPECT_FALSE(locator.find_face_overlapping(box, std::span<const Ball>(&far, 1), nullptr,
                                             [](std::uint32_t) { return true; }));
}

// any_face_within is exactly closest(p).distance < radius, for points near and far from the
// surface and radii on both sides of the nearest distance, and exactly at it.
TEST(ClosestPoint, AnyFaceWithinAnswersAsTheNearestDistanceDoes) {
  const TriangleMesh mesh = make_builtin_object("mug", 64);
  const SurfaceLocator locator(mesh);
  Rng rng(53);
  int yes = 0, no = 0;
  for (int i = 0; i < 2000; ++i) {
    const std::size_t face = rng.below(mesh.num_faces());
    const Eigen::Vector3d p = mesh.sample_point(face, rng) +
                              rng.uniform(-0.02, 0.02) * mesh.normal(face) +
                              0.005 * Eigen::Vector3d(rng.normal(), rng.normal(), rng.normal());
    const double nearest = locator.closest(p).distance;
    for (const double radius : {nearest, nearest * (1.0 + 1e-12), nearest * (1.0 - 1e-12),
                                nearest * rng.uniform(0.0, 2.0), 0.0, -1.0}) {
      const bool expected = nearest < radius;
      ASSERT_EQ(locator.any_face_within(p, radius), expected) << i << " " << radius;
      (expected ? yes : no) += 1;
    }
  }
  EXPECT_GT(yes, 2000);
  EXPECT_GT(no, 2000);
}

TEST(FacePairs, DescentOfBothHierarchiesFindsThePairsAScanFinds) {
  Rng rng(47);
  std::size_t found_pairs = 0, must_pairs = 0, skipped = 0, box_pairs = 0, all_pairs = 0;
  for (int trial = 0; trial < 12; ++trial) {
    const TriangleMesh mesh = triangle_soup(200 + rng.below(200), rng);
    const SurfaceLocator locator(mesh);
    const auto other_mesh =
        std::make_shared<const TriangleMesh>(triangle_soup(80 + rng.below(160), rng));
    const FaceHierarchy other(other_mesh, static_cast<std::uint32_t>(1 + trial % 8));
    const Eigen::Matrix3d R =
        Eigen::Quaterniond(rng.normal(), rng.normal(), rng.normal(), rng.normal())
            .normalized()
            .toRotationMatrix();
    // Other's cube near this one's in this frame: x in this frame is R x + T in other's.
    const Eigen::Vector3d shift(rng.uniform(-0.3, 0.3), rng.uniform(-0.3, 0.3),
                                rng.uniform(-0.3, 0.3));
    const Eigen::Vector3d T =
        -R * (Eigen::Vector3d::Constant(0.5) + shift) + Eigen::Vector3d::Constant(0.5);
    const double margin = trial % 2 == 0 ? 1e-3 : 1e-2;
    std::set<std::pair<std::uint32_t, std::uint32_t>> must, may;
    for (std::uint32_t f = 0; f < mesh.num_faces(); ++f) {
      const std::array<Eigen::Vector3d, 3> t{R * mesh.corner(f, 0) + T, R * mesh.corner(f, 1) + T,
                                             R * mesh.corner(f, 2) + T};
      Eigen::AlignedBox3d t_box;
      for (const auto& p : t) t_box.extend(p);
      t_box.min().array() -= margin;
      t_box.max().array() += margin;
      for (std::uint32_t g = 0; g < other_mesh->num_faces(); ++g) {
        const std::array<Eigen::Vector3d, 3> u{other_mesh->corner(g, 0), other_mesh->corner(g, 1),
                                               other_mesh->corner(g, 2)};
        Eigen::AlignedBox3d u_box;
        for (const auto& p : u) u_box.extend(p);
        if (t_box.intersects(u_box)) may.insert({f, g});
        if (near_by_scan(t, u, margin)) must.insert({f, g});
      }
    }
    std::vector<std::pair<std::uint32_t, std::uint32_t>> found;
    EXPECT_FALSE(
        locator.find_face_pair(other, R, T, margin, nullptr, [&](std::uint32_t f, std::uint32_t g) {
          found.emplace_back(f, g);
          return false;
        }));
    const std::set<std::pair<std::uint32_t, std::uint32_t>> found_set(found.begin(), found.end());
    EXPECT_EQ(found_set.size(), found.size()) << "a pair visited twice, trial " << trial;
    EXPECT_TRUE(std::includes(found_set.begin(), found_set.end(), must.begin(), must.end()))
        << "trial " << trial;
    EXPECT_TRUE(std::includes(may.begin(), may.end(), found_set.begin(), found_set.end()))
        << "trial " << trial;
    found_pairs += found_set.size();
    must_pairs += must.size();
    box_pairs += may.size();
    all_pairs += mesh.num_faces() * other_mesh->num_faces();

    // A ball around a random point of this soup's cube: the same pairs less those inside it.
    const Ball ball{
        Eigen::Vector3d(rng.uniform(0.2, 0.8), rng.uniform(0.2, 0.8), rng.uniform(0.2, 0.8)),
        rng.uniform(0.1, 0.4)};
    const Eigen::Vector3d centre_other = R * ball.center + T;
    const auto inside = [&](const Eigen::Vector3d& p, const Eigen::Vector3d& centre) {
      return (p - centre).squaredNorm() <= ball.radius * ball.radius;
    };
    std::set<std::pair<std::uint32_t, std::uint32_t>> outside;
    for (const auto& [f, g] : found_set) {
      bool all_inside = true;
      for (int c = 0; c < 3; ++c)
        all_inside &= inside(mesh.corner(f, c), ball.center) &&
                      inside(other_mesh->corner(g, c), centre_other);
      if (!all_inside) outside.insert({f, g});
    }
    skipped += found_set.size() - outside.size();
    std::set<std::pair<std::uint32_t, std::uint32_t>> found_outside;
    locator.find_face_pair(other, R, T, margin, &ball, [&](std::uint32_t f, std::uint32_t g) {
      EXPECT_TRUE(found_outside.insert({f, g}).second);
      return false;
    });
    EXPECT_EQ(found_outside, outside) << "trial " << trial;

    if (found.empty()) continue;
    int calls = 0;
    EXPECT_TRUE(locator.find_face_pair(other, R, T, margin, nullptr,
                                       [&](std::uint32_t, std::uint32_t) { return ++calls > 0; }));
    EXPECT_EQ(calls, 1);
  }
  // The soups meet, the descent leaves most pairs out, and the balls hold pairs.
  EXPECT_GT(must_pairs, 500u);
  EXPECT_LT(found_pairs, all_pairs / 10);
  EXPECT_GT(skipped, 100u);
  std::printf(
      "[ pairs    ] %zu must, %zu found, %zu with boxes within the margin, %zu in all, %zu "
      "skipped\n",
      must_pairs, found_pairs, box_pairs, all_pairs, skipped);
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
