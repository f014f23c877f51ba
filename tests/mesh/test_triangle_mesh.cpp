#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <numbers>
#include <utility>
#include <vector>

#include "graspmap/core/error.hpp"
#include "graspmap/core/random.hpp"
#include "graspmap/mesh/builtin_objects.hpp"
#include "graspmap/mesh/mesh_cleaning.hpp"
#include "mesh_fixtures.hpp"

namespace graspmap {
namespace {

TEST(TriangleMesh, UnitCubeMatchesClosedForm) {
  const TriangleMesh cube = test::unit_cube();
  EXPECT_DOUBLE_EQ(cube.total_area(), 6.0);
  EXPECT_NEAR(cube.volume(), 1.0, 1e-15);
  EXPECT_TRUE(cube.closed());
  EXPECT_TRUE(cube.consistently_oriented());
  EXPECT_TRUE(cube.center_is_volume_centroid());
  EXPECT_LT((cube.center() - Eigen::Vector3d(0.5, 0.5, 0.5)).norm(), 1e-15);
  EXPECT_NEAR(cube.rho(), std::sqrt(3.0) / 2.0, 1e-15);  // half the space diagonal
  // Outward normals: the face (0,2,1) lies in z = 0, so its normal is -z.
  EXPECT_LT((cube.normal(0) - Eigen::Vector3d(0, 0, -1)).norm(), 1e-15);
  for (std::size_t f = 0; f < cube.num_faces(); ++f) {
    const Eigen::Vector3d outward = cube.face_centroid(f) - cube.center();
    EXPECT_GT(cube.normal(f).dot(outward), 0.0) << "face " << f;
    EXPECT_DOUBLE_EQ(cube.area(f), 0.5);
  }
}

TEST(TriangleMesh, OpenMeshUsesAreaCentroid) {
  const TriangleMesh cube = test::unit_cube();
  std::vector<Face> faces(cube.faces().begin() + 2, cube.faces().end());  // drop the bottom
  const TriangleMesh open(cube.vertices(), faces);
  EXPECT_FALSE(open.closed());
  EXPECT_FALSE(open.center_is_volume_centroid());
  // Five unit squares: the centroids of the four sides are at z = 0.5, the top's at z = 1,
  // so the area centroid is at z = (4 * 0.5 + 1) / 5 = 0.6.
  EXPECT_NEAR(open.center().z(), 0.6, 1e-15);
  EXPECT_NEAR(open.center().x(), 0.5, 1e-15);
}

TEST(TriangleMesh, FlippedFaceBreaksOrientation) {
  const TriangleMesh cube = test::unit_cube();
  std::vector<Face> faces = cube.faces();
  std::swap(faces[3][1], faces[3][2]);
  const TriangleMesh flipped(cube.vertices(), faces);
  EXPECT_TRUE(flipped.closed());
  EXPECT_FALSE(flipped.consistently_oriented());
}

TEST(TriangleMesh, IcosphereApproachesTheSphere) {
  // An inscribed icosphere of 5120 faces: its area and volume lie below 4 pi r^2 and
  // 4/3 pi r^3 by less than 1 % (the chordal error of edges ~ r/10 is about 0.3 %).
  const TriangleMesh sphere = make_builtin_object("sphere");
  const double r = 0.04;
  EXPECT_LT(sphere.total_area(), 4 * std::numbers::pi * r * r);
  EXPECT_GT(sphere.total_area(), 0.99 * 4 * std::numbers::pi * r * r);
  EXPECT_LT(sphere.volume(), 4.0 / 3.0 * std::numbers::pi * r * r * r);
  EXPECT_GT(sphere.volume(), 0.99 * 4.0 / 3.0 * std::numbers::pi * r * r * r);
  EXPECT_LT(sphere.center().norm(), 1e-12);
  EXPECT_NEAR(sphere.rho(), r, 1e-12);
}

TEST(TriangleMesh, RigidTransformMovesCentreKeepsVolume) {
  const TriangleMesh cube = test::unit_cube();
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.rotate(Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()));
  t.pretranslate(Eigen::Vector3d(5, -1, 2));
  const TriangleMesh moved = cube.transformed(t);
  EXPECT_NEAR(moved.volume(), 1.0, 1e-12);
  EXPECT_LT((moved.center() - t * cube.center()).norm(), 1e-12);
  EXPECT_LT((moved.normal(0) - t.linear() * cube.normal(0)).norm(), 1e-12);
  Eigen::Isometry3d mirror = Eigen::Isometry3d::Identity();
  mirror.linear().diagonal() << -1, 1, 1;
  EXPECT_THROW(cube.transformed(mirror), InputError);
}

// A box of 4 x 2 x 1, each side fanned from its centre into four triangles so that the face
// centroids lie symmetric about the box's planes: the principal axes are its edges'
// directions, longest first, and they turn with the mesh: axes of the rotated box are the
// rotated axes, up to each one's sign.
TEST(TriangleMesh, PrincipalAxesAreTheBoxEdgesLongestFirst) {
  const Eigen::Vector3d size(0.4, 0.2, 0.1);
  std::vector<Eigen::Vector3d> corners = test::unit_cube().vertices();
  for (Eigen::Vector3d& v : corners) v = v.cwiseProduct(size);
  // The unit cube's sides as outward counter-clockwise quads.
  const std::vector<std::array<std::uint32_t, 4>> sides = {
      {0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4}, {1, 2, 6, 5}, {2, 3, 7, 6}, {3, 0, 4, 7}};
  std::vector<Face> faces;
  for (const auto& side : sides) {
    const auto centre = static_cast<std::uint32_t>(corners.size());
    corners.push_back(0.25 *
                      (corners[side[0]] + corners[side[1]] + corners[side[2]] + corners[side[3]]));
    for (int i = 0; i < 4; ++i) faces.push_back({side[i], side[(i + 1) % 4], centre});
  }
  const TriangleMesh box(std::move(corners), std::move(faces));
  ASSERT_TRUE(box.closed() && box.consistently_oriented());
  EXPECT_NEAR(box.volume(), 0.008, 1e-15);
  const Eigen::Matrix3d axes = principal_axes(box);
  EXPECT_LT((axes.transpose() * axes - Eigen::Matrix3d::Identity()).norm(), 1e-12);
  EXPECT_NEAR(std::abs(axes.col(0).x()), 1.0, 1e-12);
  EXPECT_NEAR(std::abs(axes.col(1).y()), 1.0, 1e-12);
  EXPECT_NEAR(std::abs(axes.col(2).z()), 1.0, 1e-12);
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.rotate(Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()));
  t.pretranslate(Eigen::Vector3d(5, -1, 2));
  const Eigen::Matrix3d turned = principal_axes(box.transformed(t));
  for (int axis = 0; axis < 3; ++axis)
    EXPECT_NEAR(std::abs(turned.col(axis).dot(t.linear() * axes.col(axis))), 1.0, 1e-9) << axis;
  EXPECT_LT((principal_extents(box) - size).norm(), 1e-12);
}

TEST(TriangleMesh, PointOnFaceIsUniform) {
  // The mean of uniform points on a triangle is its centroid; with 40000 samples the standard
  // error per coordinate is below 0.3 / sqrt(40000) = 1.5e-3.
  const TriangleMesh cube = test::unit_cube();
  Rng rng(2);
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  const int n = 40000;
  for (int i = 0; i < n; ++i) sum += cube.sample_point(4, rng);
  EXPECT_LT((sum / n - cube.face_centroid(4)).norm(), 8e-3);
}

TEST(TriangleMesh, ContentHashIdentifiesGeometry) {
  const TriangleMesh cube = test::unit_cube();
  EXPECT_EQ(cube.content_hash(), test::unit_cube().content_hash());
  std::vector<Eigen::Vector3d> v = cube.vertices();
  v[6].z() += 1e-9;
  EXPECT_NE(TriangleMesh(v, cube.faces()).content_hash(), cube.content_hash());
}

TEST(TriangleMesh, RejectsInvalidConstruction) {
  EXPECT_THROW(TriangleMesh({}, {}), InputError);
  EXPECT_THROW(TriangleMesh({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, {{0, 1, 3}}), InputError);
  EXPECT_THROW(TriangleMesh({{0, 0, 0}, {1, NAN, 0}, {0, 1, 0}}, {{0, 1, 2}}), InputError);
}

TEST(MeshCleaning, MergesDropsAndReports) {
  // Two triangles sharing an edge, stored STL-style (6 corner vertices), plus one unused vertex,
  // one zero-area face and one duplicate face.
  std::vector<Eigen::Vector3d> v = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 0, 0},
                                    {1, 1, 0}, {0, 1, 0}, {5, 5, 5}, {2, 0, 0}};
  std::vector<Face> f = {{0, 1, 2}, {3, 4, 5}, {0, 1, 7}, {2, 0, 1}};
  RepairReport report;
  const TriangleMesh cleaned = clean_mesh(TriangleMesh(v, f), report);
  EXPECT_EQ(report.merged_vertices, 2u);
  EXPECT_EQ(report.degenerate_faces, 1u);  // (0, 1, 7) is collinear
  EXPECT_EQ(report.duplicate_faces, 1u);
  EXPECT_EQ(report.unreferenced_vertices, 2u);  // (5,5,5) and, after dropping, (2,0,0)
  EXPECT_EQ(cleaned.num_vertices(), 4u);
  EXPECT_EQ(cleaned.num_faces(), 2u);
  EXPECT_DOUBLE_EQ(cleaned.total_area(), 1.0);
}

TEST(MeshCleaning, AllDegenerateIsAnError) {
  std::vector<Eigen::Vector3d> v = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}};
  RepairReport report;
  EXPECT_THROW(clean_mesh(TriangleMesh(v, {{0, 1, 2}, {0, 0, 1}}), report), InputError);
}

/// Every face's corners as vertices of their own, as Assimp reads OBJ and STL files, each copy
/// moved by up to `jitter` (so copies of one vertex straddle the merge grid's cells), and with
/// each face split in four at its edge midpoints `splits` times (the midpoint of a shared edge
/// is computed from the same two corners, so the split surface stays closed once merged).
std::pair<std::vector<Eigen::Vector3d>, std::vector<Face>> unindexed(const TriangleMesh& mesh,
                                                                     int splits, double jitter,
                                                                     Rng& rng) {
  std::vector<std::array<Eigen::Vector3d, 3>> triangles;
  for (std::size_t f = 0; f < mesh.num_faces(); ++f)
    triangles.push_back({mesh.corner(f, 0), mesh.corner(f, 1), mesh.corner(f, 2)});
  for (int level = 0; level < splits; ++level) {
    std::vector<std::array<Eigen::Vector3d, 3>> finer;
    finer.reserve(4 * triangles.size());
    for (const auto& [a, b, c] : triangles) {
      const Eigen::Vector3d ab = 0.5 * (a + b), bc = 0.5 * (b + c), ca = 0.5 * (c + a);
      finer.push_back({a, ab, ca});
      finer.push_back({b, bc, ab});
      finer.push_back({c, ca, bc});
      finer.push_back({ab, bc, ca});
    }
    triangles = std::move(finer);
  }
  std::vector<Eigen::Vector3d> vertices;
  std::vector<Face> faces;
  vertices.reserve(3 * triangles.size());
  for (const auto& corners : triangles) {
    const auto base = static_cast<std::uint32_t>(vertices.size());
    for (const Eigen::Vector3d& corner : corners) {
      Eigen::Vector3d offset(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1));
      vertices.push_back(corner + jitter / std::sqrt(3.0) * offset);
    }
    faces.push_back({base, base + 1, base + 2});
  }
  return {std::move(vertices), std::move(faces)};
}

// The merge grid searches only the neighbour cells a vertex lies within the tolerance of
// (issue 23): copies moved by up to 0.45 of the tolerance, so that any two lie within it and
// many fall into different cells, must all merge, giving back the indexed mesh.
TEST(MeshCleaning, CornerCopiesNearCellSidesAllMerge) {
  const TriangleMesh sphere = make_builtin_object("sphere", 48);
  Rng rng(7);
  const double tolerance = CleanOptions{}.merge_tolerance * sphere.bounds().diagonal().norm();
  auto [vertices, faces] = unindexed(sphere, 0, 0.45 * tolerance, rng);
  RepairReport report;
  const TriangleMesh cleaned =
      clean_mesh(TriangleMesh(std::move(vertices), std::move(faces)), report);
  EXPECT_EQ(cleaned.num_vertices(), sphere.num_vertices());
  EXPECT_EQ(cleaned.num_faces(), sphere.num_faces());
  EXPECT_EQ(report.merged_vertices, 3 * sphere.num_faces() - sphere.num_vertices());
  EXPECT_TRUE(cleaned.closed());
  EXPECT_TRUE(cleaned.consistently_oriented());
  for (std::size_t f = 0; f < sphere.num_faces(); ++f)
    for (int k = 0; k < 3; ++k)
      ASSERT_LE((cleaned.corner(f, k) - sphere.corner(f, k)).norm(), tolerance);
}

// A million-triangle scan as Assimp hands it over (3.9 million corner copies) cleans into a
// closed, consistently oriented mesh with one vertex per corner of the split sphere: V' = V + E
// per split, E = 3F / 2. A smaller count under the sanitizers.
TEST(MeshCleaning, MillionTriangleSoupCleansToAClosedMesh) {
#if defined(GRASPMAP_SANITIZED_BUILD)
  const int splits = 1;  // 82k triangles
#else
  const int splits = 2;  // 1.3 million triangles
#endif
  const TriangleMesh sphere = make_builtin_object("sphere", 150);  // 20,480 faces
  Rng rng(11);
  auto [vertices, faces] = unindexed(sphere, splits, 0.0, rng);
  std::size_t expected_vertices = sphere.num_vertices(), expected_faces = sphere.num_faces();
  for (int level = 0; level < splits; ++level) {
    expected_vertices += 3 * expected_faces / 2;
    expected_faces *= 4;
  }
  ASSERT_EQ(faces.size(), expected_faces);
  RepairReport report;
  const TriangleMesh cleaned =
      clean_mesh(TriangleMesh(std::move(vertices), std::move(faces)), report);
  EXPECT_EQ(cleaned.num_faces(), expected_faces);
  EXPECT_EQ(cleaned.num_vertices(), expected_vertices);
  EXPECT_EQ(report.degenerate_faces + report.duplicate_faces, 0u);
  EXPECT_TRUE(cleaned.closed());
  EXPECT_TRUE(cleaned.consistently_oriented());
  EXPECT_NEAR(cleaned.total_area(), sphere.total_area(), 1e-12);
}

}  // namespace
}  // namespace graspmap
