#include "reference_quality.hpp"

#include <algorithm>
#include <limits>
#include <string>

#include "affine_simplex.hpp"
#include "graspmap/core/error.hpp"
#include "qhull_hull.hpp"

namespace graspmap::detail {

namespace {

struct FacetScan {
  double nearest = std::numeric_limits<double>::infinity();  ///< min distance to the origin
  double ows = std::numeric_limits<double>::infinity();      ///< min fit ratio
};

FacetScan scan_facets(const Hull& hull, const ObjectWrenchSpace* ows) {
  FacetScan scan;
  for (const HullFacet& f : hull.facets) scan.nearest = std::min(scan.nearest, -f.offset);
  if (ows != nullptr && scan.nearest > kInteriorTolerance)
    for (const HullFacet& f : hull.facets)
      scan.ows = std::min(
          scan.ows, ObjectWrenchSpace::fit_ratio(-f.offset, ows->support_brute_force(f.normal)));
  return scan;
}

}  // namespace

void minkowski_points(std::span<const Wrench> wrenches, int edges, std::vector<Wrench>& out) {
  out.clear();
  if (edges <= 0 || wrenches.size() % static_cast<std::size_t>(edges) != 0)
    throw Error("minkowski_points: the wrenches are not groups of " + std::to_string(edges));
  const std::size_t contacts = wrenches.size() / static_cast<std::size_t>(edges);
  // Each contact's distinct points, the origin first (without friction all edges coincide).
  std::vector<std::vector<Wrench>> sets(contacts);
  std::size_t count = 1;
  for (std::size_t i = 0; i < contacts; ++i) {
    sets[i].push_back(Wrench::Zero());
    for (int j = 0; j < edges; ++j) {
      const Wrench& w = wrenches[i * static_cast<std::size_t>(edges) + j];
      if (std::find(sets[i].begin(), sets[i].end(), w) == sets[i].end()) sets[i].push_back(w);
    }
    if (count > kMaxMinkowskiPoints / sets[i].size())
      throw InputError("the Qhull hull of the L-infinity GWS of " + std::to_string(contacts) +
                       " contacts with " + std::to_string(edges) +
                       "-edge pyramids (the reference backend, the volume) needs more than " +
                       std::to_string(kMaxMinkowskiPoints) + " points");
    count *= sets[i].size();
  }
  out.reserve(count);
  // Mixed-radix counter over one point per contact.
  std::vector<std::size_t> choice(contacts, 0);
  for (std::size_t n = 0; n < count; ++n) {
    Wrench sum = Wrench::Zero();
    for (std::size_t i = 0; i < contacts; ++i) sum += sets[i][choice[i]];
    out.push_back(sum);
    for (std::size_t i = 0; i < contacts && ++choice[i] == sets[i].size(); ++i) choice[i] = 0;
  }
}

QualityResult reference_quality(std::span<const Wrench> wrenches, int edges, GwsNorm gws,
                                const Metrics& metrics, const ObjectWrenchSpace* ows) {
  const bool l1 = gws == GwsNorm::L1;
  const Hull hull = qhull_hull(wrenches, {.facets = true, .volume = metrics.volume && l1});
  const FacetScan decision = scan_facets(hull, l1 && metrics.ows ? ows : nullptr);
  QualityResult result;
  result.force_closure = decision.nearest > kInteriorTolerance;
  if (metrics.volume) result.volume = l1 ? hull.volume : gws_volume(wrenches, edges, gws);
  FacetScan measured = decision;
  if (!l1 && result.force_closure && (metrics.epsilon || metrics.ows)) {
    std::vector<Wrench> sums;
    minkowski_points(wrenches, edges, sums);
    measured = scan_facets(qhull_hull(sums, {.facets = true}), metrics.ows ? ows : nullptr);
  }
  if (metrics.epsilon) result.epsilon = result.force_closure ? measured.nearest : 0.0;
  if (metrics.ows) result.ows = result.force_closure ? measured.ows : 0.0;
  return result;
}

double gws_volume(std::span<const Wrench> wrenches, int edges, GwsNorm gws) {
  if (gws == GwsNorm::L1) return qhull_hull(wrenches, {.facets = false, .volume = true}).volume;
  // The sums include the origin, so they may span 6-D where the wrenches alone are flat (six
  // frictionless contacts: 6 points in a 5-flat, but a 6-D parallelotope of sums).
  std::vector<Wrench> sums, residuals;
  minkowski_points(wrenches, edges, sums);
  if (greedy_affine_simplex(sums, residuals).flatness <= kInteriorTolerance) return 0.0;
  return qhull_hull(sums, {.facets = false, .volume = true}).volume;
}

}  // namespace graspmap::detail
