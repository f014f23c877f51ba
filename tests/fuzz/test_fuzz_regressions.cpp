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
#include "graspmap/capability/map_file.hpp"
#include "graspmap/core/error.hpp"
#include "graspmap/core/hdf5_file.hpp"
#include "graspmap/grasp_map/grasp_map_file.hpp"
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

// The five inputs that crashed HDF5 1.10.8 in its own header decoding behind a valid seal (a
// layout message relabelled version 1, attribute messages overrunning their message or chunk, a
// continuation chunk of 12 GB) are refused by graspmap's structure check before HDF5 opens them:
// at their superblock, whose end-of-file address the fuzzer's insertions had made wrong, and, in
// the -eof-fixed copies (that address set to the file's size), at the damage HDF5 met.
TEST(FuzzRegressions, TheHdf5HeaderInputsAreRefusedByTheStructureCheck) {
  struct Case {
    const char* target;
    const char* input;
    const char* problem;  ///< the -eof-fixed copy's
  };
  const Case cases[] = {
      {"grasp_map_sealed", "crash-7a130d5cdcae0117c7b41fe6d5e2acb5bcfea6b9",
       "the datatype of attribute grasps of / is not a little-endian integer"},
      {"grasp_map_sealed", "crash-53559b08eda0831211c668ce745450652bba8ea9",
       "the datatype of attribute quality_scale of / is not a little-endian IEEE float"},
      {"grasp_map_sealed", "crash-2b287b3623de4ab4836f9db1bef54c053015448f",
       "attribute quality_scale of /'s dataspace overruns its message"},
      {"grasp_map_sealed", "oom-062984976427bc897592319aac5266246c88f1c8",
       "a continuation chunk of / (12884901888 bytes at address 12682136550675317536) lies past "
       "the end of the file"},
      {"capability_map_sealed", "crash-5252204a3b7a7d13760fdb5c0011b0592b6563b1",
       "attribute base_link of /'s datatype overruns its message"},
  };
  const hdf5::SealedFormat grasp_map{"graspmap grasp map", "grasp map", kGraspMapFormatVersion,
                                     kGraspMapFormatVersion, nullptr};
  const hdf5::SealedFormat capability_map{"graspmap capability map", "capability map",
                                          kCapabilityFormatVersion, kCapabilityFormatVersion,
                                          nullptr};
  for (const Case& c : cases) {
    const bool is_grasp_map = std::string(c.target) == "grasp_map_sealed";
    for (const std::string suffix : {"", "-eof-fixed"}) {
      const std::string name = c.input + suffix;
      const fs::path path = test::temp_dir("fuzz-hdf5") / (name + ".h5");
      const std::vector<std::uint8_t> input = bytes_of(regressions_dir() / c.target / name);
      test::write_bytes(
          path, std::string(hdf5::kSealBytes, '\0') + std::string(input.begin(), input.end()));
      hdf5::write_seal(is_grasp_map ? grasp_map : capability_map, path, path);
      const std::string expected = std::string("the file's HDF5 structure is damaged: ") +
                                   (suffix.empty() ? "end-of-file address" : c.problem);
      try {
        if (is_grasp_map)
          load_grasp_map(path);
        else
          load_capability_map(path);
        ADD_FAILURE() << name << " was read";
      } catch (const FileError& e) {
        EXPECT_EQ(e.problem().rfind(expected, 0), 0u) << name << ": " << e.problem();
      }
    }
  }
}

}  // namespace
}  // namespace graspmap
