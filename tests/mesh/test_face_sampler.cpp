#include <gtest/gtest.h>

#include <vector>

#include "graspmap/mesh/builtin_objects.hpp"
#include "graspmap/mesh/face_sampler.hpp"
#include "mesh_fixtures.hpp"

namespace graspmap {
namespace {

TEST(FaceSampler, UniformDrawsEveryFaceEqually) {
  const TriangleMesh cube = test::unit_cube();
  const UniformFaceSampler sampler(cube);
  Rng rng(11);
  std::vector<int> counts(cube.num_faces(), 0);
  const int n = 120000;
  for (int i = 0; i < n; ++i) ++counts[sampler.sample(rng)];
  // Chi-square with 11 degrees of freedom: the 99.99 % quantile is 35.6.
  double chi2 = 0;
  for (int c : counts) chi2 += (c - n / 12.0) * (c - n / 12.0) / (n / 12.0);
  EXPECT_LT(chi2, 35.6);
  EXPECT_DOUBLE_EQ(sampler.probability(3), 1.0 / 12.0);
}

TEST(FaceSampler, AreaWeightedFollowsArea) {
  const TriangleMesh mug = make_builtin_object("mug");
  const AreaWeightedFaceSampler sampler(mug);
  for (std::size_t f = 0; f < mug.num_faces(); f += 97)
    EXPECT_NEAR(sampler.probability(f), mug.area(f) / mug.total_area(), 1e-15);
}

TEST(FaceSampler, SurfaceSamplesCoverPartsByArea) {
  // The fraction of surface samples on the mug's handle estimates the handle's share of the
  // area; with 20000 samples the binomial standard error is below 0.3 %, 5 sigma 1.5 %.
  const TriangleMesh mug = make_builtin_object("mug");
  Rng rng(4);
  const auto samples = sample_surface(mug, 20000, rng);
  const int handle = mug.part_index("handle");
  double handle_area = 0;
  for (std::size_t f = 0; f < mug.num_faces(); ++f)
    if (mug.face_part(f) == handle) handle_area += mug.area(f);
  int on_handle = 0;
  for (const auto& s : samples) on_handle += mug.face_part(s.face) == handle;
  EXPECT_NEAR(on_handle / 20000.0, handle_area / mug.total_area(), 0.015);
  // Determinism: the same seed gives the same samples.
  Rng again(4);
  const auto repeat = sample_surface(mug, 20000, again);
  EXPECT_EQ(repeat.back().face, samples.back().face);
  EXPECT_EQ(repeat.back().point, samples.back().point);
}

}  // namespace
}  // namespace graspmap
