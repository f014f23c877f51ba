#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

#include "graspmap/mesh/triangle_mesh.hpp"
#include "graspmap/wrench/contact.hpp"
#include "graspmap/wrench/wrench_set.hpp"

namespace graspmap {

/// Which disturbance forces the object wrench space holds at each surface sample.
enum class OwsForces {
  Cone,    ///< every edge of the sample's friction pyramid (unit normal force), Borst et al.
  Normal,  ///< only the unit inward normal force (no friction in the disturbances)
};
/// "cone" or "normal" (InputError otherwise).
OwsForces parse_ows_forces(std::string_view name);
std::string to_string(OwsForces forces);

struct OwsOptions {
  std::size_t samples = 500;  ///< area-weighted surface samples, each with its own pyramid
  std::uint64_t seed = 1;     ///< seed of the sampling stream
  OwsForces forces = OwsForces::Cone;
};

/// The object wrench space (Borst et al. 2004): the convex hull of the wrenches of
/// unit-normal-force friction pyramids at points covering the whole surface (OwsForces::Cone), or
/// of the unit inward normal forces alone (OwsForces::Normal). It depends only on the object (and
/// the friction model), so it is built once and shared read-only by every evaluation and thread.
///
/// The OWS measure k = max{s : s OWS inside GWS} = min over the GWS's facets (normal a, distance
/// d > 0) of d / h_OWS(a), taken over the facets with h_OWS(a) > 0 only: s h_OWS(a) <= d holds
/// for every s >= 0 when h_OWS(a) <= 0 (fit_ratio). So k is exact for any OWS, also one that is
/// flat (a sphere's normal forces have no torque about its centre: a 3-D ball) or does not hold
/// the origin strictly inside.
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
  /// With OwsForces::Normal only the sample points and normals are used (not the friction).
  static ObjectWrenchSpace build(const TriangleMesh& mesh, const FrictionModel& friction,
                                 const OwsOptions& options = {});

  /// The hull of arbitrary wrenches (used by build and by tests). A Cone OWS must hold the origin
  /// strictly inside (InputError otherwise: with friction at every sample it does on any closed
  /// surface, so anything else is an open or degenerate surface); a Normal OWS only needs one
  /// nonzero wrench, because it is flat on a sphere.
  explicit ObjectWrenchSpace(std::vector<Wrench> wrenches, OwsForces forces = OwsForces::Cone);

  /// The wrenches, reordered by cluster.
  const std::vector<Wrench>& wrenches() const { return wrenches_; }
  OwsForces forces() const { return forces_; }
  /// The scale limit of one GWS facet at `distance` with h_OWS(normal) = `support`: d / h, or
  /// +infinity when h <= 0 (that facet never limits the scale). Both backends use it.
  static double fit_ratio(double distance, double support) {
    return support > 0.0 ? distance / support : std::numeric_limits<double>::infinity();
  }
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
  void require_origin_inside() const;
  void build_clusters();

  OwsForces forces_ = OwsForces::Cone;
  std::vector<Wrench> wrenches_;  ///< ordered by cluster
  std::vector<Cluster> clusters_;
  double max_force_ = 0.0;
  double max_torque_ = 0.0;
};

}  // namespace graspmap
