#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "graspmap/core/random.hpp"
#include "graspmap/hand/hand_configuration.hpp"
#include "graspmap/hand/hand_model.hpp"
#include "graspmap/kinematics/kinematic_chain.hpp"
#include "graspmap/wrench/contact.hpp"

namespace graspmap {

/// A start for the configurator's refinement: a palm pose in the object frame and every finger
/// variable (fingers concatenated in order, HandModel::total_finger_dof() values).
struct HandStart {
  Eigen::Isometry3d palm_in_object = Eigen::Isometry3d::Identity();
  std::vector<double> joints;
};

/// One posture of the configurator's library, palm frame: fingertip sphere centres and pad
/// directions per finger, and the finger variables (fingers concatenated in order).
struct LibraryPosture {
  std::span<const Eigen::Vector3d> centers;
  std::span<const Eigen::Vector3d> pads;
  std::span<const double> joints;
};

struct ConfiguratorOptions {
  double position_tolerance = 0.002;  ///< m
  double mu = 0.5;          ///< the pad's push direction must lie within the friction cone atan(mu)
  int max_iterations = 50;  ///< Levenberg-Marquardt iterations per start
  /// Start poses tried (from the posture library): more configure more feasible contact sets, at
  /// a cost per failing call (docs/BENCHMARKS.md). The planner uses 1
  /// (planner_configurator_options): it is cheaper to try another candidate.
  int starts = 8;
  /// The refinement aims this far (rad) inside the friction cone, so converged solutions are
  /// strictly inside it; acceptance itself uses the cone.
  double direction_margin = 0.03;
  /// A start is abandoned when, from iteration 10 on and under heavy damping (lambda >= 0.1),
  /// the last five iterations have not brought its cost below stall_ratio times what it was:
  /// such starts sit in local minima with the pads outside the cone. 1 never abandons; 0.5 keeps
  /// nearly every solution and makes failing calls several times cheaper (docs/BENCHMARKS.md).
  double stall_ratio = 0.5;
  /// Postures sampled at construction (deterministic: fixed seed); more = better start poses.
  int library_size = 4096;
  std::uint64_t library_seed = 0x68616e64;  ///< "hand"
  /// estimate_palm_pose gives up when the best aligned posture's fingertip centres are farther
  /// than this (m, RMS) from the contacts' sphere centres. Generous: it is a cheap estimate.
  double estimate_tolerance = 0.03;
  /// With an obstacle (the object's distance field), a converged configuration whose links cut
  /// into the object is refined further, for at most clearance_iterations, with one residual
  /// per link proxy sphere: clearance_weight * (radius + clearance_margin - distance) where
  /// positive. 0 iterations turns the clearance phase off.
  double clearance_margin = 0.001;  ///< m kept between the proxies and the surface
  double clearance_weight = 1.0;    ///< per metre of overlap, like a metre of fingertip error
  int clearance_iterations = 30;
  /// The clearance phase also pushes apart the links of different fingers where their proxy
  /// spheres (and fingertip spheres) overlap, with the same weight and margin: two fingers in
  /// one place make no grasp (HandSelfCollision checks it exactly). Pairs of spheres that
  /// overlap with every joint at zero are left alone. A configuration with such an overlap
  /// also enters the clearance phase.
  bool separate_fingers = false;
  /// Throws InputError for values out of range.
  void validate() const;
};

namespace hand_detail {
class PostureLibrary;
}  // namespace hand_detail
struct ClearanceProxy;

class SignedDistanceField;

/// Per-thread working memory of HandConfigurator (matrices, FK buffers). Reusable across calls
/// and movable; sized on first use, after which configure() does not allocate.
class ConfiguratorScratch {
 public:
  ConfiguratorScratch();
  ~ConfiguratorScratch();
  ConfiguratorScratch(ConfiguratorScratch&&) noexcept;
  ConfiguratorScratch& operator=(ConfiguratorScratch&&) noexcept;

  struct Data;
  Data& data() { return *data_; }

 private:
  std::unique_ptr<Data> data_;
};

/// Finds a palm pose and finger joints for one contact per finger: start poses from a posture
/// library (nearest pose-invariant signature, then a rigid Kabsch/Umeyama alignment), refined by
/// Levenberg-Marquardt over the 6-D palm pose plus all finger joints, joint limits by projection.
/// Immutable after construction (the library is built there) and shared between threads.
class HandConfigurator {
 public:
  /// `obstacle`, the object's signed distance field, enables the clearance phase (options):
  /// converged hands are pushed out of the object before the accept check sees them.
  HandConfigurator(std::shared_ptr<const HandModel> hand, ConfiguratorOptions options = {},
                   std::shared_ptr<const SignedDistanceField> obstacle = nullptr);
  ~HandConfigurator();
  HandConfigurator(HandConfigurator&&) noexcept;
  HandConfigurator& operator=(HandConfigurator&&) noexcept;

  const HandModel& hand() const { return *hand_; }
  const ConfiguratorOptions& options() const { return options_; }

  /// contacts[i] is for finger i (contacts.size() == num_fingers(), else InputError), object
  /// frame, outward normals. Returns a configuration with every fingertip within
  /// position_tolerance of its contact, the pads within the friction cone and the joints within
  /// limits, or nothing. Of options().starts starts, a quarter (rounded down) are library
  /// postures drawn with `rng` (they escape the signature's blind spots), the rest the nearest
  /// signatures. Allocates only the returned configuration once `scratch` is warm.
  std::optional<HandConfiguration> configure(std::span<const Contact> contacts,
                                             ConfiguratorScratch& scratch, Rng& rng) const;

  /// Like configure(), but a converged configuration is returned only if `accept` approves it
  /// (e.g. a collision check); otherwise the remaining starts go on, so a second, different
  /// solution can replace one that collides. `accept` is called at most options().starts times.
  std::optional<HandConfiguration> configure(
      std::span<const Contact> contacts, ConfiguratorScratch& scratch, Rng& rng,
      const std::function<bool(const HandConfiguration&)>& accept) const;

  /// Like configure(), from one given start instead of the library's: for contact sets proposed
  /// together with the posture that nearly takes them (the hand-aware candidate generator), the
  /// configurator refines rather than searches. `accept` may be empty. InputError when
  /// start.joints does not hold total_finger_dof() values.
  std::optional<HandConfiguration> configure_from(
      std::span<const Contact> contacts, const HandStart& start, ConfiguratorScratch& scratch,
      const std::function<bool(const HandConfiguration&)>& accept) const;

  /// Cheap early palm-pose estimate from the contacts alone (the best posture-library
  /// alignment): the hand configuration stage's gate for finger assignments when it has no
  /// finger-pair filter. Nothing when no posture aligns within options().estimate_tolerance.
  std::optional<Eigen::Isometry3d> estimate_palm_pose(std::span<const Contact> contacts,
                                                      ConfiguratorScratch& scratch) const;

  /// Number of postures in the library.
  std::size_t library_size() const;
  /// Posture k of the library (k < library_size()); views into the configurator's memory.
  LibraryPosture library_posture(std::size_t k) const;

 private:
  std::shared_ptr<const HandModel> hand_;
  ConfiguratorOptions options_;
  std::unique_ptr<const hand_detail::PostureLibrary> library_;
  std::shared_ptr<const SignedDistanceField> obstacle_;
  void separate_fingers();
  std::vector<ClearanceProxy> proxies_;
  /// With separate_fingers: the finger spheres (proxies on finger links and the fingertip
  /// spheres) and the pairs of them on different fingers the clearance phase keeps apart.
  std::vector<ClearanceProxy> finger_spheres_;
  std::vector<std::array<std::uint32_t, 2>> separated_pairs_;
};

}  // namespace graspmap
