// The OBJ reader against Assimp, which read OBJ files before it (issue 23): every file both can
// read gives the same cleaned mesh, bit for bit (the content hash ties grasp maps to it), and
// broken files get an error naming the line.

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "graspmap/core/error.hpp"
#include "graspmap/mesh/builtin_objects.hpp"
#include "graspmap/mesh/mesh_cleaning.hpp"
#include "graspmap/mesh/mesh_io.hpp"
#include "mesh_readers.hpp"
#include "test_support.hpp"

namespace graspmap {
namespace {

namespace fs = std::filesystem;

TriangleMesh cleaned(detail::RawMesh raw) {
  RepairReport report;
  return clean_mesh(TriangleMesh(std::move(raw.vertices), std::move(raw.faces)), report);
}

/// Both readers give the same cleaned mesh: the same vertices in the same order (bit for bit:
/// the content hash covers the coordinates' bytes) and the same triangles.
void expect_same_as_assimp(const fs::path& path) {
  SCOPED_TRACE(path.string());
  const TriangleMesh before = cleaned(detail::read_with_assimp(path.string()));
  const TriangleMesh after = cleaned(detail::read_obj(path.string()));
  ASSERT_EQ(after.num_vertices(), before.num_vertices());
  ASSERT_EQ(after.num_faces(), before.num_faces());
  std::size_t different_vertices = 0, different_faces = 0;
  for (std::size_t v = 0; v < before.num_vertices(); ++v)
    different_vertices += before.vertices()[v] != after.vertices()[v];
  for (std::size_t f = 0; f < before.num_faces(); ++f)
    different_faces += before.face(f) != after.face(f);
  EXPECT_EQ(different_vertices, 0u);
  EXPECT_EQ(different_faces, 0u);
  EXPECT_EQ(after.content_hash(), before.content_hash());
  // load_mesh cleans the reader's arrays without building the raw mesh first: the same mesh.
  EXPECT_EQ(load_mesh(path).mesh.content_hash(), before.content_hash());
}

fs::path write_obj(const std::string& name, const std::string& text) {
  const fs::path path = test::temp_dir("obj_reader") / name;
  test::write_bytes(path, text);
  return path;
}

TEST(ObjReader, SharedScansReadAsAssimpReadThem) {
  for (const char* relative :
       {"objects/ycb_011_banana/textured.obj", "objects/ycb_011_banana/collision.obj",
        "objects/pybullet_toys/bunny.obj", "objects/pybullet_toys/torus_textured.obj"}) {
    GRASPMAP_REQUIRE_SHARED(path, relative);
    expect_same_as_assimp(path);
  }
}

TEST(ObjReader, BuiltinObjectsWrittenAsObjReadAsAssimpReadThem) {
  for (const std::string& name : builtin_object_names()) {
    const fs::path path = test::temp_dir("obj_reader") / (name + ".obj");
    save_mesh(make_builtin_object(name), path);
    expect_same_as_assimp(path);
  }
}

TEST(ObjReader, WhatRealFilesHoldReadsAsAssimpReadIt) {
  // Texture and normal indices, negative indices, comments, CRLF, a continued line, groups,
  // smoothing groups, materials, lines and points, blank lines, w and numbers of every form.
  const std::string text =
      "# a comment\r\nmtllib scene.mtl\r\no box\r\n"
      "v 0 0 0\r\nv 1 0 0\r\nv 1 1 0\r\nv 0 1 0\r\n"
      "v 0 0 1.0\r\nv 1.e0 0 1\r\nv 2 2 2 2\r\nv -0 +1 1E0\r\n"
      "v 0.021029244484765345 -1.0000000000000000001 7.5e-3\r\n"
      "vt 0 0\r\nvt 1 0\r\nvn 0 0 1\r\n\r\nusemtl red\r\ns 1\r\n"
      "f 1/1/1 4/2/1 3/1/1 2/2/1\r\nf 5//1 6//1 7//1 8//1\r\n"
      "g side\r\nf 1/1 2/2 \\\r\n 6/1\r\nf -8 -3 -4\r\n"
      "l 1 2\r\np 3\r\nusemtl blue\r\nf 2 3 7 6\r\nf 3 4 8 7\r\nf 4 1 5 8\r\n"
      "f 9 1 2\r\n";
  expect_same_as_assimp(write_obj("features.obj", text));
}

TEST(ObjReader, ConcaveQuadsAreSplitAtTheirConcaveCorner) {
  // Corner 2 (1, 1) of the first quad and corner 3 of the second are concave; the third is a
  // bent (non-planar) quad.
  const std::string text =
      "v 0 0 0\nv 4 0 0\nv 1 1 0\nv 0 4 0\nv 5 5 0\nv 9 5 0\nv 9 9 0\nv 8 6 0\n"
      "v 0 0 3\nv 1 0 3\nv 1 1 4\nv 0 1 3\n"
      "f 1 2 3 4\nf 5 6 7 8\nf 9 10 11 12\n";
  expect_same_as_assimp(write_obj("concave.obj", text));
  const detail::RawMesh raw = detail::read_obj(write_obj("concave.obj", text).string());
  ASSERT_EQ(raw.faces.size(), 6u);
  // The fan from the concave corner (vertex 3 of the file, numbered 2 here).
  EXPECT_EQ(raw.faces[0], (Face{2, 3, 0}));
  EXPECT_EQ(raw.faces[1], (Face{2, 0, 1}));
}

TEST(ObjReader, AnObjectNamedAgainGetsItsLaterMeshesInAssimpsOrder) {
  // 'o a' again makes object a current; the mesh its new material starts belongs to a, so
  // Assimp's scene lists those faces before b's.
  const std::string text =
      "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nv 1 1 1\n"
      "o a\nusemtl m1\nf 1 2 3\no b\nf 1 2 4\no a\nf 2 3 5\nusemtl m2\nf 1 3 4\n"
      "g c\nf 3 4 5\ng c\nf 1 4 5\ng d\nusemtl m1\nf 2 4 5\n";
  expect_same_as_assimp(write_obj("objects.obj", text));
}

TEST(ObjReader, ForwardReferencesAndUnusedVerticesAreCounted) {
  const fs::path path = write_obj(
      "forward.obj", "f 1 2 3\nv 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nv 5 5 5\nf -4 -3 -2\n");
  expect_same_as_assimp(path);
  const LoadedMesh loaded = load_mesh(path);
  EXPECT_EQ(loaded.mesh.num_faces(), 2u);
  EXPECT_EQ(loaded.repairs.unreferenced_vertices, 1u);
  EXPECT_EQ(loaded.repairs.merged_vertices, 0u);
}

TEST(ObjReader, ConvexPolygonsAreFannedFromTheirLastCornerAsAssimpDid) {
  // Planar convex polygons of 5 to 12 corners, which Assimp's earcut fans from the last corner.
  std::string text;
  for (const int n : {5, 6, 7, 8, 12}) {
    for (int i = 0; i < n; ++i) {
      const double a = 2.0 * M_PI * i / n;
      text += "v " + std::to_string(std::cos(a)) + " " + std::to_string(std::sin(a)) + " 0\n";
    }
  }
  text += "f 1 2 3 4 5\nf 6 7 8 9 10 11\nf 12 13 14 15 16 17 18\nf 19 20 21 22 23 24 25 26\n";
  text += "f 27 28 29 30 31 32 33 34 35 36 37 38\n";
  const fs::path path = write_obj("polygons.obj", text);
  expect_same_as_assimp(path);
  const detail::RawMesh raw = detail::read_obj(path.string());
  EXPECT_EQ(raw.faces.size(), 3u + 4u + 5u + 6u + 10u);
}

TEST(ObjReader, ConcaveAndNonPlanarPolygonsAreCutAsAssimpCutThem) {
  // An L, a comb (corners on the diagonals earcut tries), collinear and repeated corners, an
  // arrow, and a bent, jagged ring of 9 corners.
  std::string text =
      "v 0 0 0\nv 2 0 0\nv 2 1 0\nv 1 1 0\nv 1 2 0\nv 0 2 0\nf 1 2 3 4 5 6\n"
      "v 0 0 1\nv 5 0 1\nv 5 3 1\nv 4 3 1\nv 4 1 1\nv 3 1 1\nv 3 3 1\nv 2 3 1\nv 2 1 1\n"
      "v 1 1 1\nv 1 3 1\nv 0 3 1\nf 7 8 9 10 11 12 13 14 15 16 17 18\n"
      "v 0 0 2\nv 1 0 2\nv 2 0 2\nv 3 0 2\nv 3 1 2\nv 1.5 2 2\nv 0 1 2\nf 19 20 21 22 23 24 25\n"
      "v 0 0 3\nv 2 0 3\nv 2 0 3\nv 2 2 3\nv 0 2 3\nf 26 27 28 29 30\n"
      "v 0 0 4\nv 4 2 4\nv 0 4 4\nv 1 2 4\nv 0.5 1 4\nf 31 32 33 34 35\n";
  for (int i = 0; i < 9; ++i) {
    const double a = 2.0 * M_PI * i / 9, r = i % 2 == 0 ? 1.0 : 0.55;
    text += "v " + std::to_string(r * std::cos(a)) + " " + std::to_string(0.3 * std::cos(a) + 5) +
            " " + std::to_string(r * std::sin(a)) + "\n";
  }
  text += "f -1 -2 -3 -4 -5 -6 -7 -8 -9\n";
  expect_same_as_assimp(write_obj("concave_polygons.obj", text));
  // The L is cut as Assimp cut it: the first ear (6, 1, 2) has corner 4 on its edge, so the
  // triangles overlap outside the L and a clockwise one cancels the overlap (area still 3).
  const detail::RawMesh raw =
      detail::read_obj(write_obj("l_shape.obj",
                                 "v 0 0 0\nv 2 0 0\nv 2 1 0\nv 1 1 0\nv 1 2 0\nv 0 2 0\n"
                                 "f 1 2 3 4 5 6\n")
                           .string());
  ASSERT_EQ(raw.faces.size(), 4u);
  double area = 0.0;
  int clockwise = 0;
  for (const Face& f : raw.faces) {
    const double z = (raw.vertices[f[1]] - raw.vertices[f[0]])
                         .cross(raw.vertices[f[2]] - raw.vertices[f[0]])
                         .z();
    area += 0.5 * z;
    clockwise += z < 0.0;
  }
  EXPECT_DOUBLE_EQ(area, 3.0);
  EXPECT_EQ(clockwise, 1);
}

TEST(ObjReader, NumbersAssimpDroppedAreReadNow) {
  // Assimp dropped a vertex whose coordinate started with '.', without an error.
  const LoadedMesh loaded =
      load_mesh(write_obj("point.obj", "v 0 0 0\nv .5 0 0\nv 0 -.25 0\nf 1 2 3\n"));
  EXPECT_EQ(loaded.mesh.bounds().max().x(), 0.5f);
  EXPECT_EQ(loaded.mesh.bounds().min().y(), -0.25f);
}

TEST(ObjReader, ACommentMayEndAFaceLine) {
  // Assimp refused it ("Invalid face index"), and so did the pre-scan before it.
  EXPECT_EQ(load_mesh(write_obj("comment.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf -1 -2 -3 # c\n"))
                .mesh.num_faces(),
            1u);
}

TEST(ObjReader, MaterialLibrariesAreNotOpened) {
  // Assimp opened them (and blocked on a FIFO, leaked on a folder); the reader does not.
  const fs::path dir = test::temp_dir("obj_reader");
  fs::create_directories(dir / "materials");
  EXPECT_EQ(load_mesh(write_obj("mtl_folder.obj",
                                "mtllib materials\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n"))
                .mesh.num_faces(),
            1u);
}

TEST(ObjReader, BrokenFilesGetTheirLineInTheError) {
  struct Case {
    const char* name;
    std::string text;
    const char* expected;
  };
  const std::vector<Case> cases = {
      {"nan.obj", "v 0 0 0\nv 1 0 0\nv 0 nan 0\nf 1 2 3\n",
       "a vertex (line 3) has a NaN or infinite coordinate"},
      {"inf.obj", "v 0 0 0\nv 1 0 0\nv 0 -1e999 0\nf 1 2 3\n",
       "a vertex (line 3) has a NaN or infinite coordinate"},
      {"w_zero.obj", "v 0 0 0\nv 1 0 0 0\nv 0 1 0\nf 1 2 3\n", "a vertex (line 2) has w = 0"},
      {"two_corners.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2\nf 1 2 3\n",
       "a face (line 4) has 2 corners; a face needs 3 or more"},
      {"truncated_face.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 1 ",
       "a face (line 5) has 1 corners; a face needs 3 or more"},
      {"truncated_vertex.obj", "v 0 0 0\nv 1 0 0\nv 0 1", "a vertex (line 3) has 2 values"},
      {"zero.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n", "a face (line 4) names vertex 0"},
      {"range.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 1 2 4\n",
       "a face (line 5) names vertex 4, but the file has 3 vertices (indices count from 1)"},
      {"huge_index.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 99999999999\n",
       "a face (line 4) names vertex 99999999999, but the file has 3 vertices"},
      {"back.obj", "v 0 0 0\nf -1 -2 -3\n", "a face (line 2) names vertex -2, but 1 vertices"},
      {"most_negative.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 -9223372036854775808\n",
       "names vertex -9223372036854775808, but 3 vertices precede it"},
      {"texture_word.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1/a 2 3\n",
       "a face (line 4) names '1/a', which is not a vertex index"},
      {"slashes.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1/1/1/1 2 3\n",
       "names '1/1/1/1', which is not a vertex index"},
      {"glued.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3x\n", "names '3x', which is not"},
      {"hex.obj", "v 0 0 0\nv 0x10 0 0\nv 0 1 0\nf 1 2 3\n",
       "a coordinate (line 2) is not a number: '0x10'"},
      {"comma.obj", "v 0 0 0\nv 1,5 0 0\nv 0 1 0\nf 1 2 3\n", "is not a number: '1,5'"},
      {"exponent.obj", "v 0 0 0\nv 1e 0 0\nv 0 1 0\nf 1 2 3\n", "is not a number: '1e'"},
      {"dot.obj", "v 0 0 0\nv . 0 0\nv 0 1 0\nf 1 2 3\n", "is not a number: '.'"},
      {"continued.obj", "v 0 0 0\nv 1 0 \\\n0 0 0\nv 0 1 0\nf 1 2 3\n",
       "a vertex (line 2) has 5 values"},
      {"no_faces.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nl 1 2\n", "the mesh is empty (no triangles)"},
      {"text.obj", "This is not a mesh.\nJust words.\n", "the mesh is empty (no triangles)"},
      {"binary.obj",
       std::string("\x7f"
                   "ELF\x02\x01\x01\0\0\0",
                   10),
       "a line (line 1) holds a control character (byte 2"},
      {"huge_polygon.obj",
       "v 0 0 0\nv 1 0 0\nv 0 1 0\nf" +
           [] {
             std::string corners;
             for (int i = 0; i < 5000; ++i)
               corners.append(i % 3 == 0 ? " 1" : i % 3 == 1 ? " 2" : " 3");
             return corners;
           }() +
           "\n",
       "a face (line 4) has 5000 corners, more than the 4096 this reader triangulates"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    const fs::path path = write_obj(c.name, c.text);
    try {
      load_mesh(path);
      ADD_FAILURE() << "loaded without error";
    } catch (const FileError& e) {
      EXPECT_EQ(e.path(), path.string());
      EXPECT_NE(std::string(e.what()).find(c.expected), std::string::npos) << e.what();
    }
  }
}

TEST(ObjReader, ALineLongerThanTheReadBlockIsReadWhole) {
  // The reader reads 1 MiB blocks: a comment of 3 MiB, then a face split across two blocks.
  std::string text = "v 0 0 0\nv 1 0 0\nv 0 1 0\n#" + std::string(3 << 20, 'x') + "\n";
  text += std::string((1 << 20) - text.size() % (1 << 20) - 3, ' ') + "f 1 2 3\n";
  const LoadedMesh loaded = load_mesh(write_obj("long_line.obj", text));
  EXPECT_EQ(loaded.mesh.num_faces(), 1u);
}

}  // namespace
}  // namespace graspmap
