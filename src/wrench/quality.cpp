#include "graspmap/wrench/quality.hpp"

#include <cmath>
#include <string>

#include "affine_simplex.hpp"
#include "expanding_polytope.hpp"
#include "graspmap/core/error.hpp"
#include "graspmap/wrench/prefilter.hpp"
#include "reference_quality.hpp"

namespace graspmap {

struct QualityWorkspace::Scratch {
  std::vector<Wrench> wrenches;
  std::vector<Wrench> residuals;
  detail::ExpandingPolytope polytope;
  std::size_t fallbacks = 0;  ///< grasps the fast backend handed to the reference
};

QualityWorkspace::QualityWorkspace() : scratch_(std::make_unique<Scratch>()) {}
QualityWorkspace::~QualityWorkspace() = default;
QualityWorkspace::QualityWorkspace(QualityWorkspace&&) noexcept = default;
QualityWorkspace& QualityWorkspace::operator=(QualityWorkspace&&) noexcept = default;
FastBackendStatistics QualityWorkspace::statistics() const {
  const detail::PolytopeStatistics& polytope = scratch_->polytope.statistics();
  return {.polytopes = polytope.solves,
          .fallbacks = scratch_->fallbacks,
          .points_added = polytope.points_added,
          .facets_created = polytope.facets_created};
}

Metrics Metrics::parse(std::string_view list) {
  Metrics metrics{.epsilon = false, .ows = false, .volume = false};
  std::size_t start = 0;
  while (start <= list.size()) {
    const std::size_t comma = std::min(list.find(',', start), list.size());
    const std::string_view name = list.substr(start, comma - start);
    if (name == "epsilon")
      metrics.epsilon = true;
    else if (name == "ows")
      metrics.ows = true;
    else if (name == "volume")
      metrics.volume = true;
    else
      throw InputError("unknown metric '" + std::string(name) +
                       "' (choose from epsilon, ows, volume, comma-separated)");
    start = comma + 1;
  }
  return metrics;
}

QualityBackend parse_backend(std::string_view name) {
  if (name == "fast") return QualityBackend::Fast;
  if (name == "qhull") return QualityBackend::Qhull;
  throw InputError("unknown backend '" + std::string(name) + "' (choose fast or qhull)");
}

std::string to_string(QualityBackend backend) {
  return backend == QualityBackend::Fast ? "fast" : "qhull";
}

QualityEvaluator::QualityEvaluator(const TorqueReference& reference, const QualityOptions& options,
                                   std::shared_ptr<const ObjectWrenchSpace> ows)
    : reference_(reference), options_(options), ows_(std::move(ows)) {
  options_.friction.validate();
  if (!(reference_.rho > 0.0) || !std::isfinite(reference_.rho) || !reference_.center.allFinite())
    throw InputError("the torque reference needs a finite centre and rho > 0");
  if (options_.metrics.ows && ows_ == nullptr)
    throw InputError("the OWS measure needs an object wrench space");
}

QualityEvaluator QualityEvaluator::for_object(const TriangleMesh& mesh,
                                              const QualityOptions& options,
                                              const OwsOptions& ows_options) {
  std::shared_ptr<const ObjectWrenchSpace> ows;
  if (options.metrics.ows)
    ows = std::make_shared<const ObjectWrenchSpace>(
        ObjectWrenchSpace::build(mesh, options.friction, ows_options));
  return QualityEvaluator(TorqueReference::of(mesh), options, std::move(ows));
}

QualityResult QualityEvaluator::evaluate(std::span<const Contact> contacts,
                                         QualityWorkspace& workspace) const {
  return evaluate(contacts, workspace, options_.metrics);
}

bool QualityEvaluator::force_closure(std::span<const Contact> contacts,
                                     QualityWorkspace& workspace) const {
  return evaluate(contacts, workspace, Metrics{.epsilon = false, .ows = false, .volume = false})
      .force_closure;
}

QualityResult QualityEvaluator::evaluate(std::span<const Contact> contacts,
                                         QualityWorkspace& workspace,
                                         const Metrics& metrics) const {
  QualityWorkspace::Scratch& scratch = workspace.scratch();
  QualityResult result;
  auto not_force_closure = [&](double volume) {
    result.force_closure = false;
    if (metrics.epsilon) result.epsilon = 0.0;
    if (metrics.ows) result.ows = 0.0;
    if (metrics.volume) result.volume = volume;
    return result;
  };

  const bool rejected =
      options_.prefilter && !passes_cone_angle_test(contacts, options_.friction.mu);
  if (rejected && !metrics.volume) {
    result.prefilter_rejected = true;
    return not_force_closure(0.0);
  }
  primitive_wrenches(contacts, options_.friction, reference_, scratch.wrenches);
  const std::span<const Wrench> wrenches = scratch.wrenches;
  const int edges = options_.friction.edges;
  const GwsNorm gws = options_.gws;
  auto volume = [&] { return detail::gws_volume(wrenches, edges, gws); };
  const detail::AffineSimplex start = detail::greedy_affine_simplex(wrenches, scratch.residuals);
  if (start.flatness <= kInteriorTolerance)
    // G_1 is flat; G_inf holds the origin too and may not be (see gws_volume).
    return not_force_closure(metrics.volume && gws == GwsNorm::Linf && !wrenches.empty() ? volume()
                                                                                         : 0.0);
  if (rejected) {
    result.prefilter_rejected = true;
    return not_force_closure(volume());
  }

  if (options_.backend == QualityBackend::Qhull)
    return detail::reference_quality(wrenches, edges, gws, metrics, ows_.get());

  const detail::PolytopeQuery query{.epsilon = metrics.epsilon,
                                    .ows = metrics.ows ? ows_.get() : nullptr,
                                    .gws = gws,
                                    .edges = edges};
  const detail::PolytopeResult fast = scratch.polytope.solve(wrenches, start, query);
  if (!fast.ok) {
    ++scratch.fallbacks;
    return detail::reference_quality(wrenches, edges, gws, metrics, ows_.get());
  }
  result.force_closure = fast.force_closure;
  if (metrics.epsilon) result.epsilon = fast.epsilon;
  if (metrics.ows) result.ows = fast.ows;
  if (metrics.volume) result.volume = volume();
  return result;
}

}  // namespace graspmap
