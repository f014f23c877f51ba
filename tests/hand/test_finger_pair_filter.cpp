#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "graspmap/core/error.hpp"
#include "graspmap/hand/finger_pair_filter.hpp"
#include "hand_test_util.hpp"
#include "test_support.hpp"

namespace graspmap {
namespace {

std::vector<std::vector<std::size_t>> all_orders(std::size_t n) {
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::vector<std::vector<std::size_t>> orders;
  do orders.push_back(order);
  while (std::next_permutation(order.begin(), order.end()));
  return orders;
}

/// Contacts a hand really realises (random joints and palm pose, pads tilted inside the cone,
/// drawn independently of the filter's own samples) must never be rejected: the filter is a
/// prefilter, and a rejection here would cost the planner a feasible grasp.
void never_rejects_realisable_contacts(const std::shared_ptr<const HandModel>& hand,
                                       std::size_t trials) {
  const FingerPairFilterOptions options;
  const FingerPairFilter filter(*hand, options);
  Rng rng(4711);
  std::size_t rejected = 0;
  for (std::size_t t = 0; t < trials; ++t) {
    const test::SyntheticGrasp g = test::synthetic_grasp(*hand, rng, 0.99 * std::atan(options.mu));
    if (!filter.admits(g.contacts)) ++rejected;
  }
  EXPECT_EQ(rejected, 0u) << "of " << trials;
  // ...while the tables are far from full, so the filter can reject something.
  for (std::size_t i = 0; i < hand->num_fingers(); ++i)
    for (std::size_t j = i + 1; j < hand->num_fingers(); ++j) {
      EXPECT_GT(filter.occupancy(i, j), 0.0);
      EXPECT_LT(filter.occupancy(i, j), 0.8) << i << "," << j;
    }
}

TEST(FingerPairFilter, DefaultHandNeverRejectsRealisableContacts) {
  never_rejects_realisable_contacts(HandModel::load_default(), test::scaled_count(100000, 50));
}

TEST(FingerPairFilter, AllegroNeverRejectsRealisableContacts) {
  GRASPMAP_REQUIRE_SHARED(
      urdf, "hands/allegro/allegro_hand_description/allegro_hand_description_right.urdf");
  never_rejects_realisable_contacts(HandModel::load_named("allegro"),
                                    test::scaled_count(10000, 20));
}

TEST(FingerPairFilter, RejectsContactsBeyondTheHandsSpan) {
  const auto hand = HandModel::load_default();
  const FingerPairFilter filter(*hand);
  Rng rng(5);
  test::SyntheticGrasp g = test::synthetic_grasp(*hand, rng, 0.3);
  ASSERT_TRUE(filter.admits(g.contacts));
  // One contact 1 m away: farther than any two fingertips can be (max_pair_distance, a true
  // bound, is well below that).
  ASSERT_LT(hand->max_pair_distance(0, 1), 0.5);
  g.contacts[1].point += Eigen::Vector3d(1.0, 0.0, 0.0);
  EXPECT_FALSE(filter.admits(g.contacts));
}

TEST(FingerPairFilter, AdmittedOrdersFindThePermutationThatWasApplied) {
  const auto hand = HandModel::load_default();
  const FingerPairFilter filter(*hand);
  const auto orders = all_orders(hand->num_fingers());
  Rng rng(21);
  std::size_t true_in_top3 = 0;
  const std::size_t trials = test::scaled_count(300, 10);
  for (std::size_t t = 0; t < trials; ++t) {
    const test::SyntheticGrasp g = test::synthetic_grasp(*hand, rng, 0.4);
    // Shuffle: drawn[k] = g.contacts[perm[k]]; finger i's contact is then at drawn index
    // inverse[i], so the order "finger i touches drawn[inverse[i]]" must be admitted.
    const std::vector<std::size_t> perm = orders[rng.below(orders.size())];
    std::vector<Contact> drawn(perm.size());
    std::vector<std::size_t> inverse(perm.size());
    for (std::size_t k = 0; k < perm.size(); ++k) {
      drawn[k] = g.contacts[perm[k]];
      inverse[perm[k]] = k;
    }
    std::vector<std::uint16_t> admitted;
    filter.admitted_orders(drawn, orders, admitted);
    const auto truth = static_cast<std::uint16_t>(std::find(orders.begin(), orders.end(), inverse) -
                                                  orders.begin());
    ASSERT_NE(std::find(admitted.begin(), admitted.end(), truth), admitted.end());
    // Every admitted order must also pass admits() on the reordered contacts, and the others
    // must not: the cached pair verdicts agree with the direct test.
    for (std::size_t k = 0; k < orders.size(); ++k) {
      std::vector<Contact> assigned(perm.size());
      for (std::size_t i = 0; i < perm.size(); ++i) assigned[i] = drawn[orders[k][i]];
      const bool listed = std::find(admitted.begin(), admitted.end(), k) != admitted.end();
      EXPECT_EQ(listed, filter.admits(assigned));
    }
    // The score ranks the true assignment near the top.
    std::vector<std::pair<double, std::size_t>> ranked;
    for (std::size_t k = 0; k < orders.size(); ++k) {
      std::vector<Contact> assigned(perm.size());
      for (std::size_t i = 0; i < perm.size(); ++i) assigned[i] = drawn[orders[k][i]];
      ranked.emplace_back(-filter.score(assigned), k);
    }
    std::sort(ranked.begin(), ranked.end());
    for (std::size_t r = 0; r < 3; ++r)
      if (ranked[r].second == truth) ++true_in_top3;
  }
  EXPECT_GE(static_cast<double>(true_in_top3) / static_cast<double>(trials), 0.6)
      << true_in_top3 << " of " << trials;
}

TEST(FingerPairFilter, BadOptionsAndContactCountsAreInputErrors) {
  const auto hand = HandModel::load_default();
  FingerPairFilterOptions options;
  options.mu = -1.0;
  EXPECT_THROW(FingerPairFilter(*hand, options), InputError);
  options = {};
  options.distance_bin = std::nan("");
  EXPECT_THROW(FingerPairFilter(*hand, options), InputError);
  options = {};
  options.postures_per_finger = 0;
  EXPECT_THROW(FingerPairFilter(*hand, options), InputError);
  const FingerPairFilter filter(*hand);
  std::vector<Contact> two(2, Contact{Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ(), 0});
  EXPECT_THROW((void)filter.admits(two), InputError);
  EXPECT_THROW((void)filter.score(two), InputError);
}

}  // namespace
}  // namespace graspmap
