// graspmap.Mesh, builtin_object, load_mesh: meshes in and out as numpy arrays.
#include <limits>
#include <memory>

#include "bindings.hpp"
#include "graspmap/core/error.hpp"
#include "graspmap/mesh/builtin_objects.hpp"
#include "graspmap/mesh/mesh_cleaning.hpp"
#include "graspmap/mesh/mesh_io.hpp"

namespace graspmap::python {

namespace {

using MeshPtr = std::shared_ptr<TriangleMesh>;

// The library stores a mesh's points as Eigen::Vector3d and its faces as 3 uint32 indices, both
// without padding, so numpy can view them in place.
static_assert(sizeof(Eigen::Vector3d) == 3 * sizeof(double));
static_assert(sizeof(Face) == 3 * sizeof(std::uint32_t));

py::array points_view(const std::vector<Eigen::Vector3d>& points, py::handle owner) {
  return readonly_view(points.empty() ? nullptr : points.front().data(),
                       {static_cast<py::ssize_t>(points.size()), 3},
                       {sizeof(Eigen::Vector3d), sizeof(double)}, owner);
}

MeshPtr mesh_from_arrays(const py::array& vertices_in, const py::array& faces_in) {
  const auto vertices =
      py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(vertices_in);
  if (!vertices || vertices.ndim() != 2 || vertices.shape(1) != 3)
    throw py::value_error("vertices must be an n x 3 array of numbers");
  // Float face indices would be truncated silently: integers only.
  const char kind = faces_in.dtype().kind();
  if ((kind != 'i' && kind != 'u') || faces_in.ndim() != 2 || faces_in.shape(1) != 3)
    throw py::value_error("faces must be an m x 3 array of integer vertex indices");
  const auto faces =
      py::array_t<std::int64_t, py::array::c_style | py::array::forcecast>::ensure(faces_in);
  const py::ssize_t n = vertices.shape(0), m = faces.shape(0);
  std::vector<Eigen::Vector3d> points(static_cast<std::size_t>(n));
  for (py::ssize_t i = 0; i < n; ++i)
    points[static_cast<std::size_t>(i)] =
        Eigen::Vector3d(vertices.at(i, 0), vertices.at(i, 1), vertices.at(i, 2));
  std::vector<Face> triangles(static_cast<std::size_t>(m));
  for (py::ssize_t f = 0; f < m; ++f)
    for (int k = 0; k < 3; ++k) {
      const std::int64_t index = faces.at(f, k);
      if (index < 0 || index >= n)
        throw py::value_error("faces[" + std::to_string(f) + "][" + std::to_string(k) +
                              "] = " + std::to_string(index) + " is not a vertex index (0 to " +
                              std::to_string(n - 1) + ")");
      triangles[static_cast<std::size_t>(f)][static_cast<std::size_t>(k)] =
          static_cast<std::uint32_t>(index);
    }
  if (n > std::numeric_limits<std::uint32_t>::max())
    throw py::value_error("a mesh has at most 2^32 - 1 vertices");
  RepairReport repairs;
  return std::make_shared<TriangleMesh>(
      clean_mesh(TriangleMesh(std::move(points), std::move(triangles)), repairs));
}

}  // namespace

void bind_mesh(py::module_& m) {
  py::class_<TriangleMesh, MeshPtr>(m, "Mesh", R"doc(
An immutable triangle mesh in metres, with outward normals (counter-clockwise faces).

Build one from numpy arrays, ``Mesh(vertices, faces)`` (cleaned like a loaded file: duplicate
vertices merged, degenerate and duplicate faces and unused vertices dropped), or get one from
``builtin_object`` or ``load_mesh``. ``vertices``, ``faces``, ``normals``, ``areas`` and
``face_parts`` are read-only numpy views of the library's own arrays (no copy); they keep the
mesh alive.
)doc")
      .def(py::init(&mesh_from_arrays), py::arg("vertices"), py::arg("faces"),
           "Mesh from an n x 3 float array of vertices (metres) and an m x 3 integer array of "
           "vertex indices per face, counter-clockwise seen from outside.")
      .def_property_readonly(
          "vertices",
          [](py::object self) {
            return points_view(self.cast<const TriangleMesh&>().vertices(), self);
          },
          "n x 3 float64, read-only view (metres)")
      .def_property_readonly(
          "faces",
          [](py::object self) {
            const auto& faces = self.cast<const TriangleMesh&>().faces();
            return readonly_view(faces.empty() ? nullptr : faces.front().data(),
                                 {static_cast<py::ssize_t>(faces.size()), 3},
                                 {sizeof(Face), sizeof(std::uint32_t)}, self);
          },
          "m x 3 uint32 vertex indices, read-only view")
      .def_property_readonly(
          "normals",
          [](py::object self) {
            const TriangleMesh& mesh = self.cast<const TriangleMesh&>();
            // normal(f) refers into the mesh's per-face vector, contiguous from face 0.
            return readonly_view(mesh.num_faces() ? mesh.normal(0).data() : nullptr,
                                 {static_cast<py::ssize_t>(mesh.num_faces()), 3},
                                 {sizeof(Eigen::Vector3d), sizeof(double)}, self);
          },
          "m x 3 outward unit face normals, read-only view")
      .def_property_readonly(
          "areas",
          [](py::object self) {
            const auto& areas = self.cast<const TriangleMesh&>().areas();
            return readonly_view(areas.data(), {static_cast<py::ssize_t>(areas.size())},
                                 {sizeof(double)}, self);
          },
          "m face areas (m^2), read-only view")
      .def_property_readonly(
          "face_parts",
          [](py::object self) -> py::array {
            const TriangleMesh& mesh = self.cast<const TriangleMesh&>();
            const auto& parts = mesh.face_parts();
            if (parts.empty())  // an unlabelled mesh: every face is in part 0
              return py::module_::import("numpy").attr("zeros")(mesh.num_faces(), "uint16");
            return readonly_view(parts.data(), {static_cast<py::ssize_t>(parts.size())},
                                 {sizeof(std::uint16_t)}, self);
          },
          "m part labels (uint16) indexing part_names; all 0 for an unlabelled mesh")
      .def_property_readonly("part_names", &TriangleMesh::part_names,
                             "names of the part labels (built-in objects name their parts)")
      .def_property_readonly(
          "center", [](const TriangleMesh& mesh) { return copy_array(mesh.center().data(), {3}); },
          "volume centroid (area centroid for an open mesh): the torque reference")
      .def_property_readonly("rho", &TriangleMesh::rho,
                             "largest distance from center to a vertex: the torque scale")
      .def_property_readonly("volume", &TriangleMesh::volume, "enclosed volume (m^3)")
      .def_property_readonly("total_area", &TriangleMesh::total_area, "surface area (m^2)")
      .def_property_readonly("closed", &TriangleMesh::closed,
                             "every edge is shared by exactly two faces")
      .def_property_readonly("consistently_oriented", &TriangleMesh::consistently_oriented)
      .def_property_readonly(
          "bounds",
          [](const TriangleMesh& mesh) {
            py::array_t<double> out({2, 3});
            for (int k = 0; k < 3; ++k) {
              out.mutable_at(0, k) = mesh.bounds().min()[k];
              out.mutable_at(1, k) = mesh.bounds().max()[k];
            }
            return out;
          },
          "2 x 3: the bounding box's lowest and highest corner")
      .def_property_readonly("num_vertices", &TriangleMesh::num_vertices)
      .def_property_readonly("num_faces", &TriangleMesh::num_faces)
      .def_property_readonly("content_hash", &TriangleMesh::content_hash,
                             "hash of vertices and faces (ties grasp maps to their mesh)")
      .def(
          "save",
          [](const TriangleMesh& mesh, const std::filesystem::path& path) {
            save_mesh(mesh, path);
          },
          py::arg("path"), "Writes OBJ, STL or PLY (by the extension), atomically.")
      .def("__repr__", [](const TriangleMesh& mesh) {
        return "<graspmap.Mesh " + std::to_string(mesh.num_vertices()) + " vertices, " +
               std::to_string(mesh.num_faces()) + " faces>";
      });

  m.def("builtin_object_names", &builtin_object_names, "Names of the built-in objects.");
  m.def(
      "builtin_object",
      [](const std::string& name, int resolution) {
        return std::make_shared<TriangleMesh>(make_builtin_object(name, resolution));
      },
      py::arg("name"), py::arg("resolution") = 0,
      "A built-in object (sphere, banana, martini, mug, primitive) in metres; resolution is "
      "the segments around its circumference (8-512, 0 = 48).");
  m.def(
      "load_mesh",
      [](const std::filesystem::path& path, std::optional<std::string> units,
         std::optional<double> scale) {
        LoadOptions options;
        if (units && scale) throw py::value_error("give either units or scale, not both");
        if (units) options.scale = unit_scale(*units);
        if (scale) {
          if (!(*scale >= 1e-9 && *scale <= 1e9))
            throw py::value_error("scale must be a finite number in [1e-09, 1e+09]");
          options.scale = *scale;
        }
        return std::make_shared<TriangleMesh>(load_mesh(path, options).mesh);
      },
      py::arg("path"), py::arg("units") = py::none(), py::arg("scale") = py::none(),
      "Loads OBJ, STL, PLY, OFF or glTF, scaled to metres (units 'm', 'cm', 'mm', or a scale "
      "factor) and cleaned. FileNotFoundError / OSError for a missing or unreadable file.");
}

}  // namespace graspmap::python
