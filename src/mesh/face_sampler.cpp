#include "graspmap/mesh/face_sampler.hpp"

#include "graspmap/core/error.hpp"

namespace graspmap {

UniformFaceSampler::UniformFaceSampler(std::size_t num_faces) : num_faces_(num_faces) {
  if (num_faces == 0) throw InputError("face sampler: the mesh has no faces");
}

std::vector<SurfacePoint> sample_surface(const TriangleMesh& mesh, std::size_t count, Rng& rng) {
  const AreaWeightedFaceSampler faces(mesh);
  std::vector<SurfacePoint> samples;
  samples.reserve(count);
  for (std::size_t i = 0; i < count; ++i) {
    const std::size_t f = faces.sample(rng);
    samples.push_back({mesh.sample_point(f, rng), f});
  }
  return samples;
}

}  // namespace graspmap
