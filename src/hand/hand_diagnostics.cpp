#include "graspmap/hand/hand_diagnostics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "graspmap/core/error.hpp"
#include "graspmap/core/random.hpp"

namespace graspmap {

void HandDiagnosticsOptions::validate() const {
  if (postures_per_finger < 1 || postures_per_finger > 20'000)
    throw InputError("hand diagnostics: postures_per_finger must be in [1, 20000]");
  if (!std::isfinite(mu) || mu <= 0.0)
    throw InputError("hand diagnostics: mu must be a finite number > 0");
}

namespace {

struct Fingertips {
  std::vector<Eigen::Vector3d> centers;  ///< sphere centres, palm frame
  std::vector<Eigen::Vector3d> pads;     ///< unit push directions, palm frame
};

Fingertips sample_fingertips(const Finger& finger, int count, Rng& rng) {
  Fingertips tips;
  JointVector q(finger.chain.dof());
  for (int k = 0; k < count; ++k) {
    for (int v = 0; v < q.size(); ++v) {
      const auto [lo, hi] = sampling_range(finger.chain, v);
      q[v] = rng.uniform(lo, hi);
    }
    const Eigen::Isometry3d tip = finger.chain.forward(q);
    tips.centers.push_back(tip * finger.tip.center);
    tips.pads.push_back((tip.linear() * finger.tip.pointing).normalized());
  }
  return tips;
}

FingerOpposition opposition(std::size_t a, std::size_t b, const Fingertips& on_a,
                            const Fingertips& on_b, double radii, double cos_cone) {
  FingerOpposition result;
  result.finger = a;
  result.partner = b;
  result.min_width = std::numeric_limits<double>::infinity();
  double best_cosine = -1.0;  // of the worse pad of the best pair
  for (std::size_t p = 0; p < on_a.centers.size(); ++p)
    for (std::size_t q = 0; q < on_b.centers.size(); ++q) {
      const Eigen::Vector3d line = on_b.centers[q] - on_a.centers[p];
      const double distance = line.norm();
      if (distance <= radii) continue;  // the spheres overlap: nothing fits between them
      const Eigen::Vector3d u = line / distance;
      const double worse = std::min(on_a.pads[p].dot(u), -on_b.pads[q].dot(u));
      best_cosine = std::max(best_cosine, worse);
      if (worse < cos_cone) continue;
      result.opposes = true;
      result.min_width = std::min(result.min_width, distance - radii);
      result.max_width = std::max(result.max_width, distance - radii);
    }
  if (!result.opposes) result.min_width = 0.0;
  result.best_angle = std::acos(std::clamp(best_cosine, -1.0, 1.0));
  return result;
}

}  // namespace

HandDiagnostics diagnose_hand(const HandModel& hand, const HandDiagnosticsOptions& options) {
  options.validate();
  const std::size_t n = hand.num_fingers();
  Rng rng(options.seed);
  std::vector<Fingertips> tips;
  for (const Finger& finger : hand.fingers())
    tips.push_back(sample_fingertips(finger, options.postures_per_finger, rng));
  const bool has_thumb = std::any_of(hand.fingers().begin(), hand.fingers().end(),
                                     [](const Finger& finger) { return finger.thumb; });
  const double cos_cone = std::cos(std::atan(options.mu));

  HandDiagnostics diagnostics;
  // Guesses the URDF loader made (package:// paths without a package.xml) come first.
  diagnostics.warnings = hand.model().warnings();
  for (std::size_t a = 0; a < n; ++a) {
    if (has_thumb && hand.fingers()[a].thumb) continue;
    bool any = false;
    double best_angle = std::numeric_limits<double>::infinity();
    for (std::size_t b = 0; b < n; ++b) {
      if (b == a || (has_thumb && !hand.fingers()[b].thumb)) continue;
      const double radii = hand.fingers()[a].tip.radius + hand.fingers()[b].tip.radius;
      diagnostics.oppositions.push_back(opposition(a, b, tips[a], tips[b], radii, cos_cone));
      any |= diagnostics.oppositions.back().opposes;
      best_angle = std::min(best_angle, diagnostics.oppositions.back().best_angle);
    }
    if (any || !std::isfinite(best_angle)) continue;
    const double degrees = best_angle * 180.0 / std::numbers::pi;
    diagnostics.warnings.push_back(
        "finger '" + hand.fingers()[a].name + "' cannot pinch against " +
        (has_thumb ? "the thumb" : "any other finger") + " in " +
        std::to_string(options.postures_per_finger) + " sampled postures (best: a pad " +
        std::to_string(static_cast<int>(std::lround(degrees))) +
        " degrees off the line between the fingertips, the friction cone allows " +
        std::to_string(
            static_cast<int>(std::lround(std::atan(options.mu) * 180.0 / std::numbers::pi))) +
        "): check its \"tip\" \"pointing\" and \"center\" in the descriptor (tip-link frame); "
        "the planner puts every finger on the object and will find few grasps or none");
  }
  return diagnostics;
}

}  // namespace graspmap
