// graspmap arm info | fk | ik
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "arm_options.hpp"
#include "cli_common.hpp"
#include "graspmap/core/error.hpp"
#include "graspmap/core/fnv1a.hpp"
#include "graspmap/core/pose.hpp"
#include "graspmap/kinematics/arm_model.hpp"

namespace graspmap::cli {

namespace {

nlohmann::json joints_json(const KinematicChain& chain, const JointVector& q) {
  nlohmann::json out = nlohmann::json::object();
  const auto names = chain.variable_names();
  for (int i = 0; i < chain.dof(); ++i) out[names[static_cast<std::size_t>(i)]] = q[i];
  return out;
}

void arm_info(const ArmOptions& choice) {
  const ArmModel arm = choice.load();
  const KinematicChain& chain = arm.chain();
  const nlohmann::json joints = chain_joints_json(chain);
  nlohmann::json out = {
      {"source", arm.model().source()},
      {"robot", arm.model().name()},
      {"links", arm.model().links().size()},
      {"base_link", chain.base_link()},
      {"tip_link", chain.tip_link()},
      {"dof", chain.dof()},
      {"joints", joints},
      {"fingerprint", hex16(chain.fingerprint())},
      {"solver", std::string(arm.solver().name())},
      {"solver_reason", arm.solver_reason()},
      {"reach_center", {arm.reach_center().x(), arm.reach_center().y(), arm.reach_center().z()}},
      {"reach_radius", arm.reach_radius()}};
  if (const SrsIkSolver* srs = arm.srs_solver()) {
    const SrsGeometry& g = srs->geometry();
    const Eigen::Vector3d shoulder = g.base_to_shoulder.translation();
    out["srs"] = {{"shoulder", {shoulder.x(), shoulder.y(), shoulder.z()}},
                  {"upper_arm", g.upper_arm},
                  {"forearm", g.forearm},
                  {"wrist_to_tip", pose_json(g.wrist_to_tip)},
                  {"axis_signs", g.axis_sign}};
  } else {
    out["srs"] = nullptr;
  }
  if (const UrIkSolver* ur = arm.ur_solver()) {
    const UrGeometry& g = ur->geometry();
    out["ur"] = {{"parallel_axis", {g.a.x(), g.a.y(), g.a.z()}},
                 {"upper_arm", g.upper_arm},
                 {"forearm", g.forearm},
                 {"wrist_offset", g.wrist_offset},
                 {"wrist_in_tip", {g.wrist_in_tip.x(), g.wrist_in_tip.y(), g.wrist_in_tip.z()}}};
  } else {
    out["ur"] = nullptr;
  }
  if (const SphericalWristIkSolver* wrist = arm.spherical_wrist_solver()) {
    const SphericalWristGeometry& g = wrist->geometry();
    out["spherical_wrist"] = {
        {"parallel_axis", {g.a.x(), g.a.y(), g.a.z()}},
        {"upper_arm", g.upper_arm},
        {"forearm", g.forearm},
        {"wrist_offset", g.wrist_offset},
        {"wrist", {g.wrist.x(), g.wrist.y(), g.wrist.z()}},
        {"wrist_in_tip", {g.wrist_in_tip.x(), g.wrist_in_tip.y(), g.wrist_in_tip.z()}}};
  } else {
    out["spherical_wrist"] = nullptr;
  }
  if (const PandaIkSolver* panda = arm.panda_solver()) {
    const PandaGeometry& g = panda->geometry();
    out["panda"] = {{"shoulder", {g.shoulder.x(), g.shoulder.y(), g.shoulder.z()}},
                    {"wrist", {g.wrist.x(), g.wrist.y(), g.wrist.z()}},
                    {"wrist_distance", {g.min_reach, g.max_reach}},
                    {"q7_samples", PandaIkSolver::kSweepSamples}};
  } else {
    out["panda"] = nullptr;
  }
  if (arm.analytic_solver() == nullptr)
    out["analytic_unavailable_reason"] = arm.analytic_unavailable_reason();
  print_json(out);
}

void arm_fk(const ArmOptions& choice, const std::vector<double>& values) {
  const ArmModel arm = choice.load();
  const KinematicChain& chain = arm.chain();
  if (static_cast<int>(values.size()) != chain.dof()) {
    throw InputError("--joints needs " + std::to_string(chain.dof()) + " values, got " +
                     std::to_string(values.size()));
  }
  JointVector q(chain.dof());
  for (int i = 0; i < chain.dof(); ++i) q[i] = values[static_cast<std::size_t>(i)];
  // NaN joints gave a pose of nulls and exit 0.
  if (!q.allFinite()) throw InputError("--joints must be finite numbers");
  nlohmann::json out = pose_json(chain.forward(q));
  out["within_limits"] = chain.within_limits(q);
  print_json(out);
}

void arm_ik(const ArmOptions& choice, const std::vector<double>& pose_values,
            const std::string& solver_name, std::uint64_t seed) {
  const ArmModel arm = choice.load();
  const Eigen::Isometry3d target = pose_from_xyz_quat(pose_values);
  const IkSolver* solver = nullptr;
  if (solver_name == "auto") {
    solver = &arm.solver();
  } else if (solver_name == "numeric") {
    solver = &arm.numeric_solver();
  } else if (solver_name == "analytic") {
    if (arm.analytic_solver() == nullptr) {
      throw InputError("no analytic solver for this arm: " + arm.analytic_unavailable_reason());
    }
    solver = arm.analytic_solver();
  } else {
    throw InputError("--solver must be auto, analytic or numeric, not '" + solver_name + "'");
  }
  IkScratch scratch(Rng::stream(seed, 0));
  const auto q = solver->solve(target, scratch);
  nlohmann::json out = {{"solver", std::string(solver->name())},
                        {"exact", solver->exact()},
                        {"reachable", q.has_value()}};
  if (q) {
    out["joints"] = joints_json(arm.chain(), *q);
    const FrameError error = frame_error(arm.chain().forward(*q), target);
    out["position_error"] = error.position;
    out["angle_error"] = error.angle;
  }
  if (solver == arm.srs_solver()) {
    std::array<ArmAngleSet, 8> sets;
    arm.srs_solver()->feasible_arm_angles(target, sets);
    nlohmann::json arm_angles = nlohmann::json::array();
    for (int k = 0; k < 8; ++k) {
      for (int i = 0; i < sets[static_cast<std::size_t>(k)].count; ++i) {
        const ArmAngleInterval& interval =
            sets[static_cast<std::size_t>(k)].intervals[static_cast<std::size_t>(i)];
        arm_angles.push_back({{"configuration", k}, {"lo", interval.lo}, {"hi", interval.hi}});
      }
    }
    out["feasible_arm_angles"] = arm_angles;
  }
  print_json(out);
}

}  // namespace

void register_arm_commands(CLI::App& app) {
  CLI::App* arm =
      app.add_subcommand("arm", "robot arm models: info, forward and inverse kinematics");
  arm->require_subcommand(1);

  auto info_choice = std::make_shared<ArmOptions>();
  CLI::App* info =
      arm->add_subcommand("info", "the arm's chain, joint limits and IK solver (JSON)");
  info_choice->add_to(*info);
  info->callback([info_choice] { arm_info(*info_choice); });

  auto fk_choice = std::make_shared<ArmOptions>();
  auto fk_joints = std::make_shared<std::vector<double>>();
  CLI::App* fk = arm->add_subcommand("fk", "flange pose for joint values (rad; m for prismatic)");
  fk_choice->add_to(*fk);
  fk->add_option("--joints", *fk_joints, "one value per joint, in chain order")->required();
  fk->callback([fk_choice, fk_joints] { arm_fk(*fk_choice, *fk_joints); });

  auto ik_choice = std::make_shared<ArmOptions>();
  auto ik_pose = std::make_shared<std::vector<double>>();
  auto ik_solver = std::make_shared<std::string>("auto");
  auto ik_seed = std::make_shared<std::uint64_t>(1);
  CLI::App* ik = arm->add_subcommand("ik", "joint values that put the flange at a pose");
  ik_choice->add_to(*ik);
  ik->add_option("--pose", *ik_pose, "flange pose in the base frame: x y z qx qy qz qw")
      ->required()
      ->expected(7);
  ik->add_option("--solver", *ik_solver,
                 "auto (analytic when the arm has a closed form), analytic, numeric");
  add_seed_option(*ik, *ik_seed, "seed of the numeric solver's random restarts");
  ik->callback([ik_choice, ik_pose, ik_solver, ik_seed] {
    arm_ik(*ik_choice, *ik_pose, *ik_solver, *ik_seed);
  });
}

}  // namespace graspmap::cli
