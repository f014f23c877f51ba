#pragma once

// The planner's standard stages (the paper's section 2.1). Their order in a pipeline is the
// slots' (planner_pipeline.hpp); the numbers below follow the paper's steps, not that order.

#include <memory>

#include "graspmap/hand/finger_pair_filter.hpp"
#include "graspmap/hand/hand_collision.hpp"
#include "graspmap/hand/hand_configurator.hpp"
#include "graspmap/hand/hand_model.hpp"
#include "graspmap/mesh/face_sampler.hpp"
#include "graspmap/mesh/surface_locator.hpp"
#include "graspmap/planner/planner_stage.hpp"
#include "graspmap/wrench/quality.hpp"

namespace graspmap {

/// 1. Contact generation: per finger a face from the sampler (uniform per face in the paper's
/// original planner, the grasp-map sampler later) and a uniform point on it. Always passes.
class ContactGenerationStage final : public PlannerStage {
 public:
  ContactGenerationStage(std::shared_ptr<const TriangleMesh> mesh,
                         std::shared_ptr<const FaceSampler> sampler, std::size_t fingers);
  std::string name() const override { return "contact_generation"; }
  bool process(GraspCandidate& candidate, StageScratch*, Rng& rng) const override;

 private:
  std::shared_ptr<const TriangleMesh> mesh_;
  std::shared_ptr<const FaceSampler> sampler_;
  std::size_t fingers_;
};

/// 2a. The cone-angle test of Borst et al. (2003): necessary for force closure, so it never
/// rejects a force-closure grasp.
class ConeAnglePrefilterStage final : public PlannerStage {
 public:
  explicit ConeAnglePrefilterStage(double mu) : mu_(mu) {}
  std::string name() const override { return "prefilter_cone"; }
  bool process(GraspCandidate& candidate, StageScratch*, Rng&) const override;

 private:
  double mu_;
};

/// How contacts are assigned to fingers. The contacts are drawn one per finger, but which finger
/// touches which contact is the hand configuration's choice (the paper's step 4).
struct FingerAssignment {
  /// Try other assignments than "contact i to finger i" (every permutation for hands of up to
  /// `max_search_fingers` fingers; larger hands keep the drawn order).
  bool search = true;
  std::size_t max_search_fingers = 4;
  /// Full configurations tried per candidate, on the assignments ranked best by the finger pair
  /// filter's score (or, without one, the first whose cheap palm estimate succeeds).
  int max_configurations = 4;
};

/// The assignments to try, as permutations `order` meaning "finger i touches contact order[i]",
/// the drawn order first.
std::vector<std::vector<std::size_t>> finger_assignments(std::size_t fingers,
                                                         const FingerAssignment& options);

/// 2b. Gripper constraints from the hand model: a finger assignment stays open only if every
/// pair of its contacts is a relative placement that pair of fingers can realise
/// (FingerPairFilter, built once per hand); the candidate is rejected when no assignment is
/// open. The open assignments go on to the hand configuration.
class HandPairPrefilterStage final : public PlannerStage {
 public:
  HandPairPrefilterStage(std::shared_ptr<const FingerPairFilter> pairs,
                         const FingerAssignment& options);
  std::string name() const override { return "prefilter_hand"; }
  bool process(GraspCandidate& candidate, StageScratch*, Rng&) const override;

 private:
  std::shared_ptr<const FingerPairFilter> pairs_;
  std::vector<std::vector<std::size_t>> assignments_;
};

enum class QualityMetric { Ows, Epsilon };
QualityMetric parse_quality_metric(const std::string& name);  ///< "ows" or "epsilon"
std::string to_string(QualityMetric metric);

/// 3a. Exact force closure of the drawn contacts. The quality measure itself is left to the
/// QualityStage in the score slot: it costs several times the force-closure decision and only
/// accepted grasps report it.
class ForceClosureStage final : public PlannerStage {
 public:
  explicit ForceClosureStage(std::shared_ptr<const QualityEvaluator> evaluator)
      : evaluator_(std::move(evaluator)) {}
  std::string name() const override { return "force_closure"; }
  std::unique_ptr<StageScratch> make_scratch() const override;
  bool process(GraspCandidate& candidate, StageScratch* scratch, Rng&) const override;

 private:
  std::shared_ptr<const QualityEvaluator> evaluator_;
};

/// Score: the grasp's quality (the OWS measure or epsilon) of the contacts and of the robustness
/// stage's perturbed sets: `quality` and `robust_quality` (the minimum). Rejects only a grasp
/// whose sets the measure does not find force closure (never, with the evaluator that decided
/// force closure earlier: both decide it the same way).
class QualityStage final : public PlannerStage {
 public:
  QualityStage(std::shared_ptr<const QualityEvaluator> evaluator, QualityMetric metric)
      : evaluator_(std::move(evaluator)), metric_(metric) {}
  std::string name() const override { return "quality"; }
  std::unique_ptr<StageScratch> make_scratch() const override;
  bool process(GraspCandidate& candidate, StageScratch* scratch, Rng&) const override;

 private:
  std::shared_ptr<const QualityEvaluator> evaluator_;
  QualityMetric metric_;
};

struct RobustnessOptions {
  double radius = 0.003;  ///< each contact moves up to this far along the surface (m)
  int samples = 4;        ///< perturbed contact sets tried
};

/// 3b. Robustness: the grasp must stay force closure when every contact moves to a random point
/// of the surface within `radius` (a uniform offset in the contact's tangent disc, projected back
/// onto the surface). The perturbed sets are kept in the candidate: the QualityStage measures
/// them, and the robust quality is the minimum over the nominal and perturbed sets.
class RobustnessStage final : public PlannerStage {
 public:
  RobustnessStage(std::shared_ptr<const QualityEvaluator> evaluator,
                  std::shared_ptr<const SurfaceLocator> locator, RobustnessOptions options);
  std::string name() const override { return "robustness"; }
  std::unique_ptr<StageScratch> make_scratch() const override;
  bool process(GraspCandidate& candidate, StageScratch* scratch, Rng& rng) const override;

 private:
  std::shared_ptr<const QualityEvaluator> evaluator_;
  std::shared_ptr<const SurfaceLocator> locator_;
  RobustnessOptions options_;
};

/// A test of a converged hand configuration, made inside the hand configuration (the accept
/// callback of HandConfigurator::configure), where the hand pose is known: a configuration it
/// rejects makes the configurator go on with its next start, and the stage with its next finger
/// assignment. Immutable and shared by threads; per-thread memory comes from make_scratch().
class ConfigurationCheck {
 public:
  virtual ~ConfigurationCheck() = default;
  /// Short name for the funnel's counters, e.g. "collision".
  virtual std::string name() const = 0;
  virtual std::unique_ptr<StageScratch> make_scratch() const { return nullptr; }
  virtual bool accept(const HandConfiguration& configuration, StageScratch* scratch) const = 0;
};

/// The hand-object collision check (fingertip contact patches excepted) as a configuration check.
class CollisionCheck final : public ConfigurationCheck {
 public:
  explicit CollisionCheck(std::shared_ptr<const HandObjectCollision> collision);
  std::string name() const override { return "collision"; }
  std::unique_ptr<StageScratch> make_scratch() const override;
  bool accept(const HandConfiguration& configuration, StageScratch* scratch) const override;

 private:
  std::shared_ptr<const HandObjectCollision> collision_;
};

/// No two fingers' links intersect (HandSelfCollision) as a configuration check.
class SelfCollisionCheck final : public ConfigurationCheck {
 public:
  explicit SelfCollisionCheck(std::shared_ptr<const HandSelfCollision> collision);
  std::string name() const override { return "self_collision"; }
  std::unique_ptr<StageScratch> make_scratch() const override;
  bool accept(const HandConfiguration& configuration, StageScratch* scratch) const override;

 private:
  std::shared_ptr<const HandSelfCollision> collision_;
};

using ConfigurationChecks = std::vector<std::shared_ptr<const ConfigurationCheck>>;

/// 4. Hand configuration: assigns contacts to fingers and finds the palm pose and finger joints
/// that put each fingertip on its contact. Contacts a hand-aware generator proposed with a
/// posture are assigned already; otherwise assignments are tried in order, each gated by the
/// cheap palm estimate, with at most max_configurations full configurations. Every converged
/// configuration must pass the `checks` (in order, cheap ones first: the first that rejects
/// decides); one that fails makes the configurator go on to its next start instead of giving up.
/// Counters per check C: "C_rejected" (converged configurations C rejected) and "C_lost"
/// (candidates left without a configuration after C had rejected at least one of theirs).
class HandConfigurationStage final : public PlannerStage {
 public:
  /// With `pairs`, assignments are ranked by FingerPairFilter::score and those outside its
  /// tables skipped; without, they are gated by the cheap palm estimate, in drawn order.
  /// InputError for a null check or more than kMaxStageCounters / 2 checks.
  HandConfigurationStage(std::shared_ptr<const HandConfigurator> configurator,
                         FingerAssignment options = {}, ConfigurationChecks checks = {},
                         std::shared_ptr<const FingerPairFilter> pairs = nullptr);
  std::string name() const override { return "hand_configuration"; }
  std::unique_ptr<StageScratch> make_scratch() const override;
  std::vector<std::string> counters() const override;
  bool process(GraspCandidate& candidate, StageScratch* scratch, Rng& rng) const override;
  const ConfigurationChecks& checks() const { return checks_; }

 private:
  std::optional<HandConfiguration> configure(std::span<const Contact> contacts,
                                             GraspCandidate& candidate, StageScratch* scratch,
                                             Rng& rng) const;
  bool configured(GraspCandidate& candidate, StageScratch* scratch) const;

  std::shared_ptr<const HandConfigurator> configurator_;
  FingerAssignment options_;
  ConfigurationChecks checks_;
  std::shared_ptr<const FingerPairFilter> pairs_;
  std::vector<std::vector<std::size_t>> assignments_;
};

}  // namespace graspmap
