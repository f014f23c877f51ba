#pragma once

#include <cstddef>
#include <span>
#include <vector>

#include "graspmap/wrench/object_wrench_space.hpp"
#include "graspmap/wrench/quality.hpp"

namespace graspmap::detail {

/// More sums than this make the reference's L-infinity hull refuse (InputError): Qhull's 6-D hull
/// of 6,561 sums (4 contacts, 8 edges) already takes about 10 s here, and its cost grows faster
/// than the number of sums.
inline constexpr std::size_t kMaxMinkowskiPoints = 200000;

/// Every sum of one point per contact, each contact's points being the origin and its `edges`
/// consecutive wrenches (duplicates dropped): up to (edges + 1)^k points whose hull is the
/// L-infinity GWS. InputError when there would be more than kMaxMinkowskiPoints.
void minkowski_points(std::span<const Wrench> wrenches, int edges, std::vector<Wrench>& out);

/// The reference backend: Qhull's full hull of the wrenches (which must span 6-D) decides force
/// closure; the measures scan every facet of the chosen GWS's hull (for L-infinity the hull of
/// minkowski_points), the OWS support by brute force over its wrenches.
QualityResult reference_quality(std::span<const Wrench> wrenches, int edges, GwsNorm gws,
                                const Metrics& metrics, const ObjectWrenchSpace* ows);

/// The volume of the chosen GWS (Qhull; 0 when it is flat); both backends use it.
double gws_volume(std::span<const Wrench> wrenches, int edges, GwsNorm gws);

}  // namespace graspmap::detail
