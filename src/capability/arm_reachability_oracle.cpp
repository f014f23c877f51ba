#include "graspmap/capability/arm_reachability_oracle.hpp"

#include <cstring>

#include "graspmap/core/error.hpp"
#include "graspmap/core/fnv1a.hpp"

namespace graspmap {

namespace {

/// A stream index that depends only on the frame's numbers: FNV-1a's constants applied to whole
/// 64-bit words (one xor and multiply per double, not per byte, so not the Fnv1a of core). The
/// numeric solver's restarts, hence maps built with it, depend on these values: keep them.
std::uint64_t frame_key(const Eigen::Isometry3d& frame) {
  std::uint64_t hash = Fnv1a::kOffsetBasis;
  const double* values = frame.matrix().data();
  for (int i = 0; i < 16; ++i) {
    std::uint64_t bits;
    std::memcpy(&bits, &values[i], sizeof bits);
    hash = (hash ^ bits) * Fnv1a::kPrime;
  }
  return hash;
}

}  // namespace

ArmReachabilityOracle::SolverChoice ArmReachabilityOracle::choice_from_name(
    const std::string& name) {
  if (name == "auto") return SolverChoice::automatic;
  if (name == "analytic") return SolverChoice::analytic;
  if (name == "numeric") return SolverChoice::numeric;
  throw InputError("unknown solver '" + name + "' (auto, analytic or numeric)");
}

ArmReachabilityOracle::ArmReachabilityOracle(ArmModel arm, std::string arm_label,
                                             SolverChoice choice)
    : arm_(std::move(arm)), label_(std::move(arm_label)), solver_(&arm_.solver()) {
  if (choice == SolverChoice::numeric) solver_ = &arm_.numeric_solver();
  if (choice == SolverChoice::analytic) {
    solver_ = arm_.analytic_solver();
    if (solver_ == nullptr)
      throw InputError("the arm has no analytic IK solver: " + arm_.analytic_unavailable_reason());
  }
}

bool ArmReachabilityOracle::reachable(const Eigen::Isometry3d& tip_in_base) const {
  thread_local IkScratch scratch;
  if (!solver_->exact()) scratch.reseed(Rng::stream(0x0ca9ab1e, frame_key(tip_in_base)));
  return solver_->reachable(tip_in_base, scratch);
}

ReachSphere ArmReachabilityOracle::reach() const {
  ReachSphere sphere;
  sphere.center = arm_.reach_center();
  sphere.radius = arm_.reach_radius();
  return sphere;
}

OracleDescription ArmReachabilityOracle::description() const {
  return {label_, arm_.chain().base_link(), arm_.chain().tip_link(), arm_model_hash(arm_),
          std::string(solver_->name())};
}

std::string arm_model_hash(const ArmModel& arm) {
  return hex16(arm.chain().fingerprint());
}

}  // namespace graspmap
