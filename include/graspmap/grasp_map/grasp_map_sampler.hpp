#pragma once

#include <cstddef>
#include <filesystem>
#include <memory>
#include <vector>

#include "graspmap/grasp_map/grasp_map.hpp"
#include "graspmap/grasp_map/grasp_map_sampler_options.hpp"
#include "graspmap/mesh/face_sampler.hpp"
#include "graspmap/mesh/triangle_mesh.hpp"

namespace graspmap {

/// The normalised features f(face) of GraspMapSamplerOptions, each in [0, 1].
struct FaceFeatures {
  std::vector<double> max_quality;
  std::vector<double> frequency;
  std::vector<double> mean_quality;
};
FaceFeatures face_features(const GraspMap& map, const TriangleMesh& mesh,
                           const GraspMapSamplerOptions& options);

/// Area-weighted mean of `values` over each face's `rings`-ring neighbourhood (faces sharing a
/// vertex with the previous ring), the face itself included.
std::vector<double> smooth_over_rings(const TriangleMesh& mesh, const std::vector<double>& values,
                                      int rings);

/// The probabilities p(face) of GraspMapSamplerOptions (sum 1, each >= floor / faces).
/// `temperature`, when given, receives the temperature the perplexity bound chose (1 when the
/// bound is off or already met).
std::vector<double> grasp_map_probabilities(const GraspMap& map, const TriangleMesh& mesh,
                                            const GraspMapSamplerOptions& options = {},
                                            double* temperature = nullptr);

/// exp(-sum p log p) of a distribution (terms with p = 0 count 0).
double perplexity(const std::vector<double>& probabilities);

/// Draws faces from grasp_map_probabilities in O(1) per draw (alias method, built once).
/// Immutable and shareable between threads like every FaceSampler.
class GraspMapSampler final : public WeightedFaceSampler {
 public:
  /// InputError when the map belongs to another mesh or the options are invalid.
  GraspMapSampler(const GraspMap& map, const TriangleMesh& mesh,
                  const GraspMapSamplerOptions& options = {});
};

/// Loads a map file and builds its sampler for `mesh` (FileError when the map is of another mesh).
std::shared_ptr<const GraspMapSampler> load_grasp_map_sampler(
    const std::filesystem::path& map_file, const TriangleMesh& mesh,
    const GraspMapSamplerOptions& options = {});

}  // namespace graspmap
