#pragma once

// The hand configurator's Levenberg-Marquardt refinement, internal to the hand module: the
// residuals of one configure() call (fingertips on their targets, pads in the friction cone,
// link proxies out of the object), their Jacobian and the damped block solve. The configurator
// (hand_configurator.cpp) picks the starts and decides what converged.

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "graspmap/hand/clearance_proxies.hpp"
#include "graspmap/hand/hand_configurator.hpp"

namespace graspmap {

class SignedDistanceField;

namespace hand_detail {
/// Start poses per configure() call at most (ConfiguratorOptions::starts).
constexpr int kMaxStarts = 32;
/// Joints per finger the block solver handles without heap memory; hands have 3 to 5.
constexpr int kMaxFingerDof = 8;
using FingerMatrix =
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxFingerDof, kMaxFingerDof>;
using FingerCoupling = Eigen::Matrix<double, Eigen::Dynamic, 6, 0, kMaxFingerDof, 6>;
using FingerVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxFingerDof, 1>;
}  // namespace hand_detail

struct ConfiguratorScratch::Data {
  std::vector<Eigen::Vector3d> targets;  ///< sphere-centre targets, object frame
  std::vector<Eigen::Vector3d> pushes;   ///< inward normals (the wanted pad directions)
  std::vector<double> signature;
  std::vector<float> library_scan;  ///< PostureLibrary::nearest's buffer
  std::array<std::size_t, hand_detail::kMaxStarts> best{};
  std::array<double, hand_detail::kMaxStarts> best_distance{};
  std::vector<Eigen::Vector3d> source_points;
  std::vector<Eigen::Vector3d> target_points;
  Eigen::VectorXd q;
  Eigen::VectorXd q_first;  ///< the solution before the clearance phase
  Eigen::VectorXd q_trial;
  Eigen::MatrixXd jacobian;
  Eigen::VectorXd residual;
  // The normal equations in blocks (see Refinement::solve_damped): palm-palm, and per finger
  // its own block, its coupling to the palm and its gradient.
  Eigen::Matrix<double, 6, 6> palm_block;
  Eigen::Matrix<double, 6, 1> palm_gradient;
  std::vector<hand_detail::FingerMatrix> finger_blocks;
  std::vector<hand_detail::FingerCoupling> couplings;
  std::vector<hand_detail::FingerVector> finger_gradients;
  std::vector<hand_detail::FingerCoupling> solved_couplings;  ///< A_f^-1 B_f
  std::vector<hand_detail::FingerVector> solved_gradients;    ///< A_f^-1 g_f
  Eigen::VectorXd step;
  std::vector<Eigen::Vector3d> centers;  ///< current sphere centres, object frame
  std::vector<Eigen::Vector3d> pads;     ///< current pad directions, object frame
  /// The clearance phase: link frames per finger (palm frame) and the proxies that intrude.
  std::vector<std::vector<Eigen::Isometry3d>> link_frames;
  struct Intrusion {
    int finger = -1;  ///< -1: rigid with the palm
    double residual = 0.0;
    Eigen::Matrix<double, 6, 1> palm = Eigen::Matrix<double, 6, 1>::Zero();  ///< d r / d twist
    hand_detail::FingerVector joints;                                        ///< d r / d q_f
  };
  std::vector<Intrusion> intrusions;
  double max_intrusion = 0.0;  ///< m, the deepest proxy's overlap with the object (<= 0: clear)
};

namespace hand_detail {

/// The refinement problem of one configure() call: targets, weights and the hand.
class Refinement {
 public:
  Refinement(const HandModel& hand, const ConfiguratorOptions& options,
             ConfiguratorScratch::Data& s, const std::vector<ClearanceProxy>& proxies,
             const SignedDistanceField* obstacle, const std::vector<ClearanceProxy>& finger_spheres,
             const std::vector<std::array<std::uint32_t, 2>>& separated_pairs);

  /// Whether the refinement also pushes the hand's links out of the object (the clearance
  /// phase); off, it matches fingertips and pads only.
  void set_clearance(bool on) { clearance_ = on && obstacle_ != nullptr; }

  /// Runs the proxies of the current configuration against the object (for the last evaluate's
  /// palm and joints): the deepest overlap, in m; <= 0 when every proxy is clear.
  double intrusion(const Eigen::Isometry3d& palm, const Eigen::VectorXd& q);

  /// Evaluates residuals (and the Jacobian when asked) at (palm, q); returns the cost 0.5 |r|^2.
  double evaluate(const Eigen::Isometry3d& palm, const Eigen::VectorXd& q, bool with_jacobian);

  /// The clearance residuals: per proxy, weight * (radius + margin - distance) when positive.
  double clearance_cost(const Eigen::Isometry3d& palm, const Eigen::VectorXd& q,
                        bool with_jacobian);

  /// The blocks of J^T J and J^T r. A finger's rows depend only on the palm and its own joints,
  /// so the normal matrix is an arrow: a 6x6 palm block, one small block per finger and their
  /// couplings to the palm, nothing between fingers.
  void normal_equations();

  /// Solves (N + lambda D) step = -g, D = diag(N) + 1e-9 (Marquardt's scaling: palm angles,
  /// palm translations and joint angles have different units; the floor covers zero columns),
  /// by eliminating the finger joints first (Schur complement on the palm block): small
  /// positive-definite solves instead of one dense one.
  /// False when a damped block is not positive definite (no step).
  bool solve_damped(double lambda);

  /// Worst position error (m) and worst angle beyond the friction cone (rad) of the last evaluate.
  void errors(double& position, double& direction) const;

  /// Levenberg-Marquardt from (palm, q); the joint limits are kept by projection (clamping).
  void solve(Eigen::Isometry3d& palm, Eigen::VectorXd& q, int iterations);

 private:
  /// A start whose worst fingertip is still far off after some iterations rarely converges
  /// later: on known-feasible contact sets (default hand) no start that converged was more than
  /// 5 tolerances off at iteration 20 or 11 tolerances off at iteration 10, while most failing
  /// starts were. Abandoning those saves most of the cost of rejecting infeasible contacts.
  bool hopeless(int iteration) const;

  bool converged() const;

  Eigen::Isometry3d apply_twist(const Eigen::Isometry3d& palm) const;

  static Eigen::Matrix3d skew(const Eigen::Vector3d& x);

  const HandModel& hand_;
  const ConfiguratorOptions& options_;
  ConfiguratorScratch::Data& s_;
  const std::vector<ClearanceProxy>& proxies_;
  const SignedDistanceField* obstacle_ = nullptr;
  const std::vector<ClearanceProxy>& finger_spheres_;
  const std::vector<std::array<std::uint32_t, 2>>& separated_pairs_;
  bool clearance_ = false;
  double cone_ = 0.0;
  double aim_ = 0.0;
  double cos_cone_ = 1.0;
  double cos_aim_ = 1.0;
  std::size_t fingers_ = 0;
  int dof_ = 0;
};

}  // namespace hand_detail
}  // namespace graspmap
