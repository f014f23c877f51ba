#pragma once

// The grasp-map sampler's parameters: set by hand, or tuned per map (`map tune`) and stored in
// the map file.

#include <optional>

namespace graspmap {

/// How a face's grasp frequency enters the sampler's features.
enum class FrequencyFeature {
  /// Grasps the face took part in. The planner's original sampler draws faces uniformly, so this
  /// estimates the face's chance of yielding a grasp when it is drawn: what a face sampler needs.
  Absolute,
  /// Grasps per unit area: the density on the surface (what the mug test compares); it favours
  /// small faces, since with uniform face sampling small faces are hit as often as large ones.
  PerUnitArea,
};

/// The biased distribution of section 2.3 in the Boltzmann form of Zucker, Kuffner and Bagnell:
/// p(face) = (1 - floor) * exp(theta . f(face)) / Z + floor / faces.
///
/// Defaults by measurement (docs/BENCHMARKS.md): `bench_graspmap --theta-sweep mug` found 8 / 8 / 8
/// with a 0.05 floor the fastest setting whose mean quality was among the best; neither feature
/// alone came close (the paper's point), and adding the mean quality helped most. Measured again
/// with the perplexity bound on, at the paper's 1,000 grasps per planner ("Sampler weights at the
/// paper's scale"), the mean quality's weight doubled raised the quality and the palm-pose
/// clusters of every map tried for 6-10 % more attempts with 300-grasp maps. When the bound
/// tempers the distribution only the thetas' ratios matter, not their scale.
struct GraspMapSamplerOptions {
  /// Weight of the face's maximum quality, normalised to [0, 1] by the largest over the mesh.
  double theta_max_quality = 8.0;
  /// Weight of the face's frequency, normalised to [0, 1] by the largest over the mesh.
  double theta_frequency = 8.0;
  /// Weight of the face's mean quality (normalised the same way); 0 leaves it out. The maximum
  /// grows with the grasps a face took part in, the mean does not: the mean weighs quality
  /// without favouring the faces the map saw most.
  double theta_mean_quality = 16.0;
  FrequencyFeature frequency_feature = FrequencyFeature::Absolute;
  /// Probability mass spread uniformly over all faces so that no face has zero chance (the
  /// planner stays complete), in [0, 1].
  double floor = 0.05;
  /// Features are averaged (area-weighted) over the faces within this many vertex-sharing rings
  /// before normalising; 0 = no smoothing. For meshes with many more faces than grasps.
  int smoothing_rings = 0;
  /// The spread the distribution keeps however few grasps the map has: a lower bound on its
  /// perplexity exp(entropy), as a fraction of the faces (a perplexity of k is that of a
  /// uniform distribution over k faces), in [0, 1]. When the Boltzmann distribution is more
  /// concentrated, its logits theta . f are divided by the smallest temperature T >= 1 that
  /// reaches the bound (bisection on log T; the entropy grows with T). A map of 10 grasps
  /// otherwise puts nearly all mass on the dozen faces of its grasps and the planner finds the
  /// same grasps again. 0 = off (the paper's form). The default is the smallest bound measured
  /// to keep small maps' grasps about as diverse as the uniform planner's (docs/BENCHMARKS.md,
  /// "A sampler that cannot collapse").
  double min_perplexity = 0.4;
  /// A second lower bound on the perplexity, as a fraction of the faces the map has grasps on
  /// (its support), in [0, 1]; the distribution is tempered to meet the larger of the two. The
  /// paper's 20,000-grasp maps have grasps on 70-100 % of the faces; with min_perplexity alone,
  /// 1,000 grasps drawn from the mug's came from 1,253 faces (the uniform planner's: 2,240) and
  /// made 0.72 of the uniform planner's palm-pose clusters at 0.97 of its quality, 21x faster;
  /// with 0.9, 0.83 of the clusters at 1.03 of the quality, 10x faster. A small map's support
  /// lies far below min_perplexity's share of the faces, so there this bound changes nothing
  /// (docs/BENCHMARKS.md, "The support bound"). 0 = off.
  double min_support_perplexity = 0.9;

  /// InputError on a non-finite theta, a floor outside [0, 1] or negative rings.
  void validate() const;
  bool operator==(const GraspMapSamplerOptions&) const = default;
};

/// The parameters a user gave (command-line options, Python keywords) and which of them: over a
/// map's stored (tuned) parameters only the given ones apply, so `map tune`'s result is used
/// unless overridden.
struct GraspMapSamplerChoice {
  /// One bit per field of GraspMapSamplerOptions.
  enum Field : unsigned {
    theta_max_quality = 1u << 0,
    theta_frequency = 1u << 1,
    theta_mean_quality = 1u << 2,
    frequency_feature = 1u << 3,
    floor = 1u << 4,
    min_perplexity = 1u << 5,
    smoothing_rings = 1u << 6,
    min_support_perplexity = 1u << 7,
  };
  GraspMapSamplerOptions given;  ///< each field the user's value or the default
  unsigned set = 0;              ///< the Fields the user gave

  /// `given` without `stored`; else `stored` with the given fields replaced. Validated.
  GraspMapSamplerOptions resolved(const std::optional<GraspMapSamplerOptions>& stored) const;
};

}  // namespace graspmap
