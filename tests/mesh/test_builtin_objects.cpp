#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "graspmap/core/error.hpp"
#include "graspmap/mesh/builtin_objects.hpp"

namespace graspmap {
namespace {

constexpr double kPi = std::numbers::pi;

// A ring of N vertices on a circle of radius r encloses the regular N-gon of area
// (N / 2) r^2 sin(2 pi / N) = polygon_factor(N) * pi r^2, and the revolved surfaces interpolate
// rings linearly, so every cross-section is such an N-gon: a revolved object's volume is exactly
// polygon_factor(N) times the volume of the true surface of revolution.
double polygon_factor(int n) {
  return n / (2 * kPi) * std::sin(2 * kPi / n);
}

// Volume of revolution of a closed (r, z) profile polygon, counter-clockwise around the material,
// as a sum of frustums: each segment sweeps pi/3 dz (r0^2 + r0 r1 + r1^2). Check on a cylinder:
// (0,0) (R,0) (R,H) (0,H) gives only the outer wall term pi/3 H 3R^2 = pi R^2 H.
double revolved_volume(const std::vector<std::pair<double, double>>& profile) {
  double v = 0;
  for (std::size_t i = 0; i < profile.size(); ++i) {
    const auto [r0, z0] = profile[i];
    const auto [r1, z1] = profile[(i + 1) % profile.size()];
    v += kPi / 3 * (z1 - z0) * (r0 * r0 + r0 * r1 + r1 * r1);
  }
  return v;
}

TEST(BuiltinObjects, AllClosedOrientedAndReasonablySized) {
  for (const std::string& name : builtin_object_names()) {
    SCOPED_TRACE(name);
    const TriangleMesh mesh = make_builtin_object(name);
    EXPECT_TRUE(mesh.closed());
    EXPECT_TRUE(mesh.consistently_oriented());
    EXPECT_GT(mesh.volume(), 0.0);
    EXPECT_TRUE(mesh.center_is_volume_centroid());
    EXPECT_GE(mesh.num_faces(), 1000u);
    EXPECT_LE(mesh.num_faces(), 20000u);
    EXPECT_FALSE(mesh.part_names().empty());
    // Deterministic: the same call gives the same mesh.
    EXPECT_EQ(mesh.content_hash(), make_builtin_object(name).content_hash());
  }
}

TEST(BuiltinObjects, PrimitiveVolumeIsExact) {
  // 6 cm cube (square rings are exact) + cylinder r = 2 cm, h = 4 cm + cone r = 3 cm, h = 4 cm,
  // the round parts as 48-gons.
  const TriangleMesh mesh = make_builtin_object("primitive");
  const double expected =
      0.06 * 0.06 * 0.06 + polygon_factor(48) * kPi * (0.02 * 0.02 * 0.04 + 0.03 * 0.03 * 0.04 / 3);
  EXPECT_NEAR(mesh.volume(), expected, 1e-12);
  EXPECT_NEAR(mesh.bounds().max().z(), 0.14, 1e-12);
  EXPECT_EQ(mesh.part_names(), (std::vector<std::string>{"cube", "cylinder", "cone"}));
}

TEST(BuiltinObjects, MartiniVolumeMatchesItsProfile) {
  const TriangleMesh mesh = make_builtin_object("martini");
  const double expected = polygon_factor(48) * revolved_volume({{0.0, 0.0},
                                                                {0.035, 0.0},
                                                                {0.035, 0.003},
                                                                {0.004, 0.010},
                                                                {0.004, 0.085},
                                                                {0.055, 0.170},
                                                                {0.0527, 0.170},
                                                                {0.0035, 0.088},
                                                                {0.0, 0.088}});
  EXPECT_NEAR(mesh.volume(), expected, 1e-12);
  EXPECT_NEAR(mesh.bounds().sizes().z(), 0.17, 1e-12);
  EXPECT_NEAR(mesh.bounds().sizes().x(), 0.11, 1e-12);
  // The inner bowl faces the axis: its normals point inwards and upwards (into the glass).
  const int inner = mesh.part_index("bowl_inner");
  ASSERT_GE(inner, 0);
  for (std::size_t f = 0; f < mesh.num_faces(); ++f) {
    if (mesh.face_part(f) != inner) continue;
    const Eigen::Vector3d c = mesh.face_centroid(f);
    EXPECT_LE(mesh.normal(f).head<2>().dot(c.head<2>()), 1e-12);
    EXPECT_GT(mesh.normal(f).z(), 0.0);
  }
}

TEST(BuiltinObjects, MugHasWallInteriorAndHandle) {
  const TriangleMesh mesh = make_builtin_object("mug");
  constexpr double R = 0.04, H = 0.095, t = 0.005, floor = 0.006;
  const double body = polygon_factor(48) * kPi * (R * R * H - (R - t) * (R - t) * (H - floor));
  // The handle is a closed tube over half a circle of radius 3.3 cm with a 5 x 8 mm elliptical
  // section: by Pappus at most pi * 0.005 * 0.008 * pi * 0.033 = 1.30e-5 m^3 (less: polygonal
  // section and chords). The mesh's volume adds it to the body's.
  const double handle_bound = kPi * 0.005 * 0.008 * kPi * 0.033;
  EXPECT_GT(mesh.volume(), body + 0.9 * handle_bound);
  EXPECT_LT(mesh.volume(), body + handle_bound);
  EXPECT_NEAR(mesh.bounds().sizes().y(), 0.08, 1e-12);
  EXPECT_NEAR(mesh.bounds().sizes().z(), 0.095, 1e-12);
  EXPECT_NEAR(mesh.bounds().max().x(), 0.0375 + 0.033 + 0.005, 1e-9);
  for (const char* part : {"outer_wall", "inner_wall", "rim", "bottom", "inner_bottom", "handle"})
    EXPECT_GE(mesh.part_index(part), 0) << part;
  const int inner = mesh.part_index("inner_wall");
  std::size_t inner_faces = 0;
  for (std::size_t f = 0; f < mesh.num_faces(); ++f) {
    if (mesh.face_part(f) != inner) continue;
    ++inner_faces;
    EXPECT_LT(mesh.normal(f).head<2>().dot(mesh.face_centroid(f).head<2>()), 0.0);
  }
  EXPECT_GT(inner_faces, 100u);
}

TEST(BuiltinObjects, BananaAndSphereSizes) {
  const TriangleMesh banana = make_builtin_object("banana");
  EXPECT_NEAR(principal_extents(banana).x(), 0.186, 0.005);  // chord of the arc + stalk ends
  EXPECT_NEAR(banana.bounds().sizes().y(), 0.036, 1e-3);
  const TriangleMesh sphere = make_builtin_object("sphere");
  EXPECT_NEAR(sphere.bounds().sizes().x(), 0.08, 1e-9);
}

TEST(BuiltinObjects, ResolutionControlsDetail) {
  const TriangleMesh coarse = make_builtin_object("mug", 16);
  const TriangleMesh fine = make_builtin_object("mug", 96);
  EXPECT_LT(coarse.num_faces() * 4, fine.num_faces());
  EXPECT_TRUE(coarse.closed());
  EXPECT_TRUE(fine.closed());
  EXPECT_THROW(make_builtin_object("mug", 4), InputError);
  EXPECT_THROW(make_builtin_object("mug", 100000), InputError);
  EXPECT_THROW(make_builtin_object("teapot"), InputError);
}

}  // namespace
}  // namespace graspmap
