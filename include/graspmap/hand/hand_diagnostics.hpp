#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "graspmap/hand/hand_model.hpp"

namespace graspmap {

struct HandDiagnosticsOptions {
  int postures_per_finger = 512;    ///< sampled per finger; every pair of two fingers' is tried
  double mu = 0.5;                  ///< the pads push within atan(mu) of the line between them
  std::uint64_t seed = 0x64696167;  ///< "diag"
  /// Throws InputError for values out of range.
  void validate() const;
};

/// Whether two fingers can pinch: some sampled pair of their postures has both pads pushing
/// toward the other fingertip, each within the friction cone of the line between the fingertip
/// sphere centres (an antipodal two-finger grasp of a ball between them). A descriptor whose
/// `pointing` or `center` is wrong for a finger (a tip frame misread) fails this for every
/// partner, and the planner then finds no grasps at all.
struct FingerOpposition {
  std::size_t finger = 0;
  std::size_t partner = 0;
  bool opposes = false;
  /// Object thickness between the pads (centre distance minus both radii) of the pinches
  /// found, m; 0 when none.
  double min_width = 0.0;
  double max_width = 0.0;
  /// The best pinch found: the larger of the two pads' angles to the line, rad (<= atan(mu)
  /// when `opposes`).
  double best_angle = 0.0;
};

struct HandDiagnostics {
  /// Each non-thumb finger against every thumb (every other finger for a hand without thumbs;
  /// nothing for a one-finger hand).
  std::vector<FingerOpposition> oppositions;
  /// For a person: what the URDF loader guessed (KinematicModel::warnings), then fingers that
  /// can pinch with none of their partners, with what to check.
  std::vector<std::string> warnings;
};

/// Sanity checks of a hand model from sampled finger postures (deterministic for the seed).
HandDiagnostics diagnose_hand(const HandModel& hand, const HandDiagnosticsOptions& options = {});

}  // namespace graspmap
