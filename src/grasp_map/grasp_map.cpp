#include "graspmap/grasp_map/grasp_map.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "graspmap/core/error.hpp"
#include "graspmap/core/fnv1a.hpp"

namespace graspmap {

namespace {

// Faces of one grasp or candidate, each once (a hand has a handful of fingers, so sorting a copy
// is cheaper than any set).
std::vector<std::size_t> distinct_faces(std::span<const std::size_t> faces) {
  std::vector<std::size_t> unique(faces.begin(), faces.end());
  std::sort(unique.begin(), unique.end());
  unique.erase(std::unique(unique.begin(), unique.end()), unique.end());
  return unique;
}

}  // namespace

std::string GraspMapParameters::difference(const GraspMapParameters& other) const {
  std::ostringstream out;
  if (hand_name != other.hand_name)
    out << "hand '" << hand_name << "' vs '" << other.hand_name << "'";
  else if (hand_fingerprint != other.hand_fingerprint)
    out << "hand '" << hand_name << "' fingerprint " << hex16(hand_fingerprint) << " vs "
        << hex16(other.hand_fingerprint);
  else if (mu != other.mu)
    out << "mu " << mu << " vs " << other.mu;
  else if (friction_edges != other.friction_edges)
    out << "friction edges " << friction_edges << " vs " << other.friction_edges;
  else if (metric != other.metric)
    out << "metric " << metric << " vs " << other.metric;
  else if (gws != other.gws)
    out << "gws " << gws << " vs " << other.gws;
  else if (ows != other.ows)
    out << "ows " << ows << " vs " << other.ows;
  return out.str();
}

std::int64_t quantize_quality(double quality) {
  // 2^30 of quality still fits 2^62 after scaling; real qualities are below about 1.
  if (!std::isfinite(quality) || quality < 0.0 || quality > 1073741824.0)
    throw InputError("a grasp quality must be finite and in [0, 2^30], got " +
                     std::to_string(quality));
  return std::llround(quality * GraspMap::kQualityScale);
}

GraspMap::GraspMap(const TriangleMesh& mesh, GraspMapParameters parameters)
    : GraspMap(mesh.num_faces(), mesh.content_hash(), std::move(parameters)) {}

GraspMap::GraspMap(std::size_t num_faces, std::uint64_t mesh_hash, GraspMapParameters parameters)
    : mesh_hash_(mesh_hash),
      parameters_(std::move(parameters)),
      frequency_(num_faces, 0),
      face_candidates_(num_faces, 0),
      min_quality_(num_faces, 0.0),
      max_quality_(num_faces, 0.0),
      quality_sum_fixed_(num_faces, 0) {
  if (num_faces == 0) throw InputError("a grasp map needs a mesh with at least one face");
}

void GraspMap::check_face(std::size_t face) const {
  if (face >= num_faces())
    throw InputError("face " + std::to_string(face) + " is out of range for a grasp map of " +
                     std::to_string(num_faces()) + " faces");
}

void GraspMap::add_grasp(std::span<const std::size_t> faces, double quality) {
  if (faces.empty()) throw InputError("a grasp must touch at least one face");
  const std::int64_t fixed = quantize_quality(quality);
  const std::vector<std::size_t> unique = distinct_faces(faces);
  for (std::size_t face : unique) {
    check_face(face);
    std::int64_t sum = 0;
    if (__builtin_add_overflow(quality_sum_fixed_[face], fixed, &sum))
      throw InputError("the quality sum of face " + std::to_string(face) + " overflows");
  }
  for (std::size_t face : unique) {
    if (frequency_[face] == 0) {
      min_quality_[face] = max_quality_[face] = quality;
    } else {
      min_quality_[face] = std::min(min_quality_[face], quality);
      max_quality_[face] = std::max(max_quality_[face], quality);
    }
    ++frequency_[face];
    quality_sum_fixed_[face] += fixed;
  }
  ++grasps_;
}

void GraspMap::add_candidate(std::span<const std::size_t> faces) {
  const std::vector<std::size_t> unique = distinct_faces(faces);
  for (std::size_t face : unique) check_face(face);
  for (std::size_t face : unique) ++face_candidates_[face];
  ++candidate_total_;
}

void GraspMap::add_run(const GraspMapRun& run) {
  const auto at =
      std::lower_bound(runs_.begin(), runs_.end(), run,
                       [](const GraspMapRun& a, const GraspMapRun& b) { return a.seed < b.seed; });
  if (at != runs_.end() && at->seed == run.seed)
    throw InputError("the grasp map already holds a run with seed " + std::to_string(run.seed) +
                     ": its grasps would be counted twice");
  runs_.insert(at, run);
}

void GraspMap::set_tuned_sampler(std::optional<GraspMapSamplerOptions> options) {
  if (options) options->validate();
  tuned_sampler_ = std::move(options);
}

void GraspMap::merge(const GraspMap& other) {
  if (other.mesh_hash_ != mesh_hash_ || other.num_faces() != num_faces())
    throw InputError("cannot merge grasp maps of different meshes (mesh hash " + hex16(mesh_hash_) +
                     " with " + std::to_string(num_faces()) + " faces vs " +
                     hex16(other.mesh_hash_) + " with " + std::to_string(other.num_faces()) + ")");
  if (const std::string why = parameters_.difference(other.parameters_); !why.empty())
    throw InputError("cannot merge grasp maps built with different parameters: " + why);
  if (simplified_from_ != other.simplified_from_)
    throw InputError("cannot merge grasp maps simplified from different meshes");
  for (std::size_t f = 0; f < num_faces(); ++f) {
    std::int64_t sum = 0;
    if (__builtin_add_overflow(quality_sum_fixed_[f], other.quality_sum_fixed_[f], &sum))
      throw InputError("the quality sum of face " + std::to_string(f) + " overflows");
  }
  GraspMap merged = *this;
  for (const GraspMapRun& run : other.runs_) merged.add_run(run);  // refuses a shared seed
  for (std::size_t f = 0; f < num_faces(); ++f) {
    if (other.frequency_[f] > 0) {
      if (merged.frequency_[f] == 0) {
        merged.min_quality_[f] = other.min_quality_[f];
        merged.max_quality_[f] = other.max_quality_[f];
      } else {
        merged.min_quality_[f] = std::min(merged.min_quality_[f], other.min_quality_[f]);
        merged.max_quality_[f] = std::max(merged.max_quality_[f], other.max_quality_[f]);
      }
    }
    merged.frequency_[f] += other.frequency_[f];
    merged.face_candidates_[f] += other.face_candidates_[f];
    merged.quality_sum_fixed_[f] += other.quality_sum_fixed_[f];
  }
  merged.grasps_ += other.grasps_;
  merged.candidate_total_ += other.candidate_total_;
  merged.tuned_sampler_.reset();
  *this = std::move(merged);
}

void GraspMap::check_mesh(const TriangleMesh& mesh) const {
  const bool matches = mesh.num_faces() == num_faces() && mesh.content_hash() == mesh_hash_;
  if (simplified_from_ && !matches) {
    const std::string copy = "the grasp map was built on a copy of " +
                             std::to_string(simplified_from_->num_faces) + " faces simplified to " +
                             std::to_string(num_faces());
    if (simplified_from_->mesh_hash == mesh.content_hash())
      throw InputError(copy +
                       " from this mesh, not for this mesh itself: use it with the "
                       "--simplify (or --simplify-error) value it was built with");
    throw InputError(copy + " from another mesh (mesh hash " + hex16(simplified_from_->mesh_hash) +
                     ", this mesh " + hex16(mesh.content_hash()) + " with " +
                     std::to_string(mesh.num_faces()) + " faces)");
  }
  if (mesh.num_faces() != num_faces())
    throw InputError("the grasp map was built for a mesh of " + std::to_string(num_faces()) +
                     " faces, this mesh has " + std::to_string(mesh.num_faces()));
  if (mesh.content_hash() != mesh_hash_)
    throw InputError("the grasp map was built for another mesh (mesh hash " + hex16(mesh_hash_) +
                     ", this mesh " + hex16(mesh.content_hash()) + ")");
}

std::uint64_t GraspMap::learned_grasps() const {
  std::uint64_t total = 0;
  for (const GraspMapRun& run : runs_)
    if (run.learning) total += run.grasps;
  return total;
}

std::uint64_t GraspMap::attempts() const {
  std::uint64_t total = 0;
  for (const GraspMapRun& run : runs_) total += run.attempts;
  return total;
}

double GraspMap::mean_quality(std::size_t face) const {
  if (frequency_[face] == 0) return 0.0;
  return static_cast<double>(quality_sum_fixed_[face]) / kQualityScale /
         static_cast<double>(frequency_[face]);
}

std::vector<double> GraspMap::mean_quality() const {
  std::vector<double> means(num_faces());
  for (std::size_t f = 0; f < num_faces(); ++f) means[f] = mean_quality(f);
  return means;
}

double GraspMap::coverage() const {
  const auto used =
      std::count_if(frequency_.begin(), frequency_.end(), [](std::uint64_t n) { return n > 0; });
  return static_cast<double>(used) / static_cast<double>(num_faces());
}

void GraspMap::restore(std::uint64_t grasps, std::uint64_t candidates,
                       std::vector<GraspMapRun> runs, std::vector<std::uint64_t> frequency,
                       std::vector<std::uint64_t> face_candidates, std::vector<double> min_quality,
                       std::vector<double> max_quality,
                       std::vector<std::int64_t> quality_sum_fixed) {
  const std::size_t n = num_faces();
  if (frequency.size() != n || face_candidates.size() != n || min_quality.size() != n ||
      max_quality.size() != n || quality_sum_fixed.size() != n)
    throw InputError("per-face statistics do not have one value per face (" + std::to_string(n) +
                     ")");
  for (std::size_t f = 0; f < n; ++f) {
    const std::string where = "face " + std::to_string(f) + ": ";
    if (frequency[f] > grasps) throw InputError(where + "frequency exceeds the number of grasps");
    if (face_candidates[f] > candidates)
      throw InputError(where + "candidate count exceeds the number of candidates");
    if (frequency[f] == 0) {
      if (min_quality[f] != 0.0 || max_quality[f] != 0.0 || quality_sum_fixed[f] != 0)
        throw InputError(where + "quality statistics on a face of no grasp");
      continue;
    }
    if (!std::isfinite(min_quality[f]) || !std::isfinite(max_quality[f]) || min_quality[f] < 0.0 ||
        min_quality[f] > max_quality[f])
      throw InputError(where + "bad quality range");
    // Every quantised quality lies between those of the minimum and the maximum.
    const double count = static_cast<double>(frequency[f]);
    const double sum = static_cast<double>(quality_sum_fixed[f]);
    if (sum < count * (std::floor(min_quality[f] * kQualityScale) - 1.0) ||
        sum > count * (std::ceil(max_quality[f] * kQualityScale) + 1.0))
      throw InputError(where + "quality sum outside [frequency * min, frequency * max]");
  }
  GraspMap restored(n, mesh_hash_, parameters_);
  for (const GraspMapRun& run : runs) restored.add_run(run);
  restored.grasps_ = grasps;
  restored.candidate_total_ = candidates;
  restored.frequency_ = std::move(frequency);
  restored.face_candidates_ = std::move(face_candidates);
  restored.min_quality_ = std::move(min_quality);
  restored.max_quality_ = std::move(max_quality);
  restored.quality_sum_fixed_ = std::move(quality_sum_fixed);
  *this = std::move(restored);
}

}  // namespace graspmap
