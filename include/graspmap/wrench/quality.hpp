#pragma once

#include <limits>
#include <memory>
#include <span>
#include <string>
#include <string_view>

#include "graspmap/mesh/triangle_mesh.hpp"
#include "graspmap/wrench/contact.hpp"
#include "graspmap/wrench/object_wrench_space.hpp"
#include "graspmap/wrench/wrench_set.hpp"

namespace graspmap {

/// "Strictly inside": the origin is strictly inside the grasp wrench space, and the grasp is force
/// closure, exactly when epsilon > kInteriorTolerance. Wrenches have unit normal force and torques
/// scaled by rho, so every coordinate is O(1) and an absolute tolerance is meaningful. Both
/// backends decide with this one constant; a grasp whose wrenches all lie within
/// kInteriorTolerance of a hyperplane (e.g. any two-contact grasp, whose wrenches span only 5
/// dimensions) is not force closure and has epsilon = ows = volume = 0.
inline constexpr double kInteriorTolerance = 1e-9;

/// Which measures to compute; force closure is always decided. Unrequested measures cost nothing
/// and are reported as NaN.
struct Metrics {
  bool epsilon = true;
  bool ows = false;
  bool volume = false;
  /// Parses a comma-separated list of "epsilon", "ows", "volume" (InputError otherwise).
  static Metrics parse(std::string_view list);
};

enum class QualityBackend {
  Fast,   ///< prefilter, expanding polytope near the origin (no full hull); volume via Qhull
  Qhull,  ///< reference: the full hull from Qhull, every facet scanned
};
/// "fast" or "qhull" (InputError otherwise).
QualityBackend parse_backend(std::string_view name);
std::string to_string(QualityBackend backend);

struct QualityOptions {
  FrictionModel friction;
  QualityBackend backend = QualityBackend::Fast;
  Metrics metrics;
  /// The GWS that epsilon, the OWS measure and the volume are taken on. Force closure does not
  /// depend on it: the origin is interior to G_inf exactly when the wrenches positively span
  /// wrench space, exactly when it is interior to G_1, and both backends decide it on G_1 (so the
  /// tolerance cuts alike too; G_1 is inside G_inf, so every measure under Linf is at least its
  /// L1 value). The OWS's own convention is ObjectWrenchSpace::forces().
  GwsNorm gws = GwsNorm::L1;
  /// Reject with the cone-angle test (prefilter.hpp) before the exact test. Conservative, so it
  /// never changes a result; it only saves time.
  bool prefilter = true;
};

struct QualityResult {
  static constexpr double kNotComputed = std::numeric_limits<double>::quiet_NaN();
  bool force_closure = false;
  double epsilon =
      kNotComputed;              ///< distance from the origin to the nearest GWS facet, 0 if not FC
  double ows = kNotComputed;     ///< largest k with k * OWS inside the GWS, 0 if not FC
  double volume = kNotComputed;  ///< 6-D volume of the GWS (0 when it is flat)
  bool prefilter_rejected = false;
};

class QualityWorkspace;

/// Work done by the fast backend, summed over the evaluations of one workspace.
struct FastBackendStatistics {
  std::size_t polytopes = 0;       ///< grasps that reached the expanding polytope
  std::size_t fallbacks = 0;       ///< numerical breakdowns handed to the reference (expected 0)
  std::size_t points_added = 0;    ///< wrenches added to polytopes
  std::size_t facets_created = 0;  ///< facets built by those additions
};

/// Evaluates grasps on one object: an immutable model (friction, torque reference, OWS, backend,
/// metrics) that many threads share, each with its own QualityWorkspace.
class QualityEvaluator {
 public:
  /// `ows` is required when options.metrics.ows is set (InputError otherwise).
  QualityEvaluator(const TorqueReference& reference, const QualityOptions& options,
                   std::shared_ptr<const ObjectWrenchSpace> ows = nullptr);
  /// Builds the OWS of `mesh` (with options.friction and ows_options.forces) when the OWS measure
  /// is requested.
  static QualityEvaluator for_object(const TriangleMesh& mesh, const QualityOptions& options,
                                     const OwsOptions& ows_options = {});

  /// Quality of one grasp; contacts are on the object, in its frame, with outward normals.
  /// Allocates nothing once `workspace` has seen a grasp of this size (Fast backend).
  QualityResult evaluate(std::span<const Contact> contacts, QualityWorkspace& workspace) const;
  /// Force closure alone, decided exactly as evaluate() decides it, without the measures (much
  /// cheaper than the OWS measure on force-closure grasps: docs/BENCHMARKS.md).
  bool force_closure(std::span<const Contact> contacts, QualityWorkspace& workspace) const;

  const QualityOptions& options() const { return options_; }
  const TorqueReference& reference() const { return reference_; }
  const std::shared_ptr<const ObjectWrenchSpace>& object_wrench_space() const { return ows_; }

 private:
  QualityResult evaluate(std::span<const Contact> contacts, QualityWorkspace& workspace,
                         const Metrics& metrics) const;

  TorqueReference reference_;
  QualityOptions options_;
  std::shared_ptr<const ObjectWrenchSpace> ows_;
};

/// Per-thread scratch memory of QualityEvaluator::evaluate; reuse one per thread.
class QualityWorkspace {
 public:
  QualityWorkspace();
  ~QualityWorkspace();
  QualityWorkspace(QualityWorkspace&&) noexcept;
  QualityWorkspace& operator=(QualityWorkspace&&) noexcept;

  /// What the fast backend did with this workspace so far.
  FastBackendStatistics statistics() const;

  struct Scratch;
  Scratch& scratch() { return *scratch_; }

 private:
  std::unique_ptr<Scratch> scratch_;
};

}  // namespace graspmap
