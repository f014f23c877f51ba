#include "graspmap/planner/stages.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <numeric>

#include "graspmap/core/error.hpp"
#include "graspmap/wrench/prefilter.hpp"

namespace graspmap {

ContactGenerationStage::ContactGenerationStage(std::shared_ptr<const TriangleMesh> mesh,
                                               std::shared_ptr<const FaceSampler> sampler,
                                               std::size_t fingers)
    : mesh_(std::move(mesh)), sampler_(std::move(sampler)), fingers_(fingers) {
  if (!mesh_ || !sampler_) throw InputError("contact generation needs a mesh and a face sampler");
  if (sampler_->num_faces() != mesh_->num_faces())
    throw InputError("the face sampler was made for another mesh (" +
                     std::to_string(sampler_->num_faces()) + " faces, the mesh has " +
                     std::to_string(mesh_->num_faces()) + ")");
  if (fingers_ == 0) throw InputError("a grasp needs at least one finger");
}

bool ContactGenerationStage::process(GraspCandidate& candidate, StageScratch*, Rng& rng) const {
  candidate.contacts.resize(fingers_);
  for (Contact& contact : candidate.contacts) {
    contact.face = sampler_->sample(rng);
    contact.point = mesh_->sample_point(contact.face, rng);
    contact.normal = mesh_->normal(contact.face);
  }
  return true;
}

bool ConeAnglePrefilterStage::process(GraspCandidate& candidate, StageScratch*, Rng&) const {
  return passes_cone_angle_test(candidate.contacts, mu_);
}

HandPairPrefilterStage::HandPairPrefilterStage(std::shared_ptr<const FingerPairFilter> pairs,
                                               const FingerAssignment& options)
    : pairs_(std::move(pairs)) {
  if (!pairs_) throw InputError("the hand prefilter needs a finger pair filter");
  assignments_ = finger_assignments(pairs_->fingers(), options);
}

bool HandPairPrefilterStage::process(GraspCandidate& candidate, StageScratch*, Rng&) const {
  candidate.open_assignments.clear();
  pairs_->admitted_orders(candidate.contacts, assignments_, candidate.open_assignments);
  candidate.assignments_screened = true;
  return !candidate.open_assignments.empty();
}

QualityMetric parse_quality_metric(const std::string& name) {
  if (name == "ows") return QualityMetric::Ows;
  if (name == "epsilon") return QualityMetric::Epsilon;
  throw InputError("unknown quality metric '" + name + "' (use ows or epsilon)");
}

std::string to_string(QualityMetric metric) {
  return metric == QualityMetric::Ows ? "ows" : "epsilon";
}

namespace {

struct QualityScratch final : StageScratch {
  QualityWorkspace workspace;
};

double metric_value(const QualityResult& result, QualityMetric metric) {
  return metric == QualityMetric::Ows ? result.ows : result.epsilon;
}

void require_metric(const QualityEvaluator& evaluator, QualityMetric metric) {
  const Metrics& metrics = evaluator.options().metrics;
  if ((metric == QualityMetric::Ows && !metrics.ows) ||
      (metric == QualityMetric::Epsilon && !metrics.epsilon))
    throw InputError("the quality evaluator does not compute the planner's metric " +
                     to_string(metric));
}

}  // namespace

std::unique_ptr<StageScratch> ForceClosureStage::make_scratch() const {
  return std::make_unique<QualityScratch>();
}

bool ForceClosureStage::process(GraspCandidate& candidate, StageScratch* scratch, Rng&) const {
  return evaluator_->force_closure(candidate.contacts,
                                   static_cast<QualityScratch*>(scratch)->workspace);
}

std::unique_ptr<StageScratch> QualityStage::make_scratch() const {
  require_metric(*evaluator_, metric_);
  return std::make_unique<QualityScratch>();
}

bool QualityStage::process(GraspCandidate& candidate, StageScratch* scratch, Rng&) const {
  auto& workspace = static_cast<QualityScratch*>(scratch)->workspace;
  candidate.nominal = evaluator_->evaluate(candidate.contacts, workspace);
  if (!candidate.nominal.force_closure) return false;
  candidate.quality = metric_value(candidate.nominal, metric_);
  double robust = candidate.quality;
  const std::size_t fingers = candidate.contacts.size();
  const std::span<const Contact> perturbed = candidate.perturbed;
  for (std::size_t start = 0; fingers > 0 && start + fingers <= perturbed.size();
       start += fingers) {
    const QualityResult result = evaluator_->evaluate(perturbed.subspan(start, fingers), workspace);
    if (!result.force_closure) return false;
    robust = std::min(robust, metric_value(result, metric_));
  }
  candidate.robust_quality = robust;
  return true;
}

RobustnessStage::RobustnessStage(std::shared_ptr<const QualityEvaluator> evaluator,
                                 std::shared_ptr<const SurfaceLocator> locator,
                                 RobustnessOptions options)
    : evaluator_(std::move(evaluator)), locator_(std::move(locator)), options_(options) {
  if (!(options_.radius >= 0.0) || !std::isfinite(options_.radius))
    throw InputError("the robustness radius must be a finite number >= 0");
  if (options_.samples < 0) throw InputError("robustness samples must be >= 0");
}

std::unique_ptr<StageScratch> RobustnessStage::make_scratch() const {
  return std::make_unique<QualityScratch>();
}

bool RobustnessStage::process(GraspCandidate& candidate, StageScratch* scratch, Rng& rng) const {
  auto& workspace = static_cast<QualityScratch*>(scratch)->workspace;
  const TriangleMesh& mesh = locator_->mesh();
  const std::size_t fingers = candidate.contacts.size();
  candidate.perturbed.clear();
  for (int s = 0; s < options_.samples; ++s) {
    const std::size_t start = candidate.perturbed.size();
    candidate.perturbed.insert(candidate.perturbed.end(), candidate.contacts.begin(),
                               candidate.contacts.end());
    const std::span<Contact> sample(candidate.perturbed.data() + start, fingers);
    for (Contact& contact : sample) {
      // Uniform in the tangent disc of radius r, then back onto the surface (the nearest surface
      // point to the offset point, which on a flat patch is the offset point itself).
      const Eigen::Vector3d& n = contact.normal;
      const Eigen::Vector3d t1 = n.unitOrthogonal();
      const Eigen::Vector3d t2 = n.cross(t1);
      const double angle = 2.0 * std::numbers::pi * rng.uniform();
      const double length = options_.radius * std::sqrt(rng.uniform());
      const Eigen::Vector3d moved =
          contact.point + length * (std::cos(angle) * t1 + std::sin(angle) * t2);
      const SurfacePoint surface = locator_->closest(moved);
      contact.point = surface.point;
      contact.face = surface.face;
      contact.normal = mesh.normal(surface.face);
    }
    if (!evaluator_->force_closure(sample, workspace)) return false;
  }
  return true;
}

namespace {
struct ConfigurationScratch final : StageScratch {
  ConfiguratorScratch scratch;
  std::vector<Contact> assigned;
  std::vector<std::unique_ptr<StageScratch>> checks;  ///< one per configuration check
  std::vector<std::uint8_t> rejected;  ///< per check: rejected a configuration of this candidate
  std::vector<std::uint16_t> admitted;
  std::vector<std::pair<double, std::uint16_t>> ranked;  ///< (-score, assignment)
};
struct CollisionStageScratch final : StageScratch {
  CollisionScratch scratch;
};

void assign(const std::vector<Contact>& drawn, const std::vector<std::size_t>& order,
            std::vector<Contact>& assigned) {
  assigned.resize(order.size());
  for (std::size_t finger = 0; finger < order.size(); ++finger)
    assigned[finger] = drawn[order[finger]];
}
}  // namespace

std::vector<std::vector<std::size_t>> finger_assignments(std::size_t fingers,
                                                         const FingerAssignment& options) {
  std::vector<std::size_t> order(fingers);
  std::iota(order.begin(), order.end(), 0);
  std::vector<std::vector<std::size_t>> all = {order};
  if (!options.search || fingers > options.max_search_fingers) return all;
  while (std::next_permutation(order.begin(), order.end())) all.push_back(order);
  return all;
}

CollisionCheck::CollisionCheck(std::shared_ptr<const HandObjectCollision> collision)
    : collision_(std::move(collision)) {
  if (!collision_) throw InputError("the collision check needs a collision model");
}

std::unique_ptr<StageScratch> CollisionCheck::make_scratch() const {
  return std::make_unique<CollisionStageScratch>();
}

bool CollisionCheck::accept(const HandConfiguration& configuration, StageScratch* scratch) const {
  return !collision_->in_collision(configuration,
                                   static_cast<CollisionStageScratch*>(scratch)->scratch);
}

SelfCollisionCheck::SelfCollisionCheck(std::shared_ptr<const HandSelfCollision> collision)
    : collision_(std::move(collision)) {
  if (!collision_) throw InputError("the self-collision check needs a self-collision model");
}

std::unique_ptr<StageScratch> SelfCollisionCheck::make_scratch() const {
  return std::make_unique<CollisionStageScratch>();
}

bool SelfCollisionCheck::accept(const HandConfiguration& configuration,
                                StageScratch* scratch) const {
  return !collision_->in_collision(configuration,
                                   static_cast<CollisionStageScratch*>(scratch)->scratch);
}

HandConfigurationStage::HandConfigurationStage(std::shared_ptr<const HandConfigurator> configurator,
                                               FingerAssignment options, ConfigurationChecks checks,
                                               std::shared_ptr<const FingerPairFilter> pairs)
    : configurator_(std::move(configurator)),
      options_(options),
      checks_(std::move(checks)),
      pairs_(std::move(pairs)),
      assignments_(finger_assignments(configurator_->hand().num_fingers(), options)) {
  if (options_.max_configurations < 1) throw InputError("max_configurations must be at least 1");
  for (const auto& check : checks_)
    if (!check) throw InputError("a configuration check is missing");
  if (2 * checks_.size() > kMaxStageCounters)
    throw InputError("the hand configuration takes at most " +
                     std::to_string(kMaxStageCounters / 2) + " configuration checks");
}

std::unique_ptr<StageScratch> HandConfigurationStage::make_scratch() const {
  auto state = std::make_unique<ConfigurationScratch>();
  for (const auto& check : checks_) state->checks.push_back(check->make_scratch());
  state->rejected.resize(checks_.size());
  return state;
}

std::vector<std::string> HandConfigurationStage::counters() const {
  std::vector<std::string> names;
  for (const auto& check : checks_) names.push_back(check->name() + "_rejected");
  for (const auto& check : checks_) names.push_back(check->name() + "_lost");
  return names;
}

std::optional<HandConfiguration> HandConfigurationStage::configure(
    std::span<const Contact> contacts, GraspCandidate& candidate, StageScratch* scratch,
    Rng& rng) const {
  auto& state = *static_cast<ConfigurationScratch*>(scratch);
  std::function<bool(const HandConfiguration&)> accept;
  if (!checks_.empty())
    accept = [&](const HandConfiguration& configuration) {
      for (std::size_t c = 0; c < checks_.size(); ++c) {
        if (checks_[c]->accept(configuration, state.checks[c].get())) continue;
        ++candidate.stage_counters[c];
        state.rejected[c] = 1;
        return false;
      }
      return true;
    };
  if (candidate.hand_start)
    return configurator_->configure_from(contacts, *candidate.hand_start, state.scratch, accept);
  return configurator_->configure(contacts, state.scratch, rng, accept);
}

// The candidate's outcome, and the "_lost" counters of the checks that rejected one of its
// configurations when it got none.
bool HandConfigurationStage::configured(GraspCandidate& candidate, StageScratch* scratch) const {
  auto& state = *static_cast<ConfigurationScratch*>(scratch);
  const bool ok = candidate.hand.has_value();
  for (std::size_t c = 0; c < checks_.size(); ++c) {
    if (!ok && state.rejected[c]) ++candidate.stage_counters[checks_.size() + c];
    state.rejected[c] = 0;
  }
  return ok;
}

bool HandConfigurationStage::process(GraspCandidate& candidate, StageScratch* scratch,
                                     Rng& rng) const {
  auto& state = *static_cast<ConfigurationScratch*>(scratch);
  // Assigned already: proposed with the posture that nearly takes it.
  if (candidate.hand_start) {
    candidate.hand = configure(candidate.contacts, candidate, scratch, rng);
    return configured(candidate, scratch);
  }
  if (pairs_) {
    // Rank the assignments the pair tables admit by how typical their pair features are for
    // the hand; ties keep the drawn order (stable sort), so the result is deterministic.
    const std::vector<std::uint16_t>* open = &candidate.open_assignments;
    if (!candidate.assignments_screened) {
      state.admitted.clear();
      pairs_->admitted_orders(candidate.contacts, assignments_, state.admitted);
      open = &state.admitted;
    }
    state.ranked.clear();
    for (const std::uint16_t k : *open) {
      assign(candidate.contacts, assignments_[k], state.assigned);
      state.ranked.emplace_back(-pairs_->score(state.assigned), k);
    }
    std::stable_sort(state.ranked.begin(), state.ranked.end(),
                     [](const auto& a, const auto& b) { return a.first < b.first; });
    const std::size_t tries =
        std::min(state.ranked.size(), static_cast<std::size_t>(options_.max_configurations));
    for (std::size_t t = 0; t < tries; ++t) {
      assign(candidate.contacts, assignments_[state.ranked[t].second], state.assigned);
      candidate.hand = configure(state.assigned, candidate, scratch, rng);
      if (candidate.hand) {
        candidate.contacts.swap(state.assigned);
        break;
      }
    }
    return configured(candidate, scratch);
  }
  int configurations = 0;
  for (const auto& order : assignments_) {
    assign(candidate.contacts, order, state.assigned);
    if (assignments_.size() > 1 &&
        !configurator_->estimate_palm_pose(state.assigned, state.scratch))
      continue;
    candidate.hand = configure(state.assigned, candidate, scratch, rng);
    if (candidate.hand) {
      candidate.contacts.swap(state.assigned);
      break;
    }
    if (++configurations >= options_.max_configurations) break;
  }
  return configured(candidate, scratch);
}

}  // namespace graspmap
