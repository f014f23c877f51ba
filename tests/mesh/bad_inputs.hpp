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
  add("garbage.stl", garbage, "cannot read mesh");
  add("garbage.ply", garbage, "cannot read mesh");
  // A binary STL whose header promises 1000 triangles but holds 2.
  std::string truncated(80, ' ');
  const std::uint32_t count = 1000;
  truncated.append(reinterpret_cast<const char*>(&count), 4);
  truncated.append(100, '\0');
  add("truncated.stl", truncated, "cannot read mesh");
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

}  // namespace graspmap::test
