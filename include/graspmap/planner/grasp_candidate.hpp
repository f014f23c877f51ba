#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "graspmap/hand/hand_configurator.hpp"
#include "graspmap/wrench/contact.hpp"
#include "graspmap/wrench/quality.hpp"

namespace graspmap {

/// Per-attempt event counters one stage may report (PlannerStage::counters()).
inline constexpr std::size_t kMaxStageCounters = 8;

/// The grasp under test while it moves through the pipeline: per-thread scratch, reused for every
/// attempt. Stages fill in what they compute; later stages read what earlier ones left.
struct GraspCandidate {
  std::vector<Contact> contacts;  ///< contacts[i] is for finger i
  /// The robustness stage's perturbed contact sets, one after the other (samples x fingers, in
  /// the drawn order), kept for the quality stage.
  std::vector<Contact> perturbed;
  QualityResult nominal;        ///< of the sampled contacts (set by the quality stage)
  double quality = 0.0;         ///< the planner's metric of `nominal` (OWS measure or epsilon)
  double robust_quality = 0.0;  ///< minimum of the metric over the nominal and perturbed sets
  /// Finger assignments (indices into finger_assignments()) a kinematic prefilter left open;
  /// meaningful only when `assignments_screened` (otherwise every assignment is open).
  std::vector<std::uint16_t> open_assignments;
  bool assignments_screened = false;
  /// The posture and palm pose a hand-aware generator built the contacts from: the hand
  /// configuration refines from it (contacts[i] is then finger i's, no assignment search).
  std::optional<HandStart> hand_start;
  std::optional<HandConfiguration> hand;  ///< palm pose and finger joints
  std::optional<JointVector> arm_joints;  ///< when an arm stage verified the grasp
  /// The running stage's event counts for this attempt (PlannerStage::counters()); the planner
  /// zeroes them before each stage and collects them after it.
  std::array<std::uint32_t, kMaxStageCounters> stage_counters{};

  /// Forgets what the previous attempt left (keeping the buffers' memory): the planner calls it
  /// before each attempt, so a stage reads only what stages of the same attempt wrote.
  void reset();
};

/// A named event count of a stage in the funnel (e.g. "capability_rejected").
struct StageCounter {
  std::string name;
  std::uint64_t count = 0;
};

/// One stage's share of the work: candidates in, candidates passed, time spent.
struct StageCount {
  std::string stage;
  std::uint64_t in = 0;
  std::uint64_t out = 0;
  double seconds = 0.0;
  std::vector<StageCounter> counters;  ///< the stage's own event counts (PlannerStage::counters)
};

/// An accepted grasp: force closure, robust, configured and collision free.
struct Grasp {
  std::uint64_t attempt = 0;      ///< index of the attempt that produced it (its random stream)
  std::vector<Contact> contacts;  ///< contacts[i] is touched by finger i
  double quality = 0.0;
  double robust_quality = 0.0;
  HandConfiguration hand;
  std::optional<JointVector> arm_joints;  ///< arm joint angles, when planned for an arm
  /// The attempts since the previous accepted grasp (exclusive) up to this one, per stage.
  std::vector<StageCount> funnel;
};

}  // namespace graspmap
