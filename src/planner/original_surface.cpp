#include "graspmap/planner/original_surface.hpp"

#include <algorithm>
#include <cmath>
#include <optional>

#include "graspmap/core/error.hpp"
#include "graspmap/core/setup_profile.hpp"

namespace graspmap {

OriginalSurface OriginalSurface::create(std::shared_ptr<const TriangleMesh> mesh,
                                        std::shared_ptr<const HandModel> hand,
                                        const PlannerSetup& setup) {
  if (!mesh || !hand) throw InputError("the original surface needs its mesh and the hand");
  OriginalSurface original;
  original.mesh = mesh;
  std::optional<SetupStep> step(std::in_place, "original: OWS samples");
  original.evaluator = std::make_shared<const QualityEvaluator>(
      QualityEvaluator::for_object(*mesh, planner_quality_options(setup), setup.ows));
  step.emplace("original: surface locator");
  original.locator = std::make_shared<const SurfaceLocator>(*mesh);
  if (setup.collision_check) {
    step.emplace("original: collision shapes");
    original.collision = std::make_shared<const HandObjectCollision>(hand, original.locator);
  }
  return original;
}

namespace {

enum Counter { kFingertip, kForceClosure, kRobustness, kCollision };

struct OriginalScratch final : StageScratch {
  std::unique_ptr<StageScratch> force_closure, robustness, quality;
  CollisionScratch collision;
};

}  // namespace

OriginalSurfaceStage::OriginalSurfaceStage(OriginalSurface original,
                                           std::shared_ptr<const HandModel> hand,
                                           const PlannerSetup& setup)
    : original_(std::move(original)),
      hand_(std::move(hand)),
      position_tolerance_(setup.configurator.position_tolerance),
      cone_angle_(std::atan(setup.friction.mu)),
      force_closure_(original_.evaluator),
      robustness_(original_.evaluator, original_.locator, setup.robustness),
      quality_(original_.evaluator, setup.metric) {
  if (!original_.mesh || !original_.evaluator || !original_.locator || !hand_)
    throw InputError("the original-surface check needs the original's models and the hand");
  if (setup.collision_check && !original_.collision)
    throw InputError("the original-surface check needs the original's collision model");
}

std::unique_ptr<StageScratch> OriginalSurfaceStage::make_scratch() const {
  auto scratch = std::make_unique<OriginalScratch>();
  scratch->force_closure = force_closure_.make_scratch();
  scratch->robustness = robustness_.make_scratch();
  scratch->quality = quality_.make_scratch();
  return scratch;
}

std::vector<std::string> OriginalSurfaceStage::counters() const {
  return {"fingertip_rejected", "force_closure_rejected", "robustness_rejected",
          "collision_rejected"};
}

// Puts each contact where its fingertip sphere meets the original surface: the surface point
// nearest to the sphere's touching point on the copy (HandConfiguration::fingertip_points), with
// that face's normal. That point lies within the tolerance and the deviation of the original, so
// the locator's search ends near its home cell; from the sphere's centre, a radius away, the
// grid-only locator searched thousands of cells of a fine scan (measured: 20 ms per grasp at
// 327,680 faces). The sphere must touch it as the configurator's acceptance test demands on the
// planned mesh (within the position tolerance, pad inside the friction cone); the
// configuration's fingertip points follow.
bool OriginalSurfaceStage::fingertips_touch(GraspCandidate& candidate) const {
  HandConfiguration& hand = *candidate.hand;
  const TriangleMesh& mesh = *original_.mesh;
  double worst = 0.0;
  for (std::size_t f = 0; f < candidate.contacts.size(); ++f) {
    const Finger& finger = hand_->fingers()[f];
    const Eigen::Isometry3d tip = hand.palm_in_object * finger.chain.forward(hand.finger_joints[f]);
    const Eigen::Vector3d center = tip * finger.tip.center;
    const SurfacePoint surface = original_.locator->closest(hand.fingertip_points[f]);
    Contact& contact = candidate.contacts[f];
    contact.point = surface.point;
    contact.face = surface.face;
    contact.normal = mesh.normal(surface.face);
    const Eigen::Vector3d touching = fingertip_contact_point(finger.tip, center, contact.normal);
    const double error = (touching - contact.point).norm();
    const Eigen::Vector3d pointing = (tip.linear() * finger.tip.pointing).normalized();
    const double angle = std::acos(std::clamp(pointing.dot(-contact.normal), -1.0, 1.0));
    if (error > position_tolerance_ || angle > cone_angle_) return false;
    hand.fingertip_points[f] = touching;
    worst = std::max(worst, error);
  }
  hand.max_position_error = worst;
  hand.max_direction_error = 0.0;  // every pad is inside its cone, checked above
  return true;
}

bool OriginalSurfaceStage::process(GraspCandidate& candidate, StageScratch* scratch,
                                   Rng& rng) const {
  auto& state = *static_cast<OriginalScratch*>(scratch);
  if (!candidate.hand || candidate.contacts.size() != hand_->num_fingers())
    throw Error("the original-surface check runs after the hand configuration");
  const auto reject = [&](Counter counter) {
    ++candidate.stage_counters[counter];
    return false;
  };
  if (!fingertips_touch(candidate)) return reject(kFingertip);
  if (!force_closure_.process(candidate, state.force_closure.get(), rng))
    return reject(kForceClosure);
  if (!robustness_.process(candidate, state.robustness.get(), rng)) return reject(kRobustness);
  if (original_.collision && original_.collision->in_collision(*candidate.hand, state.collision))
    return reject(kCollision);
  // Force closure of every set is decided already; the measure cannot disagree with it.
  if (!quality_.process(candidate, state.quality.get(), rng)) return reject(kForceClosure);
  return true;
}

}  // namespace graspmap
