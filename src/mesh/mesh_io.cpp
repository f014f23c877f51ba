#include "graspmap/mesh/mesh_io.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <fstream>
#include <optional>
#include <sstream>

#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <assimp/Importer.hpp>

#include "graspmap/core/atomic_file.hpp"
#include "graspmap/core/error.hpp"
#include "graspmap/core/setup_profile.hpp"
#include "graspmap/core/text.hpp"
#include "graspmap/mesh/builtin_objects.hpp"
#include "mesh_prescan.hpp"
#include "mesh_readers.hpp"

namespace graspmap {

namespace fs = std::filesystem;

double unit_scale(const std::string& unit) {
  if (unit == "m") return 1.0;
  if (unit == "cm") return 0.01;
  if (unit == "mm") return 0.001;
  throw InputError("unknown unit '" + unit + "' (use m, cm or mm)");
}

namespace {

/// No object to grasp spans a thousand kilometres: a coordinate beyond it is a wrong unit, a
/// corrupt file or an attack on the arithmetic downstream (squared distances overflow near 1e154).
constexpr double kMaxCoordinateMetres = 1e6;

std::string lower_extension(const fs::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

// Appends every triangle of the node's meshes, in the scene's root frame.
void collect(const aiScene& scene, const aiNode& node, const aiMatrix4x4& parent,
             std::vector<Eigen::Vector3d>& vertices, std::vector<Face>& faces,
             std::size_t& skipped_primitives) {
  const aiMatrix4x4 transform = parent * node.mTransformation;
  for (unsigned m = 0; m < node.mNumMeshes; ++m) {
    const aiMesh& mesh = *scene.mMeshes[node.mMeshes[m]];
    const auto base = static_cast<std::uint32_t>(vertices.size());
    for (unsigned v = 0; v < mesh.mNumVertices; ++v) {
      const aiVector3D p = transform * mesh.mVertices[v];
      vertices.emplace_back(p.x, p.y, p.z);
    }
    for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
      const aiFace& face = mesh.mFaces[f];
      if (face.mNumIndices != 3) {
        ++skipped_primitives;
        continue;
      }
      faces.push_back({base + face.mIndices[0], base + face.mIndices[1], base + face.mIndices[2]});
    }
  }
  for (unsigned c = 0; c < node.mNumChildren; ++c)
    collect(scene, *node.mChildren[c], transform, vertices, faces, skipped_primitives);
}

}  // namespace

namespace detail {

RawMesh read_with_assimp(const std::string& name) {
  Assimp::Importer importer;
  // Lines and points are dropped by the importer; we clean the triangles ourselves so that every
  // repair can be reported.
  importer.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE,
                              aiPrimitiveType_POINT | aiPrimitiveType_LINE);
  const aiScene* scene = importer.ReadFile(
      name, aiProcess_Triangulate | aiProcess_SortByPType | aiProcess_ValidateDataStructure);
  if (scene == nullptr) {
    // Assimp's messages can quote the file's bytes (a binary STL header as a mesh name).
    std::string why = printable(importer.GetErrorString());
    if (why.empty()) why = "unreadable or malformed mesh file";
    if (why.find("bad_alloc") != std::string::npos)
      why = "out of memory: the file declares more data than it holds (corrupt?)";
    throw FileError(name, "cannot read mesh: " + why);
  }
  if ((scene->mFlags & AI_SCENE_FLAGS_INCOMPLETE) != 0 || scene->mRootNode == nullptr)
    throw FileError(name, "the file holds no complete mesh");
  RawMesh raw;
  collect(*scene, *scene->mRootNode, aiMatrix4x4(), raw.vertices, raw.faces,
          raw.skipped_primitives);
  return raw;
}

}  // namespace detail

namespace {

/// The file's mesh as its reader gives it: OBJ by our own reader, the rest through Assimp after
/// the pre-scan of what Assimp misreads.
detail::RawMesh read_mesh_file(const std::string& name, const std::string& ext) {
  if (ext == ".obj") {
    const SetupStep step("read (OBJ)");
    return detail::read_obj(name);
  }
  {
    const SetupStep step("pre-scan");
    detail::prescan_mesh_file(name, ext);
  }
  const SetupStep step("read (Assimp)");
  return detail::read_with_assimp(name);
}

/// Scales to metres and refuses coordinates no object has.
void scale_vertices(std::vector<Eigen::Vector3d>& vertices, double scale, const std::string& name) {
  for (auto& v : vertices) {
    if (!v.allFinite()) throw FileError(name, "a vertex has a NaN or infinite coordinate");
    v *= scale;
    if (!v.allFinite()) throw FileError(name, "a vertex overflows after scaling to metres");
    if (v.cwiseAbs().maxCoeff() > kMaxCoordinateMetres) {
      std::ostringstream why;
      why << "a vertex lies " << v.cwiseAbs().maxCoeff() << " m from the origin, beyond the "
          << kMaxCoordinateMetres << " m any object can span (wrong units?)";
      throw FileError(name, why.str());
    }
  }
}

}  // namespace

LoadedMesh load_mesh(const fs::path& path, const LoadOptions& options) {
  const std::string name = path.string();
  std::error_code ec;
  if (!fs::exists(path, ec)) throw FileError(name, "no such file");
  if (fs::is_directory(path, ec)) throw FileError(name, "is a directory, not a mesh file");
  {
    std::ifstream probe(path, std::ios::binary);
    if (!probe) throw FileError(name, std::string("cannot open: ") + std::strerror(errno));
    if (probe.peek() == std::ifstream::traits_type::eof()) throw FileError(name, "file is empty");
  }
  if (!(options.scale > 0.0) || !std::isfinite(options.scale))
    throw InputError("the unit scale must be a positive finite number");
  static const char* const kFormats[] = {".obj", ".stl", ".ply", ".off", ".gltf", ".glb"};
  const std::string ext = lower_extension(path);
  if (std::find(std::begin(kFormats), std::end(kFormats), ext) == std::end(kFormats))
    throw FileError(
        name, "unsupported mesh format '" + ext + "' (use .obj, .stl, .ply, .off, .gltf or .glb)");

  detail::RawMesh raw = read_mesh_file(name, ext);
  if (raw.faces.empty()) throw FileError(name, "the mesh is empty (no triangles)");
  scale_vertices(raw.vertices, options.scale, name);

  LoadedMesh loaded;
  loaded.source = name;
  try {
    const SetupStep step("cleaning");
    loaded.mesh = detail::clean_mesh_arrays(std::move(raw.vertices), std::move(raw.faces),
                                            loaded.repairs, options.clean);
  } catch (const FileError&) {
    throw;
  } catch (const InputError& e) {
    throw FileError(name, e.what());
  }
  // The OBJ reader leaves out the vertices no face names; cleaning would have dropped them.
  loaded.repairs.unreferenced_vertices += raw.unreferenced_vertices;
  return loaded;
}

LoadedMesh load_object(const std::string& name_or_path, const LoadOptions& options,
                       int resolution) {
  std::error_code ec;
  if (is_builtin_object(name_or_path) && !fs::exists(name_or_path, ec)) {
    LoadedMesh loaded;
    loaded.mesh = make_builtin_object(name_or_path, resolution);
    loaded.source = "builtin:" + name_or_path;
    return loaded;
  }
  return load_mesh(name_or_path, options);
}

namespace {

template <typename T>
void put(std::ostream& out, T value) {
  out.write(reinterpret_cast<const char*>(&value), sizeof(T));
}

void write_obj(const TriangleMesh& mesh, std::ostream& out) {
  out.precision(17);
  out << "# graspmap mesh, metres\n";
  for (const auto& v : mesh.vertices())
    out << "v " << v.x() << ' ' << v.y() << ' ' << v.z() << '\n';
  for (const Face& f : mesh.faces())
    out << "f " << f[0] + 1 << ' ' << f[1] + 1 << ' ' << f[2] + 1 << '\n';
}

void write_stl(const TriangleMesh& mesh, std::ostream& out) {
  char header[80] = {};
  std::snprintf(header, sizeof header, "graspmap binary STL, metres");
  out.write(header, sizeof header);
  put(out, static_cast<std::uint32_t>(mesh.num_faces()));
  for (std::size_t f = 0; f < mesh.num_faces(); ++f) {
    for (int k = 0; k < 3; ++k) put(out, static_cast<float>(mesh.normal(f)[k]));
    for (int c = 0; c < 3; ++c)
      for (int k = 0; k < 3; ++k) put(out, static_cast<float>(mesh.corner(f, c)[k]));
    put(out, std::uint16_t{0});
  }
}

void write_ply(const TriangleMesh& mesh, const FaceAttributes& attributes, std::ostream& out) {
  const bool colors = !attributes.colors.empty();
  const bool parts = !mesh.part_names().empty();
  out << "ply\nformat binary_little_endian 1.0\ncomment graspmap mesh, metres\n";
  for (std::size_t p = 0; p < mesh.part_names().size(); ++p)
    out << "comment part " << p << ' ' << mesh.part_names()[p] << '\n';
  out << "element vertex " << mesh.num_vertices()
      << "\nproperty double x\nproperty double y\nproperty double z\n";
  out << "element face " << mesh.num_faces() << "\nproperty list uchar int vertex_indices\n";
  if (colors) out << "property uchar red\nproperty uchar green\nproperty uchar blue\n";
  if (parts) out << "property ushort part\n";
  for (const auto& [name, values] : attributes.scalars) out << "property double " << name << '\n';
  out << "end_header\n";
  for (const auto& v : mesh.vertices())
    for (int k = 0; k < 3; ++k) put(out, v[k]);
  for (std::size_t f = 0; f < mesh.num_faces(); ++f) {
    put(out, std::uint8_t{3});
    for (std::uint32_t index : mesh.face(f)) put(out, static_cast<std::int32_t>(index));
    if (colors)
      for (std::uint8_t c : attributes.colors[f]) put(out, c);
    if (parts) put(out, mesh.face_part(f));
    for (const auto& scalar : attributes.scalars) put(out, scalar.second[f]);
  }
}

void check_attributes(const TriangleMesh& mesh, const FaceAttributes& attributes,
                      const std::string& name) {
  if (!attributes.colors.empty() && attributes.colors.size() != mesh.num_faces())
    throw FileError(name, "face colours: one per face needed");
  for (const auto& [property, values] : attributes.scalars) {
    if (values.size() != mesh.num_faces())
      throw FileError(name, "face property '" + property + "': one value per face needed");
    if (property.empty() || property.find_first_of(" \t\n") != std::string::npos)
      throw FileError(name, "face property names must be single words");
  }
}

}  // namespace

void save_mesh(const TriangleMesh& mesh, const fs::path& path, const FaceAttributes& attributes) {
  const std::string name = path.string();
  const std::string ext = lower_extension(path);
  if (ext != ".obj" && ext != ".stl" && ext != ".ply")
    throw FileError(name, "cannot write format '" + ext + "' (use .obj, .stl or .ply)");
  check_attributes(mesh, attributes, name);
  const bool has_attributes = !attributes.colors.empty() || !attributes.scalars.empty();
  if (has_attributes && ext != ".ply")
    throw FileError(name, "per-face colours and values can only be written to .ply");
  write_file_atomically(path, [&](const fs::path& temp) {
    std::ofstream out(temp, std::ios::binary | std::ios::trunc);
    if (!out) throw FileError(name, std::string("cannot write: ") + std::strerror(errno));
    if (ext == ".obj")
      write_obj(mesh, out);
    else if (ext == ".stl")
      write_stl(mesh, out);
    else
      write_ply(mesh, attributes, out);
    out.flush();
    if (!out) throw FileError(name, write_failure());
  });
}

}  // namespace graspmap
