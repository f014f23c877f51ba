#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <utility>
#include <vector>

#include "affine_simplex.hpp"
#include "graspmap/wrench/object_wrench_space.hpp"
#include "graspmap/wrench/wrench_set.hpp"

namespace graspmap::detail {

struct PolytopeQuery {
  bool epsilon = true;
  const ObjectWrenchSpace* ows = nullptr;  ///< the OWS measure is computed when set
  /// The GWS of the measures. Force closure is decided on the hull of the points either way
  /// (quality.hpp: the same grasps are force closure under both norms).
  GwsNorm gws = GwsNorm::L1;
  /// Linf: the points are contact-major groups of this many (one contact's pyramid edges).
  int edges = 0;
};

/// Work done, summed over calls (for benchmarks and the planner's counters).
struct PolytopeStatistics {
  std::size_t solves = 0;
  std::size_t points_added = 0;
  std::size_t facets_created = 0;
  std::size_t planes_by_lu = 0;  ///< facet planes the cheap pencil update could not give exactly
};

struct PolytopeResult {
  bool ok = true;  ///< false on a numerical breakdown: the caller uses the reference instead
  bool force_closure = false;
  double epsilon = 0.0;
  double ows = 0.0;
};

/// The fast backend: an expanding polytope (after Zheng 2013's EPA-style algorithm) that builds
/// only the facets of the grasp wrench space nearest the origin.
///
/// A polytope P inside the GWS G, with simplicial facets, starts as the greedy 7-point simplex.
/// Each step takes the facet with the smallest key (signed distance d from the origin while
/// deciding force closure and computing epsilon; d / h_OWS(normal) for the OWS measure), finds
/// the primitive wrench farthest along its normal (the support point of G) and, unless that point
/// is on the facet's plane (the facet then lies on a facet of G), adds it: the facets that see it
/// are removed and the horizon is coned to it. Because P is inside G, the first chosen facet that
/// lies on G gives the exact minimum over G's facets. At most one point is added per step.
///
/// Facet planes solve (v_i - c) . a = 1 for an interior point c of the starting simplex, so they
/// are oriented without a vertex order. All storage is reused between calls: after the first few
/// grasps of a given size, solve() allocates nothing.
///
/// The L-infinity GWS G_inf (the Minkowski sum of the contacts' conv({0} u W_i)) needs only its
/// support function, h(u) = sum_i max(0, max_j u . w_ij), and support point (the sum of each
/// contact's maximiser, or 0): the polytope is first expanded on the hull of the points to decide
/// force closure, then, being inside G_1, which is inside G_inf, expanded further with G_inf's
/// support points, which are added to the pool of vertices as they are found.
class ExpandingPolytope {
 public:
  const PolytopeStatistics& statistics() const { return statistics_; }
  PolytopeResult solve(std::span<const Wrench> points, const AffineSimplex& start,
                       const PolytopeQuery& query);

 private:
  struct Facet {
    std::array<int, 6> vertex;    ///< indices into the points
    std::array<int, 6> neighbor;  ///< neighbor[k] shares every vertex but vertex[k]
    std::array<int, 6> cone;      ///< while visible: the new facet on horizon ridge k, or -1
    Wrench normal;                ///< unit, outward
    double distance;              ///< plane normal . x = distance; > 0 when the origin is inside
    double ows_support;           ///< h_OWS(normal), once computed
    bool has_ows_support;
    bool alive;
    std::uint32_t generation;
    std::uint32_t visible_stamp;
    std::uint32_t hidden_stamp;
  };
  struct QueueEntry {
    double key;
    int facet;
    std::uint32_t generation;
    bool exact;  ///< key is final (else a lower bound to be refined)
    bool operator<(const QueueEntry& other) const { return key > other.key; }  // min-heap
  };
  struct HorizonRidge {
    int facet;  ///< visible facet
    int slot;   ///< its neighbor across this slot is hidden
  };
  enum class Order { Distance, OwsRatio };

  void reset(std::span<const Wrench> points, const AffineSimplex& start);
  /// From now on the target set is G_inf of groups of `edges` points.
  void use_minkowski_sum(int edges);
  /// The largest normal . x over the target set: the value, and in `index` the point's index in
  /// points_ (hull of the points), or -1 with the point in `point` (Minkowski sum, see pool_index).
  double support(const Wrench& normal, int& index, Wrench& point) const;
  /// The index of `point` in points_, appended (not yet in the polytope) when it is new.
  int pool_index(const Wrench& point);
  int allocate_facet();
  bool compute_plane(Facet& facet) const;
  /// The plane through horizon ridge `ridge` and point p from the planes of the ridge's two
  /// facets (they span the pencil of hyperplanes through the ridge); false if it misses a vertex.
  bool plane_from_pencil(Facet& created, const Facet& visible, const Facet& hidden,
                         const Wrench& p) const;
  void push(int facet);
  /// Pops the facet with the smallest exact key; -1 when the queue is empty.
  int pop_nearest();
  void rebuild_queue(Order order);
  /// Adds point `p`, seen by facet `seed`; false on a topological or numerical breakdown.
  bool add_point(int p, int seed);
  /// The new facet across the ridge of new facet `created` (built on horizon ridge `slot` of
  /// visible facet `base`) that omits base.vertex[omit]: found by walking around the subridge
  /// base.vertex minus {slot, omit} through the visible facets to the horizon.
  /// Returns that facet and the slot of the shared ridge in it, or {-1, -1}.
  std::pair<int, int> find_cone_neighbor(int base, int slot, int omit) const;
  /// Expands until the nearest facet (in the current order) lies on the hull of all points.
  /// Returns that facet, or -1 on breakdown. With `stop_above` the loop stops early as soon as
  /// the nearest distance exceeds it.
  int expand(bool stop_early, double stop_above);
  double termination_gap(double distance) const;

  std::span<const Wrench> wrenches_;  ///< the input: the contacts' pyramid edges
  std::vector<Wrench> points_;        ///< vertex pool: the input, then G_inf support points
  int sum_edges_ = 0;                 ///< > 0 while the target set is G_inf
  const ObjectWrenchSpace* ows_ = nullptr;
  Order order_ = Order::Distance;
  Wrench interior_;
  double scale_ = 1.0;
  std::uint32_t stamp_ = 0;
  std::vector<Facet> facets_;
  std::vector<int> free_;
  std::vector<QueueEntry> queue_;
  std::vector<int> visible_;
  std::vector<HorizonRidge> horizon_;
  std::vector<int> created_;
  PolytopeStatistics statistics_;
  std::vector<char> in_polytope_;
};

}  // namespace graspmap::detail
