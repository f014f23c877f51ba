#include "reference_quality.hpp"

#include <algorithm>
#include <limits>

#include "qhull_hull.hpp"

namespace graspmap::detail {

QualityResult reference_quality(std::span<const Wrench> wrenches, const Metrics& metrics,
                                const ObjectWrenchSpace* ows) {
  const Hull hull = qhull_hull(wrenches, {.facets = true, .volume = metrics.volume});
  double nearest = std::numeric_limits<double>::infinity();
  for (const HullFacet& f : hull.facets) nearest = std::min(nearest, -f.offset);
  QualityResult result;
  result.force_closure = nearest > kInteriorTolerance;
  if (metrics.epsilon) result.epsilon = result.force_closure ? nearest : 0.0;
  if (metrics.volume) result.volume = hull.volume;
  if (metrics.ows) {
    double k = std::numeric_limits<double>::infinity();
    if (result.force_closure)
      for (const HullFacet& f : hull.facets)
        k = std::min(k, -f.offset / ows->support_brute_force(f.normal));
    result.ows = result.force_closure ? k : 0.0;
  }
  return result;
}

double hull_volume(std::span<const Wrench> wrenches) {
  return qhull_hull(wrenches, {.facets = false, .volume = true}).volume;
}

}  // namespace graspmap::detail
