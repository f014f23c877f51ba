#pragma once

// Hand-aware contact generation: contact sets the hand can nearly take by construction.

#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "graspmap/core/alias_table.hpp"
#include "graspmap/core/ball_tree.hpp"
#include "graspmap/hand/hand_configurator.hpp"
#include "graspmap/mesh/distance_field.hpp"
#include "graspmap/mesh/face_sampler.hpp"
#include "graspmap/mesh/surface_locator.hpp"
#include "graspmap/planner/planner_stage.hpp"
#include "graspmap/wrench/quality.hpp"

namespace graspmap {

struct HandAwareOptions {
  /// A library sample of a finger touches the surface when its fingertip sphere is within this
  /// distance (m) of touching it: the configurator closes the rest from the proposal's start.
  double touch_tolerance = 0.003;
  /// A finger with no library sample within touch_tolerance in its whole search takes one
  /// within this distance (m) of touching instead (0: none). The library is discrete, and where
  /// the surface leaves a finger few samples (the last finger on a ball) it may hold none within
  /// the tight tolerance although the configurator closes a larger gap: on a 20,480-face sphere
  /// the tight tolerance alone needed 18,000 attempts per grasp (docs/BENCHMARKS.md).
  double fallback_touch_tolerance = 0.008;
  /// Library samples scanned per finger and proposal at once (a window of the configurator's
  /// posture library at a random place).
  std::size_t finger_samples = 512;
  /// A finger whose window yields no touching sample scans the next windows, up to this many
  /// samples in all (the whole default library): on the 8 cm sphere, where few of a window's
  /// samples touch, the default hand went from 2 grasps in 100,000 attempts to 30 in 54,678.
  std::size_t max_finger_samples = 4096;
  /// Touching samples checked exactly (nearest surface point, friction cone, the finger's links
  /// clear of the object) per finger and window before the next window is scanned.
  int contact_tries = 8;
  /// A link proxy sphere (the configurator's clearance proxies) cutting deeper than this (m)
  /// into the object rejects the palm pose (a proxy rigid with the palm) or a finger's sample:
  /// the configurator's clearance phase pushes out shallower cuts.
  double clearance_slack = 0.002;
  /// With the fingers kept apart: their spheres must clear each other by this much more (m).
  /// The link proxies lie inside the link meshes the exact self-collision check uses; without
  /// the gap 187 of the sphere's 216 proposals failed that check after configuration (with it
  /// none of 30).
  double finger_gap = 0.003;
  /// A finger's library sample is taken when its pad pushes within the friction cone of the
  /// surface it touches, widened by this factor on mu (1 = the cone itself, at most 4). The
  /// configurator still refines the proposal and force closure is decided with the true mu; a
  /// cone a little wider lets through the wraps whose pads meet the surface at a slant. On the
  /// ball 1.15 took 2.8-4.4x fewer attempts per grasp than 1 at 7-10 % more quality over three
  /// seeds, level or a little better on the mug, martini, bananas and the Allegro; 1.5 raised
  /// the ball's quality further but most of its proposals then failed the hand configuration
  /// (docs/BENCHMARKS.md, issue 14 "Session 21").
  double pad_cone_factor = 1.15;
  /// Anchor postures: of the library postures that are grasps in themselves, this fraction with
  /// the largest epsilon of their own pads (at least 16 postures; 1 = all).
  double anchor_fraction = 0.5;
  /// A finger's search screens the library through a ball tree of its fingertip centres: one
  /// test per ball rejects the samples far from touching at once. The
  /// same samples pass as without it (false: every sample of every window tested, the
  /// reference the tests compare with).
  bool library_tree = true;
  /// Anchor postures weighed by a pilot on the object, at construction: each anchor placed at
  /// this many anchor points, drawn with a weight of 0.05 plus the share of them that gave a
  /// whole proposal (0: all drawn uniformly, as before the pilot).
  std::size_t anchor_pilot_trials = 8;
  /// How strongly the pilot favours anchors whose trial proposals grasp well: an anchor's
  /// share of whole proposals is multiplied by (its proposals' mean quality / the mean over all
  /// anchors) to this power. Quality: the OWS measure when the evaluator computes it, else
  /// epsilon, of the contacts as proposed (0 if not force closure). 0: the share alone. With 1
  /// (the weight is then the mean quality per trial) the mug's and the real banana scan's mean
  /// quality rose from 0.88 and 0.92 to 0.92-0.95 of the uniform planner's (docs/BENCHMARKS.md,
  /// "Session 17"). 3 (with anchor_workspace_density) against 1, 300 grasps, seeds 5-7: mean
  /// quality +2 to +11 % on the mug, the martini and both bananas, up to +33 % on the Allegro
  /// hand, palm-pose clusters 2-7 % fewer; on the ball level quality at 2.6x the time per grasp
  /// (docs/BENCHMARKS.md, "Session 23").
  double anchor_pilot_quality = 3.0;
  /// Anchors weighed by how sparsely the library's fingertip positions of their finger lie
  /// around theirs (the cube of the distance to the kAnchorDensityNeighbours-th nearest
  /// fingertip of the same finger, palm frame), besides the pilot's weights. The library is
  /// uniform in joint space, and a curled finger's fingertip moves little per joint angle, so
  /// drawing anchors per posture crowded them on curled fingers and pinches; this makes the
  /// anchor fingertips uniform over the finger's workspace instead. More of the attempts give
  /// a proposal: the default hand took 1.4-1.7x fewer attempts per grasp on the mug, the martini
  /// and both bananas with anchor_pilot_quality 1 (seeds 5-7, quality level), 1.2-2.4x with 3
  /// (docs/BENCHMARKS.md, "Session 23"). false: per posture, as before.
  bool anchor_workspace_density = true;
  /// The fallback tolerance is dropped (as if 0) after the anchor pilot when fewer than this
  /// share of the pilot's proposals (of at least 20) needed it: its search then costs more time
  /// than its proposals give grasps. 0: always kept (as before); needs the pilot.
  double fallback_min_share = 1.0 / 3.0;
  /// After the anchor pilot a finger's search is cut to the number of library windows that gives
  /// the most proposals per screened window, replayed on the pilot's trials, when that beats
  /// the whole max_finger_samples search by this factor (0: never cut, the default). With 1.1
  /// the default hand's searches on the mug, the martini and both bananas were cut to 1-2
  /// windows: 1.15-1.65x less planning time and 0-15 % more mean quality, for 1.2-2x the
  /// attempts per grasp; but the Allegro hand's attempts rose 1.7-4x, and on the martini it
  /// found 27 of 30 grasps in 600,000 attempts against 30 in 44,613 uncut: the replay counts
  /// screened windows, not the attempts' other costs (docs/BENCHMARKS.md, "Session 18").
  double search_budget_gain = 0.0;
  /// After the anchor pilot, the fingers other than the anchor search for their contacts in
  /// the order of how often each found none in the pilot, most often first, so that a proposal
  /// that fails does so before the other fingers' searches (false: in the hand's finger order,
  /// as before). Needs the pilot. The Allegro hand took 1.2-1.7x fewer attempts per grasp on the
  /// martini, the bananas and the mug at the same quality and diversity, the default hand the same
  /// (docs/BENCHMARKS.md, "Session 22").
  bool pilot_finger_order = true;
  /// The anchor finger's pad pushes along a direction drawn uniformly over the cap of half-angle
  /// anchor_tilt * atan(mu) about the inward normal, its sphere resting on the anchor contact
  /// (0: along the normal, as before; at most 1, the friction cone). Wraps meet the surface at a
  /// slant, and with the pad along the normal the sampler hardly proposed them: on the 4 cm ball
  /// 0.5 raised the mean quality from 0.77 to 1.2 of the uniform planner's (at 4-8x the attempts
  /// per grasp, still over 100x fewer than uniform's), on the martini it took 1.4x fewer
  /// attempts per grasp, on the Allegro hand it raised the quality of every object tried
  /// (docs/BENCHMARKS.md, "Session 22").
  double anchor_tilt = 0.5;
  /// The palm's roll about the anchor's normal is drawn relative to the object's long axis
  /// (principal_axes(), projected onto the anchor's tangent plane; the second axis where the
  /// first runs nearly along the normal) and the hand's finger row, from this many equal bins
  /// weighed by the anchor pilot's trials (each bin's share of whole proposals times its
  /// proposals' mean quality over the mean of all, to the power 1). A uniform roll mostly laid
  /// the finger row across a long object, the fingers wrapping its thin cross-section in short
  /// pinches. Over four pilot streams (300 grasps, seed 5) 12 bins took 1.2-1.7x fewer
  /// attempts per grasp on the martini and both bananas, raised the mean quality 2-9 % on them
  /// and the mug, and kept 92-98 % of the palm-pose clusters (docs/BENCHMARKS.md, "Session
  /// 24"). 0: the roll uniform, revision 6's proposals (the same grasps for the same seed);
  /// with no pilot, or no proposal in it, the bins are drawn uniformly. At most 360.
  std::size_t roll_bins = 12;
  /// Throws InputError for values out of range.
  void validate() const;
};

/// Revision of the hand-aware sampler's behaviour: raised whenever a change alters its proposals
/// for the same options and seed, so that caches of its output (grasp maps built with it) are
/// rebuilt. 1: up to 2026-12-24 (session 19). 2: the anchor finger's links checked against the
/// object (anchor_finger_in_object). 3: the pads' cone widened (HandAwareOptions::pad_cone_factor).
/// 4: the fingers search in the pilot's order (HandAwareOptions::pilot_finger_order). 5: the
/// anchor's pad tilted within the cone (HandAwareOptions::anchor_tilt). 6: anchors weighed by
/// their fingertips' workspace density (HandAwareOptions::anchor_workspace_density), the pilot's
/// quality exponent 3. 7: the palm's roll drawn from bins about the object's long axis
/// (HandAwareOptions::roll_bins).
inline constexpr int kHandSamplerRevision = 7;
/// HandAwareOptions::anchor_workspace_density estimates the density of a finger's library
/// fingertips around one from its distance to this many-th nearest (a k-nearest-neighbour
/// estimate: 16 and 64 gave the same attempts and quality on the mug, martini and bananas).
inline constexpr std::size_t kAnchorDensityNeighbours = 16;

namespace hand_aware_detail {
/// One finger's search within the touch tolerance: the library windows it screened, and whether
/// it found a sample there.
struct FingerSearch {
  std::uint32_t windows = 0;
  bool found = false;
};
}  // namespace hand_aware_detail

/// 1'. Contact generation aware of the hand ("reachable contact regions" for a sampled palm
/// pose). One proposal per attempt:
///  - an anchor contact: a face from the stage's face sampler (uniform, or a grasp map's
///    distribution) and a uniform point on it;
///  - a library posture that is a grasp in itself (its pads, pushing where they are, in force
///    closure; of those the HandAwareOptions::anchor_fraction best by their pads' own epsilon)
///    and an anchor finger, drawn by anchor_weights() (the workspace density's and the
///    pilot's), and the palm pose that puts the anchor fingertip's sphere on the anchor contact
///    with its pad pushing along the inward normal tilted uniformly within
///    HandAwareOptions::anchor_tilt of the friction cone, rolled about the normal by a turn
///    drawn from the pilot's roll bins about the object's long axis (HandAwareOptions::roll_bins);
///  - for every other finger, with the palm there: among its library samples
///    (HandAwareOptions::finger_samples of them) whose fingertip sphere nearly touches the
///    surface from outside (screened by the object's distance field) with the pad inside the
///    friction cone, one drawn uniformly over the surface they touch (a uniform patch of it,
///    then a uniform sample there: library samples crowd where the finger's joints map densely,
///    and a draw over samples bunched the fingers together), with the finger's links clear of
///    the object; the contact is the surface
///    point below the sphere's centre (down the field's gradient, then the exact nearest
///    surface point there), within touch_tolerance of touching. The proposal is rejected when the
///    palm itself cuts into the object ("palm_in_object"), the anchor finger's links do
///    ("anchor_finger_in_object"), or a finger has no such sample ("no_contact").
/// The contacts are finger-ordered, and the palm pose with each finger's sample joints goes on
/// in the candidate as the hand configuration's start (GraspCandidate::hand_start), so the
/// configurator refines instead of searching. A rejected proposal leaves no contacts.
/// Immutable, shared by threads.
class HandAwareGenerationStage final : public PlannerStage {
 public:
  /// InputError for a null argument or a sampler of another mesh. `field` is the object's
  /// distance field, the cheap screen of the fingers' samples; `evaluator` (its friction) decides
  /// which library postures are grasps in themselves (their pads, pushing where they are, in
  /// force closure): anchor samples are drawn from those.
  HandAwareGenerationStage(std::shared_ptr<const TriangleMesh> mesh,
                           std::shared_ptr<const SurfaceLocator> locator,
                           std::shared_ptr<const SignedDistanceField> field,
                           std::shared_ptr<const FaceSampler> sampler,
                           std::shared_ptr<const HandConfigurator> configurator,
                           const QualityEvaluator& evaluator, HandAwareOptions options = {});
  std::string name() const override { return "hand_aware_generation"; }
  std::vector<std::string> counters() const override;
  std::unique_ptr<StageScratch> make_scratch() const override;
  bool process(GraspCandidate& candidate, StageScratch* scratch, Rng& rng) const override;

  const HandAwareOptions& options() const { return options_; }
  /// The fallback tolerance in effect: the options' unless the pilot dropped it
  /// (HandAwareOptions::fallback_min_share).
  double fallback_touch_tolerance() const { return fallback_tolerance_; }
  /// Library samples a finger's search screens at most: the options' max_finger_samples unless
  /// the pilot cut it (HandAwareOptions::search_budget_gain).
  std::size_t max_finger_samples() const { return search_budget_; }
  /// The order in which the fingers other than `anchor_finger` search for their contacts
  /// (HandAwareOptions::pilot_finger_order).
  const std::vector<std::uint32_t>& finger_order(std::size_t anchor_finger) const {
    return finger_orders_.at(anchor_finger);
  }
  /// The (library posture, anchor finger) pairs anchors are drawn from, and each one's draw
  /// weight (the pilot's times the workspace density's; empty when both are off: uniform).
  const std::vector<std::pair<std::uint32_t, std::uint32_t>>& anchors() const { return anchors_; }
  const std::vector<double>& anchor_weights() const { return anchor_weights_; }
  /// The roll bins' draw weights (HandAwareOptions::roll_bins; empty: the roll uniform).
  const std::vector<double>& roll_weights() const { return roll_weights_; }
  /// The palm roll about `normal` that lines the hand's finger row (palm frame) up with the
  /// object's long axis in the tangent plane, for anchor `anchor_index` pushing along
  /// -pad_normal: the origin of the roll bins.
  double reference_roll(std::size_t anchor_index, const Eigen::Vector3d& normal,
                        const Eigen::Vector3d& pad_normal) const;

 private:
  /// Library sample of `finger` (an index into the configurator's library) whose sphere the
  /// palm pose puts nearly on the surface, drawn uniformly; writes its contact. False if none.
  /// With none within touch_tolerance in the whole search, one within the fallback tolerance.
  bool touch(std::size_t finger, const Eigen::Isometry3d& palm, Contact& contact,
             std::size_t& sample, StageScratch* scratch, Rng& rng) const;
  /// Marks in the scratch the library samples of `finger` that the ball tree cannot rule out
  /// with the palm at `palm` (their node distance may pass the screen); screen_samples then
  /// screens only those until the next finger.
  void collect_near_samples(std::size_t finger, const Eigen::Isometry3d& palm,
                            StageScratch* scratch) const;
  /// Screens `count` library samples of `finger` from `first` on (wrapping) with the palm at
  /// `palm`: those whose sphere nearly touches the surface, grouped by the patch they touch,
  /// into the scratch; those within the fallback tolerance only are kept aside there.
  void screen_samples(std::size_t finger, const Eigen::Isometry3d& palm, std::size_t first,
                      std::size_t count, StageScratch* scratch) const;
  /// Screens library sample `k` of `finger` into the scratch's touching or loose samples;
  /// with `defer`, one whose node distance only the fallback tolerance passes goes to the
  /// deferred samples unscreened.
  void screen_sample(std::size_t finger, const Eigen::Isometry3d& palm, std::size_t k, bool defer,
                     StageScratch& scratch) const;
  enum class Placement { kPlaced, kPalmInObject, kAnchorFingerInObject, kNoContact };
  /// The counter (an index into counters()) of a placement that gave no proposal.
  static std::size_t rejection_counter(Placement placement);
  /// The proposal of anchor `anchor_index` at `point` on `face`, rolled by `roll`: the palm
  /// pose, then every other finger's contact (writes `contacts`, and the samples and palm pose
  /// to the scratch).
  /// `roll` is about the normal from reference_roll() with roll bins, from the anchor posture's
  /// shortest turn onto the normal without.
  Placement place(std::size_t face, const Eigen::Vector3d& point, std::size_t anchor_index,
                  double roll, std::vector<Contact>& contacts, StageScratch* scratch,
                  Rng& rng) const;
  /// Sets object_axes_ and finger_row_.
  void set_roll_frames();
  /// The palm pose that puts `anchor`'s fingertip of library `sample` on `point` (its sphere
  /// resting there on the surface of outward `normal`) with its pad pushing along -pad_normal,
  /// rolled by `roll` about the normal.
  Eigen::Isometry3d anchor_palm(std::size_t sample, std::size_t anchor,
                                const Eigen::Vector3d& point, const Eigen::Vector3d& normal,
                                const Eigen::Vector3d& pad_normal, double roll) const;
  /// The palm's clearance proxy centres with the palm at `palm` (object frame).
  void palm_proxy_centers(const Eigen::Isometry3d& palm,
                          std::vector<Eigen::Vector3d>& centers) const;
  /// The first, cheapest screen of a library sample whose fingertip centre is `center` (object
  /// frame): inside the reach box and its nearest grid node within the widest screen
  /// tolerance of touching; writes that node's |distance - radius|.
  bool passes_node_screen(const Eigen::Vector3d& center, double radius, double& node_off) const;
  /// With HandAwareOptions::anchor_pilot_trials, weighs the anchors by how often their trial
  /// placements on the object gave a proposal and how well those proposals grasp (by
  /// `evaluator`): sets anchor_weights_, or multiplies them in when the density set them.
  void weigh_anchors_by_pilot(const QualityEvaluator& evaluator);
  /// Sets anchor_weights_ to each anchor fingertip's sparseness in its finger's library
  /// (HandAwareOptions::anchor_workspace_density); the pilot multiplies its weights in after.
  void weigh_anchors_by_workspace_density();
  /// The hand configuration's start for the proposal the scratch holds: the palm pose and each
  /// finger's library sample joints.
  HandStart proposal_start(const StageScratch& scratch) const;
  /// Sorts the scratch's touching samples by patch and marks where each patch starts.
  static void group_by_patch(StageScratch& scratch);
  /// Draws screened samples (a patch, then a sample in it) until one touches within
  /// `tolerance` exactly; false after HandAwareOptions::contact_tries or when none is left.
  bool draw_touching(std::size_t finger, const Eigen::Isometry3d& palm, double tolerance,
                     Contact& contact, std::size_t& sample, StageScratch* scratch, Rng& rng) const;

  std::shared_ptr<const TriangleMesh> mesh_;
  std::shared_ptr<const SurfaceLocator> locator_;
  std::shared_ptr<const SignedDistanceField> field_;
  std::shared_ptr<const FaceSampler> sampler_;
  std::shared_ptr<const HandConfigurator> configurator_;
  HandAwareOptions options_;
  double fallback_tolerance_ = 0.0;  ///< see fallback_touch_tolerance()
  std::size_t search_budget_ = 0;    ///< see max_finger_samples()
  double cos_cone_ = 1.0;
  double anchor_tilt_cos_ = 1.0;  ///< cos(anchor_tilt * atan(mu)): the anchor pads' cap
  /// The screens' tolerances on |distance - tip radius| (m), fixed by the options and the field:
  /// at the nearest grid node and in the trilinear field, for the touch tolerance (tight) and
  /// the widest one the screens pass (the fallback's when there is one).
  /// A trial placement of the anchor pilot: its anchor, whether it gave a whole proposal, and
  /// its fingers' searches.
  struct PilotTrial {
    std::uint32_t anchor = 0;
    bool placed = false;
    std::vector<hand_aware_detail::FingerSearch> searches;
  };
  /// Sorts each anchor finger's order of the other fingers by the share of the pilot's trials
  /// that reached a finger and found no contact for it (`failed` / `reached`, [anchor][finger]).
  void order_fingers_by_pilot(const std::vector<std::vector<double>>& reached,
                              const std::vector<std::vector<double>>& failed);
  /// Sets search_budget_ from the pilot's trials (HandAwareOptions::search_budget_gain).
  void choose_search_budget(const std::vector<PilotTrial>& trials,
                            const std::vector<double>& anchor_weights);
  /// Sets screens_ from the touch and fallback tolerances.
  void set_screens();
  struct Screens {
    double tight_node = 0.0, wide_node = 0.0, tight_field = 0.0, wide_field = 0.0;
  } screens_;
  /// The object's bounds grown by the largest fingertip radius and the tolerance: a sphere
  /// centre outside cannot touch.
  Eigen::AlignedBox3d reach_box_;
  /// Per finger: the library's sphere centres and pad directions (palm frame), sample-major.
  std::vector<std::vector<Eigen::Vector3d>> centers_;
  /// Per finger: a ball tree of centers_[f].
  std::vector<BallTree> trees_;
  /// Edge (m) of the cells on the surface over which a finger's touching samples are drawn
  /// uniformly.
  double patch_size_ = 0.0;
  std::vector<std::vector<Eigen::Vector3d>> pads_;
  std::vector<std::size_t> joint_offsets_;  ///< where finger f's variables start in a posture
  /// (library posture, anchor finger) pairs anchors are drawn from: every finger of the
  /// postures that are grasps in themselves.
  std::vector<std::pair<std::uint32_t, std::uint32_t>> anchors_;
  /// Per anchor finger: the order in which the other fingers search for their contacts.
  std::vector<std::vector<std::uint32_t>> finger_orders_;
  /// The anchors' draw weights (empty: uniform) and their alias table.
  std::vector<double> anchor_weights_;
  AliasTable anchor_table_;
  /// The roll bins' weights (empty: uniform roll) and their alias table.
  std::vector<double> roll_weights_;
  AliasTable roll_table_;
  /// The object's principal axes, longest first (object frame), and the hand's finger row:
  /// the major axis of its fingers' mean library fingertip positions (palm frame), the thumb's
  /// left out.
  Eigen::Matrix3d object_axes_ = Eigen::Matrix3d::Identity();
  Eigen::Vector3d finger_row_ = Eigen::Vector3d::UnitX();
  /// The clearance proxies rigid with the palm (palm frame) and their radii.
  std::vector<Eigen::Vector3d> palm_proxies_;
  std::vector<double> palm_proxy_radii_;
  /// Per finger: its proxies' radii, and their centres (palm frame) per library sample,
  /// sample-major (sample k's at [k * count, (k + 1) * count)).
  std::vector<std::vector<double>> finger_proxy_radii_;
  std::vector<std::vector<Eigen::Vector3d>> finger_proxies_;
  /// Fingers are kept apart when the configurator keeps them apart (and the plan checks it).
  bool apart_ = false;
  /// Per finger: its proxies' radii, then its fingertip's.
  std::vector<std::vector<double>> finger_sphere_radii_;
  /// [f][g][i * spheres of g + j]: the squared distance under which sphere i of finger f and
  /// sphere j of finger g are too close, or negative for a pair never rejected (no gap to keep,
  /// or overlapping with every joint at zero: part of the hand's build).
  std::vector<std::vector<std::vector<double>>> pair_limits_;
  /// Per finger and library sample: the bounding sphere of its spheres (palm-frame centre,
  /// radius).
  std::vector<std::vector<Eigen::Vector4d>> finger_bounds_;

  /// The spheres of `finger`'s library `sample` (its link proxies, then its fingertip) with the
  /// palm at `palm`, written to and returned as `spheres`.
  const std::vector<Eigen::Vector3d>& finger_spheres(std::size_t finger, std::size_t sample,
                                                     const Eigen::Isometry3d& palm,
                                                     std::vector<Eigen::Vector3d>& spheres) const;
  /// Whether the spheres of `finger`'s library `sample` (its link proxies and its fingertip)
  /// with the palm at `palm` keep clear of those of the fingers chosen so far in the scratch
  /// (up to clearance_slack, with finger_gap). May overwrite the scratch's sphere buffer.
  bool apart(std::size_t finger, std::size_t sample, const Eigen::Isometry3d& palm,
             StageScratch& scratch) const;
  /// Records in the scratch `finger`'s library `sample`, whose `spheres` (object frame) the
  /// palm at `palm` gives, as chosen: later fingers keep apart from it.
  void choose(std::size_t finger, std::size_t sample, const Eigen::Isometry3d& palm,
              const std::vector<Eigen::Vector3d>& spheres, StageScratch& scratch) const;
  /// Whether sphere proxies at `centers` (already in the object frame) with `radii` are clear
  /// of the object up to clearance_slack.
  bool clear(std::span<const Eigen::Vector3d> centers, std::span<const double> radii) const;
};

}  // namespace graspmap
