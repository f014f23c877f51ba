#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "graspmap/capability/reachability_oracle.hpp"
#include "graspmap/kinematics/arm_model.hpp"
#include "graspmap/kinematics/fk_seed_table.hpp"

namespace graspmap {

/// How the warm-started numeric reachability of a voxel's session tries a frame: descents from
/// the solutions of the session's nearest solved frames (its sphere's neighbouring points and
/// rolls), then from the FK seed table's nearest samples, then random restarts. Every descent
/// is capped and gives up when it stalls (NumericIkSolver::solve_from); a solution counts only
/// after the solver's FK check. The defaults were chosen on the Panda's and the UR5's 5 cm maps
/// (docs/BENCHMARKS.md: the same bits as the analytic solvers on 60 random voxels each).
struct WarmStartOptions {
  int neighbour_seeds = 2;  ///< solutions of the session's nearest solved frames
  int table_seeds = 3;      ///< nearest FK-table samples
  int random_restarts = 0;  ///< after the seeds
  int max_iterations = 40;  ///< per seeded descent (the cold solver's: 150)
  /// When those fail although a solved frame of the session is this near (the table's frame
  /// distance, m^2: about 0.75 rad or 0.22 m), the frame is at the border of what the voxel
  /// reaches, where a miss is likeliest: it gets `border_restarts` more random starts of the
  /// cold solver's full length.
  double border_distance = 0.05;
  int border_restarts = 12;
  FkSeedTableOptions table{};
};

/// The reachability of a real arm, decided by its inverse kinematics: the analytic solver
/// (SRS, UR or Panda) when the arm has one, else the numeric one (which may miss solutions).
///
/// Each calling thread gets its own IkScratch. The numeric solver's random restarts are seeded
/// from the queried frame itself, so its answers do not depend on which thread asks or in what
/// order. With the warm-started numeric choice, session() gives a voxel's queries warm starts
/// from each other's solutions and from an FK seed table (built once with the oracle, from a
/// fixed seed), so a map's bits still depend only on the voxel.
class ArmReachabilityOracle final : public ReachabilityOracle {
 public:
  /// automatic: the analytic solver when the arm has one, else the warm-started numeric one;
  /// analytic: the analytic one (InputError with the reason when the arm has none); numeric:
  /// always numeric, warm-started ("numeric-dls-warm"); numeric_cold: numeric with 1 + 30
  /// starts per frame and no warm starts ("numeric-dls", the maps of earlier versions).
  enum class SolverChoice { automatic, analytic, numeric, numeric_cold };
  /// "auto", "analytic", "numeric" or "numeric-cold" (InputError otherwise).
  static SolverChoice choice_from_name(const std::string& name);
  /// The choice that rebuilds or checks a map recorded with solver `name`: numeric-cold for
  /// "numeric-dls", numeric for "numeric-dls-warm", else auto.
  static std::string choice_for_map_solver(const std::string& name);

  /// `arm_label` names the arm in map files: "default" or the URDF path.
  ArmReachabilityOracle(ArmModel arm, std::string arm_label,
                        SolverChoice choice = SolverChoice::automatic, WarmStartOptions warm = {});

  /// Warm numeric: the FK table's nearest samples, then the cold solver's 1 + 30 starts.
  bool reachable(const Eigen::Isometry3d& tip_in_base) const override;
  /// The other solver, when the one deciding is not exact: numeric IK (1 + 30 starts from the
  /// frame's own stream) behind the Panda's q7 sweep, the analytic solver behind numeric IK.
  /// False for an exact solver or when there is no other.
  bool reachable_on_second_look(const Eigen::Isometry3d& tip_in_base) const override;
  std::unique_ptr<ReachabilitySession> session() const override;
  ReachSphere reach() const override;
  OracleDescription description() const override;

  const ArmModel& arm() const { return arm_; }
  const IkSolver& solver() const { return *solver_; }

 private:
  ArmModel arm_;
  std::string label_;
  const IkSolver* solver_;
  WarmStartOptions warm_;
  std::shared_ptr<const FkSeedTable> table_;  ///< only for the warm-started numeric choice
};

/// The angle (radians, in [0, pi/2]) between the tip frame's z axis and the axis of the chain's
/// last joint when that joint turns (0 for a prismatic last joint or none). A capability map
/// rolls the tip about its z axis (MapSettings::rolls) and keeps one answer per direction, which
/// samples every roll only when the last joint turns the tip about z: an ABB IRB-like arm with
/// its flange frame not turned (90 degrees off) agreed with exact IK on 63 % of the frames inside
/// the reach sphere, against 95 % with z along axis 6 (docs/BENCHMARKS.md, issue 21).
double tip_roll_axis_offset(const KinematicChain& chain);
/// `capmap build` warns about a tip frame further off its last joint's axis than this (rad).
inline constexpr double kTipRollAxisTolerance = 0.05;

/// The arm's model hash as stored in map files: its chain fingerprint in hexadecimal.
std::string arm_model_hash(const ArmModel& arm);

}  // namespace graspmap
