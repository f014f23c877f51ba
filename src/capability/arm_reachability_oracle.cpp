#include "graspmap/capability/arm_reachability_oracle.hpp"

#include <cstdio>
#include <cstring>

namespace graspmap {

namespace {

/// A stream index that depends only on the frame's numbers (FNV-1a over their bytes).
std::uint64_t frame_key(const Eigen::Isometry3d& frame) {
  std::uint64_t hash = 0xcbf29ce484222325ULL;
  const double* values = frame.matrix().data();
  for (int i = 0; i < 16; ++i) {
    std::uint64_t bits;
    std::memcpy(&bits, &values[i], sizeof bits);
    hash = (hash ^ bits) * 0x100000001b3ULL;
  }
  return hash;
}

}  // namespace

ArmReachabilityOracle::ArmReachabilityOracle(ArmModel arm, std::string arm_label,
                                             SolverChoice choice)
    : arm_(std::move(arm)),
      label_(std::move(arm_label)),
      solver_(choice == SolverChoice::numeric ? &arm_.numeric_solver() : &arm_.solver()) {}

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
  char buffer[17];
  std::snprintf(buffer, sizeof buffer, "%016llx",
                static_cast<unsigned long long>(arm.chain().fingerprint()));
  return buffer;
}

}  // namespace graspmap
