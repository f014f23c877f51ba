#include "expanding_polytope.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/LU>

#include "graspmap/wrench/quality.hpp"

namespace graspmap::detail {
namespace {

// A point is beyond a facet when it is farther than this (times the largest wrench norm) from the
// facet's plane; rounding in the planes of O(1) wrenches is far smaller, so exactly coplanar
// points (all edges of one contact lie in a 2-flat) are never "seen" by their own facets.
constexpr double kCoplanarTolerance = 1e-12;
// A facet whose support point is within kCoplanarTolerance * scale + kRelativeGap * distance of
// its plane lies on the hull: the measure is then exact to kRelativeGap relative.
constexpr double kRelativeGap = 1e-10;

}  // namespace

double ExpandingPolytope::termination_gap(double distance) const {
  return kCoplanarTolerance * scale_ + kRelativeGap * std::abs(distance);
}

int ExpandingPolytope::allocate_facet() {
  if (!free_.empty()) {
    const int f = free_.back();
    free_.pop_back();
    return f;
  }
  facets_.emplace_back();
  facets_.back().generation = 0;
  facets_.back().visible_stamp = 0;
  facets_.back().hidden_stamp = 0;
  return static_cast<int>(facets_.size()) - 1;
}

bool ExpandingPolytope::compute_plane(Facet& facet) const {
  Eigen::Matrix<double, 6, 6> m;
  for (int i = 0; i < 6; ++i) m.row(i) = (points_[facet.vertex[i]] - interior_).transpose();
  const Eigen::PartialPivLU<Eigen::Matrix<double, 6, 6>> lu(m);
  const Wrench a = lu.solve(Wrench::Ones());
  const double length = a.norm();
  if (!std::isfinite(length) || length == 0.0) return false;
  facet.normal = a / length;
  facet.distance = 1.0 / length + facet.normal.dot(interior_);
  facet.has_ows_support = false;
  facet.alive = true;
  return true;
}

bool ExpandingPolytope::plane_from_pencil(Facet& created, const Facet& visible, const Facet& hidden,
                                          const Wrench& p) const {
  // Both planes contain the ridge; a combination with weights that put p on it, positive so the
  // result stays outward: alpha (n_v . x - d_v) + beta (n_h . x - d_h) = 0 at x = p.
  const double alpha = hidden.distance - hidden.normal.dot(p);
  const double beta = visible.normal.dot(p) - visible.distance;
  const Wrench normal = alpha * visible.normal + beta * hidden.normal;
  const double length = normal.norm();
  if (!(beta > 0.0) || !(length > 0.0)) return false;
  created.normal = normal / length;
  created.distance = (alpha * visible.distance + beta * hidden.distance) / length;
  const double tolerance = 1e-14 * scale_;
  for (const int v : created.vertex)
    if (std::abs(created.normal.dot(points_[v]) - created.distance) > tolerance) return false;
  if (!(created.normal.dot(interior_) < created.distance)) return false;
  created.has_ows_support = false;
  created.alive = true;
  return true;
}

void ExpandingPolytope::push(int f) {
  const Facet& facet = facets_[f];
  double key = facet.distance;
  bool exact = true;
  if (order_ == Order::OwsRatio) {
    // The bound on h_OWS gives a lower bound on the ratio; refined when the facet comes up.
    key = facet.distance / ows_->support_bound(facet.normal);
    exact = false;
  }
  queue_.push_back({key, f, facet.generation, exact});
  std::push_heap(queue_.begin(), queue_.end());
}

int ExpandingPolytope::pop_nearest() {
  while (!queue_.empty()) {
    std::pop_heap(queue_.begin(), queue_.end());
    const QueueEntry entry = queue_.back();
    queue_.pop_back();
    Facet& facet = facets_[entry.facet];
    if (!facet.alive || facet.generation != entry.generation) continue;
    if (entry.exact) return entry.facet;
    facet.ows_support = ows_->support(facet.normal);
    facet.has_ows_support = true;
    queue_.push_back({ObjectWrenchSpace::fit_ratio(facet.distance, facet.ows_support), entry.facet,
                      entry.generation, true});
    std::push_heap(queue_.begin(), queue_.end());
  }
  return -1;
}

void ExpandingPolytope::rebuild_queue(Order order) {
  order_ = order;
  queue_.clear();
  for (int f = 0; f < static_cast<int>(facets_.size()); ++f)
    if (facets_[f].alive) push(f);
}

void ExpandingPolytope::reset(std::span<const Wrench> points, const AffineSimplex& start) {
  wrenches_ = points;
  points_.assign(points.begin(), points.end());
  sum_edges_ = 0;
  facets_.clear();
  free_.clear();
  queue_.clear();
  in_polytope_.assign(points.size(), 0);
  scale_ = 0.0;
  for (const Wrench& p : points) scale_ = std::max(scale_, p.norm());
  interior_.setZero();
  for (int i : start.indices) interior_ += points[i];
  interior_ /= 7.0;
  // Facet i of the simplex omits vertex i; across its vertex j it meets facet j.
  for (int i = 0; i < 7; ++i) {
    const int f = allocate_facet();
    Facet& facet = facets_[f];
    int slot = 0;
    for (int j = 0; j < 7; ++j) {
      if (j == i) continue;
      facet.vertex[slot] = start.indices[j];
      facet.neighbor[slot] = j;
      ++slot;
    }
    in_polytope_[start.indices[i]] = 1;
  }
}

bool ExpandingPolytope::add_point(int p, int seed) {
  const Wrench& point = points_[p];
  ++stamp_;
  visible_.clear();
  horizon_.clear();
  facets_[seed].visible_stamp = stamp_;
  facets_[seed].cone.fill(-1);
  visible_.push_back(seed);
  for (std::size_t q = 0; q < visible_.size(); ++q) {
    const int f = visible_[q];
    for (int k = 0; k < 6; ++k) {
      const int g = facets_[f].neighbor[k];
      Facet& neighbor = facets_[g];
      if (neighbor.visible_stamp == stamp_) continue;
      if (neighbor.hidden_stamp != stamp_) {
        if (neighbor.normal.dot(point) - neighbor.distance > kCoplanarTolerance * scale_) {
          neighbor.visible_stamp = stamp_;
          neighbor.cone.fill(-1);
          visible_.push_back(g);
          continue;
        }
        neighbor.hidden_stamp = stamp_;
      }
      horizon_.push_back({f, k});
    }
  }

  // Cone the horizon to the point: each horizon ridge plus p is a new facet, with p in the slot
  // of the vertex the ridge omits.
  created_.clear();
  for (const HorizonRidge& ridge : horizon_) {
    const int f = allocate_facet();  // may move facets_: index, never hold references across it
    Facet& created = facets_[f];
    const Facet& old = facets_[ridge.facet];
    created.vertex = old.vertex;
    created.vertex[ridge.slot] = p;
    created.neighbor.fill(-1);
    const int outside = old.neighbor[ridge.slot];
    created.neighbor[ridge.slot] = outside;
    for (int& n : facets_[outside].neighbor)
      if (n == ridge.facet) n = f;
    if (!plane_from_pencil(created, old, facets_[outside], point)) {
      ++statistics_.planes_by_lu;
      if (!compute_plane(created)) return false;
    }
    facets_[ridge.facet].cone[ridge.slot] = f;
    created_.push_back(f);
  }
  statistics_.facets_created += created_.size();

  // New facets meet each other across ridges that contain p: match them by their other four
  // vertices.
  // New facets meet each other across ridges through p.
  for (std::size_t i = 0; i < created_.size(); ++i) {
    const int f = created_[i];
    const HorizonRidge& ridge = horizon_[i];
    for (int s = 0; s < 6; ++s) {
      if (s == ridge.slot || facets_[f].neighbor[s] >= 0) continue;
      const auto [other, back] = find_cone_neighbor(ridge.facet, ridge.slot, s);
      if (other < 0 || back < 0 || other == f) return false;
      if (facets_[other].neighbor[back] >= 0 && facets_[other].neighbor[back] != f) return false;
      facets_[f].neighbor[s] = other;
      facets_[other].neighbor[back] = f;
    }
  }

  for (const int f : visible_) {
    facets_[f].alive = false;
    ++facets_[f].generation;
    free_.push_back(f);
  }
  for (const int f : created_) push(f);
  in_polytope_[p] = 1;
  ++statistics_.points_added;
  return true;
}

std::pair<int, int> ExpandingPolytope::find_cone_neighbor(int base, int slot, int omit) const {
  // Q = base minus {slot, omit}. Facet c holds Q, the vertex `keep` and one more; we leave c
  // across its ridge Q + keep (opposite the other vertex) into n = Q + keep + x, then leave n
  // opposite keep, and so on around Q, until the facet across is hidden: that ridge is on the
  // horizon, and the new facet on it holds Q, keep and p.
  int c = base;
  int leave = omit;
  int keep = facets_[base].vertex[slot];
  for (std::size_t steps = 0; steps <= visible_.size(); ++steps) {
    const Facet& current = facets_[c];
    const int n = current.neighbor[leave];
    if (facets_[n].visible_stamp != stamp_) {
      const int created = current.cone[leave];
      if (created < 0) return {-1, -1};
      const auto& vertex = facets_[created].vertex;
      const auto at = std::find(vertex.begin(), vertex.end(), keep);
      return {created, at == vertex.end() ? -1 : static_cast<int>(at - vertex.begin())};
    }
    const Facet& next = facets_[n];
    int x_slot = -1, keep_slot = -1;
    for (int t = 0; t < 6; ++t) {
      if (next.neighbor[t] == c) x_slot = t;
      if (next.vertex[t] == keep) keep_slot = t;
    }
    if (x_slot < 0 || keep_slot < 0) return {-1, -1};
    c = n;
    leave = keep_slot;
    keep = next.vertex[x_slot];
  }
  return {-1, -1};
}

void ExpandingPolytope::use_minkowski_sum(int edges) {
  sum_edges_ = edges;
  // Every point of G_inf is a sum of one point per contact: its norm is at most the sum of the
  // contacts' largest wrench norms (the tolerances' scale).
  scale_ = 0.0;
  for (std::size_t first = 0; first < wrenches_.size(); first += edges) {
    double largest = 0.0;
    for (int j = 0; j < edges; ++j) largest = std::max(largest, wrenches_[first + j].norm());
    scale_ += largest;
  }
}

double ExpandingPolytope::support(const Wrench& normal, int& index, Wrench& point) const {
  if (sum_edges_ == 0) {
    index = 0;
    double best = -std::numeric_limits<double>::infinity();
    for (int i = 0; i < static_cast<int>(wrenches_.size()); ++i) {
      const double h = normal.dot(wrenches_[i]);
      if (h > best) best = h, index = i;
    }
    return best;
  }
  // h_i(u) = max(0, max_j u . w_ij): the origin is in each contact's set, so a contact whose
  // edges all point away from u contributes 0 (and nothing to the point).
  index = -1;
  point.setZero();
  double total = 0.0;
  for (std::size_t first = 0; first < wrenches_.size(); first += sum_edges_) {
    double best = 0.0;
    int choice = -1;
    for (int j = 0; j < sum_edges_; ++j) {
      const double h = normal.dot(wrenches_[first + j]);
      if (h > best) best = h, choice = j;
    }
    if (choice >= 0) {
      total += best;
      point += wrenches_[first + choice];
    }
  }
  return total;
}

int ExpandingPolytope::pool_index(const Wrench& point) {
  // The pool stays small (the input plus the few support points added), and a support point
  // equal to a pooled one is the same vertex: one contact's edge with the others at 0 is an
  // input wrench.
  for (std::size_t i = 0; i < points_.size(); ++i)
    if (points_[i] == point) return static_cast<int>(i);
  points_.push_back(point);
  in_polytope_.push_back(0);
  return static_cast<int>(points_.size()) - 1;
}

int ExpandingPolytope::expand(bool stop_early, double stop_above) {
  for (;;) {
    const int f = pop_nearest();
    if (f < 0) return -1;
    const Facet& facet = facets_[f];
    if (stop_early && facet.distance > stop_above) return f;
    int farthest = 0;
    Wrench point;
    const double h = support(facet.normal, farthest, point);
    if (h - facet.distance <= termination_gap(facet.distance)) return f;
    // Deciding only: no point reaches beyond the tolerance along this facet's normal, so the
    // origin is at most that far inside the hull whatever the expansion would find (a convex
    // set's support along any unit direction bounds its inner distance to the origin).
    if (stop_early && h <= stop_above) return f;
    if (farthest < 0) farthest = pool_index(point);
    // A support point already in P beyond one of its facets means P lost convexity to rounding.
    if (in_polytope_[farthest]) return -1;
    if (!add_point(farthest, f)) return -1;
  }
}

PolytopeResult ExpandingPolytope::solve(std::span<const Wrench> points, const AffineSimplex& start,
                                        const PolytopeQuery& query) {
  PolytopeResult result;
  ++statistics_.solves;
  reset(points, start);
  for (Facet& facet : facets_)
    if (!compute_plane(facet)) return {.ok = false};
  rebuild_queue(Order::Distance);

  // Force closure first, deciding only: the expansion may stop as soon as every facet of P is
  // beyond the tolerance (P lies inside G), or as soon as a facet's normal has no wrench beyond
  // it. Most grasps are not force closure (72 % of random mug grasps), and their epsilon is 0
  // whatever the nearest facet of G is, so expanding to it would be wasted.
  int nearest = expand(true, kInteriorTolerance);
  if (nearest < 0) return {.ok = false};
  result.force_closure = facets_[nearest].distance > kInteriorTolerance;
  if (!result.force_closure) return result;
  if (query.gws == GwsNorm::Linf && (query.epsilon || query.ows != nullptr)) {
    if (query.edges <= 0 || wrenches_.size() % static_cast<std::size_t>(query.edges) != 0)
      return {.ok = false};
    use_minkowski_sum(query.edges);
  }
  // Epsilon: the nearest facet by distance of the target set (G_1 or G_inf), continuing from P.
  if (query.epsilon) {
    rebuild_queue(Order::Distance);
    nearest = expand(false, 0.0);
    if (nearest < 0) return {.ok = false};
    result.epsilon = facets_[nearest].distance;
  }

  if (query.ows != nullptr) {
    ows_ = query.ows;
    rebuild_queue(Order::OwsRatio);
    const int limiting = expand(false, 0.0);
    if (limiting < 0) return {.ok = false};
    result.ows =
        ObjectWrenchSpace::fit_ratio(facets_[limiting].distance, facets_[limiting].ows_support);
  }
  return result;
}

}  // namespace graspmap::detail
