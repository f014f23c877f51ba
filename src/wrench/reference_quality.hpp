#pragma once

#include <span>

#include "graspmap/wrench/object_wrench_space.hpp"
#include "graspmap/wrench/quality.hpp"

namespace graspmap::detail {

/// The reference backend: Qhull's full hull of the wrenches (which must span 6-D), every facet
/// scanned; the OWS support by brute force over its vertices.
QualityResult reference_quality(std::span<const Wrench> wrenches, const Metrics& metrics,
                                const ObjectWrenchSpace* ows);

/// The GWS volume alone (Qhull); both backends use it.
double hull_volume(std::span<const Wrench> wrenches);

}  // namespace graspmap::detail
