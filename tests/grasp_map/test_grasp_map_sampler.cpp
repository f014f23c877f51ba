#include "graspmap/grasp_map/grasp_map_sampler.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numeric>
#include <set>
#include <tuple>

#include "graspmap/core/error.hpp"
#include "graspmap/grasp_map/grasp_map_file.hpp"
#include "graspmap_fixtures.hpp"
#include "test_support.hpp"

namespace graspmap {
namespace {

using test::grid_mesh;
using test::test_parameters;

double sum(const std::vector<double>& values) {
  return std::accumulate(values.begin(), values.end(), 0.0);
}

/// The map and weights of ProbabilitiesDerivedByHand (on grid_mesh(2)).
GraspMap hand_derivation_map(const TriangleMesh& mesh) {
  GraspMap map(mesh, test_parameters());
  map.add_grasp(std::vector<std::size_t>{0}, 0.5);
  map.add_grasp(std::vector<std::size_t>{0}, 0.25);
  map.add_grasp(std::vector<std::size_t>{1}, 1.0);
  return map;
}
GraspMapSamplerOptions hand_derivation_options() {
  GraspMapSamplerOptions options;
  options.theta_max_quality = 2.0;
  options.theta_frequency = 2.0;
  options.theta_mean_quality = 0.0;  // the two features of the hand derivation only
  options.min_perplexity = 0.0;      // the paper's form
  return options;
}

TEST(GraspMapSampler, AllZeroMapIsUniformAndSamplesEveryFace) {
  const TriangleMesh mesh = grid_mesh(4);  // 32 faces
  const GraspMap empty(mesh, test_parameters());
  const GraspMapSampler sampler(empty, mesh);
  ASSERT_EQ(sampler.num_faces(), 32u);
  for (std::size_t f = 0; f < 32; ++f) EXPECT_NEAR(sampler.probability(f), 1.0 / 32, 1e-15);
  std::vector<int> hits(32, 0);
  Rng rng(5);
  for (int i = 0; i < 32 * 50; ++i) ++hits[sampler.sample(rng)];
  for (std::size_t f = 0; f < 32; ++f) EXPECT_GT(hits[f], 0) << "face " << f << " never drawn";
}

// Two faces with grasps on an 8-face grid; the distribution by hand:
// face 0: frequency 2 (normalised 1), max quality 0.5 (normalised 0.5) -> logit 2*1 + 2*0.5 = 3
// face 1: frequency 1 (0.5), max quality 1.0 (1)                       -> logit 2*0.5 + 2*1 = 3
// faces 2..7: logit 0. Z = 2 e^3 + 6; p = 0.9 w / Z + 0.1 / 8.
TEST(GraspMapSampler, ProbabilitiesDerivedByHand) {
  const TriangleMesh mesh = grid_mesh(2);
  const GraspMap map = hand_derivation_map(mesh);
  GraspMapSamplerOptions options = hand_derivation_options();
  options.floor = 0.1;
  const std::vector<double> p = grasp_map_probabilities(map, mesh, options);
  const double z = 2 * std::exp(3.0) + 6;
  EXPECT_NEAR(p[0], 0.9 * std::exp(3.0) / z + 0.0125, 1e-14);
  EXPECT_NEAR(p[1], p[0], 1e-14);
  for (std::size_t f = 2; f < 8; ++f) EXPECT_NEAR(p[f], 0.9 / z + 0.0125, 1e-14);
  EXPECT_NEAR(sum(p), 1.0, 1e-14);
  // The sampler's alias table holds the same distribution.
  const GraspMapSampler sampler(map, mesh, options);
  for (std::size_t f = 0; f < 8; ++f) EXPECT_NEAR(sampler.probability(f), p[f], 1e-14);

  // The paper's point (section 2.3): a face in one excellent grasp ranks below a face often in
  // good grasps. Face 0 (twice, max 0.5) against face 1 (once, max 1.0) with mean quality in.
  options.theta_mean_quality = 1.0;
  const std::vector<double> with_mean = grasp_map_probabilities(map, mesh, options);
  EXPECT_GT(with_mean[1], with_mean[0]);  // mean quality 1.0 vs 0.375 decides a tie
}

// The map of ProbabilitiesDerivedByHand: faces 0 and 1 with logit 3, six faces with 0, floor
// 0.1. At temperature T: p(0) = p(1) = 0.9 e^(3/T) / (2 e^(3/T) + 6) + 0.0125, the others
// 0.9 / (2 e^(3/T) + 6) + 0.0125. Its perplexity at T = 1 is 4.03 (of 8 faces); a bound of
// 0.75 (6 faces) must be met with equality by the smallest T, and the distribution must be
// that formula at the T reported.
TEST(GraspMapSampler, PerplexityBoundTempersToTheSmallestTemperatureByHand) {
  const TriangleMesh mesh = grid_mesh(2);
  const GraspMap map = hand_derivation_map(mesh);
  GraspMapSamplerOptions options = hand_derivation_options();
  options.floor = 0.1;
  const auto at = [](double t) {
    const double z = 2 * std::exp(3.0 / t) + 6;
    std::vector<double> p(8, 0.9 / z + 0.0125);
    p[0] = p[1] = 0.9 * std::exp(3.0 / t) / z + 0.0125;
    return p;
  };
  EXPECT_NEAR(perplexity(at(1.0)), 4.02724, 1e-5);  // exp(entropy), computed once by hand
  EXPECT_NEAR(perplexity(std::vector<double>(8, 0.125)), 8.0, 1e-12);
  double t = 0.0;
  // A bound already met leaves the paper's distribution, bit for bit.
  options.min_perplexity = 0.4;  // 3.2 faces
  EXPECT_EQ(
      grasp_map_probabilities(map, mesh, options, &t),
      grasp_map_probabilities(map, mesh, {2.0, 2.0, 0.0, FrequencyFeature::Absolute, 0.1, 0, 0.0}));
  EXPECT_EQ(t, 1.0);
  options.min_perplexity = 0.75;
  const std::vector<double> p = grasp_map_probabilities(map, mesh, options, &t);
  EXPECT_GT(t, 1.0);
  EXPECT_NEAR(perplexity(p), 6.0, 1e-9);
  const std::vector<double> expected = at(t);
  for (std::size_t f = 0; f < 8; ++f) EXPECT_NEAR(p[f], expected[f], 1e-12) << f;
  EXPECT_LT(perplexity(at(t * (1 - 1e-6))), 6.0);  // the smallest such temperature
  EXPECT_GT(p[0], p[2]);                           // tempered, not reordered
  // The largest bound gives the uniform distribution.
  options.min_perplexity = 1.0;
  for (double q : grasp_map_probabilities(map, mesh, options)) EXPECT_NEAR(q, 0.125, 1e-12);
  options.min_perplexity = 1.5;
  EXPECT_THROW(options.validate(), InputError);
}

// A map with grasps on 6 of 8 faces, one of them dominant: face 0 in 5 grasps of quality 1
// (frequency and max quality normalised 1: logit 8 + 8 = 16), faces 1-5 in one grasp of 0.1 each
// (0.2 and 0.1: logit 2.4), faces 6 and 7 none (0); floor 0.1. The support bound asks for a
// perplexity of min_support_perplexity x 6 faces, the face bound of min_perplexity x 8: the
// larger one is met with equality, by the tempered form at the temperature reported.
TEST(GraspMapSampler, SupportBoundTempersToAShareOfTheFacesWithGraspsByHand) {
  const TriangleMesh mesh = grid_mesh(2);
  GraspMap map(mesh, test_parameters());
  for (int i = 0; i < 5; ++i) map.add_grasp(std::vector<std::size_t>{0}, 1.0);
  for (std::size_t f = 1; f <= 5; ++f) map.add_grasp(std::vector<std::size_t>{f}, 0.1);
  GraspMapSamplerOptions options;
  options.theta_max_quality = 8.0;
  options.theta_frequency = 8.0;
  options.theta_mean_quality = 0.0;
  options.floor = 0.1;
  options.min_perplexity = 0.0;
  options.min_support_perplexity = 0.0;
  const auto at = [](double t) {
    const double big = std::exp(16.0 / t), small = std::exp(2.4 / t);
    const double z = big + 5 * small + 2;
    std::vector<double> p(8, 0.9 / z + 0.0125);
    p[0] = 0.9 * big / z + 0.0125;
    for (std::size_t f = 1; f <= 5; ++f) p[f] = 0.9 * small / z + 0.0125;
    return p;
  };
  double t = 0.0;
  const std::vector<double> paper = grasp_map_probabilities(map, mesh, options, &t);
  EXPECT_EQ(t, 1.0);
  ASSERT_LT(perplexity(paper), 2.0);  // concentrated on face 0
  for (const auto& [face_share, support_share, wanted] :
       {std::tuple{0.0, 0.5, 3.0}, {0.0, 1.0, 6.0}, {0.5, 0.5, 4.0}, {0.25, 0.75, 4.5}}) {
    options.min_perplexity = face_share;
    options.min_support_perplexity = support_share;
    const std::vector<double> p = grasp_map_probabilities(map, mesh, options, &t);
    EXPECT_GT(t, 1.0);
    EXPECT_NEAR(perplexity(p), wanted, 1e-9) << face_share << " " << support_share;
    const std::vector<double> expected = at(t);
    for (std::size_t f = 0; f < 8; ++f) EXPECT_NEAR(p[f], expected[f], 1e-12) << f;
  }
  // A map without grasps has no support: the bound is 0 and the distribution uniform.
  options.min_perplexity = 0.0;
  options.min_support_perplexity = 1.0;
  const GraspMap empty(mesh, test_parameters());
  for (double q : grasp_map_probabilities(empty, mesh, options, &t)) EXPECT_NEAR(q, 0.125, 1e-15);
  EXPECT_EQ(t, 1.0);
  options.min_support_perplexity = 1.01;
  EXPECT_THROW(options.validate(), InputError);
  options.min_support_perplexity = std::nan("");
  EXPECT_THROW(options.validate(), InputError);
}

TEST(GraspMapSampler, FloorKeepsEveryFaceReachable) {
  const TriangleMesh mesh = grid_mesh(4);
  const GraspMap map = test::random_map(mesh, 40, 9);
  GraspMapSamplerOptions options;
  options.theta_max_quality = 300.0;  // exp() would underflow without the shift and the floor
  options.theta_frequency = 300.0;
  options.floor = 0.02;
  const std::vector<double> p = grasp_map_probabilities(map, mesh, options);
  for (double value : p) {
    EXPECT_TRUE(std::isfinite(value));
    EXPECT_GE(value, 0.02 / 32 * (1 - 1e-12));
  }
  EXPECT_NEAR(sum(p), 1.0, 1e-12);
}

double chi_square(const std::vector<std::uint64_t>& observed, const std::vector<double>& p,
                  std::uint64_t draws) {
  double chi2 = 0.0;
  for (std::size_t f = 0; f < p.size(); ++f) {
    const double expected = p[f] * static_cast<double>(draws);
    chi2 += (static_cast<double>(observed[f]) - expected) *
            (static_cast<double>(observed[f]) - expected) / expected;
  }
  return chi2;
}

// Empirical frequencies against the probabilities. Critical value of chi-square with df = 31 at
// p = 0.001 by Wilson-Hilferty: df (1 - 2/(9 df) + 3.0902 sqrt(2/(9 df)))^3 = 61.2 (tables: 61.10).
// With a fixed seed the test is deterministic; the same draws against the uniform distribution
// must fail it, so the check has power.
TEST(GraspMapSampler, EmpiricalFrequenciesMatchProbabilities) {
  const TriangleMesh mesh = grid_mesh(4);
  const GraspMap map = test::random_map(mesh, 60, 21);
  GraspMapSamplerOptions options;
  options.theta_max_quality = 3.0;
  options.theta_frequency = 3.0;
  const GraspMapSampler sampler(map, mesh, options);
  const std::uint64_t draws = test::scaled_count(200000);
  std::vector<std::uint64_t> observed(32, 0);
  Rng rng(2024);
  for (std::uint64_t i = 0; i < draws; ++i) ++observed[sampler.sample(rng)];
  std::vector<double> p(32);
  for (std::size_t f = 0; f < 32; ++f) p[f] = sampler.probability(f);
  const double df = 31;
  const double critical = df * std::pow(1 - 2 / (9 * df) + 3.0902 * std::sqrt(2 / (9 * df)), 3.0);
  EXPECT_LT(chi_square(observed, p, draws), critical);
  EXPECT_GT(chi_square(observed, std::vector<double>(32, 1.0 / 32), draws), critical);
}

TEST(GraspMapSampler, PerUnitAreaFavoursTheDenserFace) {
  // Two triangles of areas 2 and 1.5, one grasp on both: densities 1/2 and 2/3.
  const std::vector<Eigen::Vector3d> v = {{0, 0, 0}, {2, 0, 0}, {2, 2, 0}, {0.5, 2, 0}};
  const TriangleMesh mesh(v, {{0, 1, 2}, {0, 2, 3}});
  ASSERT_NEAR(mesh.area(0), 2.0, 1e-12);
  ASSERT_NEAR(mesh.area(1), 1.5, 1e-12);
  GraspMap map(mesh, test_parameters());
  map.add_grasp(std::vector<std::size_t>{0, 1}, 0.5);
  GraspMapSamplerOptions options;
  options.theta_max_quality = 0.0;
  options.floor = 0.0;
  options.min_support_perplexity = 0.0;  // both faces have grasps: it would temper the ratio
  const FaceFeatures absolute = face_features(map, mesh, options);
  EXPECT_EQ(absolute.frequency, (std::vector<double>{1.0, 1.0}));
  options.frequency_feature = FrequencyFeature::PerUnitArea;
  const FaceFeatures dense = face_features(map, mesh, options);
  EXPECT_NEAR(dense.frequency[0], 0.75, 1e-15);  // (1/2) / (1/1.5)
  EXPECT_EQ(dense.frequency[1], 1.0);
  const std::vector<double> p = grasp_map_probabilities(map, mesh, options);
  EXPECT_NEAR(p[1] / p[0], std::exp(options.theta_frequency * 0.25), 1e-12);
}

// The n-ring neighbourhood against a brute-force one: grow a set of vertices and take every
// face with a vertex in it, ring by ring.
TEST(GraspMapSampler, RingSmoothingMatchesBruteForce) {
  const TriangleMesh mesh = grid_mesh(5);
  std::vector<double> values(mesh.num_faces());
  Rng rng(4);
  for (double& v : values) v = rng.uniform() < 0.2 ? rng.uniform() : 0.0;
  for (int rings : {1, 2}) {
    const std::vector<double> smoothed = smooth_over_rings(mesh, values, rings);
    for (std::size_t f = 0; f < mesh.num_faces(); ++f) {
      std::set<std::size_t> region = {f};
      for (int r = 0; r < rings; ++r) {
        std::set<std::uint32_t> corners;
        for (std::size_t g : region)
          for (std::uint32_t v : mesh.face(g)) corners.insert(v);
        for (std::size_t g = 0; g < mesh.num_faces(); ++g)
          for (std::uint32_t v : mesh.face(g))
            if (corners.count(v)) region.insert(g);
      }
      double weighted = 0, area = 0;
      for (std::size_t g : region) {
        weighted += mesh.area(g) * values[g];
        area += mesh.area(g);
      }
      EXPECT_NEAR(smoothed[f], weighted / area, 1e-14) << "face " << f << ", " << rings << " rings";
    }
  }
  // A constant field stays constant; zero rings is the identity.
  const std::vector<double> constant(mesh.num_faces(), 0.25);
  for (double v : smooth_over_rings(mesh, constant, 3)) EXPECT_NEAR(v, 0.25, 1e-15);
  EXPECT_EQ(smooth_over_rings(mesh, values, 0), values);
}

// A corner face of the grid has a 1-ring of the faces sharing its three vertices: face 0 has
// corners (0,0), (1,0), (1,1): the faces touching them are 0 and 1 (square (0,0)), 2 and 3
// (square (1,0)), 10 (square (0,1), lower) and 12, 13 (square (1,1)) -> 7 faces of area 1/2. A
// value 1 on face 0 alone smooths to 1/7 there.
TEST(GraspMapSampler, OneRingOfACornerFaceByHand) {
  const TriangleMesh mesh = grid_mesh(5);
  std::vector<double> values(mesh.num_faces(), 0.0);
  values[0] = 1.0;
  const std::vector<double> smoothed = smooth_over_rings(mesh, values, 1);
  EXPECT_NEAR(smoothed[0], 1.0 / 7.0, 1e-15);
}

TEST(GraspMapSampler, RefusesWrongMeshAndBadOptions) {
  const GraspMap map = test::random_map(grid_mesh(3), 10, 1);
  EXPECT_THROW(GraspMapSampler(map, grid_mesh(3, 0.3)), InputError);
  GraspMapSamplerOptions options;
  options.floor = 1.5;
  EXPECT_THROW(GraspMapSampler(map, grid_mesh(3), options), InputError);
  options = {};
  options.theta_frequency = NAN;
  EXPECT_THROW(GraspMapSampler(map, grid_mesh(3), options), InputError);
  options = {};
  options.smoothing_rings = -1;
  EXPECT_THROW(GraspMapSampler(map, grid_mesh(3), options), InputError);
}

TEST(GraspMapSampler, LoadsFromAMapFile) {
  const TriangleMesh mesh = grid_mesh(3);
  const GraspMap map = test::random_map(mesh, 30, 2);
  const auto path = test::temp_dir("sampler") / "map.h5";
  save_grasp_map(map, path);
  const auto sampler = load_grasp_map_sampler(path, mesh);
  const GraspMapSampler direct(map, mesh);
  for (std::size_t f = 0; f < mesh.num_faces(); ++f)
    EXPECT_EQ(sampler->probability(f), direct.probability(f));
  EXPECT_THROW(load_grasp_map_sampler(path, grid_mesh(3, 0.1)), FileError);
}

}  // namespace
}  // namespace graspmap
