#include <gtest/gtest.h>

#include <sys/stat.h>

#include <algorithm>
#include <cerrno>

#include "bad_inputs.hpp"
#include "graspmap/core/error.hpp"
#include "graspmap/mesh/mesh_io.hpp"

namespace graspmap {
namespace {

void expect_clear_errors(const std::vector<test::BadInput>& inputs) {
  for (const auto& bad : inputs) {
    SCOPED_TRACE(bad.file);
    try {
      load_mesh(bad.file);
      ADD_FAILURE() << "loaded without error";
    } catch (const FileError& e) {
      const std::string message = e.what();
      EXPECT_EQ(e.path(), bad.file);
      EXPECT_EQ(message.rfind(bad.file, 0), 0u) << "the message starts with the file: " << message;
      EXPECT_NE(message.find(bad.expected), std::string::npos) << message;
      EXPECT_EQ(message.find('\n'), std::string::npos) << "one line: " << message;
      for (const char c : message) EXPECT_TRUE(c >= 0x20 && c < 0x7F) << "printable: " << message;
    }
  }
}

/// add(name, bytes, expected): writes the broken file `name` into `dir` and adds it to `cases`
/// with the words its error must hold.
auto case_adder(const std::filesystem::path& dir, std::vector<test::BadInput>& cases) {
  return [dir, &cases](const std::string& name, const std::string& bytes,
                       const std::string& expected) {
    test::write_bytes(dir / name, bytes);
    cases.push_back({(dir / name).string(), expected});
  };
}

TEST(BadMeshInput, EveryBrokenFileGetsAClearError) {
  expect_clear_errors(test::make_bad_inputs(test::temp_dir("bad")));
}

TEST(BadMeshInput, SelfContradictingFilesAreRefusedBeforeTheImporterReadsThem) {
  expect_clear_errors(test::make_inconsistent_inputs(test::temp_dir("inconsistent")));
}

// Inputs the hostile-input audit left accepted or mishandled (issue 22).
TEST(BadMeshInput, AbsurdCoordinatesAndMaterialLibrariesAreRefused) {
  const std::filesystem::path dir = test::temp_dir("absurd");
  std::vector<test::BadInput> cases;
  const auto add = case_adder(dir, cases);
  // Assimp split the 10-million-digit number into 4 KiB pieces and read them as coordinates.
  add("long_number.obj", "v 0 0 0\nv 1 0 0\nv 1 1 " + std::string(10'000'000, '1') + "\nf 1 2 3\n",
      "a coordinate (line 3) has 10000000 characters");
  // 20 integer digits: Assimp's fast_atof overflowed and read a wrong finite value.
  add("overflow.obj", "v 0 0 0\nv 1 0 0\nv 1 1 98765432109876543210\nf 1 2 3\n",
      "more digits than the importer reads right");
  add("word.obj", "v 0 0 0\nv 1 0 0\nv 0 1 one\nf 1 2 3\n", "(line 3) is not a number: 'one'");
  // Found by fuzzing (regressions/mesh_obj): vertices of 5 values (the importer misread the
  // faces after them), and colours on some vertices only.
  add("five_values.obj", "v 0 0 0\nv 1 0 0 5 6\nv 0 1 0\nf 1 2 3\n",
      "a vertex (line 2) has 5 values; a vertex has 3 (x y z), 4 (x y z w) or 6 (x y z r g b)");
  // Found by fuzzing (regressions/mesh_obj): a face of a second object naming a vertex that
  // does not exist; the importer threw and leaked the first object's mesh.
  add("second_object.obj", "o a\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\no b\nf 1 2 9\n",
      "a face (line 7) names vertex 9, but the file has 3 vertices (indices count from 1)");
  add("back_too_far.obj", "v 0 0 0\nv 1 0 0\nf -1 -2 -3\nv 0 1 0\n",
      "a face (line 3) names vertex -3, but 2 vertices precede it");
  add("zero_index.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n", "names vertex 0");
  add("word_index.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 three\n",
      "names 'three', which is not a vertex index");
  add("two_values.obj", "v 0 0 0\nv 1 0\nv 0 1 0\nf 1 2 3\n", "a vertex (line 2) has 2 values");
  add("some_colours.obj", "v 0 0 0\nv 1 0 0 0.5 0.5 0.5\nv 0 1 0\nf 1 2 3\n",
      "vertex colours on some vertices only (line 2 has x y z r g b, line 1 has no colour)");
  add("far.obj", "v 0 0 0\nv 2e6 0 0\nv 0 1 0\nf 1 2 3\n",
      "a vertex lies 2e+06 m from the origin, beyond the 1e+06 m");
  add("far.ply",
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
      "0 0 0\n1 0 0\n0 -3e7 0\n3 0 1 2\n",
      "beyond the 1e+06 m");
  add("far.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 0 5e9\n3 0 1 2\n", "beyond the 1e+06 m");
  // Found by fuzzing (tests/fuzz/regressions/mesh_glb, mesh_gltf): Assimp allocated the 4 GB a
  // GLB chunk declared, and leaked on a data URI byte that is not base64.
  auto u32 = [](std::uint32_t value) { return std::string(reinterpret_cast<char*>(&value), 4); };
  const std::string json = R"({"asset":{"version":"2.0"}})";
  add("huge_chunk.glb", "glTF" + u32(2) + u32(12 + 8 + 28) + u32(0xfffffe10) + "JSON" + json + " ",
      "GLB: a chunk declares 4294966800 bytes, more than the file holds");
  add("short.glb", "glTF" + u32(2) + u32(4000) + u32(28) + "JSON" + json + " ",
      "GLB: the header declares 4000 bytes, the file has 48");
  add("bad_base64.gltf",
      R"({"asset":{"version":"2.0"},"buffers":[{"byteLength":3,"uri":"data:application/octet-stream;base64,AA\xffA"}]})",
      "a base64 data URI holds a byte that is not base64");
  // Found by fuzzing (tests/fuzz/regressions/mesh_ply): Assimp aborted on a face without
  // vertices, in the Release build too (an ai_assert in its triangulation).
  add("empty_face.ply",
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "property float z\nelement face 2\nproperty list uchar int vertex_indices\nend_header\n"
      "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n0\n",
      "'face' element 1 lists no vertices");
  // Found by fuzzing (tests/fuzz/regressions/mesh_off): Assimp read the digits before the '-' as
  // the face count and allocated 65 GB.
  add("counts.off", "OFF\n#0 1 3\n3 004073709551-15 1\n0 0 0\n1 0 0\n0 1 0\n",
      "the header's vertex and face counts '3 004073709551-15' are not whole numbers");
  // Found by fuzzing (tests/fuzz/regressions/mesh_off): Assimp read the count glued to the
  // keyword and asked for 35 GB; a variant's counts are checked like OFF's.
  add("glued.off", "OFF771095571095509 4\n1COFF3\n", "keyword 'OFF771095571095509' is not OFF");
  add("variant.off", "COFF\n771095571095509 1 0\n0 0 0 1 1 1 1\n",
      "declares 771095571095509 vertices and 1 faces, more than the file can hold");
  add("dimension.off", "nOFF 3\n8 900000000 0\n0 0 0\n", "more than the file can hold");
  // Found by fuzzing (tests/fuzz/regressions/mesh_off): a count line of one word, the face count
  // read from the next line (2 GB).
  add("split_counts.off", "OFF\n#0 1  3\n3004073709551\n34 0 1 4\n3 0 1 2\n",
      "count line '3004073709551' needs the vertex and the face count");
  // Found by fuzzing (tests/fuzz/regressions/mesh_glb): "GlTF" read by Assimp past the file's
  // end.
  add("magic.glb",
      std::string("GlTF\x02\0\0\0\x2f\0\0\0\x1b\0\0\0JSON{\"asset\":{\"version\":\"2.0\"}}", 47),
      "not a GLB file");
  // Found by fuzzing (tests/fuzz/regressions/mesh_ply): Assimp leaked on a second format line
  // with a property glued to its version.
  add("two_formats.ply",
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "property float z\nelement face 1\nformat binary_big_endian 1.0property list uchar int "
      "vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n",
      "malformed PLY format line");
  add("format_twice.ply",
      "ply\nformat ascii 1.0\nformat ascii 1.0\nelement vertex 3\nproperty float x\n"
      "property float y\nproperty float z\nelement face 1\nproperty list uchar int "
      "vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n",
      "a second PLY format line");
  // Found by fuzzing (tests/fuzz/regressions/mesh_ply): Assimp sized the mesh's vertices by the
  // first 'vertex' element and wrote a second, longer one past them (a heap overflow); a second
  // element of faces ('face' or 'tristrips') overflowed its faces the same way.
  // Found by fuzzing: Assimp read an unknown element's count from the digits its name starts
  // with, 444444444444444 (truncated to 1.2 billion instances of 24 bytes).
  add("element_name_digits.ply",
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "property float z\nelement 444444444444444face 1\nproperty list uchar int "
      "vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n",
      "a PLY element name must start with a letter: '444444444444444face' (line 7)");
  add("second_vertex_element.ply",
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "property float z\nelement vertex 4\nproperty float x\nproperty float y\n"
      "property float z\nend_header\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n1 0 1\n0 1 1\n1 1 1\n",
      "a second PLY 'vertex' element (line 7)");
  add("second_face_element.ply",
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "property float z\nelement face 1\nproperty list uchar int vertex_indices\n"
      "element face 2\nproperty list uchar int vertex_indices\nend_header\n"
      "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n3 0 1 2\n3 0 2 1\n",
      "a second PLY element of faces ('face', line 9");
  add("strips_then_faces.ply",
      "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
      "property float z\nelement tristrips 1\nproperty list int int vertex_indices\n"
      "element face 3\nproperty list uchar int vertex_indices\nend_header\n"
      "0 0 0\n1 0 0\n0 1 0\n1 1 0\n4 0 1 2 3\n3 0 1 2\n3 1 3 2\n3 0 1 3\n",
      "PLY triangle strips ('tristrips' element, line 7)");
  // Assimp 5.2 keeps one triangle of each strip: a strip of 4 triangles loaded as 1, silently.
  add("strip.ply",
      "ply\nformat ascii 1.0\nelement vertex 6\nproperty float x\nproperty float y\n"
      "property float z\nelement tristrips 1\nproperty list int int vertex_indices\n"
      "end_header\n0 0 0\n1 0 0\n0 1 0\n1 1 0\n0 2 0\n1 2 0\n6 0 1 2 3 4 5\n",
      "are not supported: the mesh importer (Assimp 5.2) keeps one triangle of each strip");
  // Made by hand from Assimp's PLY reader: it reads a face's texture coordinates two by two for
  // the vertices of its index list, through a null pointer without one (SEGV, in Release too)
  // and past the end of a shorter one.
  add("texcoords_without_indices.ply",
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "property float z\nelement face 1\nproperty list uchar float texcoord\nend_header\n"
      "0 0 0\n1 0 0\n0 1 0\n6 0 0 1 0 0 1\n",
      "the PLY 'face' element has a 'texcoord' list but no 'vertex_indices' list");
  add("texcoords_past_indices.ply",
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "property float z\nelement face 1\nproperty list uchar int vertex_indices\n"
      "property list uchar float texcoord\nend_header\n0 0 0\n1 0 0\n0 1 0\n"
      "1 0 6 0 0 1 0 0 1\n",
      "'face' element 0 has 6 texture coordinates for 1 vertices (at most two for each)");
  // Found by fuzzing (tests/fuzz/regressions/mesh_ply): Assimp leaked on a word among the values
  // (this one holds a control character, refused as such; a word without one is refused as not
  // a number).
  add("word.ply",
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
      "0 0 0\n1 0 0\n0 1\x01 0\n3 0 1 2\n",
      "'vertex' element 2 (line 12) holds a control character (byte 1)");
  // Found by fuzzing (tests/fuzz/regressions/mesh_ply): a vertical tab after end_header made
  // Assimp's reader seek forever.
  add("tab_after_end_header.ply",
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\v\n"
      "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n",
      "the PLY header (line 9) holds a control character (byte 11)");
  // Found by fuzzing (regressions/mesh_ply): a form feed among a vertex's values; Assimp read
  // the values around it otherwise and aborted in its triangulation.
  add("form_feed.ply",
      "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
      "property float z\nelement face 2\nproperty list uchar int vertex_indices\nend_header\n"
      "0 0 0\n1 0 0\n0 1 0\n01\f 0 31\n3 0 1 3\n3 0 3 2\n",
      "'vertex' element 3 (line 13) holds a control character (byte 12)");
  // Assimp's OBJ and OFF readers end a line or a number at other control characters than the
  // pre-scan's word splitting does (as its PLY reader did above): text lines hold none of them.
  add("form_feed.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2\f 3\n",
      "a line (line 4) holds a control character (byte 12");
  add("vertical_tab.obj", "v 0 0 0\nv 1 0\v 0\nv 0 1 0\nf 1 2 3\n",
      "a line (line 2) holds a control character (byte 11");
  add("lone_carriage_return.obj", "v 0 0 0\rv 1 0 0\nv 0 1 0\nf 1 2 3\n",
      "a line (line 1) holds a control character (byte 13");
  add("nul.obj", std::string("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\0\n", 33),
      "a line (line 4) holds a control character (byte 0");
  add("form_feed.off", "OFF\n3 1 0\n0 0 0\n1 0\f 0\n0 1 0\n3 0 1 2\n",
      "line 4 holds a control character (byte 12");
  add("data_after_end_header.ply", "ply\nformat ascii 1.0\ncomment x\nend_header 1 0 0\n",
      "the PLY end_header line (line 4) holds more than 'end_header'");
  expect_clear_errors(cases);
  // Colours on every vertex, and a homogeneous w, still load.
  test::write_bytes(dir / "coloured.obj",
                    "v 0 0 0 1 0 0\nv 1 0 0 0 1 0\nv 0 1 0 0 0 1\nv 0 0 1 1 1 1\n"
                    "f 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n");
  EXPECT_EQ(load_mesh((dir / "coloured.obj").string()).mesh.num_faces(), 4u);
  // A face may name a vertex defined after it (the importer resolves indices at the end).
  test::write_bytes(dir / "forward.obj",
                    "f 1 2 3\nv 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf -4 -3 -1\n");
  EXPECT_EQ(load_mesh((dir / "forward.obj").string()).mesh.num_faces(), 2u);
  test::write_bytes(dir / "homogeneous.obj", "v 0 0 0\nv 2 0 0 2\nv 0 1 0 1\nf 1 2 3\n");
  EXPECT_EQ(load_mesh((dir / "homogeneous.obj").string()).mesh.bounds().max().x(), 1.0);
  // What Assimp's OBJ importer needed refused, the OBJ reader reads (test_obj_reader.cpp): a
  // material library that is a folder or a FIFO (it is never opened), and a coordinate '.125287'
  // (Assimp dropped the whole vertex; fuzzing, regressions/mesh_obj).
  std::filesystem::create_directories(dir / "materials");
  ASSERT_EQ(::mkfifo((dir / "pipe.mtl").c_str(), 0600) == 0 || errno == EEXIST, true);
  for (const char* library : {"materials", "mis/", "mis/..", "pipe.mtl"}) {
    test::write_bytes(dir / "library.obj",
                      std::string("mtllib ") + library + "\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
    EXPECT_EQ(load_mesh((dir / "library.obj").string()).mesh.num_faces(), 1u) << library;
  }
  test::write_bytes(dir / "leading_point.obj",
                    "v 0.2751470 .125287 0.446676\nv 0.3 0.05 0.6\nv 0.05 -0.6 0.3\nf 3 2 1\n");
  EXPECT_EQ(load_mesh((dir / "leading_point.obj").string()).mesh.num_vertices(), 3u);
  // Two texture coordinates for each of a face's vertices still load.
  test::write_bytes(dir / "texcoords.ply",
                    "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                    "property float z\nelement face 1\nproperty list uchar int vertex_indices\n"
                    "property list uchar float texcoord\nend_header\n0 0 0\n1 0 0\n0 1 0\n"
                    "3 0 1 2 6 0 0 1 0 0 1\n");
  EXPECT_EQ(load_mesh((dir / "texcoords.ply").string()).mesh.num_faces(), 1u);
}

/// A glTF of one primitive of `mode` over the square's 4 vertices, its POSITION accessor
/// declaring `count` of them (`count_json`: the JSON value, for counts that are not numbers).
std::string square_gltf(int mode, const std::string& count_json) {
  return R"({"asset":{"version":"2.0"},"scene":0,"scenes":[{"nodes":[0]}],"nodes":[{"mesh":0}],)"
         R"("buffers":[{"byteLength":48,"uri":"data:application/octet-stream;base64,)"
         R"(AAAAAAAAAAAAAAAAAACAPwAAAAAAAAAAAAAAAAAAgD8AAAAAAACAPwAAgD8AAAAA"}],)"
         R"("bufferViews":[{"buffer":0,"byteOffset":0,"byteLength":48}],)"
         R"("accessors":[{"bufferView":0,"componentType":5126,"count":)" +
         count_json +
         R"(,"type":"VEC3","min":[0,0,0],"max":[1,1,0]}],)"
         R"("meshes":[{"primitives":[{"attributes":{"POSITION":0},"mode":)" +
         std::to_string(mode) + "}]}]}";
}

// Found by CI's fuzz campaign (tests/fuzz/regressions/mesh_glb): Assimp sized a triangle strip's
// faces as its vertex count less 2, unchecked, and asked for 64 GB for a strip of no vertex.
TEST(BadMeshInput, GltfPrimitivesTheImporterMishandlesAreRefused) {
  const std::filesystem::path dir = test::temp_dir("strips");
  std::vector<test::BadInput> cases;
  const auto add = case_adder(dir, cases);
  add("strip0.gltf", square_gltf(5, "0"),
      "glTF: primitive 1 of mesh 1 is a triangle strip of 0 vertices; it needs at least 3");
  add("strip2.gltf", square_gltf(5, "2"), "triangle strip of 2 vertices");
  add("fan1.gltf", square_gltf(6, "1"), "triangle fan of 1 vertices");
  add("line_strip0.gltf", square_gltf(3, "0"), "line strip of 0 vertices; it needs at least 2");
  add("negative.gltf", square_gltf(5, "-1"), "triangle strip of -1 vertices");
  add("fraction.gltf", square_gltf(5, "2.5"), "triangle strip of 2.5 vertices");
  add("not_json.gltf", square_gltf(5, "4") + "}", "glTF: its JSON does not parse");
  // Found by fuzzing (regressions/mesh_gltf): a long media type wrapped Assimp's offsets into
  // the URI, and it decoded the bytes before it as base64 (a throw and a leak).
  add(
      "long_media_type.gltf",
      [&] {
        std::string text = square_gltf(4, "4");
        const std::string type = "application/octet-stream";
        return text.replace(text.find(type), type.size(), std::string(120, 'x') + type);
      }(),
      "a data URI's header (before its comma) has 156 characters, more than the 126");
  // Found by fuzzing (tests/fuzz/regressions/mesh_glb): a line loop with indices and no POSITION
  // made Assimp dereference a null accessor; indices that are not scalars made it leak.
  const auto edited = [](std::string text, const std::string& from, const std::string& to) {
    return text.replace(text.find(from), from.size(), to);
  };
  const std::string square = square_gltf(4, "4");
  add("no_position.gltf", edited(square, R"("attributes":{"POSITION":0})", R"("attributes":{})"),
      "glTF: primitive 1 of mesh 1 has no POSITION attribute");
  add("missing_accessor.gltf", edited(square, R"("POSITION":0)", R"("POSITION":3)"),
      "its POSITION accessor 3 does not exist");
  add("scalar_positions.gltf", edited(square, R"("type":"VEC3")", R"("type":"SCALAR")"),
      R"(its POSITION accessor's type is "SCALAR", not "VEC3")");
  add("vector_indices.gltf", edited(square, R"("mode":4)", R"("mode":2,"indices":0)"),
      R"(its indices accessor's type is "VEC3", not "SCALAR")");
  // Found by fuzzing (tests/fuzz/regressions/mesh_glb, crash-64429e4...): a line loop with
  // indices whose POSITION accessor had no componentType: Assimp skipped the accessor's size
  // check and read the vertices through a null pointer (a SEGV, in Release too).
  add("no_component_type.gltf",
      edited(edited(square, R"("componentType":5126,)", ""), R"("mode":4)", R"("mode":2)"),
      "its POSITION accessor's componentType is none, not one of glTF's");
  add("byte_positions.gltf", edited(square, R"("componentType":5126)", R"("componentType":5121)"),
      "its POSITION accessor's componentType is 5121, not 5126 (float)");
  add("odd_component_type.gltf",
      edited(square, R"("componentType":5126)", R"("componentType":5124)"),
      "its POSITION accessor's componentType is 5124, not one of glTF's");
  auto u32 = [](std::uint32_t value) { return std::string(reinterpret_cast<char*>(&value), 4); };
  const std::string json = square_gltf(5, "1");
  const std::string padded = json + std::string((4 - json.size() % 4) % 4, '\0');
  add("strip1.glb",
      "glTF" + u32(2) + u32(static_cast<std::uint32_t>(20 + padded.size())) +
          u32(static_cast<std::uint32_t>(padded.size())) + "JSON" + padded,
      "triangle strip of 1 vertices");
  expect_clear_errors(cases);

  // A strip and a fan that can hold faces still load: the square's 4 vertices are 2 triangles.
  for (const int mode : {5, 6}) {
    SCOPED_TRACE(mode);
    test::write_bytes(dir / "square.gltf", square_gltf(mode, "4"));
    EXPECT_EQ(load_mesh((dir / "square.gltf").string()).mesh.num_faces(), 2u);
  }
}

// Found by fuzzing (tests/fuzz/regressions/mesh_stl): Assimp's ASCII STL importer throws on
// what it cannot parse and leaks the mesh and node of the solid (an ASan leak report; in Release
// an error naming Assimp's buffers). The pre-scan refuses the file by the format's grammar first.
TEST(BadMeshInput, AsciiStlOutsideTheGrammarIsRefusedBeforeTheImporter) {
  const std::filesystem::path dir = test::temp_dir("ascii-stl");
  std::vector<test::BadInput> cases;
  const auto add = case_adder(dir, cases);
  const std::string facet =
      "facet normal 0 0 1\n outer loop\n  vertex 0 0 0\n  vertex 1 0 0\n  vertex 0 1 0\n"
      " endloop\nendfacet\n";
  // The fuzzer's input: a facet whose 'normal' is damaged. Assimp stored one normal for it
  // instead of three, so its normals outnumbered its vertices: it threw and leaked 2464 bytes.
  add("no_normal.stl",
      "solid t\n" + facet +
          "facet normaVmHWM: 0\n outer loop\n  vertex 0 0 0\n  vertex 0 0 1\n  vertex 0 1 0\n"
          " endloop\nendfacet\nendsolid t\n",
      "ASCII STL facet 2 (line 9): 'facet' must be followed by 'normal' and three numbers");
  add("normal_word.stl",
      "solid t\n" + facet + "facet normal 0 0 up\n" + facet.substr(19) + "endsolid\n",
      "facet 2 (line 9): a facet normal needs three numbers");
  add("two_vertices.stl",
      "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nendloop\nendfacet\n"
      "endsolid t\n",
      "ASCII STL facet 1 (line 6) has 2 vertices, a facet has 3");
  // Numbers Assimp's fast_atof throws on (an exponent without digits), stops inside ("0x1", a
  // comma not followed by a digit) or overflows on (20 integer digits).
  for (const std::string number : {"1e", "0x1", "1,", "98765432109876543210", ".", "1.5.", "-"})
    add("number_" + std::to_string(cases.size()) + ".stl",
        "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 " + number +
            " 0\nvertex 0 1 0\nendloop\nendfacet\nendsolid t\n",
        "facet 1 (line 5): a vertex needs three numbers");
  add("name_keyword.stl", "solid t facet normal 0 0 1\n" + facet + "endsolid t\n",
      "(line 1): the solid's name holds the keyword 'facet'");
  add("long_name.stl", "solid " + std::string(1024, 'n') + "\n" + facet + "endsolid\n",
      "the solid's name has 1024 characters, the importer reads at most 1023");
  add("empty_solid.stl", "solid a\n" + facet + "endsolid a\nsolid b\nendsolid b\n",
      "ASCII STL solid 2 (line 10) has no facets");
  add("no_endsolid.stl", "solid t\n" + facet,
      "the file ends before 'endsolid' of solid 1 (truncated)");
  add("stray_word.stl", "solid t\n" + facet + "endsolid t\ngarbage\n",
      "(line 10): 'garbage' after 'endsolid', where only another 'solid' may follow");
  add("carriage_return.stl", "solid t\rfacet normal 0 0 1\n" + facet.substr(19) + "endsolid\n",
      "ASCII STL (line 1) holds a control character (byte 13");
  add("blank_first_line.stl", "\nsolid t\n" + facet + "endsolid\n",
      "the first line must begin with 'solid'");
  add("outer.stl", "solid t\nfacet normal 0 0 1\nouter\n",
      "facet 1 (line 3): 'outer loop' expected");
  expect_clear_errors(cases);
}

TEST(BadMeshInput, AsciiStlWithinTheGrammarLoads) {
  const std::filesystem::path dir = test::temp_dir("ascii-stl-good");
  // CRLF line ends, tabs, blank lines, indentation, two solids, names after endsolid or none,
  // every number form Assimp reads (a comma as the decimal mark; a NaN normal: the mesh's normals
  // come from its vertices).
  test::write_bytes(
      dir / "two.stl",
      "solid first part\r\n\r\n\tfacet normal nan -nan INF\r\n outer loop\r\n"
      "  vertex 0 0 0\r\n  vertex\t1. 0 0\r\n  vertex 0 +.1e1 -0\r\n endloop\r\nendfacet\r\n"
      "endsolid first part\r\n\r\nsolid\r\nfacet normal 0 0 1\nouter loop\nvertex 0 0 1E+0\n"
      "vertex 1,0 0 1\nvertex 0 1 000000000000000000001\nendloop\nendfacet\nendsolid");
  const LoadedMesh loaded = load_mesh(dir / "two.stl");
  EXPECT_EQ(loaded.mesh.num_faces(), 2u);
  double highest = 0.0;
  for (const auto& v : loaded.mesh.vertices()) highest = std::max(highest, v.z());
  EXPECT_EQ(highest, 1.0);
}

// The OFF keyword's variants pass the pre-scan (their lines are the importer's to read).
TEST(BadMeshInput, OffVariantsWithinTheirCountsLoad) {
  const std::filesystem::path dir = test::temp_dir("off-variants");
  const std::string triangle = "3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
  const std::string coloured = "3 1 0\n0 0 0 1 0 0 1\n1 0 0 0 1 0 1\n0 1 0 0 0 1 1\n3 0 1 2\n";
  for (const auto& [name, text] : std::vector<std::pair<std::string, std::string>>{
           {"plain.off", "OFF\n" + triangle},
           {"one_line.off", "OFF 3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"},
           {"no_keyword.off", triangle},
           {"coloured.off", "COFF\n" + coloured}}) {
    SCOPED_TRACE(name);
    test::write_bytes(dir / name, text);
    EXPECT_EQ(load_mesh(dir / name).mesh.num_faces(), 1u);
  }
}

TEST(BadMeshInput, TheCoordinateRangeIsInMetresAfterTheUnits) {
  const std::filesystem::path dir = test::temp_dir("absurd-units");
  test::write_bytes(dir / "mm.obj", "v 0 0 0\nv 9e8 0 0\nv 0 1 0\nf 1 2 3\n");
  LoadOptions millimetres;
  millimetres.scale = 0.001;
  double farthest = 0.0;
  const LoadedMesh loaded = load_mesh(dir / "mm.obj", millimetres);
  for (const auto& v : loaded.mesh.vertices()) farthest = std::max(farthest, v.x());
  EXPECT_NEAR(farthest, 9e5, 1e-6);
  EXPECT_THROW(load_mesh(dir / "mm.obj"), FileError);  // 9e8 m
  // A missing material library is only the importer's warning: the mesh loads.
  test::write_bytes(dir / "nomtl.obj", "mtllib gone.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  EXPECT_EQ(load_mesh(dir / "nomtl.obj").mesh.num_faces(), 1u);
}

TEST(BadMeshInput, BadScaleIsRefused) {
  LoadOptions options;
  options.scale = -1;
  EXPECT_THROW(load_object("mug-file-that-does-not-exist.obj", options), InputError);
}

}  // namespace
}  // namespace graspmap
