// graspmap.GraspMap and graspmap.CapabilityMap: building, files, per-face and per-voxel arrays,
// and batched reachability queries.
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "bindings.hpp"
#include "graspmap/capability/arm_reachability_oracle.hpp"
#include "graspmap/capability/capability_map.hpp"
#include "graspmap/capability/map_file.hpp"
#include "graspmap/capability/sphere_map_builder.hpp"
#include "graspmap/core/cancelled.hpp"
#include "graspmap/core/error.hpp"
#include "graspmap/core/parallel_for.hpp"
#include "graspmap/core/pose.hpp"
#include "graspmap/grasp_map/grasp_map_builder.hpp"
#include "graspmap/grasp_map/grasp_map_file.hpp"

namespace graspmap::python {

namespace {

struct PyGraspMap {
  GraspMap map;
  std::shared_ptr<const TriangleMesh> mesh;  ///< null for a map loaded without its mesh
};

struct PyCapabilityMap {
  std::shared_ptr<const ReachabilitySphereMap> spheres;
  std::shared_ptr<const CapabilityMap> map;
};

template <class T>
py::array_t<T> vector_array(const std::vector<T>& values) {
  return copy_array(values.data(), {static_cast<py::ssize_t>(values.size())});
}

const TriangleMesh& mesh_for(const PyGraspMap& self, const std::shared_ptr<TriangleMesh>& mesh) {
  if (mesh) {
    self.map.check_mesh(*mesh);
    return *mesh;
  }
  if (!self.mesh) throw py::value_error("this map was loaded without its mesh: pass mesh=");
  return *self.mesh;
}

int worker_threads(int threads) {
  if (threads < 0 || threads > 1024) throw py::value_error("threads must be in [0, 1024]");
  return threads > 0 ? threads
                     : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
}

PyGraspMap build_grasp_map_py(std::shared_ptr<TriangleMesh> mesh, const py::object& hand,
                              std::size_t grasps, std::uint64_t seed, int threads,
                              std::uint64_t max_attempts, const py::object& progress_callback,
                              const py::kwargs& kwargs) {
  if (grasps < 1) throw py::value_error("grasps must be at least 1");
  worker_threads(threads);
  Options options(kwargs, "GraspMap.build()");
  // The CLI's `map build` defaults: the paper's uniform sampler, the finger-finger check on.
  const PlannerSetup setup = planner_setup(options, ContactSampling::Uniform, true);
  options.finish();
  PyGraspMap out{GraspMap(), mesh};
  const auto hand_model = hand_from_python(hand);
  LongCall call(progress_callback);
  GraspMapBuildOptions build;
  build.grasps = grasps;
  call.configure(build, seed, threads, max_attempts);
  call.run([&] {
    const PlanningContext context = PlanningContext::create(mesh, hand_model, setup);
    out.map = build_grasp_map(context, build);
  });
  return out;
}

// Poses as n x 7 ([x, y, z, qx, qy, qz, qw]) or n x 4 x 4; one pose alone (7 or 4 x 4) too.
py::array_t<bool> reachable(const PyCapabilityMap& self, const py::array& poses_in, int threads) {
  const int workers = worker_threads(threads);
  const auto poses =
      py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(poses_in);
  if (!poses) throw py::value_error("poses must be an array of numbers");
  const bool quaternions = poses.ndim() >= 1 && poses.shape(poses.ndim() - 1) == 7;
  const bool matrices =
      poses.ndim() >= 2 && poses.shape(poses.ndim() - 1) == 4 && poses.shape(poses.ndim() - 2) == 4;
  const bool single = (quaternions && poses.ndim() == 1) || (matrices && poses.ndim() == 2);
  if (!(quaternions && poses.ndim() <= 2) && !(matrices && poses.ndim() <= 3))
    throw py::value_error("poses must be n x 7 ([x, y, z, qx, qy, qz, qw]) or n x 4 x 4");
  const std::size_t n = single ? 1 : static_cast<std::size_t>(poses.shape(0));
  const double* data = poses.data();
  std::vector<std::uint8_t> answers(n);
  {
    py::gil_scoped_release release;
    const CapabilityMap& map = *self.map;
    constexpr std::size_t kPerTask = 4096;
    parallel_for((n + kPerTask - 1) / kPerTask, workers, [&](std::size_t task, std::size_t) {
      const std::size_t end = std::min(n, (task + 1) * kPerTask);
      for (std::size_t i = task * kPerTask; i < end; ++i) {
        Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
        if (quaternions) {
          const double* v = data + 7 * i;
          // A quaternion of any length names the same rotation; a zero or non-finite one no pose:
          // unreachable, like a position outside the map.
          const Eigen::Quaterniond q(v[6], v[3], v[4], v[5]);
          const double norm = q.norm();
          if (!(norm > 1e-12) || !std::isfinite(norm)) continue;
          pose.linear() = Eigen::Quaterniond(q.coeffs() / norm).toRotationMatrix();
          pose.translation() = Eigen::Vector3d(v[0], v[1], v[2]);
        } else {
          const double* v = data + 16 * i;
          for (int r = 0; r < 3; ++r) {
            for (int c = 0; c < 3; ++c) pose.linear()(r, c) = v[4 * r + c];
            pose.translation()[r] = v[4 * r + 3];
          }
        }
        answers[i] = map.reachable(pose);
      }
    });
  }
  std::vector<py::ssize_t> shape;
  if (!single) shape.push_back(static_cast<py::ssize_t>(n));
  py::array_t<bool> out(shape);
  std::copy(answers.begin(), answers.end(), out.mutable_data());
  return out;
}

template <class T>
py::array_t<T> grid_array(const CapabilityMap& map, const std::vector<T>& values) {
  const auto& dims = map.grid().dims();
  return copy_array(values.data(), {dims[0], dims[1], dims[2]});
}

}  // namespace

void bind_maps(py::module_& m) {
  py::class_<PyGraspMap>(m, "GraspMap", R"doc(
A grasp map: per mesh face, how often it took part in an accepted grasp and the min / max /
mean quality of those grasps (the paper's section 2.2; ``graspmap map``).
)doc")
      .def_static("build", &build_grasp_map_py, py::arg("mesh"), py::arg("hand") = "default",
                  py::arg("grasps") = 20000, py::arg("seed") = 1, py::arg("threads") = 0,
                  py::arg("max_attempts") = 0, py::arg("progress") = py::none(), R"doc(
Plans ``grasps`` grasps on ``mesh`` (by default with the paper's uniform sampler, as ``graspmap
map build``) and folds them into a map. Takes the Planner's set-up keywords (sampler, mu,
edges, metric, ...). The map does not depend on ``threads``. The GIL is released; Ctrl-C raises
KeyboardInterrupt; ``progress(grasps_found, attempts)`` is called on the calling thread.
)doc")
      .def_static(
          "load",
          [](const std::filesystem::path& path, std::shared_ptr<TriangleMesh> mesh) {
            return mesh ? PyGraspMap{load_grasp_map(path, *mesh), mesh}
                        : PyGraspMap{load_grasp_map(path), nullptr};
          },
          py::arg("path"), py::arg("mesh") = nullptr,
          "Reads a map file; with mesh, checks that the map was built for it. A map of an older "
          "format (1-4) is refused: GraspMap.upgrade it once.")
      .def_static("upgrade", &upgrade_grasp_map, py::arg("old"), py::arg("new"),
                  "Rewrites a map file you trust of any format version (1-4 included, whose "
                  "strings HDF5 reads unchecked) in the current one, atomically (new may be "
                  "old), and returns the version it had. The map is unchanged.")
      .def(
          "save",
          [](const PyGraspMap& self, const std::filesystem::path& path) {
            save_grasp_map(self.map, path);
          },
          py::arg("path"), "Writes the map (HDF5), atomically.")
      .def_property_readonly("num_faces", [](const PyGraspMap& s) { return s.map.num_faces(); })
      .def_property_readonly(
          "grasps", [](const PyGraspMap& s) { return s.map.grasps(); }, "accepted grasps folded in")
      .def_property_readonly("attempts", [](const PyGraspMap& s) { return s.map.attempts(); })
      .def_property_readonly(
          "coverage", [](const PyGraspMap& s) { return s.map.coverage(); },
          "fraction of the faces in at least one grasp")
      .def_property_readonly(
          "frequency", [](const PyGraspMap& s) { return vector_array(s.map.frequency()); },
          "per face: the accepted grasps it took part in")
      .def_property_readonly(
          "candidates", [](const PyGraspMap& s) { return vector_array(s.map.face_candidates()); },
          "per face: the drawn candidates it took part in")
      .def_property_readonly("min_quality",
                             [](const PyGraspMap& s) { return vector_array(s.map.min_quality()); })
      .def_property_readonly("max_quality",
                             [](const PyGraspMap& s) { return vector_array(s.map.max_quality()); })
      .def_property_readonly("mean_quality",
                             [](const PyGraspMap& s) { return vector_array(s.map.mean_quality()); })
      .def_property_readonly(
          "runs",
          [](const PyGraspMap& s) {
            py::list runs;
            for (const GraspMapRun& run : s.map.runs())
              runs.append(py::dict(py::arg("seed") = run.seed, py::arg("attempts") = run.attempts,
                                   py::arg("grasps") = run.grasps,
                                   py::arg("learning") = run.learning));
            return runs;
          },
          "the planner runs folded in: seed, attempts, grasps, learning")
      .def(
          "probabilities",
          [](const PyGraspMap& self, std::shared_ptr<TriangleMesh> mesh, const py::kwargs& kw) {
            Options options(kw, "GraspMap.probabilities()");
            // As `map export`: the given parameters (or the defaults), not the map's tuned ones.
            const GraspMapSamplerOptions sampler =
                grasp_map_sampler_choice(options).resolved(std::nullopt);
            options.finish();
            return vector_array(grasp_map_probabilities(self.map, mesh_for(self, mesh), sampler));
          },
          py::arg("mesh") = nullptr,
          "Per face: the grasp-map sampler's probability (keywords theta_quality, "
          "theta_frequency, theta_mean, frequency_feature, floor, min_perplexity, smoothing, "
          "min_support_perplexity).");

  py::class_<PyCapabilityMap>(m, "CapabilityMap", R"doc(
The capability map of an arm (``graspmap capmap``): per workspace voxel, the directions from
which the arm's flange reaches it, fitted by a shape (cone, cylinder, ...).
)doc")
      .def_static(
          "build",
          [](const std::string& arm, const std::string& base, const std::string& tip,
             const std::string& solver, double voxel, int points, int rolls, int threads,
             const py::object& progress_callback) {
            MapSettings settings;
            settings.voxel_edge = voxel;
            settings.points = points;
            settings.rolls = rolls;
            settings.validate();
            worker_threads(threads);
            const ArmReachabilityOracle oracle(load_arm(arm, base, tip), arm,
                                               ArmReachabilityOracle::choice_from_name(solver));
            LongCall call(progress_callback);
            BuildOptions options;
            options.threads = threads;
            const auto stop = call.stop_requested();
            const auto progress = call.on_progress();
            options.stop_requested = [&](std::size_t voxels) {
              progress(voxels, 0);
              return stop();
            };
            PyCapabilityMap out;
            call.run([&] {
              BuildReport report;
              auto spheres = std::make_shared<const ReachabilitySphereMap>(
                  build_sphere_map(oracle, settings, options, &report));
              if (report.interrupted) throw Cancelled();
              out.map =
                  std::make_shared<const CapabilityMap>(CapabilityMap::fit(*spheres, threads));
              out.spheres = std::move(spheres);
            });
            return out;
          },
          py::arg("arm") = "default", py::arg("base") = "", py::arg("tip") = "",
          py::arg("solver") = "auto", py::arg("voxel") = 0.05, py::arg("points") = 200,
          py::arg("rolls") = 8, py::arg("threads") = 0, py::arg("progress") = py::none(), R"doc(
Builds the capability map of an arm ("default" or a URDF with base and tip links) with voxels
of ``voxel`` metres (``graspmap capmap build``); solver "auto", "analytic" or "numeric".
``progress(voxels_done, 0)`` is called on the calling thread; Ctrl-C raises KeyboardInterrupt.
)doc")
      .def_static(
          "load",
          [](const std::filesystem::path& path) {
            return PyCapabilityMap{
                std::make_shared<const ReachabilitySphereMap>(load_sphere_map(path)),
                std::make_shared<const CapabilityMap>(load_capability_map(path))};
          },
          py::arg("path"), "Reads a capability map file (capmap build --out).")
      .def(
          "save",
          [](const PyCapabilityMap& self, const std::filesystem::path& path) {
            save_capability_file(path, *self.spheres, *self.map);
          },
          py::arg("path"), "Writes the map (HDF5), atomically.")
      .def("reachable", &reachable, py::arg("poses"), py::arg("threads") = 0, R"doc(
Whether the map says the flange can reach each pose (base frame): ``poses`` is n x 7
([x, y, z, qx, qy, qz, qw]) or n x 4 x 4 (or a single pose); returns a bool array of n. Runs
on ``threads`` threads (0 = all cores) with the GIL released.
)doc")
      .def_property_readonly(
          "reachability_index",
          [](const PyCapabilityMap& s) {
            return grid_array(*s.map, s.map->reachability_indices());
          },
          "per voxel (a dims array): the percentage of its sphere points reachable (0-100)")
      .def_property_readonly(
          "shapes",
          [](const PyCapabilityMap& s) {
            std::vector<std::uint8_t> kinds;
            for (const Shape& shape : s.map->shapes())
              kinds.push_back(static_cast<std::uint8_t>(shape.kind));
            return grid_array(*s.map, kinds);
          },
          "per voxel (a dims array): the shape kind, an index into shape_names")
      .def_property_readonly_static(
          "shape_names",
          [](py::object) {
            std::vector<std::string> names;
            for (ShapeKind kind : {ShapeKind::empty, ShapeKind::sphere, ShapeKind::cone,
                                   ShapeKind::cylinder, ShapeKind::band})
              names.emplace_back(shape_name(kind));
            return names;
          })
      .def_property_readonly("voxel", [](const PyCapabilityMap& s) { return s.map->grid().edge(); })
      .def_property_readonly("dims", [](const PyCapabilityMap& s) { return s.map->grid().dims(); })
      .def_property_readonly(
          "origin",
          [](const PyCapabilityMap& s) { return copy_array(s.map->grid().origin().data(), {3}); },
          "the grid's lowest corner (base frame)")
      .def_property_readonly("mean_sfe",
                             [](const PyCapabilityMap& s) { return s.map->mean_sfe(); });
}

}  // namespace graspmap::python
