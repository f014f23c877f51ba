#pragma once

#include <cstdint>
#include <string>

#include "graspmap/capability/reachability_oracle.hpp"
#include "graspmap/kinematics/arm_model.hpp"

namespace graspmap {

/// The reachability of a real arm, decided by its inverse kinematics: the analytic SRS solver
/// (exact) when the arm has that layout, else the numeric one (which may miss solutions).
///
/// Each calling thread gets its own IkScratch. The numeric solver's random restarts are seeded
/// from the queried frame itself, so its answers do not depend on which thread asks or in what
/// order.
class ArmReachabilityOracle final : public ReachabilityOracle {
 public:
  /// automatic: the analytic solver when the arm has one, else the numeric one; analytic: the
  /// analytic one (InputError with the reason when the arm has none); numeric: always numeric.
  enum class SolverChoice { automatic, analytic, numeric };
  /// "auto", "analytic" or "numeric" (InputError otherwise).
  static SolverChoice choice_from_name(const std::string& name);

  /// `arm_label` names the arm in map files: "default" or the URDF path.
  ArmReachabilityOracle(ArmModel arm, std::string arm_label,
                        SolverChoice choice = SolverChoice::automatic);

  bool reachable(const Eigen::Isometry3d& tip_in_base) const override;
  ReachSphere reach() const override;
  OracleDescription description() const override;

  const ArmModel& arm() const { return arm_; }
  const IkSolver& solver() const { return *solver_; }

 private:
  ArmModel arm_;
  std::string label_;
  const IkSolver* solver_;
};

/// The arm's model hash as stored in map files: its chain fingerprint in hexadecimal.
std::string arm_model_hash(const ArmModel& arm);

}  // namespace graspmap
