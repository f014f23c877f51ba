#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>

#include "graspmap/core/atomic_file.hpp"
#include "graspmap/core/error.hpp"
#include "graspmap/mesh/builtin_objects.hpp"
#include "graspmap/mesh/mesh_io.hpp"
#include "mesh_fixtures.hpp"
#include "test_support.hpp"

namespace graspmap {
namespace {

namespace fs = std::filesystem;

// Sorted list of triangles as corner coordinates rounded to `quantum`, each rotated so its
// smallest corner comes first (which keeps its orientation): a mesh's geometry independent of
// vertex and face numbering.
std::vector<std::array<double, 9>> geometry(const TriangleMesh& mesh, double quantum) {
  using Corner = std::array<double, 3>;
  std::vector<std::array<double, 9>> triangles;
  for (std::size_t f = 0; f < mesh.num_faces(); ++f) {
    std::array<Corner, 3> c;
    for (int k = 0; k < 3; ++k)
      for (int d = 0; d < 3; ++d) c[k][d] = std::round(mesh.corner(f, k)[d] / quantum) * quantum;
    std::rotate(c.begin(), std::min_element(c.begin(), c.end()), c.end());
    std::array<double, 9> t;
    for (int k = 0; k < 9; ++k) t[k] = c[k / 3][k % 3];
    triangles.push_back(t);
  }
  std::sort(triangles.begin(), triangles.end());
  return triangles;
}

class RoundTrip : public ::testing::TestWithParam<std::string> {};

TEST_P(RoundTrip, EveryWriterIsReadBack) {
  const TriangleMesh mug = make_builtin_object("mug");
  const fs::path path = test::temp_dir("io") / ("mug" + GetParam());
  save_mesh(mug, path);
  const LoadedMesh loaded = load_mesh(path);
  EXPECT_EQ(loaded.mesh.num_faces(), mug.num_faces());
  EXPECT_EQ(loaded.mesh.num_vertices(), mug.num_vertices());
  EXPECT_TRUE(loaded.mesh.closed());
  EXPECT_TRUE(loaded.mesh.consistently_oriented());
  EXPECT_NEAR(loaded.mesh.volume(), mug.volume(), 1e-6 * mug.volume());
  EXPECT_NEAR(loaded.mesh.total_area(), mug.total_area(), 1e-6 * mug.total_area());
  // Assimp reads coordinates as 32-bit floats: compare geometry at 1e-6 m.
  EXPECT_TRUE(geometry(loaded.mesh, 1e-6) == geometry(mug, 1e-6)) << "same triangles";
  EXPECT_FALSE(loaded.repairs.degenerate_faces);
}

INSTANTIATE_TEST_SUITE_P(Formats, RoundTrip, ::testing::Values(".obj", ".stl", ".ply"));

TEST(MeshIo, PlyCarriesFaceColoursValuesAndParts) {
  const TriangleMesh cube = test::unit_cube();
  FaceAttributes attributes;
  std::vector<double> values;
  for (std::size_t f = 0; f < cube.num_faces(); ++f) {
    attributes.colors.push_back({static_cast<std::uint8_t>(20 * f), 0, 255});
    values.push_back(0.25 * static_cast<double>(f));
  }
  attributes.scalars.emplace_back("frequency", values);
  const fs::path path = test::temp_dir("io") / "cube.ply";
  save_mesh(cube, path, attributes);
  const std::string bytes = read_file(path);
  const std::string header = bytes.substr(0, bytes.find("end_header"));
  EXPECT_NE(header.find("element face 12"), std::string::npos);
  EXPECT_NE(header.find("property uchar red"), std::string::npos);
  EXPECT_NE(header.find("property double frequency"), std::string::npos);
  // Binary body: 8 vertices x 3 doubles, then per face 1 + 3*4 bytes of indices, 3 colour bytes
  // and one double.
  const std::size_t body = bytes.size() - (bytes.find("end_header\n") + 11);
  EXPECT_EQ(body, 8u * 24u + 12u * (13u + 3u + 8u));
  // The last face's value is the last 8 bytes.
  double last = 0;
  std::memcpy(&last, bytes.data() + bytes.size() - 8, 8);
  EXPECT_DOUBLE_EQ(last, 0.25 * 11);
  const LoadedMesh loaded = load_mesh(path);
  EXPECT_EQ(loaded.mesh.num_faces(), 12u);
  EXPECT_NEAR(loaded.mesh.volume(), 1.0, 1e-6);
}

TEST(MeshIo, UnitsScaleToMetres) {
  // A 10 cm cube written in centimetres (edge 10): loaded with scale 0.01 its volume is 1e-3.
  const TriangleMesh cube = test::unit_cube();
  std::vector<Eigen::Vector3d> v = cube.vertices();
  for (auto& p : v) p *= 10.0;
  const fs::path path = test::temp_dir("io") / "cube_cm.stl";
  save_mesh(TriangleMesh(v, cube.faces()), path);
  LoadOptions options;
  options.scale = unit_scale("cm");
  const LoadedMesh loaded = load_mesh(path, options);
  EXPECT_NEAR(loaded.mesh.volume(), 1e-3, 1e-12);
  EXPECT_DOUBLE_EQ(unit_scale("mm"), 1e-3);
  EXPECT_THROW(unit_scale("inch"), InputError);
  // STL repeats every corner: 36 corners merge to 8 vertices, and the report says so.
  EXPECT_EQ(loaded.repairs.merged_vertices, 36u - 8u);
}

TEST(MeshIo, ReadsAsciiStlOffAndGltf) {
  const fs::path dir = test::temp_dir("io");
  // A right tetrahedron with legs 1: volume 1/6, area 3/2 + sqrt(3)/2.
  const double area = 1.5 + std::sqrt(3.0) / 2;
  test::write_bytes(dir / "tet.stl",
                    "solid tet\n"
                    "facet normal 0 0 -1\nouter loop\nvertex 0 0 0\nvertex 0 1 0\nvertex 1 0 0\n"
                    "endloop\nendfacet\n"
                    "facet normal 0 -1 0\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 0 1\n"
                    "endloop\nendfacet\n"
                    "facet normal -1 0 0\nouter loop\nvertex 0 0 0\nvertex 0 0 1\nvertex 0 1 0\n"
                    "endloop\nendfacet\n"
                    "facet normal 1 1 1\nouter loop\nvertex 1 0 0\nvertex 0 1 0\nvertex 0 0 1\n"
                    "endloop\nendfacet\nendsolid tet\n");
  test::write_bytes(dir / "tet.off",
                    "OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n");
  // glTF 2.0 with an embedded buffer: 4 float vertices (48 bytes) + 12 uint16 indices (24 bytes).
  std::string buffer(72, '\0');
  const float vertices[12] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1};
  const std::uint16_t indices[12] = {0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3};
  std::memcpy(buffer.data(), vertices, 48);
  std::memcpy(buffer.data() + 48, indices, 24);
  static const char* kAlphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string base64;
  for (std::size_t i = 0; i < buffer.size(); i += 3) {
    const unsigned n = (static_cast<unsigned char>(buffer[i]) << 16) |
                       (static_cast<unsigned char>(buffer[i + 1]) << 8) |
                       static_cast<unsigned char>(buffer[i + 2]);
    for (int k = 3; k >= 0; --k) base64 += kAlphabet[(n >> (6 * k)) & 63];
  }
  test::write_bytes(
      dir / "tet.gltf",
      R"({"asset":{"version":"2.0"},"scene":0,"scenes":[{"nodes":[0]}],"nodes":[{"mesh":0}],)"
      R"("meshes":[{"primitives":[{"attributes":{"POSITION":0},"indices":1}]}],)"
      R"("buffers":[{"byteLength":72,"uri":"data:application/octet-stream;base64,)" +
          base64 +
          R"("}],"bufferViews":[{"buffer":0,"byteOffset":0,"byteLength":48},)"
          R"({"buffer":0,"byteOffset":48,"byteLength":24}],)"
          R"("accessors":[{"bufferView":0,"componentType":5126,"count":4,"type":"VEC3",)"
          R"("min":[0,0,0],"max":[1,1,1]},{"bufferView":1,"componentType":5123,"count":12,)"
          R"("type":"SCALAR"}]})");
  for (const char* name : {"tet.stl", "tet.off", "tet.gltf"}) {
    SCOPED_TRACE(name);
    const LoadedMesh loaded = load_mesh(dir / name);
    EXPECT_EQ(loaded.mesh.num_faces(), 4u);
    EXPECT_EQ(loaded.mesh.num_vertices(), 4u);
    EXPECT_TRUE(loaded.mesh.closed());
    EXPECT_NEAR(loaded.mesh.volume(), 1.0 / 6.0, 1e-7);
    EXPECT_NEAR(loaded.mesh.total_area(), area, 1e-6);
  }
}

TEST(MeshIo, RealYcbBananaInCentimetres) {
  GRASPMAP_REQUIRE_SHARED(path, "objects/ycb_011_banana/textured.obj");
  LoadOptions options;
  options.scale = unit_scale("cm");
  const LoadedMesh loaded = load_mesh(path, options);
  EXPECT_EQ(loaded.mesh.num_faces(), 6506u);
  EXPECT_TRUE(loaded.mesh.closed());
  EXPECT_TRUE(loaded.mesh.consistently_oriented());
  EXPECT_GT(loaded.mesh.volume(), 0.0);
  const double length = principal_extents(loaded.mesh).x();
  EXPECT_GT(length, 0.18);
  EXPECT_LT(length, 0.20);
  // The texture seams of the scan duplicate vertices, which cleaning merges.
  EXPECT_GT(loaded.repairs.merged_vertices, 0u);
}

TEST(MeshIo, BuiltinNamesAndFilesAreObjects) {
  const LoadedMesh builtin = load_object("sphere");
  EXPECT_EQ(builtin.source, "builtin:sphere");
  const fs::path path = test::temp_dir("io") / "sphere.obj";
  save_mesh(builtin.mesh, path);
  EXPECT_EQ(load_object(path.string()).source, path.string());
  EXPECT_THROW(load_object("no-such-object"), FileError);
}

}  // namespace
}  // namespace graspmap
