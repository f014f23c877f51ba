// HandConfigurator: the starts (posture library, rigid alignment) and what converged; the
// Levenberg-Marquardt refinement itself is configuration_refinement.cpp.
#include "graspmap/hand/hand_configurator.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "configuration_refinement.hpp"
#include "graspmap/core/error.hpp"
#include "graspmap/core/rigid_alignment.hpp"
#include "graspmap/hand/clearance_proxies.hpp"
#include "graspmap/mesh/distance_field.hpp"
#include "posture_library.hpp"

namespace graspmap {

using hand_detail::kAlignmentLever;
using hand_detail::Refinement;

void ConfiguratorOptions::validate() const {
  auto require = [](bool ok, const char* what) {
    if (!ok) throw InputError(std::string("hand configurator: ") + what);
  };
  require(std::isfinite(position_tolerance) && position_tolerance > 0.0,
          "position_tolerance must be > 0");
  require(std::isfinite(mu) && mu >= 0.0, "mu must be >= 0");
  require(max_iterations >= 1 && max_iterations <= 10000, "max_iterations must be in [1, 10000]");
  require(starts >= 1 && starts <= hand_detail::kMaxStarts, "starts must be in [1, 32]");
  require(std::isfinite(direction_margin) && direction_margin >= 0.0,
          "direction_margin must be >= 0");
  require(library_size >= 1 && library_size <= 1'000'000, "library_size must be in [1, 1000000]");
  require(std::isfinite(stall_ratio) && stall_ratio >= 0.0 && stall_ratio <= 1.0,
          "stall_ratio must be in [0, 1]");
  require(std::isfinite(estimate_tolerance) && estimate_tolerance > 0.0,
          "estimate_tolerance must be > 0");
  require(std::isfinite(clearance_margin) && clearance_margin >= 0.0 && clearance_margin <= 0.01,
          "clearance_margin must be in [0, 0.01] m");
  require(std::isfinite(clearance_weight) && clearance_weight > 0.0,
          "clearance_weight must be > 0");
  require(clearance_iterations >= 0 && clearance_iterations <= 10000,
          "clearance_iterations must be in [0, 10000]");
}

ConfiguratorScratch::ConfiguratorScratch() : data_(std::make_unique<Data>()) {}
ConfiguratorScratch::~ConfiguratorScratch() = default;
ConfiguratorScratch::ConfiguratorScratch(ConfiguratorScratch&&) noexcept = default;
ConfiguratorScratch& ConfiguratorScratch::operator=(ConfiguratorScratch&&) noexcept = default;

HandConfigurator::HandConfigurator(std::shared_ptr<const HandModel> hand,
                                   ConfiguratorOptions options,
                                   std::shared_ptr<const SignedDistanceField> obstacle)
    : hand_(std::move(hand)), options_(options), obstacle_(std::move(obstacle)) {
  if (!hand_) throw InputError("hand configurator: no hand model");
  options_.validate();
  if (hand_->num_fingers() < 2)
    throw InputError("hand configurator: the hand needs at least two fingers");
  for (const Finger& finger : hand_->fingers())
    if (finger.chain.dof() > hand_detail::kMaxFingerDof)
      throw InputError("hand configurator: finger " + finger.name + " has " +
                       std::to_string(finger.chain.dof()) + " joints, at most " +
                       std::to_string(hand_detail::kMaxFingerDof) + " are supported");
  library_ = std::make_unique<const hand_detail::PostureLibrary>(
      *hand_, static_cast<std::size_t>(options_.library_size), options_.library_seed);
  if (obstacle_) proxies_ = clearance_proxies(*hand_);
  if (obstacle_ && options_.separate_fingers) separate_fingers();
}

void HandConfigurator::separate_fingers() {
  for (const ClearanceProxy& proxy : proxies_)
    if (proxy.finger >= 0) finger_spheres_.push_back(proxy);
  for (std::size_t f = 0; f < hand_->num_fingers(); ++f) {
    const Finger& finger = hand_->fingers()[f];
    ClearanceProxy tip;
    tip.finger = static_cast<int>(f);
    tip.path_link = finger.chain.path_links().size() - 1;
    tip.center = finger.tip.center;
    tip.radius = finger.tip.radius;
    finger_spheres_.push_back(tip);
  }
  // Sphere centres with every joint at zero (clamped to the limits), palm frame.
  std::vector<std::vector<Eigen::Isometry3d>> frames(hand_->num_fingers());
  for (std::size_t f = 0; f < hand_->num_fingers(); ++f) {
    const KinematicChain& chain = hand_->fingers()[f].chain;
    chain.forward_links(chain.clamp_to_limits(JointVector::Zero(chain.dof())), frames[f]);
  }
  for (std::size_t a = 0; a < finger_spheres_.size(); ++a)
    for (std::size_t b = a + 1; b < finger_spheres_.size(); ++b) {
      const ClearanceProxy& first = finger_spheres_[a];
      const ClearanceProxy& second = finger_spheres_[b];
      if (first.finger == second.finger) continue;
      const Eigen::Vector3d ca =
          frames[static_cast<std::size_t>(first.finger)][first.path_link] * first.center;
      const Eigen::Vector3d cb =
          frames[static_cast<std::size_t>(second.finger)][second.path_link] * second.center;
      if ((ca - cb).norm() <= first.radius + second.radius) continue;
      separated_pairs_.push_back({static_cast<std::uint32_t>(a), static_cast<std::uint32_t>(b)});
    }
}

HandConfigurator::~HandConfigurator() = default;
HandConfigurator::HandConfigurator(HandConfigurator&&) noexcept = default;
HandConfigurator& HandConfigurator::operator=(HandConfigurator&&) noexcept = default;

std::size_t HandConfigurator::library_size() const {
  return library_->size();
}

namespace {

/// Fills the targets (sphere centres), pushes and signature for `contacts`; false when a pair of
/// contacts is outside the hand's conservative pair-distance bounds (no configuration exists).
bool prepare(const HandModel& hand, std::span<const Contact> contacts,
             ConfiguratorScratch::Data& s) {
  const std::size_t n = hand.num_fingers();
  if (contacts.size() != n)
    throw InputError("hand configurator: " + std::to_string(contacts.size()) + " contacts for " +
                     std::to_string(n) + " fingers");
  s.targets.resize(n);
  s.pushes.resize(n);
  s.signature.resize(hand_detail::signature_size(n));
  for (std::size_t f = 0; f < n; ++f) {
    const Eigen::Vector3d& normal = contacts[f].normal;
    if (!contacts[f].point.allFinite() || !normal.allFinite() ||
        std::abs(normal.norm() - 1.0) > 1e-6)
      throw InputError("hand configurator: contact " + std::to_string(f) +
                       " needs a finite point and a unit outward normal");
    s.targets[f] = contacts[f].point + hand.fingers()[f].tip.radius * normal;
    s.pushes[f] = -normal;
  }
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j) {
      const double d = (contacts[i].point - contacts[j].point).norm();
      if (d > hand.max_pair_distance(i, j) || d < hand.min_pair_distance(i, j)) return false;
    }
  hand_detail::fingertip_signature(s.targets, s.pushes, s.signature);
  return true;
}

/// Palm pose that best aligns posture k's fingertips (centres and pad directions) to the targets.
Eigen::Isometry3d align(const hand_detail::PostureLibrary& library, std::size_t k,
                        ConfiguratorScratch::Data& s) {
  const std::size_t n = library.fingers();
  s.source_points.resize(2 * n);
  s.target_points.resize(2 * n);
  const auto centers = library.centers(k);
  const auto pads = library.pad_directions(k);
  for (std::size_t f = 0; f < n; ++f) {
    s.source_points[2 * f] = centers[f];
    s.source_points[2 * f + 1] = centers[f] + kAlignmentLever * pads[f];
    s.target_points[2 * f] = s.targets[f];
    s.target_points[2 * f + 1] = s.targets[f] + kAlignmentLever * s.pushes[f];
  }
  return rigid_alignment(s.source_points, s.target_points);
}

double centre_rms(const hand_detail::PostureLibrary& library, std::size_t k,
                  const Eigen::Isometry3d& palm, const ConfiguratorScratch::Data& s) {
  const auto centers = library.centers(k);
  double sum = 0.0;
  for (std::size_t f = 0; f < library.fingers(); ++f)
    sum += (palm * centers[f] - s.targets[f]).squaredNorm();
  return std::sqrt(sum / static_cast<double>(library.fingers()));
}

/// Refines one start (palm, s.q) onto the prepared targets: the fingertips first, then, when
/// links cut into the object, the clearance phase. The configuration if it converges and
/// `accept` (when set) approves it.
std::optional<HandConfiguration> refine_start(
    const HandModel& hand, const ConfiguratorOptions& options, std::span<const Contact> contacts,
    Eigen::Isometry3d& palm, Refinement& refinement, ConfiguratorScratch::Data& s,
    const std::function<bool(const HandConfiguration&)>& accept) {
  refinement.set_clearance(false);
  refinement.solve(palm, s.q, options.max_iterations);
  double position = 0.0, direction = 0.0;
  refinement.errors(position, direction);
  if (position > options.position_tolerance || direction > 0.0) return std::nullopt;
  // The fingertips are on their contacts; if links cut into the object, push them out while
  // keeping the fingertips there (cheaper than the next start, and most converged hands of
  // thin-walled objects intersect them).
  // When the refinement loses the contacts, the first solution goes to the accept check
  // after all (the proxies are a generous cover: it may still be collision free).
  if (options.clearance_iterations > 0 && refinement.intrusion(palm, s.q) > 0.0) {
    const Eigen::Isometry3d first_palm = palm;
    s.q_first = s.q;
    refinement.set_clearance(true);
    refinement.solve(palm, s.q, options.clearance_iterations);
    refinement.set_clearance(false);
    refinement.errors(position, direction);
    if (position > options.position_tolerance || direction > 0.0) {
      palm = first_palm;
      s.q = s.q_first;
      refinement.evaluate(palm, s.q, false);
      refinement.errors(position, direction);
    }
  }

  HandConfiguration result;
  result.palm_in_object = palm;
  result.max_position_error = position;
  result.max_direction_error = std::max(0.0, direction);
  result.finger_joints.reserve(hand.num_fingers());
  result.fingertip_points.reserve(hand.num_fingers());
  int offset = 0;
  for (std::size_t f = 0; f < hand.num_fingers(); ++f) {
    const Finger& finger = hand.fingers()[f];
    result.finger_joints.emplace_back(s.q.segment(offset, finger.chain.dof()));
    result.fingertip_points.push_back(
        fingertip_contact_point(finger.tip, s.centers[f], contacts[f].normal));
    offset += finger.chain.dof();
  }
  if (accept && !accept(result)) return std::nullopt;
  return result;
}

}  // namespace

std::optional<Eigen::Isometry3d> HandConfigurator::estimate_palm_pose(
    std::span<const Contact> contacts, ConfiguratorScratch& scratch) const {
  ConfiguratorScratch::Data& s = scratch.data();
  if (!prepare(*hand_, contacts, s)) return std::nullopt;
  const std::size_t count =
      std::min<std::size_t>(static_cast<std::size_t>(options_.starts), library_->size());
  library_->nearest(s.signature, {s.best.data(), count}, {s.best_distance.data(), count},
                    s.library_scan);
  std::optional<Eigen::Isometry3d> best;
  double best_rms = options_.estimate_tolerance;
  for (std::size_t b = 0; b < count; ++b) {
    const Eigen::Isometry3d palm = align(*library_, s.best[b], s);
    const double rms = centre_rms(*library_, s.best[b], palm, s);
    if (rms <= best_rms) {
      best_rms = rms;
      best = palm;
    }
  }
  return best;
}

std::optional<HandConfiguration> HandConfigurator::configure(std::span<const Contact> contacts,
                                                             ConfiguratorScratch& scratch,
                                                             Rng& rng) const {
  return configure(contacts, scratch, rng, {});
}

std::optional<HandConfiguration> HandConfigurator::configure(
    std::span<const Contact> contacts, ConfiguratorScratch& scratch, Rng& rng,
    const std::function<bool(const HandConfiguration&)>& accept) const {
  ConfiguratorScratch::Data& s = scratch.data();
  if (!prepare(*hand_, contacts, s)) return std::nullopt;
  const auto starts =
      std::min<std::size_t>(static_cast<std::size_t>(options_.starts), library_->size());
  // Most starts come from the nearest signatures; the last quarter are random postures, which
  // escape the signature's blind spots (it ignores where the contacts sit relative to the palm).
  const std::size_t random_starts = starts >= 4 ? starts / 4 : 0;
  const std::size_t nearest = starts - random_starts;
  library_->nearest(s.signature, {s.best.data(), nearest}, {s.best_distance.data(), nearest},
                    s.library_scan);
  for (std::size_t b = nearest; b < starts; ++b) s.best[b] = rng.below(library_->size());

  Refinement refinement(*hand_, options_, s, proxies_, obstacle_.get(), finger_spheres_,
                        separated_pairs_);
  s.q.resize(hand_->total_finger_dof());
  for (std::size_t b = 0; b < starts; ++b) {
    const std::size_t k = s.best[b];
    Eigen::Isometry3d palm = align(*library_, k, s);
    const auto joints = library_->joints(k);
    for (int v = 0; v < s.q.size(); ++v) s.q[v] = joints[static_cast<std::size_t>(v)];
    if (auto result = refine_start(*hand_, options_, contacts, palm, refinement, s, accept))
      return result;
  }
  return std::nullopt;
}

std::optional<HandConfiguration> HandConfigurator::configure_from(
    std::span<const Contact> contacts, const HandStart& start, ConfiguratorScratch& scratch,
    const std::function<bool(const HandConfiguration&)>& accept) const {
  if (start.joints.size() != static_cast<std::size_t>(hand_->total_finger_dof()))
    throw InputError("hand configurator: a start with " + std::to_string(start.joints.size()) +
                     " joint values for a hand with " + std::to_string(hand_->total_finger_dof()) +
                     " finger variables");
  ConfiguratorScratch::Data& s = scratch.data();
  if (!prepare(*hand_, contacts, s)) return std::nullopt;
  Refinement refinement(*hand_, options_, s, proxies_, obstacle_.get(), finger_spheres_,
                        separated_pairs_);
  s.q = Eigen::Map<const Eigen::VectorXd>(start.joints.data(),
                                          static_cast<Eigen::Index>(start.joints.size()));
  Eigen::Isometry3d palm = start.palm_in_object;
  return refine_start(*hand_, options_, contacts, palm, refinement, s, accept);
}

LibraryPosture HandConfigurator::library_posture(std::size_t k) const {
  if (k >= library_->size())
    throw InputError("hand configurator: posture " + std::to_string(k) + " of " +
                     std::to_string(library_->size()));
  return {library_->centers(k), library_->pad_directions(k), library_->joints(k)};
}

}  // namespace graspmap
