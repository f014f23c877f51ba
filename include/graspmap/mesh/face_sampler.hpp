#pragma once

#include <cstddef>
#include <vector>

#include "graspmap/core/alias_table.hpp"
#include "graspmap/core/random.hpp"
#include "graspmap/mesh/triangle_mesh.hpp"

namespace graspmap {

/// Draws face indices of one mesh from some distribution. Implementations are immutable after
/// construction and safe to share between threads (the caller owns the Rng).
class FaceSampler {
 public:
  virtual ~FaceSampler() = default;
  virtual std::size_t sample(Rng& rng) const = 0;
  virtual double probability(std::size_t face) const = 0;
  virtual std::size_t num_faces() const = 0;
};

/// Every face equally likely (the paper's original planner).
class UniformFaceSampler final : public FaceSampler {
 public:
  explicit UniformFaceSampler(std::size_t num_faces);
  explicit UniformFaceSampler(const TriangleMesh& mesh) : UniformFaceSampler(mesh.num_faces()) {}
  std::size_t sample(Rng& rng) const override { return rng.below(num_faces_); }
  double probability(std::size_t) const override { return 1.0 / static_cast<double>(num_faces_); }
  std::size_t num_faces() const override { return num_faces_; }

 private:
  std::size_t num_faces_;
};

/// Faces drawn with probability proportional to an arbitrary non-negative weight (alias method).
class WeightedFaceSampler : public FaceSampler {
 public:
  explicit WeightedFaceSampler(const std::vector<double>& weights) : table_(weights) {}
  std::size_t sample(Rng& rng) const override { return table_.sample(rng); }
  double probability(std::size_t face) const override { return table_.probability(face); }
  std::size_t num_faces() const override { return table_.size(); }

 private:
  AliasTable table_;
};

/// Faces drawn proportionally to their area: with a uniform point on the face, a uniform point on
/// the surface.
class AreaWeightedFaceSampler final : public WeightedFaceSampler {
 public:
  explicit AreaWeightedFaceSampler(const TriangleMesh& mesh) : WeightedFaceSampler(mesh.areas()) {}
};

/// `count` points uniform over the surface (area-weighted), deterministic for a given rng state.
std::vector<SurfacePoint> sample_surface(const TriangleMesh& mesh, std::size_t count, Rng& rng);

}  // namespace graspmap
