#include <gtest/gtest.h>

#include <sys/mman.h>

#include <cstring>

#include "graspmap/core/setup_profile.hpp"

namespace graspmap {
namespace {

// A step that touches 64 MB and frees them before it ends: its own peak shows them, the
// resident memory after it need not, and the next step's peak starts afresh (the kernel's peak
// is reset at each step's start).
TEST(SetupProfile, EachStepHasItsOwnPeak) {
  SetupProfile::set_note_threshold(-1.0);
  SetupProfile::reset();
  const double before = resident_mb();
  ASSERT_GT(before, 0.0);  // /proc/self/status is there on Linux
  constexpr std::size_t kBytes = 64u << 20;
  {
    const SetupStep step("touch 64 MB");
    // Straight from the kernel and back: the sanitizers' allocator keeps freed blocks in its
    // quarantine (resident), which would say nothing about the profile.
    void* block = mmap(nullptr, kBytes, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
    ASSERT_NE(block, MAP_FAILED);
    std::memset(block, 1, kBytes);
    EXPECT_GE(resident_mb(), before + 60.0);
    ASSERT_EQ(munmap(block, kBytes), 0);
  }
  { const SetupStep step("nothing"); }
  const auto steps = SetupProfile::steps();
  ASSERT_EQ(steps.size(), 2u);
  EXPECT_EQ(steps[0].name, "touch 64 MB");
  EXPECT_GE(steps[0].peak_rss_mb, before + 60.0);
  EXPECT_GE(steps[0].seconds, 0.0);
  EXPECT_GE(steps[0].cpu_seconds, 0.0);
  EXPECT_LT(steps[1].peak_rss_mb, steps[0].peak_rss_mb - 30.0);
  EXPECT_GE(steps[1].peak_rss_mb, steps[1].rss_mb);
  EXPECT_GE(SetupProfile::peak_rss_mb(), steps[0].peak_rss_mb);
  SetupProfile::reset();
  EXPECT_TRUE(SetupProfile::steps().empty());
}

// A step inside another (the hand's link meshes read while the distance field is set up) is
// part of it: only the enclosing step is listed, and its peak keeps the memory touched before
// the inner step began (an inner step that reset the kernel's peak lost it).
TEST(SetupProfile, NestedStepsArePartOfTheEnclosingStep) {
  SetupProfile::set_note_threshold(-1.0);
  SetupProfile::reset();
  const double before = resident_mb();
  constexpr std::size_t kBytes = 64u << 20;
  {
    const SetupStep outer("outer");
    void* block = mmap(nullptr, kBytes, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
    ASSERT_NE(block, MAP_FAILED);
    std::memset(block, 1, kBytes);
    ASSERT_EQ(munmap(block, kBytes), 0);
    { const SetupStep inner("inner"); }
    { const SetupStep again("inner"); }
  }
  { const SetupStep next("next"); }
  const auto steps = SetupProfile::steps();
  ASSERT_EQ(steps.size(), 2u);
  EXPECT_EQ(steps[0].name, "outer");
  EXPECT_EQ(steps[1].name, "next");
  EXPECT_GE(steps[0].peak_rss_mb, before + 60.0);
  EXPECT_LT(steps[1].peak_rss_mb, steps[0].peak_rss_mb - 30.0);
  SetupProfile::reset();
}

}  // namespace
}  // namespace graspmap
