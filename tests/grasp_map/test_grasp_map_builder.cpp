// Grasp maps built by running the planner (compiled only when the planner module exists).
#include "graspmap/grasp_map/grasp_map_builder.hpp"

#include <gtest/gtest.h>

#include <iostream>
#include <set>

#include "graspmap/core/error.hpp"
#include "graspmap/grasp_map/grasp_map_sampler.hpp"
#include "graspmap/hand/hand_model.hpp"
#include "graspmap/mesh/builtin_objects.hpp"
#include "test_support.hpp"

namespace graspmap {
namespace {

/// Counts the faces it hands out, per candidate of `fingers` consecutive draws (valid with one
/// planner thread, where draws come in attempt order): the candidate counts by a path independent
/// of the builder's replay.
class RecordingSampler final : public FaceSampler {
 public:
  RecordingSampler(std::size_t faces, std::size_t fingers)
      : uniform_(faces), fingers_(fingers), counts_(faces, 0) {}
  std::size_t sample(Rng& rng) const override {
    const std::size_t face = uniform_.sample(rng);
    current_.insert(face);
    if (++drawn_ % fingers_ == 0) {
      for (std::size_t f : current_) ++counts_[f];
      current_.clear();
    }
    return face;
  }
  double probability(std::size_t face) const override { return uniform_.probability(face); }
  std::size_t num_faces() const override { return uniform_.num_faces(); }
  const std::vector<std::uint64_t>& counts() const { return counts_; }

 private:
  UniformFaceSampler uniform_;
  std::size_t fingers_;
  // Test instrumentation: mutable state in a const sampler, so one thread only.
  mutable std::set<std::size_t> current_;
  mutable std::uint64_t drawn_ = 0;
  mutable std::vector<std::uint64_t> counts_;
};

class GraspMapBuilderTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    auto mesh = std::make_shared<const TriangleMesh>(make_builtin_object("mug"));
    context_ = new PlanningContext(PlanningContext::create(mesh, HandModel::load_default(), {}));
  }
  static void TearDownTestSuite() { delete context_; }
  static PlanningContext* context_;
};
PlanningContext* GraspMapBuilderTest::context_ = nullptr;

TEST_F(GraspMapBuilderTest, CandidateCountsMatchAnIndependentRecording) {
  const TriangleMesh& mesh = *context_->mesh;
  const std::size_t fingers = context_->hand->num_fingers();
  auto recorder = std::make_shared<const RecordingSampler>(mesh.num_faces(), fingers);
  const GraspPlanner planner(standard_stages(*context_, recorder));
  PlannerOptions options;
  options.count = 1000000;  // never reached: the run stops at exactly max_attempts
  options.max_attempts = test::scaled_count(1000, 5);
  options.threads = 1;
  options.seed = 5;
  const PlanResult result = planner.plan(options);
  ASSERT_EQ(result.attempts, options.max_attempts);
  // Copied now: the builder's replay draws from the same sampler and would count again.
  const std::vector<std::uint64_t> recorded = recorder->counts();

  GraspMap map(mesh, grasp_map_parameters(*context_));
  add_plan_result(map, result, planner, options.seed, 1);  // the recorder is not thread safe
  EXPECT_EQ(map.candidates(), result.attempts);
  EXPECT_EQ(map.face_candidates(), recorded);
  EXPECT_EQ(map.grasps(), result.grasps.size());
  ASSERT_EQ(map.runs().size(), 1u);
  EXPECT_EQ(map.runs()[0].attempts, result.attempts);
  for (std::size_t f = 0; f < mesh.num_faces(); ++f)
    EXPECT_LE(map.frequency()[f], map.face_candidates()[f]);
}

TEST_F(GraspMapBuilderTest, RefusesAMapOfOtherParameters) {
  GraspMap map(*context_->mesh, grasp_map_parameters(*context_));
  EXPECT_NO_THROW(check_grasp_map_context(map, *context_));
  GraspMapParameters other = grasp_map_parameters(*context_);
  other.mu = 0.3;
  EXPECT_THROW(check_grasp_map_context(GraspMap(*context_->mesh, other), *context_), InputError);
  other = grasp_map_parameters(*context_);
  other.hand_name = "allegro";
  EXPECT_THROW(check_grasp_map_context(GraspMap(*context_->mesh, other), *context_), InputError);
  const TriangleMesh sphere = make_builtin_object("sphere");
  EXPECT_THROW(
      check_grasp_map_context(GraspMap(sphere, grasp_map_parameters(*context_)), *context_),
      InputError);
}

// The map depends on the seed only, not on the threads; two seeds' maps merge into the map of
// both runs added to one map. On the sphere, whose grasps are cheapest to find, with few grasps
// (each costs the full pipeline).
TEST(GraspMapBuilder, DeterministicAndMergeable) {
  auto mesh = std::make_shared<const TriangleMesh>(make_builtin_object("sphere", 16));
  const PlanningContext context = PlanningContext::create(mesh, HandModel::load_default(), {});
  const GraspPlanner planner(standard_stages(context));
  const auto plan = [&](std::uint64_t seed, int threads) {
    PlannerOptions options;
    options.count = 2;
    options.seed = seed;
    options.threads = threads;
    return planner.plan(options);
  };
  const auto map_of = [&](const PlanResult& result, std::uint64_t seed) {
    GraspMap map(*mesh, grasp_map_parameters(context));
    add_plan_result(map, result, planner, seed, 2);
    return map;
  };
  const PlanResult first = plan(11, 1);
  const PlanResult second = plan(12, 2);
  const GraspMap one_thread = map_of(first, 11);
  EXPECT_TRUE(one_thread == map_of(plan(11, 2), 11));
  EXPECT_EQ(one_thread.grasps(), 2u);

  GraspMapBuildOptions options;
  options.grasps = 2;
  options.seed = 12;
  options.threads = 2;
  const GraspMap built = build_grasp_map(context, options);
  EXPECT_TRUE(built == map_of(second, 12));

  GraspMap merged = one_thread;
  merged.merge(built);
  GraspMap direct(*mesh, grasp_map_parameters(context));
  add_plan_result(direct, second, planner, 12);
  add_plan_result(direct, first, planner, 11);
  EXPECT_TRUE(direct == merged);
  EXPECT_EQ(merged.grasps(), 4u);
  EXPECT_EQ(merged.attempts(), first.attempts + second.attempts);
  EXPECT_THROW(merged.merge(one_thread), InputError);  // seed 11 again
  EXPECT_THROW(add_plan_result(direct, first, planner, 11), InputError);
}

// The paper's observation (section 2.4): on the coffee mug the handle and the inner surface
// rarely take part in grasps; the outer wall does. Per unit area (sum of frequencies over a
// part's faces / its area) for the inside; for the handle also per candidate (frequency /
// candidates), since its small triangles are drawn about three times as often per unit area as
// the wall's under uniform face sampling, which inflates its per-area count.
TEST_F(GraspMapBuilderTest, MugHandleAndInsideAreRarelyGrasped) {
  const TriangleMesh& mesh = *context_->mesh;
  GraspMapBuildOptions options;
  // 30 grasps (120 contacts): with 10, the handle's share swung above the wall's between
  // planner versions. Measured with 30, seed 5: handle 0.89 of the wall per area and 0.30 per
  // candidate, inside 0.07 and 0.05 (40 grasps: 0.83, 0.28, 0.05). Sanitizer builds plan 6 and
  // check only the inside, whose gap is wide enough for so few contacts; the handle is checked by
  // the normal build.
  options.grasps = test::kSanitized ? 6 : 30;
  options.seed = 5;
  const GraspMap map = build_grasp_map(*context_, options);
  struct PartStatistics {
    double per_area = 0.0;
    double per_candidate = 0.0;
  };
  const auto statistics = [&](const std::vector<std::string>& parts) {
    double grasps = 0.0, candidates = 0.0, area = 0.0;
    for (const std::string& name : parts) {
      const int part = mesh.part_index(name);
      EXPECT_GE(part, 0) << name;
      for (std::size_t f = 0; f < mesh.num_faces(); ++f)
        if (mesh.face_part(f) == part) {
          grasps += static_cast<double>(map.frequency()[f]);
          candidates += static_cast<double>(map.face_candidates()[f]);
          area += mesh.area(f);
        }
    }
    return PartStatistics{grasps / area, grasps / candidates};
  };
  const PartStatistics outer = statistics({"outer_wall"});
  const PartStatistics handle = statistics({"handle"});
  const PartStatistics inside = statistics({"inner_wall", "inner_bottom"});
  std::cerr << "mug (" << map.grasps() << " grasps): grasps per m^2 / per candidate: outer wall "
            << outer.per_area << " / " << outer.per_candidate << ", handle " << handle.per_area
            << " / " << handle.per_candidate << ", inside " << inside.per_area << " / "
            << inside.per_candidate << "\n";
  EXPECT_GT(outer.per_area, 0.0);
  EXPECT_LT(inside.per_area, 0.5 * outer.per_area);
  EXPECT_LT(inside.per_candidate, 0.5 * outer.per_candidate);
  if (!test::kSanitized) {
    EXPECT_LT(handle.per_area, outer.per_area);
    EXPECT_LT(handle.per_candidate, 0.5 * outer.per_candidate);
  }
}

}  // namespace
}  // namespace graspmap
