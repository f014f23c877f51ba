#include "graspmap/wrench/surface_contact.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>
#include <thread>

#include "graspmap/core/error.hpp"
#include "graspmap/core/parallel_for.hpp"

namespace graspmap {

Contact surface_contact(const SurfaceLocator& locator, const Eigen::Vector3d& point,
                        const std::optional<Eigen::Vector3d>& normal, const std::string& context) {
  const TriangleMesh& mesh = locator.mesh();
  if (!point.allFinite()) throw InputError(context + " has a non-finite coordinate");
  const double tolerance = kSurfaceContactTolerance * mesh.rho();
  const SurfacePoint nearest = locator.closest(point);
  if (nearest.distance > tolerance) {
    std::ostringstream message;
    message << context << " is " << nearest.distance << " m from the surface (more than "
            << kSurfaceContactTolerance * 100 << "% of the object's radius, " << tolerance
            << " m); wrong units or frame?";
    throw InputError(message.str());
  }
  if (!normal) return Contact{nearest.point, mesh.normal(nearest.face), nearest.face};
  if (!normal->allFinite()) throw InputError(context + ": the normal has a non-finite coordinate");
  if (!(normal->norm() > 1e-12)) throw InputError(context + ": the normal has zero length");
  const Eigen::Vector3d unit = normal->normalized();
  // Refused, not flipped: a normal into the object is nearly always the other convention
  // (inward normals) or another frame, and flipping one of several would hide that.
  const double cosine = unit.dot(mesh.normal(nearest.face));
  if (cosine < 0.0) {
    std::ostringstream message;
    message << context << ": the normal points into the object ("
            << std::acos(std::clamp(cosine, -1.0, 1.0)) * 180.0 / std::numbers::pi
            << " degrees from the surface's outward normal there); normals must point out of "
               "the object";
    throw InputError(message.str());
  }
  return Contact{point, unit, nearest.face};
}

std::vector<QualityResult> evaluate_point_grasps(const QualityEvaluator& evaluator,
                                                 const SurfaceLocator& locator,
                                                 std::span<const double> points,
                                                 std::span<const double> normals,
                                                 std::size_t fingers, int threads, bool single) {
  if (fingers == 0) throw InputError("a grasp needs at least one contact point");
  if (points.size() % (3 * fingers) != 0 || (!normals.empty() && normals.size() != points.size()))
    throw InputError("points and normals must hold 3 coordinates per contact of every grasp");
  const std::size_t grasps = points.size() / (3 * fingers);
  const int workers =
      threads > 0 ? threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  // Tasks of many grasps: one grasp costs microseconds, a task hand-out an atomic increment.
  constexpr std::size_t kGraspsPerTask = 64;
  struct Worker {
    QualityWorkspace workspace;
    std::vector<Contact> contacts;
    std::size_t bad_grasp = SIZE_MAX;
    std::string problem;
  };
  std::vector<Worker> state(static_cast<std::size_t>(workers));
  std::vector<QualityResult> results(grasps);
  parallel_for(
      (grasps + kGraspsPerTask - 1) / kGraspsPerTask, workers,
      [&](std::size_t task, std::size_t thread) {
        Worker& worker = state[thread];
        worker.contacts.resize(fingers);
        const std::size_t end = std::min(grasps, (task + 1) * kGraspsPerTask);
        for (std::size_t g = task * kGraspsPerTask; g < end; ++g) {
          std::size_t i = 0;
          try {
            for (; i < fingers; ++i) {
              const std::size_t at = 3 * (g * fingers + i);
              std::optional<Eigen::Vector3d> normal;
              if (!normals.empty())
                normal = Eigen::Vector3d(normals[at], normals[at + 1], normals[at + 2]);
              // Without a context: the messages start with it, so it is prepended
              // below, only for a bad point.
              worker.contacts[i] = surface_contact(
                  locator, Eigen::Vector3d(points[at], points[at + 1], points[at + 2]), normal, "");
            }
          } catch (const InputError& e) {
            if (g < worker.bad_grasp) {
              worker.bad_grasp = g;
              worker.problem = (single ? "point " : "grasp " + std::to_string(g) + ", point ") +
                               std::to_string(i) + e.what();
            }
            continue;
          }
          results[g] = evaluator.evaluate(worker.contacts, worker.workspace);
        }
      });
  const auto first =
      std::min_element(state.begin(), state.end(),
                       [](const Worker& a, const Worker& b) { return a.bad_grasp < b.bad_grasp; });
  if (first->bad_grasp != SIZE_MAX) throw InputError(first->problem);
  return results;
}

}  // namespace graspmap
