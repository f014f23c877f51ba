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
/// Only the hull vertices are kept; support() answers h_OWS(u) = max over vertices of u . v,
/// exactly, using a cluster bound to skip most vertices.
class ObjectWrenchSpace {
 public:
  /// Samples the surface (sample_surface, Rng stream(seed, 0)) and keeps the hull vertices.
  /// Throws InputError when the origin is not strictly inside the result (an open or
  /// degenerate surface), because the OWS measure is then undefined.
  static ObjectWrenchSpace build(const TriangleMesh& mesh, const FrictionModel& friction,
                                 const OwsOptions& options = {});

  /// The hull of arbitrary wrenches (used by build and by tests of linear invariance).
  explicit ObjectWrenchSpace(const std::vector<Wrench>& points);

  const std::vector<Wrench>& vertices() const { return vertices_; }
  /// h(u) = max over the hull vertices of u . v, with pruning by clusters.
  double support(const Wrench& u) const;
  /// The same by scanning every vertex (the reference backend's independent path).
  double support_brute_force(const Wrench& u) const;
  /// A cheap upper bound of support(u): |u_force| * max|v_force| + |u_torque| * max|v_torque|.
  double support_bound(const Wrench& u) const {
    return u.head<3>().norm() * max_force_ + u.tail<3>().norm() * max_torque_;
  }

 private:
  struct Cluster {
    Wrench center;
    double radius;
    std::size_t begin, end;  ///< range in vertices_
  };
  void build_clusters();

  std::vector<Wrench> vertices_;  ///< ordered by cluster
  std::vector<Cluster> clusters_;
  double max_force_ = 0.0;
  double max_torque_ = 0.0;
};

}  // namespace graspmap
