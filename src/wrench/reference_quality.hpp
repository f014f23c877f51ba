#pragma once

#include <cstddef>
#include <span>
#include <vector>

#include "graspmap/wrench/object_wrench_space.hpp"
#include "graspmap/wrench/quality.hpp"
#include "qhull_hull.hpp"

namespace graspmap::detail {

/// More sums than this make the L-infinity GWS volume refuse (InputError): Qhull's 6-D hull of
/// 6,561 sums (4 contacts, 8 edges) already takes about 8 s CPU here, and its cost grows faster
/// than the number of sums.
inline constexpr std::size_t kMaxMinkowskiPoints = 200000;

/// More choices of faces than this make minkowski_sum_facets refuse (InputError): about 0.3 us
/// CPU each here (4 contacts with 8 edges: 166,188 at most, 0.05 s; 8 contacts: 69 million).
inline constexpr double kMaxFaceChoices = 1e8;

/// Every sum of one point per contact, each contact's points being the origin and its `edges`
/// consecutive wrenches (duplicates dropped): up to (edges + 1)^k points whose hull is the
/// L-infinity GWS (for its volume). InputError when there would be more than kMaxMinkowskiPoints.
void minkowski_points(std::span<const Wrench> wrenches, int edges, std::vector<Wrench>& out);

/// A pyramid-face direction whose component orthogonal to the directions chosen before it is
/// shorter than this times its length is taken as dependent on them (the choice is skipped).
inline constexpr double kIndependence = 1e-10;

/// Every facet of the L-infinity GWS G_inf = P_1 + ... + P_k (P_i = conv({0} u W_i), a pyramid
/// over contact i's `edges` consecutive wrenches), without building a hull: the normal fan of a
/// Minkowski sum is the common refinement of the summands' fans, so every facet normal u is
/// orthogonal to faces F_i of the P_i (F_i the face of P_i maximising u) whose directions span
/// 5-D, and faces with dimensions summing to exactly 5 can always be chosen among them. The
/// function tries every choice of at most one face of dimension 1-3 per contact with dimensions
/// summing to 5, takes both normals of the directions' span, and keeps u when each chosen face
/// attains max over P_i of u . x (to a loose tolerance, see the source); the offset is -h(u),
/// h(u) = sum_i max(0, max_j u . w_ij). A facet may appear more than once (degenerate grasps),
/// and a few supporting hyperplanes that are not facets may too: neither changes a minimum over
/// facets of h(u) or of h(u) / h_OWS(u), since every unit u has h(u) >= epsilon and
/// h(u) / h_OWS(u) >= the OWS measure. InputError above kMaxFaceChoices choices.
void minkowski_sum_facets(std::span<const Wrench> wrenches, int edges, std::vector<HullFacet>& out);

/// The reference backend: Qhull's full hull of the wrenches (which must span 6-D) decides force
/// closure; the measures scan every facet of the chosen GWS (for L-infinity those of
/// minkowski_sum_facets), the OWS support by brute force over its wrenches.
QualityResult reference_quality(std::span<const Wrench> wrenches, int edges, GwsNorm gws,
                                const Metrics& metrics, const ObjectWrenchSpace* ows);

/// The volume of the chosen GWS (Qhull; 0 when it is flat); both backends use it.
double gws_volume(std::span<const Wrench> wrenches, int edges, GwsNorm gws);

}  // namespace graspmap::detail
