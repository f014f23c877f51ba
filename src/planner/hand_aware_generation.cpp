#include "graspmap/planner/hand_aware_generation.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <functional>
#include <numbers>

#include <Eigen/Eigenvalues>

#include "graspmap/core/error.hpp"
#include "graspmap/core/random.hpp"
#include "graspmap/hand/clearance_proxies.hpp"

namespace graspmap {

namespace {
enum Counter : std::size_t { kPalmInObject, kAnchorFingerInObject, kNoContact };
/// The screen accepts pads up to this factor below the cone's cosine: the field's gradient is
/// only near the exact normal (cos 26.6 deg = 0.894 becomes 0.805, about 36 deg).
constexpr double kConeSlack = 0.9;
/// The anchor pilot's streams, and the weight of an anchor that never gave a proposal in it
/// (against 1 for one that always did).
constexpr std::uint64_t kPilotSeed = 0x9E3779B97F4A7C15ull;
constexpr double kPilotFloor = 0.05;
/// Fewer pilot proposals than this say too little about the fallback's share to drop it.
constexpr std::size_t kMinPilotProposals = 20;
/// The object's long axis orients the roll where its projection on the tangent plane is at
/// least this long (the sine of its angle to the normal); the second axis elsewhere.
constexpr double kMinProjectedAxis = 0.3;
/// The roll bins' quality exponent (HandAwareOptions::roll_bins): the anchors' 3 concentrated
/// the martini's rolls on a few bins, 21 % fewer palm-pose clusters than a uniform roll, 1 lost
/// 2-8 % of them (over four pilot streams, docs/BENCHMARKS.md "Session 24").
constexpr double kRollPilotQuality = 1.0;
/// Below this many anchors from grasp postures, anchors come from every posture and finger.
constexpr std::size_t kMinAnchorPostures = 16;
/// Integer coordinates of the grid cell of edge `size` holding p, packed in 64 bits (21 bits per
/// axis, wrapping far outside: only equality within one object's bounds matters).
std::uint64_t cell_key(const Eigen::Vector3d& p, double size) {
  std::uint64_t key = 0;
  for (int axis = 0; axis < 3; ++axis) {
    const auto index = static_cast<std::int64_t>(std::floor(p[axis] / size));
    key = (key << 21) | (static_cast<std::uint64_t>(index) & ((1u << 21) - 1));
  }
  return key;
}

using hand_aware_detail::FingerSearch;

struct TouchScratch final : StageScratch {
  /// Library samples that pass the distance-field screen, each with the key of the surface
  /// patch below it.
  std::vector<std::pair<std::uint64_t, std::uint32_t>> touching;
  std::vector<std::uint32_t> patch_starts;  ///< where each patch's samples start in `touching`
  bool used_fallback = false;  ///< a finger of the last placement took the fallback tolerance
  /// The tight searches of the last placement's fingers, in the order they ran.
  std::vector<FingerSearch> searches;
  /// Samples of the finger's search so far within the fallback tolerance only, keyed as
  /// `touching`: drawn from when no sample touches within the tight tolerance.
  std::vector<std::pair<std::uint64_t, std::uint32_t>> loose;
  /// Samples of the search whose node distance only the fallback tolerance passes: screened
  /// fully only if no sample touches within the tight tolerance.
  std::vector<std::uint32_t> deferred;
  /// Per library sample, one bit: the ball tree kept it for the current palm pose and finger.
  /// A window's screen visits only the set bits (a finger that finds no contact scans the whole
  /// library, whose samples the tree mostly rules out).
  std::vector<std::uint64_t> near;
  std::size_t near_count = 0;            ///< samples the last collection kept
  bool near_valid = false;               ///< `near` holds the current finger's collection
  std::vector<std::size_t> samples;      ///< the sample chosen per finger
  std::vector<Eigen::Vector3d> proxies;  ///< the palm's proxy centres in the object frame
  std::vector<Eigen::Vector3d> spheres;  ///< a finger sample's spheres in the object frame
  Eigen::Isometry3d palm = Eigen::Isometry3d::Identity();  ///< the last placement's palm pose
  /// Per finger chosen so far: its spheres (link proxies, then the fingertip) in the object
  /// frame; empty for fingers not chosen yet.
  std::vector<std::vector<Eigen::Vector3d>> chosen;
  /// Per finger chosen so far: the bounding sphere of its spheres (object-frame centre, radius).
  std::vector<Eigen::Vector4d> chosen_bounds;
  std::uint32_t failed_finger = 0;  ///< the finger that found no contact, after kNoContact
};
}  // namespace

void HandAwareOptions::validate() const {
  if (!std::isfinite(touch_tolerance) || touch_tolerance <= 0.0 || touch_tolerance > 0.05)
    throw InputError("hand-aware sampler: touch_tolerance must be in (0, 0.05] m");
  if (!std::isfinite(fallback_touch_tolerance) ||
      (fallback_touch_tolerance != 0.0 &&
       (fallback_touch_tolerance < touch_tolerance || fallback_touch_tolerance > 0.05)))
    throw InputError(
        "hand-aware sampler: fallback_touch_tolerance must be 0 (none) or in [touch_tolerance, "
        "0.05] m");
  if (finger_samples < 1 || finger_samples > 1'000'000)
    throw InputError("hand-aware sampler: finger_samples must be in [1, 1000000]");
  if (contact_tries < 1 || contact_tries > 1000)
    throw InputError("hand-aware sampler: contact_tries must be in [1, 1000]");
  if (!std::isfinite(clearance_slack) || clearance_slack < 0.0 || clearance_slack > 0.05)
    throw InputError("hand-aware sampler: clearance_slack must be in [0, 0.05] m");
  if (!std::isfinite(anchor_fraction) || anchor_fraction <= 0.0 || anchor_fraction > 1.0)
    throw InputError("hand-aware sampler: anchor_fraction must be in (0, 1]");
  if (anchor_pilot_trials > 1000)
    throw InputError("hand-aware sampler: anchor_pilot_trials must be in [0, 1000]");
  if (!std::isfinite(anchor_pilot_quality) || anchor_pilot_quality < 0.0 ||
      anchor_pilot_quality > 8.0)
    throw InputError("hand-aware sampler: anchor_pilot_quality must be in [0, 8]");
  if (max_finger_samples < 1 || max_finger_samples > 10'000'000)
    throw InputError("hand-aware sampler: max_finger_samples must be in [1, 10000000]");
  if (!std::isfinite(fallback_min_share) || fallback_min_share < 0.0 || fallback_min_share > 1.0)
    throw InputError("hand-aware sampler: fallback_min_share must be in [0, 1]");
  if (!std::isfinite(search_budget_gain) ||
      (search_budget_gain != 0.0 && (search_budget_gain < 1.0 || search_budget_gain > 10.0)))
    throw InputError("hand-aware sampler: search_budget_gain must be 0 (off) or in [1, 10]");
  if (!std::isfinite(finger_gap) || finger_gap < 0.0 || finger_gap > 0.05)
    throw InputError("hand-aware sampler: finger_gap must be in [0, 0.05] m");
  if (!std::isfinite(pad_cone_factor) || pad_cone_factor < 1.0 || pad_cone_factor > 4.0)
    throw InputError("hand-aware sampler: pad_cone_factor must be in [1, 4]");
  if (!std::isfinite(anchor_tilt) || anchor_tilt < 0.0 || anchor_tilt > 1.0)
    throw InputError("hand-aware sampler: anchor_tilt must be in [0, 1]");
  if (roll_bins > 360) throw InputError("hand-aware sampler: roll_bins must be in [0, 360]");
}

HandAwareGenerationStage::HandAwareGenerationStage(
    std::shared_ptr<const TriangleMesh> mesh, std::shared_ptr<const SurfaceLocator> locator,
    std::shared_ptr<const SignedDistanceField> field, std::shared_ptr<const FaceSampler> sampler,
    std::shared_ptr<const HandConfigurator> configurator, const QualityEvaluator& evaluator,
    HandAwareOptions options)
    : mesh_(std::move(mesh)),
      locator_(std::move(locator)),
      field_(std::move(field)),
      sampler_(std::move(sampler)),
      configurator_(std::move(configurator)),
      options_(options) {
  if (!mesh_ || !locator_ || !field_ || !sampler_ || !configurator_)
    throw InputError(
        "hand-aware generation needs a mesh, a surface locator, a distance field, a face "
        "sampler and a hand configurator");
  if (sampler_->num_faces() != mesh_->num_faces())
    throw InputError("the face sampler was made for another mesh (" +
                     std::to_string(sampler_->num_faces()) + " faces, the mesh has " +
                     std::to_string(mesh_->num_faces()) + ")");
  options_.validate();
  fallback_tolerance_ = options_.fallback_touch_tolerance;
  search_budget_ = options_.max_finger_samples;
  cos_cone_ = std::cos(std::atan(evaluator.options().friction.mu * options_.pad_cone_factor));
  anchor_tilt_cos_ = std::cos(options_.anchor_tilt * std::atan(evaluator.options().friction.mu));
  set_screens();
  const HandModel& hand = configurator_->hand();
  const std::size_t size = configurator_->library_size();
  double largest_radius = 0.0;
  std::size_t offset = 0;
  centers_.resize(hand.num_fingers());
  pads_.resize(hand.num_fingers());
  for (std::size_t f = 0; f < hand.num_fingers(); ++f) {
    largest_radius = std::max(largest_radius, hand.fingers()[f].tip.radius);
    joint_offsets_.push_back(offset);
    offset += static_cast<std::size_t>(hand.fingers()[f].chain.dof());
    centers_[f].reserve(size);
    pads_[f].reserve(size);
    for (std::size_t k = 0; k < size; ++k) {
      const LibraryPosture posture = configurator_->library_posture(k);
      centers_[f].push_back(posture.centers[f]);
      pads_[f].push_back(posture.pads[f]);
    }
  }
  patch_size_ = 0.5 * largest_radius;
  for (const std::vector<Eigen::Vector3d>& centers : centers_) trees_.emplace_back(centers);
  // The link proxies: those rigid with the palm once, each finger's per library sample.
  std::vector<std::vector<ClearanceProxy>> per_finger(hand.num_fingers());
  finger_proxy_radii_.resize(hand.num_fingers());
  for (const ClearanceProxy& proxy : clearance_proxies(hand)) {
    if (proxy.finger < 0) {
      palm_proxies_.push_back(proxy.center);
      palm_proxy_radii_.push_back(proxy.radius);
    } else {
      per_finger[static_cast<std::size_t>(proxy.finger)].push_back(proxy);
      finger_proxy_radii_[static_cast<std::size_t>(proxy.finger)].push_back(proxy.radius);
    }
  }
  // Anchors from postures that are grasps in themselves: the palm pose they give puts the other
  // fingers where an object of the posture's size would be, in opposition. (Also requiring the
  // palm to clear the anchor's tangent plane was tried: it keeps postures that push away from
  // the palm, and the mug's grasps per attempt fell 8-fold.)
  std::vector<Contact> pads(hand.num_fingers());
  QualityWorkspace workspace;
  QualityOptions pad_options;  // epsilon alone
  pad_options.friction = evaluator.options().friction;
  std::vector<double> posture_epsilon;  ///< per grasp posture, in anchor order
  for (int all = 0; all < 2 && anchors_.size() < kMinAnchorPostures; ++all) {
    anchors_.clear();
    posture_epsilon.clear();
    for (std::size_t k = 0; k < size; ++k) {
      const LibraryPosture posture = configurator_->library_posture(k);
      for (std::size_t f = 0; f < hand.num_fingers(); ++f)
        pads[f] = {posture.centers[f] + hand.fingers()[f].tip.radius * posture.pads[f],
                   -posture.pads[f], 0};
      // A hand whose sampled postures hardly ever oppose their pads gets anchors from all.
      if (all == 0 && !evaluator.force_closure(pads, workspace)) continue;
      if (all == 0) {
        // How well the pads hold in place: epsilon about their centroid, torques scaled by the
        // object's rho.
        Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
        for (const Contact& pad : pads) centroid += pad.point;
        centroid /= static_cast<double>(pads.size());
        const QualityEvaluator posture_quality(TorqueReference{centroid, evaluator.reference().rho},
                                               pad_options);
        posture_epsilon.push_back(posture_quality.evaluate(pads, workspace).epsilon);
      }
      for (std::size_t a = 0; a < hand.num_fingers(); ++a)
        anchors_.emplace_back(static_cast<std::uint32_t>(k), static_cast<std::uint32_t>(a));
    }
  }
  // Of the grasp postures, the best-opposed fraction: their palm poses spread the other fingers
  // as a good grasp does (on the mug a quarter fewer attempts per grasp and a fifth more mean
  // quality with half of them, docs/BENCHMARKS.md).
  if (!posture_epsilon.empty() && options_.anchor_fraction < 1.0) {
    std::vector<double> sorted = posture_epsilon;
    const auto keep = std::max(kMinAnchorPostures,
                               static_cast<std::size_t>(std::ceil(
                                   options_.anchor_fraction * static_cast<double>(sorted.size()))));
    if (keep < sorted.size()) {
      std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(keep - 1),
                       sorted.end(), std::greater<>());
      const double cut = sorted[keep - 1];
      std::vector<std::pair<std::uint32_t, std::uint32_t>> kept;
      for (std::size_t i = 0; i < anchors_.size(); ++i)
        if (posture_epsilon[i / hand.num_fingers()] >= cut) kept.push_back(anchors_[i]);
      anchors_ = std::move(kept);
    }
  }
  std::vector<Eigen::Isometry3d> frames;
  finger_proxies_.resize(hand.num_fingers());
  for (std::size_t f = 0; f < hand.num_fingers(); ++f) {
    const KinematicChain& chain = hand.fingers()[f].chain;
    finger_proxies_[f].reserve(size * per_finger[f].size());
    for (std::size_t k = 0; k < size; ++k) {
      const std::span<const double> joints = configurator_->library_posture(k).joints;
      const JointVector q = Eigen::Map<const JointVector>(joints.data() + joint_offsets_[f],
                                                          static_cast<Eigen::Index>(chain.dof()));
      chain.forward_links(q, frames);
      for (const ClearanceProxy& proxy : per_finger[f])
        finger_proxies_[f].push_back(frames[proxy.path_link] * proxy.center);
    }
  }
  // The fingers' spheres kept apart (as the configurator keeps them): link proxies and the
  // fingertip; pairs that overlap with every joint at zero are part of the hand's build.
  apart_ = configurator_->options().separate_fingers;
  finger_sphere_radii_.resize(hand.num_fingers());
  std::vector<std::vector<Eigen::Vector3d>> at_zero(hand.num_fingers());
  for (std::size_t f = 0; f < hand.num_fingers(); ++f) {
    const Finger& finger = hand.fingers()[f];
    finger_sphere_radii_[f] = finger_proxy_radii_[f];
    finger_sphere_radii_[f].push_back(finger.tip.radius);
    finger.chain.forward_links(finger.chain.clamp_to_limits(finger.chain.zero()), frames);
    for (const ClearanceProxy& proxy : per_finger[f])
      at_zero[f].push_back(frames[proxy.path_link] * proxy.center);
    at_zero[f].push_back(frames.back() * finger.tip.center);
  }
  // Per pair of spheres of two fingers, the squared distance under which they are too close;
  // negative for pairs never rejected (no gap to keep, or overlapping with every joint at zero,
  // part of the hand's build).
  pair_limits_.assign(hand.num_fingers(), std::vector<std::vector<double>>(hand.num_fingers()));
  for (std::size_t f = 0; f < hand.num_fingers(); ++f)
    for (std::size_t g = 0; g < hand.num_fingers(); ++g)
      for (std::size_t i = 0; i < at_zero[f].size(); ++i)
        for (std::size_t j = 0; j < at_zero[g].size(); ++j) {
          const double limit = finger_sphere_radii_[f][i] + finger_sphere_radii_[g][j] +
                               options_.finger_gap - options_.clearance_slack;
          const bool at_zero_overlap = (at_zero[f][i] - at_zero[g][j]).norm() <
                                       finger_sphere_radii_[f][i] + finger_sphere_radii_[g][j];
          pair_limits_[f][g].push_back(limit > 0.0 && !at_zero_overlap ? limit * limit : -1.0);
        }
  // Each library sample's bounding sphere of its spheres (palm frame): two fingers whose
  // bounding spheres are far apart need no pair test.
  finger_bounds_.resize(hand.num_fingers());
  std::vector<Eigen::Vector3d> spheres;
  for (std::size_t f = 0; f < hand.num_fingers(); ++f) {
    finger_bounds_[f].reserve(size);
    for (std::size_t k = 0; k < size; ++k) {
      finger_spheres(f, k, Eigen::Isometry3d::Identity(), spheres);
      Eigen::Vector3d center = Eigen::Vector3d::Zero();
      for (const Eigen::Vector3d& c : spheres) center += c;
      center /= static_cast<double>(spheres.size());
      double radius = 0.0;
      for (std::size_t i = 0; i < spheres.size(); ++i)
        radius = std::max(radius, (spheres[i] - center).norm() + finger_sphere_radii_[f][i]);
      finger_bounds_[f].emplace_back(center.x(), center.y(), center.z(), radius);
    }
  }
  const Eigen::Vector3d grow = Eigen::Vector3d::Constant(largest_radius + options_.touch_tolerance);
  reach_box_ = Eigen::AlignedBox3d(mesh_->bounds().min() - grow, mesh_->bounds().max() + grow);
  finger_orders_.resize(hand.num_fingers());
  for (std::size_t a = 0; a < hand.num_fingers(); ++a)
    for (std::size_t f = 0; f < hand.num_fingers(); ++f)
      if (f != a) finger_orders_[a].push_back(static_cast<std::uint32_t>(f));
  if (options_.roll_bins > 0) set_roll_frames();
  if (options_.anchor_workspace_density) weigh_anchors_by_workspace_density();
  weigh_anchors_by_pilot(evaluator);
  if (!anchor_weights_.empty()) anchor_table_ = AliasTable(anchor_weights_);
  if (!roll_weights_.empty()) roll_table_ = AliasTable(roll_weights_);
}

void HandAwareGenerationStage::set_roll_frames() {
  // A banana's first axis runs along it, a mug's and a martini's along their height.
  object_axes_ = principal_axes(*mesh_);
  // The finger row: the major axis of the fingers' mean fingertip positions over the library
  // (the fingers but the thumb, all fingers when fewer than two are left).
  const HandModel& hand = configurator_->hand();
  std::vector<Eigen::Vector3d> tips;
  for (int with_thumb = 0; with_thumb < 2 && tips.size() < 2; ++with_thumb) {
    tips.clear();
    for (std::size_t f = 0; f < hand.num_fingers(); ++f) {
      if (with_thumb == 0 && hand.fingers()[f].thumb) continue;
      Eigen::Vector3d tip = Eigen::Vector3d::Zero();
      for (const Eigen::Vector3d& c : centers_[f]) tip += c;
      tips.push_back(tip / static_cast<double>(centers_[f].size()));
    }
  }
  if (tips.size() < 2) return;  // one finger: any palm axis serves
  Eigen::Vector3d tips_mean = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& t : tips) tips_mean += t;
  tips_mean /= static_cast<double>(tips.size());
  Eigen::Matrix3d spread = Eigen::Matrix3d::Zero();
  for (const Eigen::Vector3d& t : tips) spread += (t - tips_mean) * (t - tips_mean).transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> row(spread);
  finger_row_ = row.eigenvectors().col(2);
}

double HandAwareGenerationStage::reference_roll(std::size_t anchor_index,
                                                const Eigen::Vector3d& normal,
                                                const Eigen::Vector3d& pad_normal) const {
  const auto [sample, anchor] = anchors_[anchor_index];
  const Eigen::Vector3d row =
      Eigen::Quaterniond::FromTwoVectors(pads_[anchor][sample], -pad_normal) * finger_row_;
  const Eigen::Vector3d row_in_plane = row - row.dot(normal) * normal;
  // The long axis in the tangent plane; near the ends of a long object, where it runs along
  // the normal, the second axis.
  Eigen::Vector3d axis = object_axes_.col(0) - object_axes_.col(0).dot(normal) * normal;
  if (axis.squaredNorm() < kMinProjectedAxis * kMinProjectedAxis)
    axis = object_axes_.col(1) - object_axes_.col(1).dot(normal) * normal;
  // A finger row along the pad's push direction has no roll to line up: any origin serves.
  if (row_in_plane.squaredNorm() < 1e-12 || axis.squaredNorm() < 1e-12) return 0.0;
  return std::atan2(normal.dot(row_in_plane.cross(axis)), row_in_plane.dot(axis));
}

void HandAwareGenerationStage::weigh_anchors_by_workspace_density() {
  // A k-nearest-neighbour density estimate: k samples lie within r_k of the fingertip, so the
  // density there goes as 1 / r_k^3, and a weight of r_k^3 per anchor draws anchor fingertips
  // uniformly over the finger's workspace (palm frame). The brute force over the library costs
  // tens of milliseconds at construction.
  anchor_weights_.assign(anchors_.size(), 1.0);
  std::vector<double> squared;
  for (std::size_t i = 0; i < anchors_.size(); ++i) {
    const auto [sample, finger] = anchors_[i];
    const std::vector<Eigen::Vector3d>& centers = centers_[finger];
    const std::size_t k = std::min(kAnchorDensityNeighbours, centers.size() - 1);
    squared.clear();
    for (const Eigen::Vector3d& c : centers) squared.push_back((c - centers[sample]).squaredNorm());
    // squared[0 .. k] holds the sample itself (distance 0) and its k nearest others.
    std::nth_element(squared.begin(), squared.begin() + static_cast<std::ptrdiff_t>(k),
                     squared.end());
    // A floor keeps coincident library fingertips (a finger whose joints all sit at a limit)
    // in the draw.
    const double radius = std::max(std::sqrt(squared[k]), 1e-6);
    anchor_weights_[i] *= radius * radius * radius;
  }
}

void HandAwareGenerationStage::set_screens() {
  // The nearest node lies within spacing * sqrt(3) / 2 of a point, the trilinear field within a
  // fraction of the spacing of the true distance near the surface.
  const double wide = std::max(options_.touch_tolerance, fallback_tolerance_);
  screens_ = {options_.touch_tolerance + 0.87 * field_->spacing(), wide + 0.87 * field_->spacing(),
              options_.touch_tolerance + 0.5 * field_->spacing(), wide + 0.5 * field_->spacing()};
}

Eigen::Isometry3d HandAwareGenerationStage::anchor_palm(std::size_t sample, std::size_t anchor,
                                                        const Eigen::Vector3d& point,
                                                        const Eigen::Vector3d& normal,
                                                        const Eigen::Vector3d& pad_normal,
                                                        double roll) const {
  // Palm rotation: the anchor's pad onto -pad_normal, then the roll about the normal.
  const Eigen::Matrix3d rotation =
      Eigen::AngleAxisd(roll, normal).toRotationMatrix() *
      Eigen::Quaterniond::FromTwoVectors(pads_[anchor][sample], -pad_normal).toRotationMatrix();
  Eigen::Isometry3d palm = Eigen::Isometry3d::Identity();
  palm.linear() = rotation;
  palm.translation() = point + configurator_->hand().fingers()[anchor].tip.radius * normal -
                       rotation * centers_[anchor][sample];
  return palm;
}

void HandAwareGenerationStage::palm_proxy_centers(const Eigen::Isometry3d& palm,
                                                  std::vector<Eigen::Vector3d>& centers) const {
  centers.resize(palm_proxies_.size());
  for (std::size_t j = 0; j < palm_proxies_.size(); ++j) centers[j] = palm * palm_proxies_[j];
}

// Inlined into screen_sample, its one caller per library sample (a call per sample was 8 % of
// the Allegro's planning time on the martini, docs/BENCHMARKS.md "Session 27").
[[gnu::always_inline]] inline bool HandAwareGenerationStage::passes_node_screen(
    const Eigen::Vector3d& center, double radius, double& node_off) const {
  if (!reach_box_.contains(center)) return false;
  const double coarse = field_->node_distance(center);
  node_off = std::abs(coarse - radius);
  return coarse < field_->band() && node_off <= screens_.wide_node;
}

void HandAwareGenerationStage::weigh_anchors_by_pilot(const QualityEvaluator& evaluator) {
  // Each anchor posture is placed at a few anchor points drawn as process() draws them (from
  // fixed streams, so the weights depend on the object and the options only, never on the
  // thread count): its weight is the share of trials that gave a whole proposal, plus a floor
  // that keeps every posture in the draw. A posture sized for a pen rarely fits a ball, and
  // drawing it uniformly spent most attempts on it (docs/BENCHMARKS.md: 8 trials took the
  // attempts per grasp down 2.0-11x on the mug, martini, banana and sphere).
  const std::size_t trials = options_.anchor_pilot_trials;
  if (trials == 0) return;
  std::vector<double> placed_counts(anchors_.size());  ///< whole proposals per anchor
  // The quality of the trials' proposals (their contacts as proposed, 0 when not in force
  // closure), per anchor and in all: postures that fit an object need not grasp it well, and
  // drawing by the share alone left the mug's grasps at 0.88 of the uniform planner's quality.
  std::vector<double> quality_sums(anchors_.size(), 0.0);
  double all_quality = 0.0;
  std::size_t all_placed = 0;
  const bool by_quality = options_.anchor_pilot_quality > 0.0;
  std::size_t by_fallback = 0;  ///< trial proposals a finger of which needed the fallback
  std::vector<Contact> contacts;
  const std::unique_ptr<StageScratch> scratch = make_scratch();
  const auto& work = static_cast<const TouchScratch&>(*scratch);
  QualityWorkspace workspace;
  std::vector<PilotTrial> records(anchors_.size() * trials);
  const std::size_t fingers = configurator_->hand().num_fingers();
  std::vector<std::vector<double>> reached(fingers, std::vector<double>(fingers, 0.0));
  std::vector<std::vector<double>> failed = reached;
  // Per roll bin (HandAwareOptions::roll_bins): the trials it had, their whole proposals and
  // those proposals' summed quality. The trials' rolls are uniform, so every bin gets its share.
  const std::size_t bins = options_.roll_bins;
  std::vector<double> bin_trials(bins, 0.0), bin_placed(bins, 0.0), bin_quality(bins, 0.0);
  for (std::size_t i = 0; i < anchors_.size(); ++i) {
    std::size_t placed = 0;
    for (std::size_t t = 0; t < trials; ++t) {
      Rng rng = Rng::stream(kPilotSeed, i * trials + t);
      const std::size_t face = sampler_->sample(rng);
      const Eigen::Vector3d point = mesh_->sample_point(face, rng);
      const double turn = rng.uniform();
      const Placement placement =
          place(face, point, i, 2.0 * std::numbers::pi * turn, contacts, scratch.get(), rng);
      const std::size_t bin =
          bins == 0
              ? 0
              : std::min(bins - 1, static_cast<std::size_t>(turn * static_cast<double>(bins)));
      if (bins > 0) ++bin_trials[bin];
      PilotTrial& record = records[i * trials + t];
      record.anchor = static_cast<std::uint32_t>(i);
      record.placed = placement == Placement::kPlaced;
      // Only the search-budget replay reads the searches (about 2,000 small copies otherwise).
      if (options_.search_budget_gain > 0.0) record.searches = work.searches;
      const std::size_t anchor_finger = anchors_[i].second;
      if (placement == Placement::kPlaced || placement == Placement::kNoContact) {
        for (const std::uint32_t f : finger_orders_[anchor_finger]) {
          ++reached[anchor_finger][f];
          if (placement == Placement::kNoContact && f == work.failed_finger) {
            ++failed[anchor_finger][f];
            break;
          }
        }
      }
      if (!record.placed) continue;
      ++placed;
      if (bins > 0) ++bin_placed[bin];
      if (work.used_fallback) ++by_fallback;
      if (!by_quality) continue;
      const QualityResult result = evaluator.evaluate(contacts, workspace);
      const double quality = !result.force_closure    ? 0.0
                             : std::isnan(result.ows) ? result.epsilon
                                                      : result.ows;
      quality_sums[i] += quality;
      all_quality += quality;
      if (bins > 0) bin_quality[bin] += quality;
    }
    placed_counts[i] = static_cast<double>(placed);
    all_placed += placed;
  }
  const double mean_quality = all_placed > 0 ? all_quality / static_cast<double>(all_placed) : 0.0;
  // weight = floor + share * (the anchor's mean proposal quality / the mean over all)^exponent,
  // and the same for the roll bins.
  auto pilot_weight = [&](double trials_had, double placed_had, double quality_sum,
                          double exponent) {
    if (!(trials_had > 0.0)) return kPilotFloor;
    double weight = placed_had / trials_had;
    if (by_quality && mean_quality > 0.0 && placed_had > 0.0)
      weight *= std::pow(quality_sum / placed_had / mean_quality, exponent);
    return kPilotFloor + weight;
  };
  std::vector<double> weights(anchors_.size());
  for (std::size_t i = 0; i < anchors_.size(); ++i)
    weights[i] = pilot_weight(static_cast<double>(trials), placed_counts[i], quality_sums[i],
                              options_.anchor_pilot_quality);
  if (bins > 0 && all_placed > 0) {
    roll_weights_.resize(bins);
    for (std::size_t b = 0; b < bins; ++b)
      roll_weights_[b] =
          pilot_weight(bin_trials[b], bin_placed[b], bin_quality[b], kRollPilotQuality);
  }
  if (anchor_weights_.empty()) {
    anchor_weights_ = std::move(weights);
  } else {
    for (std::size_t i = 0; i < anchors_.size(); ++i) anchor_weights_[i] *= weights[i];
  }
  if (options_.pilot_finger_order) order_fingers_by_pilot(reached, failed);
  // The fallback search screens again every sample the tight one deferred, for each finger
  // that found none: on the mug and the martini it cost 30-40 % of the planning time for the
  // 14-17 % of the pilot's proposals that needed it, and the same attempts per grasp without it;
  // on the 8 cm ball two thirds of them needed it, and without it 7x the attempts per grasp
  // (docs/BENCHMARKS.md, "Session 18"). Kept where the pilot found at least this share of its
  // proposals through it, or too few proposals to tell.
  if (options_.fallback_min_share > 0.0 && fallback_tolerance_ > 0.0 &&
      all_placed >= kMinPilotProposals &&
      static_cast<double>(by_fallback) <
          options_.fallback_min_share * static_cast<double>(all_placed)) {
    fallback_tolerance_ = 0.0;
    set_screens();
  }
  if (options_.search_budget_gain > 0.0 && all_placed >= kMinPilotProposals)
    choose_search_budget(records, anchor_weights_);
}

void HandAwareGenerationStage::order_fingers_by_pilot(
    const std::vector<std::vector<double>>& reached,
    const std::vector<std::vector<double>>& failed) {
  // A proposal ends at the first finger that finds no contact, after the searches of the fingers
  // before it, so the fingers most likely to fail go first. The shares are those of the pilot's
  // own order (later fingers were reached only when the earlier found contacts): a heuristic.
  // On the Allegro hand it took 1.2-1.7x fewer attempts per grasp on the martini, the bananas
  // and the mug, the default hand's were level (docs/BENCHMARKS.md, "Session 22").
  for (std::size_t a = 0; a < finger_orders_.size(); ++a) {
    auto share = [&](std::uint32_t f) {
      return reached[a][f] > 0.0 ? failed[a][f] / reached[a][f] : 0.0;
    };
    std::stable_sort(finger_orders_[a].begin(), finger_orders_[a].end(),
                     [&](std::uint32_t x, std::uint32_t y) { return share(x) > share(y); });
  }
}

void HandAwareGenerationStage::choose_search_budget(const std::vector<PilotTrial>& trials,
                                                    const std::vector<double>& anchor_weights) {
  // A finger's search that has found nothing in its first windows rarely finds a sample in the
  // later ones on some objects (the martini: 8 % of its finds came after the fourth window,
  // while the failing searches, most of its attempts, screened all eight) and often on others
  // (the ball). Replayed on the pilot's trials, each weighted as its anchor is drawn: a search
  // cut to b windows keeps the finds made within b windows, and its proposal fails at the
  // first finger that found later or nothing. The budget with the most proposals per screened
  // window is taken when it beats the whole search by search_budget_gain.
  const std::size_t window = std::min(options_.finger_samples, centers_.front().size());
  const std::size_t full =
      (std::min(search_budget_, centers_.front().size()) + window - 1) / window;
  auto rate = [&](std::size_t budget) {
    double proposals = 0.0, windows = 0.0;
    for (const PilotTrial& trial : trials) {
      const double weight = anchor_weights[trial.anchor];
      bool placed = trial.placed;
      double cost = 0.0;
      for (const FingerSearch& search : trial.searches) {
        if (budget < full && (!search.found || search.windows > budget)) {
          cost += static_cast<double>(budget);
          placed = false;
          break;
        }
        cost += static_cast<double>(search.windows);
      }
      if (placed) proposals += weight;
      windows += weight * cost;
    }
    return windows > 0.0 ? proposals / windows : 0.0;
  };
  const double whole = rate(full);
  std::size_t best = full;
  double best_rate = whole;
  for (std::size_t budget = 1; budget < full; ++budget) {
    const double r = rate(budget);
    if (r > best_rate) {
      best = budget;
      best_rate = r;
    }
  }
  if (best < full && best_rate >= options_.search_budget_gain * whole)
    search_budget_ = best * window;
}

std::size_t HandAwareGenerationStage::rejection_counter(Placement placement) {
  switch (placement) {
    case Placement::kPalmInObject:
      return kPalmInObject;
    case Placement::kAnchorFingerInObject:
      return kAnchorFingerInObject;
    case Placement::kNoContact:
    case Placement::kPlaced:
      break;
  }
  return kNoContact;
}

std::vector<std::string> HandAwareGenerationStage::counters() const {
  return {"palm_in_object", "anchor_finger_in_object", "no_contact"};
}

bool HandAwareGenerationStage::clear(std::span<const Eigen::Vector3d> centers,
                                     std::span<const double> radii) const {
  for (std::size_t i = 0; i < centers.size(); ++i)
    if (field_->distance(centers[i]) < radii[i] - options_.clearance_slack) return false;
  return true;
}

std::unique_ptr<StageScratch> HandAwareGenerationStage::make_scratch() const {
  return std::make_unique<TouchScratch>();
}

bool HandAwareGenerationStage::touch(std::size_t finger, const Eigen::Isometry3d& palm,
                                     Contact& contact, std::size_t& sample, StageScratch* scratch,
                                     Rng& rng) const {
  // Windows of the library, from a random place, until a sample touches or the search budget
  // is spent: most fingers touch in the first window, and a finger that does not (on a ball,
  // most of them) still gets the whole library rather than the proposal being thrown away
  // after the palm and the fingers before it were placed.
  const std::size_t size = centers_[finger].size();
  const std::size_t window = std::min(options_.finger_samples, size);
  const std::size_t budget = std::min(std::max(search_budget_, window), size);
  const std::size_t first = rng.below(size);
  auto& work = *static_cast<TouchScratch*>(scratch);
  work.near_valid = false;
  work.loose.clear();
  work.deferred.clear();
  std::uint32_t windows = 0;
  for (std::size_t scanned = 0; scanned < budget; scanned += window) {
    ++windows;
    const std::size_t count = std::min(window, budget - scanned);
    // The ball tree rules out the library's far samples for every window, the first too: a
    // finger that finds nothing scans all of them (most of the martini's attempts), and a
    // finger that touches in its first window pays one descent (the same samples pass either
    // way; the generation took 5-6 % less time on the martini, the mug and the banana, 14 % on
    // the ball: docs/BENCHMARKS.md, "Session 19").
    if (options_.library_tree && !work.near_valid) collect_near_samples(finger, palm, scratch);
    screen_samples(finger, palm, (first + scanned) % size, count, scratch);
    if (draw_touching(finger, palm, options_.touch_tolerance, contact, sample, scratch, rng)) {
      work.searches.push_back({windows, true});
      return true;
    }
  }
  work.searches.push_back({windows, false});
  for (const std::uint32_t k : work.deferred) screen_sample(finger, palm, k, false, work);
  if (work.loose.empty()) return false;
  work.touching.swap(work.loose);
  group_by_patch(work);
  if (!draw_touching(finger, palm, fallback_tolerance_, contact, sample, scratch, rng))
    return false;
  work.used_fallback = true;
  return true;
}

void HandAwareGenerationStage::collect_near_samples(std::size_t finger,
                                                    const Eigen::Isometry3d& palm,
                                                    StageScratch* scratch) const {
  auto& work = *static_cast<TouchScratch*>(scratch);
  auto& near = work.near;
  near.assign((centers_[finger].size() + 63) / 64, 0);
  work.near_count = 0;
  work.near_valid = true;
  const double radius = configurator_->hand().fingers()[finger].tip.radius;
  // A sample passes the node screen when |node_distance - radius| <= screens_.wide_node. The
  // clamped field is 1-Lipschitz and a node lies within spacing * sqrt(3) / 2 of its point, so node
  // distances of points within r of a ball's centre differ from the centre's by at most
  // r + sqrt(3) * spacing: a ball further than that from passing holds no sample that passes.
  // (The micrometre covers the field's float storage.)
  const double margin = screens_.wide_node + std::sqrt(3.0) * field_->spacing() + 1e-6;
  const BallTree& tree = trees_[finger];
  tree.visit(
      [&](const Eigen::Vector3d& center, double ball) {
        const Eigen::Vector3d c = palm * center;
        if (reach_box_.exteriorDistance(c) > ball) return false;
        return std::abs(field_->node_distance(c) - radius) <= margin + ball;
      },
      [&](std::uint32_t begin, std::uint32_t end) {
        work.near_count += end - begin;
        for (std::uint32_t i = begin; i < end; ++i) {
          const std::uint32_t k = tree.order()[i];
          near[k / 64] |= std::uint64_t{1} << (k % 64);
        }
      });
}

void HandAwareGenerationStage::screen_samples(std::size_t finger, const Eigen::Isometry3d& palm,
                                              std::size_t first, std::size_t count,
                                              StageScratch* scratch) const {
  auto& work = *static_cast<TouchScratch*>(scratch);
  work.touching.clear();
  const std::size_t size = centers_[finger].size();
  // With a collection (collect_near_samples) only the samples the ball tree kept: the same
  // samples pass as in a screen of the whole window, in the same order.
  if (!work.near_valid) {
    for (std::size_t i = 0; i < count; ++i) {
      const std::size_t k = first + i < size ? first + i : first + i - size;
      screen_sample(finger, palm, k, true, work);
    }
  } else if (work.near_count > 0) {
    // The window [first, first + count) wraps at most once: its two runs in ascending order,
    // each the set bits of its words.
    const std::uint64_t* near = work.near.data();
    auto run = [&](std::size_t begin, std::size_t end) {
      for (std::size_t word = begin / 64; word * 64 < end; ++word) {
        std::uint64_t bits = near[word];
        if (word * 64 < begin) bits &= ~std::uint64_t{0} << (begin % 64);
        if (end < word * 64 + 64) bits &= (std::uint64_t{1} << (end % 64)) - 1;
        for (; bits != 0; bits &= bits - 1)
          screen_sample(finger, palm, word * 64 + static_cast<std::size_t>(std::countr_zero(bits)),
                        true, work);
      }
    };
    const std::size_t end = first + count;
    run(first, std::min(end, size));
    if (end > size) run(0, end - size);
  }
  group_by_patch(work);
}

void HandAwareGenerationStage::screen_sample(std::size_t finger, const Eigen::Isometry3d& palm,
                                             std::size_t k, bool defer,
                                             StageScratch& scratch) const {
  auto& work = static_cast<TouchScratch&>(scratch);
  const double radius = configurator_->hand().fingers()[finger].tip.radius;
  // Two screens before the exact test: the nearest grid node's distance (one read; within
  // spacing * sqrt(3) / 2 of the true distance), then the trilinear field and its gradient
  // (off by a fraction of the spacing near the surface). Each at the widest tolerance; a
  // sample within the tight one joins `touching`, one within the fallback's only `loose`.
  const Eigen::Vector3d center = palm * centers_[finger][k];
  double node_off = 0.0;
  if (!passes_node_screen(center, radius, node_off)) return;
  // A sample only the fallback could take waits, unscreened, until the tight search failed:
  // screening it at once cost 35-60 % more time where the fallback is never needed.
  if (defer && node_off > screens_.tight_node) {
    work.deferred.push_back(static_cast<std::uint32_t>(k));
    return;
  }
  Eigen::Vector3d gradient;
  const double distance = field_->distance(center, gradient);
  const double field_off = std::abs(distance - radius);
  if (field_off > screens_.wide_field) return;
  // The field's gradient points away from the surface, along the outward normal there: the
  // pad must push against it, within the cone (with slack for the gradient's error).
  const double length = gradient.norm();
  if (!(length > 0.0) ||
      -(palm.linear() * pads_[finger][k]).dot(gradient) < kConeSlack * cos_cone_ * length)
    return;
  // Samples that cut into a finger chosen before are no candidates: dropping them here, not
  // after the draw, keeps every try on a sample the hand can take (the ring finger, chosen
  // last, found none in its tries on the sphere).
  if (apart_ && !apart(finger, k, palm, work)) return;
  const bool tight = node_off <= screens_.tight_node && field_off <= screens_.tight_field;
  (tight ? work.touching : work.loose)
      .emplace_back(cell_key(center - (distance / length) * gradient, patch_size_),
                    static_cast<std::uint32_t>(k));
}

void HandAwareGenerationStage::group_by_patch(StageScratch& scratch) {
  // Group the touching samples by the surface patch below them: a draw picks a patch, then a
  // sample in it.
  auto& work = static_cast<TouchScratch&>(scratch);
  auto& touching = work.touching;
  std::sort(touching.begin(), touching.end());
  auto& starts = work.patch_starts;
  starts.clear();
  for (std::size_t i = 0; i < touching.size(); ++i)
    if (i == 0 || touching[i].first != touching[i - 1].first)
      starts.push_back(static_cast<std::uint32_t>(i));
}

bool HandAwareGenerationStage::draw_touching(std::size_t finger, const Eigen::Isometry3d& palm,
                                             double tolerance, Contact& contact,
                                             std::size_t& sample, StageScratch* scratch,
                                             Rng& rng) const {
  auto& work = *static_cast<TouchScratch*>(scratch);
  auto& touching = work.touching;
  auto& starts = work.patch_starts;
  const double radius = configurator_->hand().fingers()[finger].tip.radius;
  const std::vector<Eigen::Vector3d>& centers = centers_[finger];
  const std::vector<Eigen::Vector3d>& pads = pads_[finger];
  for (int tries = 0; tries < options_.contact_tries && !starts.empty(); ++tries) {
    const std::size_t patch = rng.below(starts.size());
    const std::size_t begin = starts[patch];
    const std::size_t end = patch + 1 < starts.size() ? starts[patch + 1] : touching.size();
    const std::size_t pick = begin + rng.below(end - begin);
    const std::size_t k = touching[pick].second;
    // A patch stays in the draw while it has untried samples (dropping it after one failed
    // sample doubled the martini's attempts per grasp).
    if (end - begin > 1) {
      touching.erase(touching.begin() + static_cast<std::ptrdiff_t>(pick));
      for (std::size_t later = patch + 1; later < starts.size(); ++later) --starts[later];
    } else {
      starts.erase(starts.begin() + static_cast<std::ptrdiff_t>(patch));
    }
    const Eigen::Vector3d center = palm * centers[k];
    // Down the field's gradient to (nearly) the surface, then the exact surface point there: a
    // query next to the surface costs a fraction of a nearest-point search from the centre.
    Eigen::Vector3d gradient;
    const double estimate = field_->distance(center, gradient);
    if (!(gradient.norm() > 0.0)) continue;
    const SurfacePoint nearest = locator_->closest(center - estimate * gradient.normalized());
    const double gap = (center - nearest.point).norm() - radius;
    if (std::abs(gap) > tolerance) continue;
    const Eigen::Vector3d& normal = mesh_->normal(nearest.face);
    // The sphere must sit outside the face it touches and push into it within the cone.
    if ((center - nearest.point).dot(normal) <= 0.0) continue;
    const Eigen::Vector3d push = palm.linear() * pads[k];
    if (-push.dot(normal) < cos_cone_) continue;
    // The contact is the surface point nearest to the descended point, which near a rim or an
    // edge need not be the nearest to the centre: the sphere must not cut into another part of
    // the surface deeper than the tolerance (one full query per sample taken, not per sample
    // tried; a yes-or-no question, much cheaper than the nearest face from that far).
    if (locator_->any_face_within(center, radius - tolerance)) continue;
    const std::vector<Eigen::Vector3d>& spheres = finger_spheres(finger, k, palm, work.spheres);
    if (!clear(std::span(spheres).first(spheres.size() - 1), finger_proxy_radii_[finger])) continue;
    if (apart_) choose(finger, k, palm, spheres, work);
    contact = {nearest.point, normal, nearest.face};
    sample = k;
    return true;
  }
  return false;
}

const std::vector<Eigen::Vector3d>& HandAwareGenerationStage::finger_spheres(
    std::size_t finger, std::size_t sample, const Eigen::Isometry3d& palm,
    std::vector<Eigen::Vector3d>& spheres) const {
  const std::size_t count = finger_proxy_radii_[finger].size();
  spheres.resize(count + 1);
  for (std::size_t j = 0; j < count; ++j)
    spheres[j] = palm * finger_proxies_[finger][sample * count + j];
  spheres[count] = palm * centers_[finger][sample];
  return spheres;
}

void HandAwareGenerationStage::choose(std::size_t finger, std::size_t sample,
                                      const Eigen::Isometry3d& palm,
                                      const std::vector<Eigen::Vector3d>& spheres,
                                      StageScratch& scratch) const {
  auto& work = static_cast<TouchScratch&>(scratch);
  work.chosen[finger] = spheres;
  const Eigen::Vector4d& bound = finger_bounds_[finger][sample];
  work.chosen_bounds[finger] << palm * bound.head<3>(), bound[3];
}

bool HandAwareGenerationStage::apart(std::size_t finger, std::size_t sample,
                                     const Eigen::Isometry3d& palm, StageScratch& scratch) const {
  auto& work = static_cast<TouchScratch&>(scratch);
  const Eigen::Vector4d& bound = finger_bounds_[finger][sample];
  const Eigen::Vector3d center = palm * bound.head<3>();
  // Two spheres of the fingers lie at least the bounds' centre distance minus both bounds'
  // radii apart (the triangle inequality), so where that clears the widest pair limit every
  // pair does (the nanometre covers rounding): the same answer as testing every
  // pair, which took a fifth of the martini's planning time (docs/BENCHMARKS.md, "Session 22").
  const double gap = options_.finger_gap - options_.clearance_slack + 1e-9;
  bool spheres_known = false;
  const std::vector<double>& radii = finger_sphere_radii_[finger];
  for (std::size_t other = 0; other < work.chosen.size(); ++other) {
    if (other == finger || work.chosen[other].empty()) continue;
    const Eigen::Vector4d& other_bound = work.chosen_bounds[other];
    const double reach = bound[3] + other_bound[3] + gap;
    if (reach <= 0.0 || (center - other_bound.head<3>()).squaredNorm() >= reach * reach) continue;
    if (!spheres_known) {
      finger_spheres(finger, sample, palm, work.spheres);
      spheres_known = true;
    }
    const std::vector<Eigen::Vector3d>& others = work.chosen[other];
    const std::vector<double>& limits = pair_limits_[finger][other];
    for (std::size_t i = 0; i < radii.size(); ++i) {
      // The same bound for each sphere against the other finger's whole bounding sphere.
      const double sphere_reach = radii[i] + other_bound[3] + gap;
      if (sphere_reach <= 0.0 ||
          (work.spheres[i] - other_bound.head<3>()).squaredNorm() >= sphere_reach * sphere_reach)
        continue;
      // Pairs never rejected have a negative limit, below any squared distance: no branch per
      // pair (the pairs' test, unpredictable, was most of this function's time).
      const double* row = limits.data() + i * others.size();
      bool close = false;
      for (std::size_t j = 0; j < others.size(); ++j)
        close |= (work.spheres[i] - others[j]).squaredNorm() < row[j];
      if (close) return false;
    }
  }
  return true;
}

HandAwareGenerationStage::Placement HandAwareGenerationStage::place(
    std::size_t face, const Eigen::Vector3d& point, std::size_t anchor_index, double roll,
    std::vector<Contact>& contacts, StageScratch* scratch, Rng& rng) const {
  const std::size_t fingers = configurator_->hand().num_fingers();
  auto& work = *static_cast<TouchScratch*>(scratch);
  contacts.resize(fingers);
  work.samples.resize(fingers);
  const Eigen::Vector3d& normal = mesh_->normal(face);
  const auto [anchor_sample, anchor] = anchors_[anchor_index];
  // The anchor's pad pushes along a direction drawn uniformly over the cap about the inward
  // normal (HandAwareOptions::anchor_tilt), its sphere resting on the contact.
  Eigen::Vector3d pad_normal = normal;
  if (anchor_tilt_cos_ < 1.0) {
    const double cos_tilt = 1.0 - rng.uniform() * (1.0 - anchor_tilt_cos_);
    const double sin_tilt = std::sqrt(std::max(0.0, 1.0 - cos_tilt * cos_tilt));
    const double azimuth = 2.0 * std::numbers::pi * rng.uniform();
    const Eigen::Vector3d u = normal.unitOrthogonal();
    const Eigen::Vector3d v = normal.cross(u);
    pad_normal = (cos_tilt * normal + sin_tilt * (std::cos(azimuth) * u + std::sin(azimuth) * v))
                     .normalized();
  }
  if (options_.roll_bins > 0) roll += reference_roll(anchor_index, normal, pad_normal);
  const Eigen::Isometry3d palm =
      anchor_palm(anchor_sample, anchor, point, normal, pad_normal, roll);
  palm_proxy_centers(palm, work.proxies);
  if (!clear(work.proxies, palm_proxy_radii_)) return Placement::kPalmInObject;
  // The anchor finger's links, as every other finger's in draw_touching: unchecked, they cut
  // into the object in 49 of the Allegro's 89 robust candidates on the martini, which the
  // configuration then lost (docs/BENCHMARKS.md, "Session 20").
  const std::vector<Eigen::Vector3d>& anchor_spheres =
      finger_spheres(anchor, anchor_sample, palm, work.spheres);
  if (!clear(std::span(anchor_spheres).first(anchor_spheres.size() - 1),
             finger_proxy_radii_[anchor]))
    return Placement::kAnchorFingerInObject;
  work.chosen.assign(fingers, {});
  work.chosen_bounds.resize(fingers);
  work.used_fallback = false;
  work.searches.clear();
  if (apart_) choose(anchor, anchor_sample, palm, anchor_spheres, work);
  contacts[anchor] = {point, normal, face};
  work.samples[anchor] = anchor_sample;
  for (const std::uint32_t f : finger_orders_[anchor]) {
    if (!touch(f, palm, contacts[f], work.samples[f], scratch, rng)) {
      work.failed_finger = f;
      return Placement::kNoContact;
    }
  }
  work.palm = palm;
  return Placement::kPlaced;
}

HandStart HandAwareGenerationStage::proposal_start(const StageScratch& scratch) const {
  const auto& work = static_cast<const TouchScratch&>(scratch);
  const HandModel& hand = configurator_->hand();
  HandStart start;
  start.palm_in_object = work.palm;
  start.joints.resize(static_cast<std::size_t>(hand.total_finger_dof()));
  for (std::size_t f = 0; f < hand.num_fingers(); ++f) {
    const std::span<const double> joints = configurator_->library_posture(work.samples[f]).joints;
    const auto dof = static_cast<std::size_t>(hand.fingers()[f].chain.dof());
    std::copy_n(joints.begin() + static_cast<std::ptrdiff_t>(joint_offsets_[f]), dof,
                start.joints.begin() + static_cast<std::ptrdiff_t>(joint_offsets_[f]));
  }
  return start;
}

bool HandAwareGenerationStage::process(GraspCandidate& candidate, StageScratch* scratch,
                                       Rng& rng) const {
  // The anchor: a face from the sampler and a point on it; the finger pushes along -normal.
  const std::size_t face = sampler_->sample(rng);
  const Eigen::Vector3d point = mesh_->sample_point(face, rng);
  const std::size_t anchor =
      anchor_table_.empty() ? rng.below(anchors_.size()) : anchor_table_.sample(rng);
  double roll = 2.0 * std::numbers::pi * rng.uniform();
  if (!roll_table_.empty())
    roll = 2.0 * std::numbers::pi * (static_cast<double>(roll_table_.sample(rng)) + rng.uniform()) /
           static_cast<double>(roll_weights_.size());
  const Placement placement = place(face, point, anchor, roll, candidate.contacts, scratch, rng);
  if (placement != Placement::kPlaced) {
    ++candidate.stage_counters[rejection_counter(placement)];
    candidate.contacts.clear();
    return false;
  }
  candidate.hand_start = proposal_start(*scratch);
  return true;
}

}  // namespace graspmap
