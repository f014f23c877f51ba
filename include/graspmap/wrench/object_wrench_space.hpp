#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "graspmap/mesh/triangle_mesh.hpp"
#include "graspmap/wrench/contact.hpp"
#include "graspmap/wrench/wrench_set.hpp"

namespace graspmap {

struct OwsOptions {
  std::size_t samples = 500;  ///< area-weighted surface samples, each with its own pyramid
  std::uint64_t seed = 1;     ///< seed of the sampling stream
};

/// The object wrench space (Borst et al. 2004): the convex hull of the wrenches of
/// unit-normal-force friction pyramids at points covering the whole surface. It depends only on the
/// object (and the friction model), so it is built once and shared read-only by every evaluation
/// and thread.
///
/// It keeps every sample wrench rather than only the hull's vertices: the support function
/// h_OWS(u) = max over wrenches of u . w is the same, and on curved surfaces nearly every sample
/// wrench is a vertex anyway (Qhull: 4000 of 4000 on the sphere and banana with 500 samples,
/// 3380 on the martini glass), while that 6-D hull of 4000 points costs 10-90 s here. support()
/// is exact and skips most wrenches with a cluster bound.
class ObjectWrenchSpace {
 public:
  /// Samples the surface (random_contacts, Rng::stream(seed, 0)), one pyramid per sample.
  /// Throws InputError when the origin is not strictly inside the result (an open or
  /// degenerate surface), because the OWS measure is then undefined.
  static ObjectWrenchSpace build(const TriangleMesh& mesh, const FrictionModel& friction,
                                 const OwsOptions& options = {});

  /// The hull of arbitrary wrenches (used by build and by tests of linear invariance). Throws
  /// InputError unless the origin is strictly inside it.
  explicit ObjectWrenchSpace(std::vector<Wrench> wrenches);

  /// The wrenches, reordered by cluster.
  const std::vector<Wrench>& wrenches() const { return wrenches_; }
  /// h(u) = max over the wrenches of u . w, with pruning by clusters.
  double support(const Wrench& u) const;
  /// The same by scanning every wrench (the reference backend's independent path).
  double support_brute_force(const Wrench& u) const;
  /// A cheap upper bound of support(u): |u_force| * max|w_force| + |u_torque| * max|w_torque|.
  double support_bound(const Wrench& u) const {
    return u.head<3>().norm() * max_force_ + u.tail<3>().norm() * max_torque_;
  }

 private:
  struct Cluster {
    Wrench center;
    double radius;
    std::size_t begin, end;  ///< range in wrenches_
  };
  void build_clusters();

  std::vector<Wrench> wrenches_;  ///< ordered by cluster
  std::vector<Cluster> clusters_;
  double max_force_ = 0.0;
  double max_torque_ = 0.0;
};

}  // namespace graspmap
