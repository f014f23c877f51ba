#include "graspmap/wrench/object_wrench_space.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "affine_simplex.hpp"
#include "graspmap/core/error.hpp"
#include "graspmap/core/random.hpp"
#include "graspmap/wrench/contact_sampling.hpp"
#include "graspmap/wrench/quality.hpp"
#include "qhull_hull.hpp"

namespace graspmap {
namespace {
constexpr std::size_t kMaxClusters = 256;
}

ObjectWrenchSpace ObjectWrenchSpace::build(const TriangleMesh& mesh, const FrictionModel& friction,
                                           const OwsOptions& options) {
  friction.validate();
  if (options.samples == 0) throw InputError("the object wrench space needs at least one sample");
  Rng rng = Rng::stream(options.seed, 0);
  const std::vector<Contact> contacts = random_contacts(mesh, options.samples, rng);
  std::vector<Wrench> wrenches;
  primitive_wrenches(contacts, friction, TorqueReference::of(mesh), wrenches);
  return ObjectWrenchSpace(wrenches);
}

ObjectWrenchSpace::ObjectWrenchSpace(const std::vector<Wrench>& points) {
  std::vector<Wrench> residuals;
  if (detail::greedy_affine_simplex(points, residuals).flatness <= kInteriorTolerance)
    throw InputError("the object wrench space is flat (its wrenches do not span 6-D)");
  const detail::Hull hull = detail::qhull_hull(points, {.facets = true, .vertices = true});
  double largest_offset = -std::numeric_limits<double>::infinity();
  for (const detail::HullFacet& f : hull.facets)
    largest_offset = std::max(largest_offset, f.offset);
  if (largest_offset >= -kInteriorTolerance)
    throw InputError(
        "the origin is not strictly inside the object wrench space (is the surface open?)");
  vertices_.reserve(hull.vertices.size());
  for (int id : hull.vertices) vertices_.push_back(points[id]);
  std::sort(vertices_.begin(), vertices_.end(), [](const Wrench& a, const Wrench& b) {
    return std::lexicographical_compare(a.data(), a.data() + 6, b.data(), b.data() + 6);
  });
  for (const Wrench& v : vertices_) {
    max_force_ = std::max(max_force_, v.head<3>().norm());
    max_torque_ = std::max(max_torque_, v.tail<3>().norm());
  }
  build_clusters();
}

// Farthest-point seeds, nearest-seed assignment, vertices reordered by cluster; each cluster
// keeps its centroid and the largest distance of a member from it.
void ObjectWrenchSpace::build_clusters() {
  const std::size_t n = vertices_.size();
  const std::size_t k =
      std::min<std::size_t>({kMaxClusters, n, static_cast<std::size_t>(std::ceil(std::sqrt(n)))});
  std::vector<std::size_t> seeds{0};
  std::vector<double> distance(n, std::numeric_limits<double>::infinity());
  while (seeds.size() < k) {
    const Wrench& last = vertices_[seeds.back()];
    for (std::size_t i = 0; i < n; ++i)
      distance[i] = std::min(distance[i], (vertices_[i] - last).squaredNorm());
    seeds.push_back(static_cast<std::size_t>(std::max_element(distance.begin(), distance.end()) -
                                             distance.begin()));
  }
  std::vector<std::size_t> owner(n);
  for (std::size_t i = 0; i < n; ++i) {
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t c = 0; c < k; ++c) {
      const double d = (vertices_[i] - vertices_[seeds[c]]).squaredNorm();
      if (d < best) best = d, owner[i] = c;
    }
  }
  std::vector<Wrench> ordered;
  ordered.reserve(n);
  clusters_.clear();
  for (std::size_t c = 0; c < k; ++c) {
    Cluster cluster{Wrench::Zero(), 0.0, ordered.size(), ordered.size()};
    for (std::size_t i = 0; i < n; ++i)
      if (owner[i] == c) ordered.push_back(vertices_[i]);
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
  vertices_ = std::move(ordered);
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
      best = std::max(best, u.dot(vertices_[i]));
  };
  scan(clusters_[first]);
  for (std::size_t c = 0; c < clusters_.size(); ++c)
    if (c != first && bound[c] > best) scan(clusters_[c]);
  return best;
}

double ObjectWrenchSpace::support_brute_force(const Wrench& u) const {
  double best = -std::numeric_limits<double>::infinity();
  for (const Wrench& v : vertices_) best = std::max(best, u.dot(v));
  return best;
}

}  // namespace graspmap
