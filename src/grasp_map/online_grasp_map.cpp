#include "graspmap/grasp_map/online_grasp_map.hpp"

#include "graspmap/core/error.hpp"
#include "graspmap/grasp_map/grasp_map_builder.hpp"
#include "graspmap/grasp_map/grasp_map_file.hpp"

namespace graspmap {

SwitchableFaceSampler::SwitchableFaceSampler(std::shared_ptr<const FaceSampler> initial)
    : current_(std::move(initial)) {
  if (!current_) throw InputError("a switchable face sampler needs a sampler");
}

void SwitchableFaceSampler::set(std::shared_ptr<const FaceSampler> next) {
  if (!next || next->num_faces() != current_->num_faces())
    throw InputError("a switchable face sampler's replacement must sample the same faces");
  current_ = std::move(next);
}

OnlineGraspMap::OnlineGraspMap(GraspMap map, std::shared_ptr<const TriangleMesh> mesh,
                               OnlineGraspMapOptions options)
    : map_(std::move(map)), mesh_(std::move(mesh)), options_(std::move(options)) {
  if (!mesh_) throw InputError("an online grasp map needs its mesh");
  snapshot();  // refuses a seed the map already holds, before any planning
  sampler_ = std::make_shared<SwitchableFaceSampler>(
      std::make_shared<const GraspMapSampler>(map_, *mesh_, options_.sampler));
}

void OnlineGraspMap::learn(const PlannerRound& round) {
  for (const std::vector<std::size_t>& faces : round.candidate_faces)
    if (!faces.empty()) map_.add_candidate(faces);
  std::vector<std::size_t> faces;
  for (const Grasp& grasp : round.grasps) {
    faces.clear();
    for (const Contact& contact : grasp.contacts) faces.push_back(contact.face);
    map_.add_grasp(faces, grasp.quality);
  }
  attempts_ = round.first_attempt + round.candidate_faces.size();
  grasps_ += round.grasps.size();
  sampler_->set(std::make_shared<const GraspMapSampler>(map_, *mesh_, options_.sampler));
  if (options_.checkpoint_grasps > 0 && !options_.file.empty() &&
      grasps_ - saved_grasps_ >= options_.checkpoint_grasps) {
    save_grasp_map(snapshot(), options_.file);
    saved_grasps_ = grasps_;
  }
}

GraspMap OnlineGraspMap::snapshot() const {
  GraspMap recorded = map_;
  recorded.add_run({options_.seed, attempts_, grasps_, true});
  return recorded;
}

GraspMap OnlineGraspMap::finish() {
  GraspMap recorded = snapshot();
  if (!options_.file.empty()) save_grasp_map(recorded, options_.file);
  saved_grasps_ = grasps_;
  return recorded;
}

std::unique_ptr<OnlineGraspMap> open_online_grasp_map(
    const std::filesystem::path& file, const PlanningContext& context, std::uint64_t seed,
    std::uint64_t checkpoint_grasps,
    const std::function<GraspMapSamplerOptions(const std::optional<GraspMapSamplerOptions>&)>&
        sampler) {
  std::error_code ec;
  const bool exists = std::filesystem::exists(file, ec) || ec;  // unreadable: let loading say why
  GraspMap start = exists ? load_grasp_map_for(file, context)
                          : GraspMap(*context.mesh, grasp_map_parameters(context));
  OnlineGraspMapOptions options;
  options.sampler = sampler(start.tuned_sampler());
  options.seed = seed;
  options.file = file;
  options.checkpoint_grasps = checkpoint_grasps;
  try {
    return std::make_unique<OnlineGraspMap>(std::move(start), context.mesh, options);
  } catch (const InputError& e) {
    throw FileError(file.string(), std::string(e.what()) + " (learn with another seed)");
  }
}

}  // namespace graspmap
