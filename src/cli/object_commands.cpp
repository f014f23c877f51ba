// graspmap object list | make | info
#include <memory>

#include "cli_common.hpp"
#include "graspmap/mesh/builtin_objects.hpp"
#include "graspmap/mesh/mesh_io.hpp"

namespace graspmap::cli {

namespace {

nlohmann::json vector_json(const Eigen::Vector3d& v) {
  return {v.x(), v.y(), v.z()};
}

nlohmann::json mesh_info(const LoadedMesh& loaded) {
  const TriangleMesh& mesh = loaded.mesh;
  nlohmann::json parts = nlohmann::json::object();
  for (std::size_t p = 0; p < mesh.part_names().size(); ++p) {
    std::size_t count = 0;
    for (std::size_t f = 0; f < mesh.num_faces(); ++f) count += mesh.face_part(f) == p;
    parts[mesh.part_names()[p]] = count;
  }
  nlohmann::json info = {{"source", loaded.source},
                         {"triangles", mesh.num_faces()},
                         {"vertices", mesh.num_vertices()},
                         {"area", mesh.total_area()},
                         {"volume", mesh.volume()},
                         {"closed", mesh.closed()},
                         {"consistently_oriented", mesh.consistently_oriented()},
                         {"center", vector_json(mesh.center())},
                         {"center_is_volume_centroid", mesh.center_is_volume_centroid()},
                         {"rho", mesh.rho()},
                         {"bbox_min", vector_json(mesh.bounds().min())},
                         {"bbox_max", vector_json(mesh.bounds().max())},
                         {"principal_extents", vector_json(principal_extents(mesh))},
                         {"length", principal_extents(mesh).x()},
                         {"repairs", repairs_to_json(loaded.repairs)}};
  if (!parts.empty()) info["parts"] = parts;
  return info;
}

}  // namespace

void register_object_commands(CLI::App& app) {
  CLI::App* object = app.add_subcommand("object", "built-in test objects and mesh files");
  object->require_subcommand(1);

  object->add_subcommand("list", "print the names of the built-in objects as a JSON array")
      ->callback([] { print_json(builtin_object_names()); });

  struct MakeArgs {
    std::string name, out;
    int resolution = 0;
  };
  auto make_args = std::make_shared<MakeArgs>();
  CLI::App* make = object->add_subcommand("make", "write a built-in object to a mesh file");
  make->add_option("name", make_args->name, "built-in object name")
      ->required()
      ->check(CLI::IsMember(builtin_object_names()));
  add_out_option(*make, make_args->out, "output file: .obj, .stl or .ply")->required();
  make->add_option("--resolution", make_args->resolution,
                   "segments around the circumference (8-512, default 48)")
      ->check(CLI::Range(8, 512));
  make->callback([make_args] {
    const TriangleMesh mesh = make_builtin_object(make_args->name, make_args->resolution);
    save_mesh(mesh, make_args->out);
    note("wrote " + make_args->out + " (" + std::to_string(mesh.num_faces()) + " triangles)");
  });

  auto info_args = std::make_shared<ObjectOptions>();
  CLI::App* info = object->add_subcommand(
      "info",
      "print a mesh's properties as JSON (triangles, area, volume, closed, center, rho, "
      "bounding box, repairs)");
  info_args->add_to(*info, ObjectOptions::Given::positional);
  info->callback([info_args] { print_json(mesh_info(info_args->load())); });
}

}  // namespace graspmap::cli
