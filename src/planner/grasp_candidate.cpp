#include "graspmap/planner/grasp_candidate.hpp"

namespace graspmap {

void GraspCandidate::reset() {
  contacts.clear();
  perturbed.clear();
  nominal = QualityResult{};
  quality = 0.0;
  robust_quality = 0.0;
  open_assignments.clear();
  assignments_screened = false;
  hand_start.reset();
  hand.reset();
  arm_joints.reset();
  stage_counters.fill(0);
}

}  // namespace graspmap
