#pragma once

#include <cstring>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "test_support.hpp"

namespace graspmap::test {

/// Real broken mesh files, each with the words its error message must contain.
struct BadInput {
  std::string file;
  std::string expected;  ///< a phrase of the error message
};

inline std::vector<BadInput> make_bad_inputs(const std::filesystem::path& dir) {
  std::vector<BadInput> cases;
  auto add = [&](const std::string& name, const std::string& bytes, const std::string& expected) {
    write_bytes(dir / name, bytes);
    cases.push_back({(dir / name).string(), expected});
  };
  cases.push_back({(dir / "missing.obj").string(), "no such file"});
  add("empty.stl", "", "empty");
  std::string garbage(4096, '\0');
  for (std::size_t i = 0; i < garbage.size(); ++i)
    garbage[i] = static_cast<char>((i * 2654435761u) >> 13);
  add("garbage.stl", garbage, "binary STL: the header declares");
  add("garbage.ply", garbage, "not a PLY file");
  // A binary STL whose header promises 1000 triangles but holds 2.
  std::string truncated(80, ' ');
  const std::uint32_t count = 1000;
  truncated.append(reinterpret_cast<const char*>(&count), 4);
  truncated.append(100, '\0');
  add("truncated.stl", truncated, "declares 1000 triangles");
  add("nan.obj", "v 0 0 0\nv 1 0 0\nv 0 nan 0\nf 1 2 3\n", "NaN");
  add("inf.obj", "v 0 0 0\nv 1 0 0\nv 0 1e999 0\nf 1 2 3\n", "NaN or infinite");
  add("index.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 7\n", "");
  add("nofaces.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\n", "");
  add("degenerate.obj", "v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\nf 1 3 2\n", "degenerate");
  add("hugecount.ply",
      "ply\nformat ascii 1.0\nelement vertex 4000000000\nproperty float x\nproperty float y\n"
      "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
      "0 0 0\n",
      "more than the file");
  add("hugecount_binary.ply",
      "ply\nformat binary_little_endian 1.0\nelement vertex 400000000\nproperty float x\n"
      "property float y\nproperty float z\nelement face 1\n"
      "property list uchar int vertex_indices\nend_header\n0000000000",
      "more than the file");
  add("hugecount.off", "OFF\n3 4000000000 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n", "more than the file");
  add("truncated.ply",
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
      "0 0 0\n1 0\n",
      "");
  add("mesh.xyz", "1 2 3\n", "unsupported mesh format");
  std::filesystem::create_directories(dir / "folder.obj");
  cases.push_back({(dir / "folder.obj").string(), "directory"});
  return cases;
}

/// Files whose structure contradicts itself in ways Assimp 5.2 does not notice: it hung, allocated
/// what the file declared, or read them silently wrong (clamped indices, zeros for missing values,
/// a dropped vertex).
inline std::vector<BadInput> make_inconsistent_inputs(const std::filesystem::path& dir) {
  std::vector<BadInput> cases;
  auto add = [&](const std::string& name, const std::string& bytes, const std::string& expected) {
    write_bytes(dir / name, bytes);
    cases.push_back({(dir / name).string(), expected});
  };
  auto binary = [](auto value) {
    return std::string(reinterpret_cast<const char*>(&value), sizeof value);
  };
  const std::string ply_header =
      "element vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
      "element face 1\n";
  std::string vertices;
  for (float v : {0.f, 0.f, 0.f, 1.f, 0.f, 0.f, 0.f, 1.f, 0.f}) vertices += binary(v);
  // Assimp looped forever on a header that never ends.
  add("no_end_header.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n",
      "no end_header");
  // Assimp allocated 2^31 indices (14 GB) for this 60-byte file.
  add("huge_list.ply",
      "ply\nformat binary_little_endian 1.0\n" + ply_header +
          "property list int int vertex_indices\nend_header\n" + vertices +
          binary(std::int32_t{0x7fffffff}) + binary(std::int32_t{0}) + binary(std::int32_t{1}),
      "declares a list of 2147483647 values");
  add("negative_list.ply",
      "ply\nformat binary_little_endian 1.0\n" + ply_header +
          "property list int int vertex_indices\nend_header\n" + vertices +
          binary(std::int32_t{-1}),
      "negative list length");
  add("truncated_vertex.ply",
      "ply\nformat binary_little_endian 1.0\n" + ply_header +
          "property list uchar int vertex_indices\nend_header\n" + vertices.substr(0, 20),
      "ends inside 'vertex' element 1");
  // Assimp read the 197 missing indices as zeros and accepted the file.
  add("short_list.ply",
      "ply\nformat ascii 1.0\n" + ply_header +
          "property list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n200 0 1 2\n",
      "fewer than its properties need");
  add("no_xyz.ply",
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float a\nproperty float b\n"
      "property float c\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
      "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n",
      "no x, y and z");
  // Assimp clamped the index to the last vertex: a different triangle, no error.
  add("index.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 5\n", "refers to vertex '5'");
  add("negative_index.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 -1\n", "refers to vertex '-1'");
  add("short_face.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n100000000 0 1 2\n",
      "declares 100000000 vertices but lists 3");
  std::string triangle = binary(0.f) + binary(0.f) + binary(1.f) + vertices + std::string(2, '\0');
  std::string header(80, ' ');
  header.replace(0, 6, "binary");
  add("huge_count.stl", header + binary(std::uint32_t{0xFFFFFFFF}) + triangle + triangle,
      "declares 4294967295 triangles");
  add("count_exceeds.stl", header + binary(std::uint32_t{10}) + triangle + triangle,
      "declares 10 triangles (584 bytes), the file has 184 bytes");
  // Starts with "solid" like many binary exporters: Assimp then parsed it as ASCII and quoted
  // the binary header in its message.
  std::string solid_header = header;
  solid_header.replace(0, 6, "solid\xff");
  add("solid_binary.stl", solid_header + binary(std::uint32_t{5}) + triangle,
      "declares 5 triangles");
  // Assimp dropped the fourth vertex silently.
  add("four_vertices.stl",
      "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\n"
      "vertex 1 1 0\nendloop\nendfacet\nendsolid t\n",
      "has 4 vertices, a facet has 3");
  add("short.stl", std::string(40, '\0'), "too short for a binary STL");
  // Assimp failed on these with a message quoting the rest of the file, and leaked memory.
  add("words.stl",
      "solid t\nfacet normal 0 0 1\nouter loop\nvertex a b c\nvertex 1 0 0\nvertex 0 1 0\n"
      "endloop\nendfacet\nendsolid t\n",
      "facet 1 (line 4): a vertex needs three numbers");
  add("cut.stl", "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\n",
      "the file ends inside the facet");
  return cases;
}

}  // namespace graspmap::test
