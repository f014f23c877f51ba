// fuzz_seeds OUT: writes the generated part of every target's seed corpus to OUT/<target>/ and
// the option parser's dictionary to OUT/cli_options.dict. Generated, not committed: meshes of the
// built-in objects in every format the tool writes (and small hand-written files for the formats
// it only reads), a grasp map and a capability map made as the tests make them, and one command
// line per command. graspmap.sh adds the shipped data and the shared test data beside them.
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "base64.hpp"
#include "capability_fixtures.hpp"
#include "cli_common.hpp"
#include "graspmap/capability/capability_map.hpp"
#include "graspmap/capability/map_file.hpp"
#include "graspmap/capability/sphere_map_builder.hpp"
#include "graspmap/core/atomic_file.hpp"
#include "graspmap/grasp_map/grasp_map_file.hpp"
#include "graspmap/mesh/builtin_objects.hpp"
#include "graspmap/mesh/mesh_io.hpp"
#include "graspmap_fixtures.hpp"

namespace fs = std::filesystem;
using namespace graspmap;

namespace {

void put(const fs::path& file, const std::string& bytes) {
  fs::create_directories(file.parent_path());
  std::ofstream(file, std::ios::binary) << bytes;
}

const char* const kAsciiStl =
    "solid tetra\n"
    "facet normal 0 0 -1\n outer loop\n  vertex 0 0 0\n  vertex 0 1 0\n  vertex 1 0 0\n"
    " endloop\nendfacet\n"
    "facet normal 0 -1 0\n outer loop\n  vertex 0 0 0\n  vertex 1 0 0\n  vertex 0 0 1\n"
    " endloop\nendfacet\n"
    "facet normal -1 0 0\n outer loop\n  vertex 0 0 0\n  vertex 0 0 1\n  vertex 0 1 0\n"
    " endloop\nendfacet\n"
    "facet normal 1 1 1\n outer loop\n  vertex 1 0 0\n  vertex 0 1 0\n  vertex 0 0 1\n"
    " endloop\nendfacet\n"
    "endsolid tetra\n";

const char* const kAsciiPly =
    "ply\nformat ascii 1.0\ncomment a tetrahedron\nelement vertex 4\nproperty float x\n"
    "property float y\nproperty float z\nelement face 4\nproperty list uchar int vertex_indices\n"
    "end_header\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";

const char* const kOff =
    "OFF\n# a tetrahedron\n4 4 6\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n"
    "3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";

// A tetrahedron: 4 float32 positions then 12 uint16 indices, 72 bytes.
std::string tetra_buffer() {
  const float positions[12] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1};
  const std::uint16_t indices[12] = {0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3};
  std::string bytes(reinterpret_cast<const char*>(positions), sizeof positions);
  bytes.append(reinterpret_cast<const char*>(indices), sizeof indices);
  return bytes;
}

std::string gltf_json(const std::string& buffer_uri) {
  return R"({"asset":{"version":"2.0"},"scene":0,"scenes":[{"nodes":[0]}],"nodes":[{"mesh":0}],)"
         R"("meshes":[{"primitives":[{"attributes":{"POSITION":0},"indices":1,"mode":4}]}],)"
         R"("buffers":[{"byteLength":72)" +
         (buffer_uri.empty() ? std::string() : R"(,"uri":")" + buffer_uri + "\"") +
         R"(}],"bufferViews":[{"buffer":0,"byteOffset":0,"byteLength":48,"target":34962},)"
         R"({"buffer":0,"byteOffset":48,"byteLength":24,"target":34963}],)"
         R"("accessors":[{"bufferView":0,"componentType":5126,"count":4,"type":"VEC3",)"
         R"("min":[0,0,0],"max":[1,1,1]},{"bufferView":1,"componentType":5123,"count":12,)"
         R"("type":"SCALAR"}]})";
}

void append_u32(std::string& bytes, std::uint32_t value) {
  bytes.append(reinterpret_cast<const char*>(&value), 4);
}

// GLB: a 12-byte header, the JSON chunk (padded with spaces) and the BIN chunk.
std::string glb() {
  std::string json = gltf_json("");
  json.resize((json.size() + 3) / 4 * 4, ' ');
  const std::string bin = tetra_buffer();
  std::string bytes = "glTF";
  append_u32(bytes, 2);
  append_u32(bytes, static_cast<std::uint32_t>(12 + 8 + json.size() + 8 + bin.size()));
  append_u32(bytes, static_cast<std::uint32_t>(json.size()));
  bytes += "JSON" + json;
  append_u32(bytes, static_cast<std::uint32_t>(bin.size()));
  bytes += std::string("BIN\0", 4) + bin;
  return bytes;
}

void mesh_seeds(const fs::path& out) {
  for (const std::string& name : builtin_object_names()) {
    const TriangleMesh mesh = make_builtin_object(name, 8);
    for (const char* ext : {"obj", "stl", "ply"}) {
      const fs::path dir = out / ("mesh_" + std::string(ext));
      fs::create_directories(dir);
      save_mesh(mesh, dir / (name + "." + ext));
    }
  }
  put(out / "mesh_obj/with_mtl.obj",
      "mtllib missing.mtl\no tetra\nv 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nvn 0 0 1\nvt 0 0\n"
      "usemtl red\ng side\ns 1\nf 1/1/1 3/1/1 2/1/1\nf 1 2 4\nf 1//1 4//1 3//1\nf -3 -2 -1\n");
  put(out / "mesh_stl/tetra_ascii.stl", kAsciiStl);
  put(out / "mesh_ply/tetra_ascii.ply", kAsciiPly);
  put(out / "mesh_off/tetra.off", kOff);
  put(out / "mesh_off/tetra_colour.off",
      "COFF\n4 4 0\n0 0 0 255 0 0 255\n1 0 0 0 255 0 255\n0 1 0 0 0 255 255\n0 0 1 9 9 9 255\n"
      "3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n");
  put(out / "mesh_gltf/tetra.gltf", gltf_json("data:application/octet-stream;base64," +
                                              base64_encode(tetra_buffer().data(), 72)));
  put(out / "mesh_glb/tetra.glb", glb());
}

void map_seeds(const fs::path& out) {
  const TriangleMesh mesh = test::grid_mesh(3);
  GraspMap map = test::random_map(mesh, 40, 3);
  const fs::path grasp_map = out / "grasp_map_file/map.h5";
  fs::create_directories(grasp_map.parent_path());
  save_grasp_map(map, grasp_map);
  put(out / "grasp_map_sealed/map.h5", read_file(grasp_map).substr(512));

  MapSettings settings;
  settings.voxel_edge = 0.25;
  settings.points = 12;
  settings.rolls = 2;
  const ReachabilitySphereMap spheres = build_sphere_map(test::tilted_cone_oracle(), settings);
  fs::create_directories(out / "capability_map");
  save_capability_file(out / "capability_map/map.h5", spheres, CapabilityMap::fit(spheres));
  save_checkpoint(out / "capability_map/checkpoint.h5", spheres);
  fs::create_directories(out / "capability_map_sealed");
  for (const char* name : {"map.h5", "checkpoint.h5"})
    put(out / "capability_map_sealed" / name, read_file(out / "capability_map" / name).substr(512));
}

void json_seeds(const fs::path& out) {
  put(out / "contacts/two.json", R"({"grasps": [{"points": [[0.05, 0, 0], [-0.05, 0, 0]]},)"
                                 R"( {"points": [[0, 0.05, 0], [0, -0.05, 0], [0, 0, 0.05]],)"
                                 R"( "normals": [[0, 1, 0], [0, -1, 0], [0, 0, 1]]}]})");
  put(out / "grasps_jsonl/one.jsonl",
      R"({"attempt": 3, "points": [[0.1, 0, 0], [-0.1, 0, 0]], "normals": [[1, 0, 0], [-1, 0, 0]],)"
      R"( "faces": [4, 9], "fingers": ["thumb", "index"], "palm_pose": [0, 0, 0.2, 0, 0, 0, 1],)"
      R"( "joints": {"a": 0.1, "b": -0.2}, "quality": 0.05, "robust_quality": 0.04,)"
      R"( "max_fingertip_error": 0.001, "funnel": [{"stage": "x", "count": 1}],)"
      R"( "arm_joints": {"j1": 0.5}, "flange_pose": [0.5, 0, 0.5, 0, 0, 0, 1]})"
      "\n\n"
      R"({"attempt": 4, "points": [], "normals": [], "faces": [], "fingers": [],)"
      R"( "palm_pose": [0, 0, 0, 0, 0, 0, 1], "joints": {}, "quality": 0, "robust_quality": 0})"
      "\n");
}

// One command line per command (one argument a line), and every command and option name as the
// option parser's dictionary.
void collect_names(const CLI::App& app, std::vector<std::string>& names) {
  for (const CLI::Option* option : app.get_options())
    for (const std::string& name : option->get_lnames()) names.push_back("--" + name);
  for (const CLI::App* command : app.get_subcommands({})) {
    names.push_back(command->get_name());
    collect_names(*command, names);
  }
}

void cli_seeds(const fs::path& out) {
  const std::vector<std::string> lines = {
      "object\nlist",
      "object\ninfo\nmug\n--units\nmm",
      "plan\n--object\nmug\n--count\n5\n--seed\n1\n--out\ng.jsonl\n--threads\n2",
      "plan\n--object\nbanana\n--map\nm.h5\n--learn\n--checkpoint\n10\n--theta-quality\n2",
      "quality\n--object\ncube.ply\n--contacts\nc.json\n--mu\n0.5\n--edges\n8\n--metrics\nepsilon,"
      "ows",
      "map\nbuild\n--object\nmug\n--grasps\n10\n--out\nm.h5",
      "map\nexport\nm.h5\n--object\nmug\n--attribute\nprobability\n--out\nm.ply",
      "map\nupgrade\nold.h5\nm.h5",
      "capmap\nbuild\n--voxel\n0.1\n--out\nc.h5",
      "capmap\ninfo\nc.h5",
      "arm\ninfo",
      "hand\ninfo\n--hand\ndefault",
      "bench\ntable1\n--objects\nsphere\nmug\n--map-grasps\n10\n--grasps\n5",
      "view\n--object\nmug\n--grasps\ng.jsonl\n--out\nv.html",
      "plan\n--object\nmug\n--export-count\n-1\n--seed\n-1",
      "--version",
  };
  for (std::size_t i = 0; i < lines.size(); ++i)
    put(out / "cli_options" / ("line" + std::to_string(i)), lines[i]);
  CLI::App app{"graspmap"};
  cli::configure_app(app);
  std::vector<std::string> names;
  collect_names(app, names);
  std::ofstream dict(out / "cli_options.dict");
  for (const std::string& name : names) dict << '"' << name << "\"\n";
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: fuzz_seeds OUT_DIR\n";
    return 2;
  }
  const fs::path out = argv[1];
  mesh_seeds(out);
  map_seeds(out);
  json_seeds(out);
  cli_seeds(out);
  return 0;
}
