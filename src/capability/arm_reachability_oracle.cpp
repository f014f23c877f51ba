#include "graspmap/capability/arm_reachability_oracle.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <optional>
#include <vector>

#include "graspmap/core/error.hpp"
#include "graspmap/core/fnv1a.hpp"
#include "graspmap/kinematics/panda_ik_solver.hpp"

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

/// The frame's own restart stream: the same for a frame whichever thread or session asks.
Rng frame_stream(const Eigen::Isometry3d& frame) {
  return Rng::stream(0x0ca9ab1e, frame_key(frame));
}

constexpr std::string_view kWarmSolverName = "numeric-dls-warm";

/// One voxel's warm-started numeric queries: each frame starts from the solutions of the
/// session's nearest solved frames (neighbouring sphere points and rolls of the voxel, asked
/// in the voxel's fixed order), then from the FK table's nearest samples, then a few random
/// restarts from the frame's own stream.
class WarmNumericSession final : public ReachabilitySession {
 public:
  WarmNumericSession(const NumericIkSolver& solver, const FkSeedTable& table,
                     const WarmStartOptions& options)
      : solver_(solver), table_(table), options_(options) {
    starts_.resize(static_cast<std::size_t>(options.neighbour_seeds + options.table_seeds));
    solved_.reserve(256);
  }

  bool reachable(const Eigen::Isometry3d& tip_in_base) override {
    scratch_.reseed(frame_stream(tip_in_base));
    double nearest = 0.0;
    std::size_t count = nearest_solved(tip_in_base, nearest);
    count += table_.nearest(
        tip_in_base,
        std::span(starts_).subspan(count, static_cast<std::size_t>(options_.table_seeds)));
    std::optional<JointVector> q = solver_.solve_from(
        tip_in_base, scratch_, std::span<const JointVector>(starts_).first(count),
        options_.random_restarts, options_.max_iterations,
        /*stop_on_stall=*/true);
    if (!q && nearest <= options_.border_distance && options_.border_restarts > 0)
      q = solver_.solve_from(tip_in_base, scratch_, {}, options_.border_restarts, 0,
                             /*stop_on_stall=*/true);
    if (q) solved_.push_back({tip_in_base, *q});
    return q.has_value();
  }

 private:
  struct Solved {
    Eigen::Isometry3d frame;
    JointVector joints;
  };

  /// Copies the joints of up to neighbour_seeds solved frames nearest `target` (the FK table's
  /// frame distance) to the front of starts_; returns how many.
  std::size_t nearest_solved(const Eigen::Isometry3d& target, double& nearest) {
    const auto want = static_cast<std::size_t>(options_.neighbour_seeds);
    const double w2 = options_.table.orientation_weight * options_.table.orientation_weight;
    std::size_t found = 0;
    best_.assign(want, {0, 0.0});
    for (std::size_t i = 0; i < solved_.size(); ++i) {
      const Eigen::Isometry3d& f = solved_[i].frame;
      const double score = (f.translation() - target.translation()).squaredNorm() +
                           w2 * (3.0 - (f.linear().cwiseProduct(target.linear())).sum());
      if (found == want && score >= best_[found - 1].second) continue;
      std::size_t at = found < want ? found++ : found - 1;
      while (at > 0 && best_[at - 1].second > score) {
        best_[at] = best_[at - 1];
        --at;
      }
      best_[at] = {i, score};
    }
    for (std::size_t s = 0; s < found; ++s) starts_[s] = solved_[best_[s].first].joints;
    nearest = found > 0 ? best_[0].second : std::numeric_limits<double>::infinity();
    return found;
  }

  const NumericIkSolver& solver_;
  const FkSeedTable& table_;
  WarmStartOptions options_;
  IkScratch scratch_;
  std::vector<Solved> solved_;
  std::vector<JointVector> starts_;
  std::vector<std::pair<std::size_t, double>> best_;
};

/// One voxel's Panda queries: each frame's q7 sweep starts at the q7 that solved the session's
/// nearest solved frame (a neighbouring sphere point or roll), turned by the roll between the
/// two. The sweep tries the same samples in another order, so every answer is the solver's
/// reachable(); only a reachable frame's cost changes (it stops at its first solution).
class PandaWarmSession final : public ReachabilitySession {
 public:
  explicit PandaWarmSession(const PandaIkSolver& solver) : solver_(solver) { solved_.reserve(256); }

  bool reachable(const Eigen::Isometry3d& tip_in_base) override {
    double hint = std::numeric_limits<double>::quiet_NaN();
    double best = std::numeric_limits<double>::infinity();
    const Solved* nearest = nullptr;
    for (const Solved& s : solved_) {
      // The approach directions decide (positions differ by at most a voxel).
      const double score = -s.frame.linear().col(2).dot(tip_in_base.linear().col(2));
      if (score < best) {
        best = score;
        nearest = &s;
      }
    }
    if (nearest != nullptr) hint = solver_.q7_hint(nearest->frame, nearest->q7, tip_in_base);
    double q7 = 0.0;
    const bool yes = solver_.reachable_near(tip_in_base, hint, &q7);
    if (yes) solved_.push_back({tip_in_base, q7});
    return yes;
  }

 private:
  struct Solved {
    Eigen::Isometry3d frame;
    double q7;
  };
  const PandaIkSolver& solver_;
  std::vector<Solved> solved_;
};

}  // namespace

std::string ArmReachabilityOracle::choice_for_map_solver(const std::string& name) {
  if (name == "numeric-dls") return "numeric-cold";
  if (name == kWarmSolverName) return "numeric";
  return "auto";
}

ArmReachabilityOracle::SolverChoice ArmReachabilityOracle::choice_from_name(
    const std::string& name) {
  if (name == "auto") return SolverChoice::automatic;
  if (name == "analytic") return SolverChoice::analytic;
  if (name == "numeric") return SolverChoice::numeric;
  if (name == "numeric-cold") return SolverChoice::numeric_cold;
  throw InputError("unknown solver '" + name + "' (auto, analytic, numeric or numeric-cold)");
}

ArmReachabilityOracle::ArmReachabilityOracle(ArmModel arm, std::string arm_label,
                                             SolverChoice choice, WarmStartOptions warm)
    : arm_(std::move(arm)), label_(std::move(arm_label)), solver_(&arm_.solver()), warm_(warm) {
  if (warm_.neighbour_seeds < 0 || warm_.table_seeds < 0 || warm_.table_seeds > 16 ||
      warm_.random_restarts < 0 || warm_.max_iterations < 1 || warm_.border_restarts < 0 ||
      !(warm_.border_distance >= 0))
    throw InputError(
        "warm starts: seeds >= 0 (table seeds <= 16), restarts >= 0, iterations >= 1, border "
        "distance >= 0");
  if (choice == SolverChoice::numeric || choice == SolverChoice::numeric_cold)
    solver_ = &arm_.numeric_solver();
  if (choice == SolverChoice::analytic) {
    solver_ = arm_.analytic_solver();
    if (solver_ == nullptr)
      throw InputError("the arm has no analytic IK solver: " + arm_.analytic_unavailable_reason());
  }
  const bool warm_numeric = choice == SolverChoice::numeric || (choice == SolverChoice::automatic &&
                                                                arm_.analytic_solver() == nullptr);
  if (warm_numeric) table_ = std::make_shared<const FkSeedTable>(arm_.chain(), warm_.table, 1);
}

bool ArmReachabilityOracle::reachable(const Eigen::Isometry3d& tip_in_base) const {
  thread_local IkScratch scratch;
  if (solver_->exact()) return solver_->reachable(tip_in_base, scratch);
  scratch.reseed(frame_stream(tip_in_base));
  if (!table_) return solver_->reachable(tip_in_base, scratch);
  // Warm numeric, one frame alone: the table's nearest samples first, then as many random
  // starts as the cold solver makes (1 + restarts).
  thread_local std::vector<JointVector> starts;
  starts.resize(static_cast<std::size_t>(warm_.table_seeds));
  const std::size_t count = table_->nearest(tip_in_base, starts);
  const NumericIkSolver& numeric = arm_.numeric_solver();
  return numeric
      .solve_from(tip_in_base, scratch, std::span<const JointVector>(starts).first(count),
                  numeric.options().restarts + 1)
      .has_value();
}

bool ArmReachabilityOracle::reachable_on_second_look(const Eigen::Isometry3d& tip_in_base) const {
  if (solver_->exact()) return false;
  const IkSolver* other = solver_ == &arm_.numeric_solver()
                              ? arm_.analytic_solver()
                              : static_cast<const IkSolver*>(&arm_.numeric_solver());
  if (other == nullptr) return false;
  thread_local IkScratch scratch;
  scratch.reseed(frame_stream(tip_in_base));
  return other->reachable(tip_in_base, scratch);
}

std::unique_ptr<ReachabilitySession> ArmReachabilityOracle::session() const {
  if (!table_) {
    if (solver_ == arm_.panda_solver())
      return std::make_unique<PandaWarmSession>(*arm_.panda_solver());
    return ReachabilityOracle::session();
  }
  return std::make_unique<WarmNumericSession>(arm_.numeric_solver(), *table_, warm_);
}

ReachSphere ArmReachabilityOracle::reach() const {
  ReachSphere sphere;
  sphere.center = arm_.reach_center();
  sphere.radius = arm_.reach_radius();
  return sphere;
}

OracleDescription ArmReachabilityOracle::description() const {
  return {label_, arm_.chain().base_link(), arm_.chain().tip_link(), arm_model_hash(arm_),
          std::string(table_ ? kWarmSolverName : solver_->name())};
}

double tip_roll_axis_offset(const KinematicChain& chain) {
  if (chain.dof() == 0) return 0.0;
  const int last = chain.dof() - 1;
  const JointType type = chain.variable_type(last);
  if (type != JointType::Revolute && type != JointType::Continuous) return 0.0;
  // The axis turns with the links before it, rigidly with the tip: any configuration serves.
  ChainJacobian jacobian;
  Eigen::Isometry3d tip;
  chain.jacobian(chain.clamp_to_limits(chain.zero()), jacobian, &tip);
  const Eigen::Vector3d axis = jacobian.block<3, 1>(3, last);
  if (!(axis.norm() > 0.0)) return 0.0;
  const double alignment = std::abs(axis.normalized().dot(tip.linear().col(2)));
  return std::acos(std::min(1.0, alignment));
}

std::string arm_model_hash(const ArmModel& arm) {
  return hex16(arm.chain().fingerprint());
}

}  // namespace graspmap
