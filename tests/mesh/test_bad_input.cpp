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
  auto add = [&](const std::string& name, const std::string& bytes, const std::string& expected) {
    test::write_bytes(dir / name, bytes);
    cases.push_back({(dir / name).string(), expected});
  };
  // Assimp split the 10-million-digit number into 4 KiB pieces and read them as coordinates.
  add("long_number.obj", "v 0 0 0\nv 1 0 0\nv 1 1 " + std::string(10'000'000, '1') + "\nf 1 2 3\n",
      "a coordinate (line 3) has 10000000 characters");
  // 20 integer digits: Assimp's fast_atof overflowed and read a wrong finite value.
  add("overflow.obj", "v 0 0 0\nv 1 0 0\nv 1 1 98765432109876543210\nf 1 2 3\n",
      "more digits than the importer reads right");
  add("word.obj", "v 0 0 0\nv 1 0 0\nv 0 1 one\nf 1 2 3\n", "(line 3) is not a number: 'one'");
  add("far.obj", "v 0 0 0\nv 2e6 0 0\nv 0 1 0\nf 1 2 3\n",
      "a vertex lies 2e+06 m from the origin, beyond the 1e+06 m");
  add("far.ply",
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
      "0 0 0\n1 0 0\n0 -3e7 0\n3 0 1 2\n",
      "beyond the 1e+06 m");
  add("far.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 0 5e9\n3 0 1 2\n", "beyond the 1e+06 m");
  // A folder as the material library: a clean error in Release, a leak inside Assimp under ASan.
  std::filesystem::create_directories(dir / "materials");
  add("mtllib_folder.obj", "mtllib materials\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n",
      "mtllib (line 1) names 'materials', which is not a regular file");
  // A FIFO: the importer blocked forever reading it.
  ASSERT_EQ(::mkfifo((dir / "pipe.mtl").c_str(), 0600) == 0 || errno == EEXIST, true);
  add("mtllib_fifo.obj", "mtllib pipe.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n",
      "names 'pipe.mtl', which is not a regular file");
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
  // Found by fuzzing (tests/fuzz/regressions/mesh_ply): Assimp leaked on a word among the values.
  add("word.ply",
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
      "0 0 0\n1 0 0\n0 1\x01 0\n3 0 1 2\n",
      "'1?' is not a number");
  expect_clear_errors(cases);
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
