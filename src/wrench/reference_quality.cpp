#include "reference_quality.hpp"

#include <algorithm>
#include <array>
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

FacetScan scan_facets(std::span<const HullFacet> facets, const ObjectWrenchSpace* ows) {
  FacetScan scan;
  for (const HullFacet& f : facets) scan.nearest = std::min(scan.nearest, -f.offset);
  if (ows != nullptr && scan.nearest > kInteriorTolerance)
    for (const HullFacet& f : facets)
      scan.ows = std::min(
          scan.ows, ObjectWrenchSpace::fit_ratio(-f.offset, ows->support_brute_force(f.normal)));
  return scan;
}

// A face of one contact's pyramid P = conv({0} u W) of dimension 1-3: its edge directions and
// one of its vertices (the faces of dimension 0 add no direction and need no check, see
// minkowski_sum_facets).
struct PyramidFace {
  int dim;
  std::array<Wrench, 3> directions;
  Wrench vertex;
};

// The faces of P for a contact whose distinct points are the origin and the base polygon
// `base` (in cyclic order: the pyramid's edges). Faces with a zero direction (fewer than three
// distinct edges) are left out; any other degenerate face only gives rank-deficient choices.
void pyramid_faces(std::span<const Wrench> base, std::vector<PyramidFace>& faces) {
  faces.clear();
  const std::size_t q = base.size();
  const Wrench zero = Wrench::Zero();
  for (std::size_t j = 0; j < q; ++j) {
    const Wrench& a = base[j];
    const Wrench& b = base[(j + 1) % q];
    faces.push_back({1, {a, zero, zero}, zero});  // lateral edge [0, a]
    if (q >= 3 || (q == 2 && j == 0)) {
      faces.push_back({1, {b - a, zero, zero}, a});  // base edge [a, b]
      faces.push_back({2, {a, b, zero}, zero});      // lateral triangle 0, a, b
    }
  }
  if (q >= 3) {
    faces.push_back({2, {base[1] - base[0], base[2] - base[0], zero}, base[0]});  // the base
    faces.push_back({3, {base[0], base[1], base[2]}, zero});                      // P itself
  }
}

}  // namespace

void minkowski_sum_facets(std::span<const Wrench> wrenches, int edges,
                          std::vector<HullFacet>& out) {
  out.clear();
  if (edges <= 0 || wrenches.size() % static_cast<std::size_t>(edges) != 0)
    throw Error("minkowski_sum_facets: the wrenches are not groups of " + std::to_string(edges));
  const std::size_t contacts = wrenches.size() / static_cast<std::size_t>(edges);
  // Each contact's distinct nonzero points (without friction all edges coincide) and faces.
  std::vector<std::vector<Wrench>> bases(contacts);
  std::vector<std::vector<PyramidFace>> faces(contacts);
  double scale = 0.0;
  for (std::size_t i = 0; i < contacts; ++i) {
    double largest = 0.0;
    for (int j = 0; j < edges; ++j) {
      const Wrench& w = wrenches[i * static_cast<std::size_t>(edges) + j];
      largest = std::max(largest, w.norm());
      if (!w.isZero(0.0) && std::find(bases[i].begin(), bases[i].end(), w) == bases[i].end())
        bases[i].push_back(w);
    }
    scale += largest;
    pyramid_faces(bases[i], faces[i]);
  }
  // The number of choices: the coefficient of x^5 in the product of the contacts' polynomials
  // 1 + sum over faces of x^dim.
  std::array<double, 6> choices{1.0, 0.0, 0.0, 0.0, 0.0, 0.0};
  for (const std::vector<PyramidFace>& contact_faces : faces) {
    std::array<double, 6> next = choices;
    for (const PyramidFace& face : contact_faces)
      for (int d = 0; d + face.dim <= 5; ++d) next[d + face.dim] += choices[d];
    choices = next;
  }
  if (choices[5] > kMaxFaceChoices)
    throw InputError("the reference's L-infinity GWS of " + std::to_string(contacts) +
                     " contacts with " + std::to_string(edges) + "-edge pyramids has " +
                     std::to_string(static_cast<long long>(choices[5])) +
                     " choices of faces to try, more than " +
                     std::to_string(static_cast<long long>(kMaxFaceChoices)) +
                     " (use the fast backend)");
  // A choice is consistent (u is a facet normal) when every chosen face is in the face of its
  // pyramid that maximises u. A looser test only adds supporting hyperplanes that are not
  // facets, which cannot lower either measure (both are minima of h_G(u) / something over all
  // directions u, attained at facet normals), so the tolerance errs on the loose side.
  const double tolerance = 1e-9 * scale;
  std::array<const PyramidFace*, 6> chosen{};
  std::array<std::size_t, 6> owner{};
  // An orthonormal basis of the chosen directions, one level per chosen direction (Gram-Schmidt,
  // twice): a choice whose directions are dependent is abandoned as soon as it is.
  std::array<Wrench, 5> basis;
  auto orthogonalise = [&](Wrench r, int rank) {
    for (int pass = 0; pass < 2; ++pass)
      for (int b = 0; b < rank; ++b) r -= basis[b].dot(r) * basis[b];
    return r;
  };
  auto consider = [&](std::size_t count) {
    // The unit normal of the five directions' span: the residual of the coordinate axis e_k with
    // the largest one, |r_k|^2 = 1 - sum_b basis[b][k]^2 >= 1/6.
    int axis = 0;
    double largest = -1.0;
    for (int k = 0; k < 6; ++k) {
      double r2 = 1.0;
      for (const Wrench& q : basis) r2 -= q[k] * q[k];
      if (r2 > largest) largest = r2, axis = k;
    }
    const Wrench u = orthogonalise(Wrench::Unit(axis), 5).normalized();
    // Both normals at once: h_i(u) = max(0, max u . w), h_i(-u) = max(0, -min u . w).
    double h_plus = 0.0, h_minus = 0.0;
    bool plus = true, minus = true;
    for (std::size_t i = 0; i < contacts && (plus || minus); ++i) {
      double high = 0.0, low = 0.0;
      for (const Wrench& w : bases[i]) {
        const double x = u.dot(w);
        high = std::max(high, x);
        low = std::min(low, x);
      }
      h_plus += high;
      h_minus -= low;
      for (std::size_t c = 0; c < count; ++c)
        if (owner[c] == i) {
          const double at = u.dot(chosen[c]->vertex);
          plus = plus && at >= high - tolerance;
          minus = minus && -at >= -low - tolerance;
        }
    }
    if (plus) out.push_back({u, -h_plus});
    if (minus) out.push_back({-u, -h_minus});
  };
  // Faces of total dimension 5, at most one per contact, contacts in increasing order.
  auto choose = [&](auto& self, std::size_t first, int rank, std::size_t count) -> void {
    if (rank == 5) {
      consider(count);
      return;
    }
    for (std::size_t i = first; i < contacts; ++i)
      for (const PyramidFace& face : faces[i]) {
        if (rank + face.dim > 5) continue;
        bool independent = true;
        for (int d = 0; d < face.dim && independent; ++d) {
          const Wrench& direction = face.directions[d];
          const Wrench r = orthogonalise(direction, rank + d);
          const double length = r.norm();
          independent = length > kIndependence * direction.norm();
          if (independent) basis[rank + d] = r / length;
        }
        if (!independent) continue;
        chosen[count] = &face;
        owner[count] = i;
        self(self, i + 1, rank + face.dim, count + 1);
      }
  };
  choose(choose, 0, 0, 0);
}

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
  const FacetScan decision = scan_facets(hull.facets, l1 && metrics.ows ? ows : nullptr);
  QualityResult result;
  result.force_closure = decision.nearest > kInteriorTolerance;
  if (metrics.volume) result.volume = l1 ? hull.volume : gws_volume(wrenches, edges, gws);
  FacetScan measured = decision;
  if (!l1 && result.force_closure && (metrics.epsilon || metrics.ows)) {
    std::vector<HullFacet> facets;
    minkowski_sum_facets(wrenches, edges, facets);
    measured = scan_facets(facets, metrics.ows ? ows : nullptr);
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
