// Surface queries per second: the nearest surface point of points moved up to 3 mm along a
// surface point's tangent plane (the robustness test's queries, 16 per candidate) and of points
// in the object's bounding box.
//   build/bin/bench_mesh
#include <benchmark/benchmark.h>

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "graspmap/core/random.hpp"
#include "graspmap/mesh/builtin_objects.hpp"
#include "graspmap/mesh/surface_locator.hpp"

namespace graspmap {
namespace {

constexpr std::size_t kQueries = 1024;

std::vector<Eigen::Vector3d> near_surface_points(const TriangleMesh& mesh, Rng& rng) {
  std::vector<Eigen::Vector3d> points;
  for (std::size_t i = 0; i < kQueries; ++i) {
    const std::size_t face = rng.below(mesh.num_faces());
    const Eigen::Vector3d n = mesh.normal(face);
    const Eigen::Vector3d t = n.unitOrthogonal();
    const double angle = 2.0 * std::numbers::pi * rng.uniform();
    points.push_back(mesh.sample_point(face, rng) +
                     0.003 * std::sqrt(rng.uniform()) *
                         (std::cos(angle) * t + std::sin(angle) * n.cross(t)));
  }
  return points;
}

std::vector<Eigen::Vector3d> box_points(const TriangleMesh& mesh, Rng& rng) {
  const Eigen::AlignedBox3d box = mesh.bounds();
  std::vector<Eigen::Vector3d> points;
  for (std::size_t i = 0; i < kQueries; ++i) {
    Eigen::Vector3d p;
    for (int k = 0; k < 3; ++k) p[k] = rng.uniform(box.min()[k], box.max()[k]);
    points.push_back(p);
  }
  return points;
}

void BM_SurfaceLocatorClosest(benchmark::State& state, const std::string& object,
                              bool near_surface) {
  const TriangleMesh mesh = make_builtin_object(object);
  const SurfaceLocator locator(mesh);
  Rng rng(5);
  const auto points = near_surface ? near_surface_points(mesh, rng) : box_points(mesh, rng);
  for (auto _ : state)
    for (const Eigen::Vector3d& p : points) benchmark::DoNotOptimize(locator.closest(p));
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * points.size()));
}

BENCHMARK_CAPTURE(BM_SurfaceLocatorClosest, near_surface_mug, std::string("mug"), true)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_SurfaceLocatorClosest, near_surface_martini, std::string("martini"), true)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_SurfaceLocatorClosest, in_box_mug, std::string("mug"), false)
    ->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace graspmap

BENCHMARK_MAIN();
