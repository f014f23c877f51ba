#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "graspmap/grasp_map/grasp_map_sampler_options.hpp"
#include "graspmap/mesh/triangle_mesh.hpp"

namespace graspmap {

/// The planner settings a grasp map was built with. Two maps can only be merged, and a map only
/// used, when these agree: statistics of different hands or friction models do not add up.
struct GraspMapParameters {
  std::string hand_name;
  std::uint64_t hand_fingerprint = 0;  ///< HandModel::fingerprint()
  double mu = 0.5;
  int friction_edges = 8;
  std::string metric = "ows";  ///< "ows" or "epsilon"
  std::string gws = "l1";      ///< the quality's grasp wrench space, "l1" or "linf"
  std::string ows = "cone";    ///< its object wrench space, "cone" or "normal"

  bool operator==(const GraspMapParameters&) const = default;
  /// The first difference to `other` in words ("mu 0.5 vs 0.7"), empty when equal.
  std::string difference(const GraspMapParameters& other) const;
};

/// One planner run folded into a map: its seed, the attempts it made, the grasps it added and
/// whether it was a learning run (`plan --map --learn`: its sampler was the map itself, updated
/// between rounds) rather than an offline build.
struct GraspMapRun {
  std::uint64_t seed = 0;
  std::uint64_t attempts = 0;
  /// 0 for runs read from files before format 3 (which did not record it).
  std::uint64_t grasps = 0;
  bool learning = false;
  bool operator==(const GraspMapRun&) const = default;
};

/// The mesh a map's mesh was simplified from (mesh/mesh_simplification.hpp, `map build
/// --simplify`): its faces are not the original's, so the map is for the same simplified copy.
struct SimplifiedFrom {
  std::uint64_t mesh_hash = 0;  ///< TriangleMesh::content_hash() of the original
  std::uint64_t num_faces = 0;  ///< the original's faces
  bool operator==(const SimplifiedFrom&) const = default;
};

/// Per-face statistics of accepted grasps (the paper's grasp map, section 2.2).
///
/// For every face: in how many accepted grasps it took part (a face touched by two fingers of
/// one grasp counts once), the minimum, maximum and mean quality of those grasps, and in how many
/// drawn candidates it took part (again once per candidate), so frequency / candidates is the
/// fraction of the face's candidates that became grasps.
///
/// Every statistic is exactly order independent: counts are integers, min and max are exact, and
/// the quality sum is kept in fixed point (quality * 2^32 rounded to an int64 per grasp), so
/// adding grasps one by one, in any order, in several runs or by merging maps gives the same map
/// bit for bit. The mean quality is that sum / 2^32 / frequency (within 2^-33 of the exact mean).
///
/// A map is tied to its mesh by TriangleMesh::content_hash() and to its GraspMapParameters.
class GraspMap {
 public:
  /// Fixed-point scale of the quality sums.
  static constexpr double kQualityScale = 4294967296.0;  // 2^32

  GraspMap() = default;
  /// An empty map (all statistics zero) of a mesh.
  GraspMap(const TriangleMesh& mesh, GraspMapParameters parameters);
  /// An empty map from its stored identity (used when loading).
  GraspMap(std::size_t num_faces, std::uint64_t mesh_hash, GraspMapParameters parameters);

  /// Folds in one accepted grasp: the faces its contacts lie on and its quality (finite, >= 0).
  /// InputError on a face out of range, a bad quality or a quality sum that would overflow.
  void add_grasp(std::span<const std::size_t> faces, double quality);
  /// Folds in one drawn candidate (accepted or not): the faces its contacts were sampled on.
  void add_candidate(std::span<const std::size_t> faces);
  /// Records a planner run; InputError when the map already holds a run with this seed (its
  /// grasps would be counted twice).
  void add_run(const GraspMapRun& run);

  /// Adds `other`'s statistics and runs. InputError when the maps belong to different meshes or
  /// parameters, or share a seed.
  void merge(const GraspMap& other);

  /// Sampler parameters tuned for this map (`map tune`), which `plan --map` uses unless options
  /// override them; empty for a map never tuned. A merge drops them (the statistics they were
  /// tuned on change); learning keeps them.
  const std::optional<GraspMapSamplerOptions>& tuned_sampler() const { return tuned_sampler_; }
  /// InputError when the options are invalid.
  void set_tuned_sampler(std::optional<GraspMapSamplerOptions> options);

  /// The original mesh, when this map was built on a simplified copy of it (a merge keeps it;
  /// maps of different provenance do not merge).
  const std::optional<SimplifiedFrom>& simplified_from() const { return simplified_from_; }
  void set_simplified_from(std::optional<SimplifiedFrom> original) { simplified_from_ = original; }
  /// InputError unless this map was built for `mesh` (same face count and content hash); for a
  /// map built on a simplified copy of `mesh`, the message says so and how to use the map.
  void check_mesh(const TriangleMesh& mesh) const;

  std::size_t num_faces() const { return frequency_.size(); }
  std::uint64_t mesh_hash() const { return mesh_hash_; }
  const GraspMapParameters& parameters() const { return parameters_; }
  /// Runs in increasing seed order.
  const std::vector<GraspMapRun>& runs() const { return runs_; }
  std::uint64_t grasps() const { return grasps_; }
  std::uint64_t candidates() const { return candidate_total_; }
  std::uint64_t attempts() const;
  /// Grasps of the learning runs (GraspMapRun::learning).
  std::uint64_t learned_grasps() const;

  const std::vector<std::uint64_t>& frequency() const { return frequency_; }
  const std::vector<std::uint64_t>& face_candidates() const { return face_candidates_; }
  /// 0 for a face in no grasp.
  const std::vector<double>& min_quality() const { return min_quality_; }
  const std::vector<double>& max_quality() const { return max_quality_; }
  /// Sum of quantised qualities (quality * kQualityScale, rounded) per face.
  const std::vector<std::int64_t>& quality_sum_fixed() const { return quality_sum_fixed_; }
  /// 0 for a face in no grasp.
  double mean_quality(std::size_t face) const;
  std::vector<double> mean_quality() const;
  /// Fraction of faces that took part in at least one grasp.
  double coverage() const;

  /// Restores stored statistics (for the file reader); InputError when they are inconsistent
  /// (lengths, min > max, negative or non-finite qualities, statistics on a face of no grasp).
  void restore(std::uint64_t grasps, std::uint64_t candidates, std::vector<GraspMapRun> runs,
               std::vector<std::uint64_t> frequency, std::vector<std::uint64_t> face_candidates,
               std::vector<double> min_quality, std::vector<double> max_quality,
               std::vector<std::int64_t> quality_sum_fixed);

  bool operator==(const GraspMap&) const = default;

 private:
  void check_face(std::size_t face) const;

  std::uint64_t mesh_hash_ = 0;
  GraspMapParameters parameters_;
  std::vector<GraspMapRun> runs_;
  std::uint64_t grasps_ = 0;
  std::uint64_t candidate_total_ = 0;
  std::vector<std::uint64_t> frequency_;
  std::vector<std::uint64_t> face_candidates_;
  std::vector<double> min_quality_;
  std::vector<double> max_quality_;
  std::vector<std::int64_t> quality_sum_fixed_;
  std::optional<GraspMapSamplerOptions> tuned_sampler_;
  std::optional<SimplifiedFrom> simplified_from_;
};

/// The quantised quality that GraspMap sums: round(quality * kQualityScale).
std::int64_t quantize_quality(double quality);

}  // namespace graspmap
