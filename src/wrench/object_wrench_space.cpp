#include "graspmap/wrench/object_wrench_space.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "affine_simplex.hpp"
#include "expanding_polytope.hpp"
#include "graspmap/core/error.hpp"
#include "graspmap/core/random.hpp"
#include "graspmap/wrench/contact_sampling.hpp"
#include "graspmap/wrench/quality.hpp"

namespace graspmap {
namespace {
constexpr std::size_t kMaxClusters = 256;
}

OwsForces parse_ows_forces(std::string_view name) {
  if (name == "cone") return OwsForces::Cone;
  if (name == "normal") return OwsForces::Normal;
  throw InputError("unknown object wrench space '" + std::string(name) +
                   "' (choose cone or normal)");
}

std::string to_string(OwsForces forces) {
  return forces == OwsForces::Cone ? "cone" : "normal";
}

ObjectWrenchSpace ObjectWrenchSpace::build(const TriangleMesh& mesh, const FrictionModel& friction,
                                           const OwsOptions& options) {
  friction.validate();
  if (options.samples == 0) throw InputError("the object wrench space needs at least one sample");
  Rng rng = Rng::stream(options.seed, 0);
  const std::vector<Contact> contacts = random_contacts(mesh, options.samples, rng);
  std::vector<Wrench> wrenches;
  if (options.forces == OwsForces::Cone)
    primitive_wrenches(contacts, friction, TorqueReference::of(mesh), wrenches);
  else
    normal_wrenches(contacts, TorqueReference::of(mesh), wrenches);
  return ObjectWrenchSpace(std::move(wrenches), options.forces);
}

ObjectWrenchSpace::ObjectWrenchSpace(std::vector<Wrench> wrenches, OwsForces forces)
    : forces_(forces), wrenches_(std::move(wrenches)) {
  for (const Wrench& w : wrenches_) {
    if (!w.allFinite()) throw InputError("the object wrench space has a non-finite wrench");
    max_force_ = std::max(max_force_, w.head<3>().norm());
    max_torque_ = std::max(max_torque_, w.tail<3>().norm());
  }
  if (!(max_force_ + max_torque_ > 0.0))
    throw InputError("the object wrench space holds no nonzero wrench");
  if (forces_ == OwsForces::Cone) require_origin_inside();
  build_clusters();
}

void ObjectWrenchSpace::require_origin_inside() const {
  std::vector<Wrench> residuals;
  const detail::AffineSimplex start = detail::greedy_affine_simplex(wrenches_, residuals);
  if (start.flatness <= kInteriorTolerance)
    throw InputError("the object wrench space is flat (its wrenches do not span 6-D)");
  // With a pyramid at every sample of a closed surface the origin is strictly inside; anything
  // else means an open or degenerate surface, on which the measure means little.
  detail::ExpandingPolytope polytope;
  const detail::PolytopeResult inside = polytope.solve(wrenches_, start, {.epsilon = false});
  if (!inside.ok) throw Error("object wrench space: numerical breakdown testing the origin");
  if (!inside.force_closure)
    throw InputError(
        "the origin is not strictly inside the object wrench space (is the surface open?)");
}

// Farthest-point seeds, nearest-seed assignment, vertices reordered by cluster; each cluster
// keeps its centroid and the largest distance of a member from it.
void ObjectWrenchSpace::build_clusters() {
  const std::size_t n = wrenches_.size();
  const std::size_t k =
      std::min<std::size_t>({kMaxClusters, n, static_cast<std::size_t>(std::ceil(std::sqrt(n)))});
  std::vector<std::size_t> seeds{0};
  std::vector<double> distance(n, std::numeric_limits<double>::infinity());
  while (seeds.size() < k) {
    const Wrench& last = wrenches_[seeds.back()];
    for (std::size_t i = 0; i < n; ++i)
      distance[i] = std::min(distance[i], (wrenches_[i] - last).squaredNorm());
    seeds.push_back(static_cast<std::size_t>(std::max_element(distance.begin(), distance.end()) -
                                             distance.begin()));
  }
  std::vector<std::size_t> owner(n);
  for (std::size_t i = 0; i < n; ++i) {
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t c = 0; c < k; ++c) {
      const double d = (wrenches_[i] - wrenches_[seeds[c]]).squaredNorm();
      if (d < best) best = d, owner[i] = c;
    }
  }
  std::vector<Wrench> ordered;
  ordered.reserve(n);
  clusters_.clear();
  for (std::size_t c = 0; c < k; ++c) {
    Cluster cluster{Wrench::Zero(), 0.0, ordered.size(), ordered.size()};
    for (std::size_t i = 0; i < n; ++i)
      if (owner[i] == c) ordered.push_back(wrenches_[i]);
    cluster.end = ordered.size();
    if (cluster.end == cluster.begin) continue;
    for (std::size_t i = cluster.begin; i < cluster.end; ++i) cluster.center += ordered[i];
    cluster.center /= static_cast<double>(cluster.end - cluster.begin);
    for (std::size_t i = cluster.begin; i < cluster.end; ++i)
      cluster.radius = std::max(cluster.radius, (ordered[i] - cluster.center).norm());
    // Rounding of the centroid must not make the bound optimistic.
    cluster.radius = cluster.radius * (1.0 + 1e-12) + 1e-15;
    clusters_.push_back(cluster);
  }
  wrenches_ = std::move(ordered);
}

double ObjectWrenchSpace::support(const Wrench& u) const {
  const double length = u.norm();
  std::array<double, kMaxClusters> bound;
  std::size_t first = 0;
  double first_center = -std::numeric_limits<double>::infinity();
  for (std::size_t c = 0; c < clusters_.size(); ++c) {
    const double center = u.dot(clusters_[c].center);
    bound[c] = center + length * clusters_[c].radius;
    if (center > first_center) first_center = center, first = c;
  }
  double best = -std::numeric_limits<double>::infinity();
  auto scan = [&](const Cluster& cluster) {
    for (std::size_t i = cluster.begin; i < cluster.end; ++i)
      best = std::max(best, u.dot(wrenches_[i]));
  };
  scan(clusters_[first]);
  for (std::size_t c = 0; c < clusters_.size(); ++c)
    if (c != first && bound[c] > best) scan(clusters_[c]);
  return best;
}

double ObjectWrenchSpace::support_brute_force(const Wrench& u) const {
  double best = -std::numeric_limits<double>::infinity();
  for (const Wrench& w : wrenches_) best = std::max(best, u.dot(w));
  return best;
}

}  // namespace graspmap
