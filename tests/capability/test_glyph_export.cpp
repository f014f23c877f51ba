#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "graspmap/capability/glyph_export.hpp"
#include "graspmap/core/error.hpp"
#include "test_support.hpp"

namespace graspmap {
namespace {

/// A 2 x 1 x 3 map with one voxel of each kind (and one empty), by hand.
CapabilityMap hand_made_map() {
  MapHeader header;
  header.grid = VoxelGrid(Eigen::Vector3d::Zero(), 0.1, {2, 1, 3});
  header.points = 10;
  header.rolls = 1;
  const Eigen::Vector3d z = Eigen::Vector3d::UnitZ();
  std::vector<Shape> shapes = {Shape{ShapeKind::cone, z, 0.5}, Shape{ShapeKind::cylinder, z, 0.4},
                               Shape{ShapeKind::band, z, 0.3}, Shape{ShapeKind::sphere},
                               Shape{ShapeKind::empty},        Shape{ShapeKind::cone, -z, 2.0}};
  return CapabilityMap(header, shapes, {50, 60, 70, 100, 0, 80}, {0, 10, 20, 0, 0, 100});
}

TEST(GlyphExport, OneGlyphPerNonEmptyVoxel) {
  const CapabilityMap map = hand_made_map();
  GlyphOptions options;
  options.segments = 12;
  FaceAttributes attributes;
  const TriangleMesh mesh = capability_glyphs(map, options, attributes);
  // Cone: a fan of 12 triangles; cylinder: two fans; band: 12 quads = 24 triangles;
  // sphere: an octahedron of 8; the second cone 12 more.
  EXPECT_EQ(mesh.num_faces(), 12u + 24u + 24u + 8u + 12u);
  ASSERT_EQ(attributes.colors.size(), mesh.num_faces());
  ASSERT_EQ(attributes.scalars.size(), 3u);
  EXPECT_EQ(attributes.scalars[1].first, "sfe");
  EXPECT_EQ(attributes.scalars[1].second.front(), 0.0);
  EXPECT_EQ(attributes.scalars[1].second.back(), 100.0);
  // The first cone (voxel 0, centre (0.05, 0.05, 0.05)) opens towards -z with half-angle 0.5:
  // its rim points lie at radius 0.045 from the centre, at angle 0.5 from -z.
  const Eigen::Vector3d centre(0.05, 0.05, 0.05);
  for (std::size_t k = 1; k <= 12; ++k) {
    const Eigen::Vector3d offset = mesh.vertices()[k] - centre;
    EXPECT_NEAR(offset.norm(), 0.045, 1e-12);
    EXPECT_NEAR(std::acos(offset.normalized().dot(-Eigen::Vector3d::UnitZ())), 0.5, 1e-9);
  }
}

TEST(GlyphExport, InstancesAreTheGlyphsWithoutTheirMesh) {
  const CapabilityMap map = hand_made_map();
  const std::vector<GlyphInstance> glyphs = capability_glyph_instances(map);
  ASSERT_EQ(glyphs.size(), 5u);  // voxel 4 is empty
  EXPECT_EQ(glyphs[3].voxel, 3u);
  EXPECT_EQ(glyphs[3].kind, ShapeKind::sphere);
  EXPECT_EQ(glyphs[4].voxel, 5u);
  EXPECT_EQ(glyphs[4].kind, ShapeKind::cone);
  EXPECT_EQ(glyphs[4].angle, 2.0);
  EXPECT_TRUE(glyphs[4].axis.isApprox(-Eigen::Vector3d::UnitZ()));
  EXPECT_TRUE(glyphs[4].centre.isApprox(map.grid().center(5)));
  // The colours of the mesh's faces, glyph by glyph.
  for (const GlyphColouring colouring :
       {GlyphColouring::shape, GlyphColouring::sfe, GlyphColouring::index}) {
    GlyphOptions options;
    options.cubes = true;  // 12 faces per glyph
    options.colouring = colouring;
    FaceAttributes attributes;
    capability_glyphs(map, options, attributes);
    for (std::size_t g = 0; g < glyphs.size(); ++g)
      EXPECT_EQ(glyph_colour(map, glyphs[g].voxel, colouring), attributes.colors[12 * g]);
  }
  EXPECT_EQ(glyph_colour(map, 0, GlyphColouring::shape),
            (std::array<std::uint8_t, 3>{220, 120, 30}));
}

TEST(GlyphExport, ColoursFollowTheChosenQuantity) {
  const CapabilityMap map = hand_made_map();
  FaceAttributes attributes;
  GlyphOptions options;
  options.cubes = true;
  options.colouring = GlyphColouring::sfe;
  const TriangleMesh cubes = capability_glyphs(map, options, attributes);
  EXPECT_EQ(cubes.num_faces(), 5u * 12u);
  // SFE 0 is light grey (220), SFE 100 dark (30), as in the paper's Fig. 7.
  EXPECT_EQ(attributes.colors.front(), (std::array<std::uint8_t, 3>{220, 220, 220}));
  EXPECT_EQ(attributes.colors.back(), (std::array<std::uint8_t, 3>{30, 30, 30}));
  options.colouring = GlyphColouring::index;
  capability_glyphs(map, options, attributes);
  EXPECT_GT(attributes.colors.front()[1], 200);  // index 50: green
  const auto dir = test::temp_dir("glyphs");
  save_mesh(cubes, dir / "cubes.ply", attributes);
  EXPECT_GT(std::filesystem::file_size(dir / "cubes.ply"), 60u * 13u);
  EXPECT_THROW(glyph_colouring_from_name("colour"), InputError);
}

}  // namespace
}  // namespace graspmap
