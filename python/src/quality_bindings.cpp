// graspmap.quality: force closure and quality measures of one grasp or a batch, in parallel.
#include <algorithm>
#include <memory>
#include <span>
#include <string>
#include <thread>
#include <vector>

#include "bindings.hpp"
#include "graspmap/core/error.hpp"
#include "graspmap/mesh/surface_locator.hpp"
#include "graspmap/wrench/quality.hpp"
#include "graspmap/wrench/surface_contact.hpp"

namespace graspmap::python {

namespace {

using Points = py::array_t<double, py::array::c_style | py::array::forcecast>;

std::string metric_list(const py::object& metrics) {
  if (py::isinstance<py::str>(metrics)) return metrics.cast<std::string>();
  std::string list;
  for (const py::handle& name : metrics) {
    if (!py::isinstance<py::str>(name)) throw py::type_error("metrics must be names (str)");
    if (!list.empty()) list += ',';
    list += name.cast<std::string>();
  }
  return list;
}

py::dict quality(const TriangleMesh& mesh, const py::array& points_in,
                 const std::optional<py::array>& normals_in, double mu, int edges,
                 const py::object& metrics_in, const std::string& backend, const std::string& gws,
                 const std::string& ows, std::size_t ows_samples, std::uint64_t seed, int threads) {
  const FrictionModel friction{.mu = mu, .edges = edges};
  friction.validate();
  const QualityOptions options{.friction = friction,
                               .backend = parse_backend(backend),
                               .metrics = Metrics::parse(metric_list(metrics_in)),
                               .gws = parse_gws(gws)};
  const OwsOptions ows_options{
      .samples = ows_samples, .seed = seed, .forces = parse_ows_forces(ows)};
  if (ows_samples < 1) throw py::value_error("ows_samples must be at least 1");
  if (threads < 0) throw py::value_error("threads must be >= 0 (0 = all cores)");

  const Points points = Points::ensure(points_in);
  if (!points || (points.ndim() != 2 && points.ndim() != 3) || points.shape(points.ndim() - 1) != 3)
    throw py::value_error("points must be k x 3 (one grasp) or g x k x 3 (g grasps)");
  const bool batch = points.ndim() == 3;
  const std::size_t grasps = batch ? static_cast<std::size_t>(points.shape(0)) : 1;
  const std::size_t fingers = static_cast<std::size_t>(points.shape(batch ? 1 : 0));
  if (fingers == 0) throw py::value_error("a grasp needs at least one contact point");
  Points normals;  // (a default array_t is an empty array, not null: normals_in decides)
  if (normals_in) {
    normals = Points::ensure(*normals_in);
    if (!normals || normals.ndim() != points.ndim() ||
        !std::equal(points.shape(), points.shape() + points.ndim(), normals.shape()))
      throw py::value_error("normals must have the shape of points (one normal per point)");
  }
  const std::span<const double> p(points.data(), static_cast<std::size_t>(points.size()));
  const std::span<const double> n(normals_in ? normals.data() : nullptr,
                                  normals_in ? static_cast<std::size_t>(normals.size()) : 0);
  std::vector<QualityResult> results;
  {
    py::gil_scoped_release release;
    const SurfaceLocator locator(mesh);
    const QualityEvaluator evaluator = QualityEvaluator::for_object(mesh, options, ows_options);
    results = evaluate_point_grasps(evaluator, locator, p, n, fingers, threads, !batch);
  }
  std::vector<py::ssize_t> shape;
  if (batch) shape.push_back(static_cast<py::ssize_t>(grasps));
  py::array_t<bool> closure(shape);
  py::array_t<double> epsilon(shape), measure(shape), volume(shape);
  for (std::size_t g = 0; g < grasps; ++g) {
    closure.mutable_data()[g] = results[g].force_closure;
    epsilon.mutable_data()[g] = results[g].epsilon;
    measure.mutable_data()[g] = results[g].ows;
    volume.mutable_data()[g] = results[g].volume;
  }
  py::dict out;
  out["force_closure"] = closure;
  if (options.metrics.epsilon) out["epsilon"] = epsilon;
  if (options.metrics.ows) out["ows"] = measure;
  if (options.metrics.volume) out["volume"] = volume;
  return out;
}

}  // namespace

void bind_quality(py::module_& m) {
  m.def("quality", &quality, py::arg("mesh"), py::arg("points"), py::arg("normals") = py::none(),
        py::arg("mu") = 0.5, py::arg("edges") = 8,
        py::arg("metrics") = py::make_tuple("epsilon", "ows"), py::arg("backend") = "fast",
        py::arg("gws") = "l1", py::arg("ows") = "cone", py::arg("ows_samples") = 500,
        py::arg("seed") = 1, py::arg("threads") = 0, R"doc(
Force closure and quality measures of grasps on ``mesh`` (``graspmap quality`` in one call).

``points`` is k x 3 (one grasp of k contacts) or g x k x 3 (g grasps), in metres in the mesh's
frame; each point must lie on the surface (within 1 % of the object's radius). Without
``normals`` a contact takes the nearest surface point and its face's outward normal; with
``normals`` (same shape, outward) the points and normals are used as given. ``metrics`` are
names among "epsilon", "ows" and "volume". Returns a dict of numpy arrays: ``force_closure``
(bool) and one float array per metric, of shape (g,) for a batch or () for one grasp. A batch
is evaluated on ``threads`` threads (0 = all cores) with the GIL released; the result does not
depend on the thread count. ValueError for a point off the surface, naming the first such grasp.
)doc");
}

}  // namespace graspmap::python
