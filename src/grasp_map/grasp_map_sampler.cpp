#include "graspmap/grasp_map/grasp_map_sampler.hpp"

#include <algorithm>
#include <cmath>

#include "graspmap/core/error.hpp"
#include "graspmap/grasp_map/grasp_map_file.hpp"

namespace graspmap {

namespace {

/// Divides by the largest value so features lie in [0, 1]; all zero stays all zero.
void normalise(std::vector<double>& values) {
  const double largest = values.empty() ? 0.0 : *std::max_element(values.begin(), values.end());
  if (largest <= 0.0) return;
  for (double& v : values) v /= largest;
}

/// The faces around each vertex, in compressed rows.
struct VertexFaces {
  std::vector<std::size_t> begin;  ///< per vertex, plus one past the end
  std::vector<std::size_t> faces;

  explicit VertexFaces(const TriangleMesh& mesh) : begin(mesh.num_vertices() + 1, 0) {
    for (const Face& face : mesh.faces())
      for (std::uint32_t v : face) ++begin[v + 1];
    for (std::size_t v = 0; v < mesh.num_vertices(); ++v) begin[v + 1] += begin[v];
    faces.resize(begin.back());
    std::vector<std::size_t> next(begin.begin(), begin.end() - 1);
    for (std::size_t f = 0; f < mesh.num_faces(); ++f)
      for (std::uint32_t v : mesh.face(f)) faces[next[v]++] = f;
  }
};

}  // namespace

GraspMapSamplerOptions GraspMapSamplerChoice::resolved(
    const std::optional<GraspMapSamplerOptions>& stored) const {
  GraspMapSamplerOptions result = stored.value_or(given);
  if (stored) {
    const auto apply = [&](Field field, auto member) {
      if (set & field) result.*member = given.*member;
    };
    apply(theta_max_quality, &GraspMapSamplerOptions::theta_max_quality);
    apply(theta_frequency, &GraspMapSamplerOptions::theta_frequency);
    apply(theta_mean_quality, &GraspMapSamplerOptions::theta_mean_quality);
    apply(frequency_feature, &GraspMapSamplerOptions::frequency_feature);
    apply(floor, &GraspMapSamplerOptions::floor);
    apply(min_perplexity, &GraspMapSamplerOptions::min_perplexity);
    apply(smoothing_rings, &GraspMapSamplerOptions::smoothing_rings);
    apply(min_support_perplexity, &GraspMapSamplerOptions::min_support_perplexity);
  }
  result.validate();
  return result;
}

void GraspMapSamplerOptions::validate() const {
  if (!std::isfinite(theta_max_quality) || !std::isfinite(theta_frequency) ||
      !std::isfinite(theta_mean_quality))
    throw InputError("grasp-map sampler weights (theta) must be finite");
  if (!(floor >= 0.0 && floor <= 1.0))
    throw InputError("the grasp-map sampler's floor probability must be in [0, 1], got " +
                     std::to_string(floor));
  if (!(min_perplexity >= 0.0 && min_perplexity <= 1.0))
    throw InputError("the grasp-map sampler's perplexity bound must be in [0, 1], got " +
                     std::to_string(min_perplexity));
  if (!(min_support_perplexity >= 0.0 && min_support_perplexity <= 1.0))
    throw InputError("the grasp-map sampler's support perplexity bound must be in [0, 1], got " +
                     std::to_string(min_support_perplexity));
  if (smoothing_rings < 0 || smoothing_rings > 64)
    throw InputError("smoothing rings must be in [0, 64], got " + std::to_string(smoothing_rings));
}

std::vector<double> smooth_over_rings(const TriangleMesh& mesh, const std::vector<double>& values,
                                      int rings) {
  if (values.size() != mesh.num_faces()) throw InputError("smoothing needs one value per face");
  if (rings <= 0) return values;
  const VertexFaces around(mesh);
  std::vector<std::size_t> seen(mesh.num_faces(), SIZE_MAX);  // the face whose ring saw it
  std::vector<std::size_t> region, frontier, next;
  std::vector<double> smoothed(values.size());
  for (std::size_t f = 0; f < mesh.num_faces(); ++f) {
    region.assign(1, f);
    frontier.assign(1, f);
    seen[f] = f;
    for (int ring = 0; ring < rings && !frontier.empty(); ++ring) {
      next.clear();
      for (std::size_t g : frontier)
        for (std::uint32_t v : mesh.face(g))
          for (std::size_t k = around.begin[v]; k < around.begin[v + 1]; ++k) {
            const std::size_t h = around.faces[k];
            if (seen[h] == f) continue;
            seen[h] = f;
            next.push_back(h);
          }
      region.insert(region.end(), next.begin(), next.end());
      frontier.swap(next);
    }
    double weighted = 0.0, area = 0.0;
    for (std::size_t g : region) {
      weighted += mesh.area(g) * values[g];
      area += mesh.area(g);
    }
    smoothed[f] = area > 0.0 ? weighted / area : values[f];
  }
  return smoothed;
}

FaceFeatures face_features(const GraspMap& map, const TriangleMesh& mesh,
                           const GraspMapSamplerOptions& options) {
  options.validate();
  map.check_mesh(mesh);
  const std::size_t n = map.num_faces();
  FaceFeatures features;
  features.max_quality = map.max_quality();
  features.mean_quality = map.mean_quality();
  features.frequency.resize(n);
  for (std::size_t f = 0; f < n; ++f) {
    const auto count = static_cast<double>(map.frequency()[f]);
    const bool per_area = options.frequency_feature == FrequencyFeature::PerUnitArea;
    features.frequency[f] = per_area ? (mesh.area(f) > 0.0 ? count / mesh.area(f) : 0.0) : count;
  }
  for (std::vector<double>* feature :
       {&features.max_quality, &features.frequency, &features.mean_quality}) {
    *feature = smooth_over_rings(mesh, *feature, options.smoothing_rings);
    normalise(*feature);
  }
  return features;
}

double perplexity(const std::vector<double>& probabilities) {
  double entropy = 0.0;
  for (double p : probabilities)
    if (p > 0.0) entropy -= p * std::log(p);
  return std::exp(entropy);
}

namespace {

/// (1 - floor) * softmax(logits / temperature) + floor / n.
std::vector<double> tempered(const std::vector<double>& logits, double temperature, double floor) {
  // Subtracting the largest logit keeps exp() in range whatever theta is.
  const double top = *std::max_element(logits.begin(), logits.end());
  std::vector<double> p(logits.size());
  double total = 0.0;
  for (std::size_t f = 0; f < logits.size(); ++f)
    total += p[f] = std::exp((logits[f] - top) / temperature);
  const double uniform = floor / static_cast<double>(logits.size());
  for (double& value : p) value = (1.0 - floor) * value / total + uniform;
  return p;
}

}  // namespace

std::vector<double> grasp_map_probabilities(const GraspMap& map, const TriangleMesh& mesh,
                                            const GraspMapSamplerOptions& options,
                                            double* temperature) {
  const FaceFeatures features = face_features(map, mesh, options);
  const std::size_t n = map.num_faces();
  std::vector<double> logits(n);
  for (std::size_t f = 0; f < n; ++f)
    logits[f] = options.theta_max_quality * features.max_quality[f] +
                options.theta_frequency * features.frequency[f] +
                options.theta_mean_quality * features.mean_quality[f];
  if (temperature) *temperature = 1.0;
  std::vector<double> p = tempered(logits, 1.0, options.floor);
  const auto support =
      static_cast<double>(std::count_if(map.frequency().begin(), map.frequency().end(),
                                        [](std::uint64_t grasps) { return grasps > 0; }));
  const double wanted = std::max(options.min_perplexity * static_cast<double>(n),
                                 options.min_support_perplexity * support);
  if (perplexity(p) >= wanted) return p;
  // Bisection on log T in [0, 40]: at T = e^40 the logits (at most |theta|_1 apart) are equal
  // to well below double precision, so the distribution is uniform and meets any bound <= 1.
  // A fixed number of steps keeps the result a pure function of the map and options.
  double low = 0.0, high = 40.0;
  for (int step = 0; step < 60; ++step) {
    const double middle = 0.5 * (low + high);
    (perplexity(tempered(logits, std::exp(middle), options.floor)) >= wanted ? high : low) = middle;
  }
  if (temperature) *temperature = std::exp(high);
  return tempered(logits, std::exp(high), options.floor);
}

GraspMapSampler::GraspMapSampler(const GraspMap& map, const TriangleMesh& mesh,
                                 const GraspMapSamplerOptions& options)
    : WeightedFaceSampler(grasp_map_probabilities(map, mesh, options)) {}

std::shared_ptr<const GraspMapSampler> load_grasp_map_sampler(
    const std::filesystem::path& map_file, const TriangleMesh& mesh,
    const GraspMapSamplerOptions& options) {
  const GraspMap map = load_grasp_map(map_file, mesh);
  return std::make_shared<const GraspMapSampler>(map, mesh, options);
}

}  // namespace graspmap
