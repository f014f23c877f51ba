// The work partition and messages of distributed builds (core/work_group.hpp).
#include "graspmap/core/work_group.hpp"

#include <gtest/gtest.h>

#include "thread_ranks.hpp"

namespace graspmap {
namespace {

TEST(WorkShare, SplitsIntoContiguousPartsInRankOrder) {
  // 10 items over 3 ranks: 10 = 3 * 3 + 1, so rank 0 takes one more.
  EXPECT_EQ(work_share(10, 0, 3).first, 0u);
  EXPECT_EQ(work_share(10, 0, 3).last, 4u);
  EXPECT_EQ(work_share(10, 1, 3).first, 4u);
  EXPECT_EQ(work_share(10, 1, 3).last, 7u);
  EXPECT_EQ(work_share(10, 2, 3).first, 7u);
  EXPECT_EQ(work_share(10, 2, 3).last, 10u);
  // Fewer items than ranks: the last ranks get none.
  EXPECT_EQ(work_share(1, 1, 3).first, work_share(1, 1, 3).last);
  for (std::uint64_t count : {0u, 1u, 7u, 64u, 1001u})
    for (int ranks = 1; ranks <= 5; ++ranks) {
      std::uint64_t next = 0;
      for (int r = 0; r < ranks; ++r) {
        const WorkShare share = work_share(count, r, ranks);
        EXPECT_EQ(share.first, next);
        EXPECT_LE(share.last - share.first, count / ranks + 1);
        EXPECT_GE(share.last - share.first, count / ranks);
        next = share.last;
      }
      EXPECT_EQ(next, count);
    }
  EXPECT_THROW(work_share(5, 3, 3), InputError);
  EXPECT_THROW(work_share(5, 0, 0), InputError);
}

TEST(ByteMessages, RoundTripAndRefuseATruncatedMessage) {
  ByteWriter out;
  out.put<std::uint8_t>(7);
  out.put(-2.5);
  out.put_all<std::uint64_t>(std::vector<std::uint64_t>{3, 1, 4});
  ByteReader in(out.bytes());
  EXPECT_EQ(in.get<std::uint8_t>(), 7);
  EXPECT_EQ(in.get<double>(), -2.5);
  EXPECT_EQ(in.get_all<std::uint64_t>(), (std::vector<std::uint64_t>{3, 1, 4}));
  EXPECT_TRUE(in.done());
  EXPECT_THROW(in.get<std::uint8_t>(), Error);
  // A count larger than what follows is refused before anything is allocated.
  ByteWriter lying;
  lying.put<std::uint64_t>(1u << 30);
  ByteReader broken(lying.bytes());
  EXPECT_THROW(broken.get_all<std::uint64_t>(), Error);
}

TEST(WorkGroup, BroadcastReachesEveryRankAndGatherKeepsRankOrder) {
  test::ThreadRanks ranks(3);
  std::vector<std::vector<std::uint64_t>> received(3);
  std::vector<std::vector<std::uint8_t>> gathered;
  ranks.run([&](WorkGroup& group) {
    const auto r = static_cast<std::size_t>(group.rank());
    received[r] = broadcast_values(group, group.coordinator() ? std::vector<std::uint64_t>{5, 6}
                                                              : std::vector<std::uint64_t>{});
    auto all = group.gather(std::vector<std::uint8_t>(r + 1, static_cast<std::uint8_t>(r)));
    if (group.coordinator())
      gathered = all;
    else
      EXPECT_TRUE(all.empty());
  });
  for (const auto& values : received) EXPECT_EQ(values, (std::vector<std::uint64_t>{5, 6}));
  ASSERT_EQ(gathered.size(), 3u);
  for (std::size_t r = 0; r < 3; ++r)
    EXPECT_EQ(gathered[r], std::vector<std::uint8_t>(r + 1, static_cast<std::uint8_t>(r)));
  SingleProcess alone;
  EXPECT_EQ(alone.gather({1, 2}), (std::vector<std::vector<std::uint8_t>>{{1, 2}}));
}

}  // namespace
}  // namespace graspmap
