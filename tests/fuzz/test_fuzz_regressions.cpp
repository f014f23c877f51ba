// Replays the inputs of past fuzzing findings (tests/fuzz/regressions/TARGET/*) through the fuzz
// targets: each must be read or refused with a graspmap::Error, never crash or throw anything
// else. Under ASan (the sanitizer build) a leak or an overflow fails the test too.
#include <gtest/gtest.h>

#include <fstream>
#include <iterator>
#include <set>
#include <string>
#include <vector>

#include "fuzz_targets.hpp"
#include "test_support.hpp"

// Whole allocation stacks under ASan, so that the suppression of an HDF5-internal leak
// (fuzz_targets.cpp) matches its frame inside libhdf5; and malloc returning null for a request
// beyond ASan's maximum, as it does without the sanitizers and in the campaign (a grasp map
// behind a valid seal makes HDF5 ask for 864 PB, fails cleanly when refused, and is refused in
// Release). Unused without the sanitizers.
extern "C" const char* __asan_default_options() {
  return "fast_unwind_on_malloc=0:allocator_may_return_null=1";
}

namespace graspmap {
namespace {

namespace fs = std::filesystem;

fs::path regressions_dir() {
  return fs::path(GRASPMAP_SOURCE_DIR) / "tests/fuzz/regressions";
}

std::vector<std::uint8_t> bytes_of(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

TEST(FuzzRegressions, EveryFolderNamesATarget) {
  std::set<std::string> names;
  for (const fuzz::Target& target : fuzz::targets()) names.insert(std::string(target.name));
  ASSERT_TRUE(fs::is_directory(regressions_dir()));
  for (const auto& entry : fs::directory_iterator(regressions_dir())) {
    if (entry.is_directory()) {
      EXPECT_TRUE(names.count(entry.path().filename().string())) << entry.path();
    }
  }
}

TEST(FuzzRegressions, EveryInputIsReadOrRefused) {
  std::size_t replayed = 0;
  for (const fuzz::Target& target : fuzz::targets()) {
    const fs::path dir = regressions_dir() / std::string(target.name);
    if (!fs::is_directory(dir)) continue;
    for (const auto& entry : fs::directory_iterator(dir)) {
      const std::vector<std::uint8_t> input = bytes_of(entry.path());
      EXPECT_NO_THROW(target.run(input)) << entry.path();
      ++replayed;
    }
  }
  EXPECT_GT(replayed, 0u) << "no regression inputs under " << regressions_dir();
}

}  // namespace
}  // namespace graspmap
