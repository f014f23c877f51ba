#include "graspmap/grasp_map/grasp_map_file.hpp"

#include <gtest/gtest.h>

#include <hdf5.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <limits>
#include <string>
#include <string_view>
#include <thread>

#include "grasp_map_file_edits.hpp"
#include "graspmap/core/atomic_file.hpp"
#include "graspmap/core/error.hpp"
#include "graspmap/core/fnv1a.hpp"
#include "graspmap_fixtures.hpp"
#include "test_support.hpp"

namespace graspmap {
namespace {

namespace fs = std::filesystem;

class GraspMapFileTest : public ::testing::Test {
 protected:
  GraspMapFileTest() : mesh_(test::grid_mesh(5)), map_(test::random_map(mesh_, 500, 3)) {
    GraspMap more = test::random_map(mesh_, 200, 4);
    map_.merge(more);  // two runs
  }
  fs::path saved(const std::string& name) const {
    const fs::path path = test::temp_dir("grasp-maps") / name;
    save_grasp_map(map_, path);
    return path;
  }
  /// Expects a FileError naming the file whose message contains `words`.
  static void expect_refused(const fs::path& path, const std::string& words) {
    try {
      load_grasp_map(path);
      ADD_FAILURE() << "loaded a broken file: " << path;
    } catch (const FileError& e) {
      EXPECT_NE(std::string(e.what()).find(path.string()), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
    }
  }
  TriangleMesh mesh_;
  GraspMap map_;
};

TEST_F(GraspMapFileTest, RoundTripIsExact) {
  const fs::path path = saved("map.h5");
  const GraspMap loaded = load_grasp_map(path, mesh_);
  EXPECT_TRUE(loaded == map_);
  EXPECT_EQ(loaded.runs().size(), 2u);
  EXPECT_EQ(loaded.mean_quality(), map_.mean_quality());
  // Saving the loaded map again gives the same bytes' meaning: it loads equal once more.
  const fs::path again = test::temp_dir("grasp-maps") / "again.h5";
  save_grasp_map(loaded, again);
  EXPECT_TRUE(load_grasp_map(again) == map_);
}

// The same map gives the same bytes, whenever it is written: HDF5 would record each object's
// modification time (1 s resolution), so the second write waits past the next second. This is
// what lets a distributed build be compared with one process by cmp.
TEST_F(GraspMapFileTest, TheSameMapWrittenLaterHasTheSameBytes) {
  const fs::path dir = test::temp_dir("same-bytes");
  save_grasp_map(map_, dir / "first.h5");
  std::this_thread::sleep_for(std::chrono::milliseconds(1100));
  save_grasp_map(map_, dir / "second.h5");
  const fs::path first = dir / "first.h5", second = dir / "second.h5";
  EXPECT_EQ(read_file(first), read_file(second));
}

TEST_F(GraspMapFileTest, DerivedMeanQualityIsStoredForReaders) {
  const fs::path path = saved("mean.h5");
  const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  ASSERT_GE(file, 0);
  const hid_t set = H5Dopen2(file, "faces/mean_quality", H5P_DEFAULT);
  ASSERT_GE(set, 0);
  std::vector<double> mean(map_.num_faces());
  ASSERT_GE(H5Dread(set, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, mean.data()), 0);
  H5Dclose(set);
  H5Fclose(file);
  EXPECT_EQ(mean, map_.mean_quality());
}

TEST_F(GraspMapFileTest, RefusesTheWrongMesh) {
  const fs::path path = saved("mesh.h5");
  try {
    load_grasp_map(path, test::grid_mesh(5, 0.2));
    FAIL() << "loaded a map against another mesh";
  } catch (const FileError& e) {
    EXPECT_NE(std::string(e.what()).find("another mesh"), std::string::npos) << e.what();
  }
  EXPECT_THROW(load_grasp_map(path, test::grid_mesh(4)), FileError);
}

// A map of a simplified copy (map build --simplify) records the original it came from, and is
// refused for that original with a message that says why (its faces are the copy's).
TEST_F(GraspMapFileTest, MapOfASimplifiedCopyNamesItsOriginal) {
  EXPECT_FALSE(load_grasp_map(saved("plain.h5")).simplified_from());
  const TriangleMesh original = test::grid_mesh(8);
  map_.set_simplified_from(SimplifiedFrom{original.content_hash(), original.num_faces()});
  const fs::path path = saved("simplified.h5");
  const GraspMap loaded = load_grasp_map(path, mesh_);
  ASSERT_TRUE(loaded.simplified_from());
  EXPECT_EQ(loaded.simplified_from()->mesh_hash, original.content_hash());
  EXPECT_EQ(loaded.simplified_from()->num_faces, original.num_faces());
  for (const TriangleMesh& other : {original, test::grid_mesh(7)}) {
    try {
      load_grasp_map(path, other);
      FAIL() << "loaded a simplified copy's map for another mesh";
    } catch (const FileError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("simplified"), std::string::npos) << what;
      const bool of_original = other.content_hash() == original.content_hash();
      EXPECT_EQ(what.find("--simplify") != std::string::npos, of_original) << what;
    }
  }
  // Maps of different provenance do not add up.
  GraspMap plain = test::random_map(mesh_, 10, 99);
  EXPECT_THROW(plain.merge(loaded), InputError);
}

TEST_F(GraspMapFileTest, RefusesTruncatedFiles) {
  const fs::path path = saved("whole.h5");
  const std::string bytes = read_file(path);
  ASSERT_GT(bytes.size(), 1000u);
  for (double fraction : {0.0, 0.01, 0.1, 0.3, 0.5, 0.7, 0.9, 0.99}) {
    const fs::path cut = test::temp_dir("grasp-maps") / "cut.h5";
    const auto size = static_cast<std::size_t>(fraction * static_cast<double>(bytes.size()));
    test::write_bytes(cut, bytes.substr(0, size));
    EXPECT_THROW(load_grasp_map(cut), FileError) << "kept " << size << " bytes";
  }
  const fs::path cut = test::temp_dir("grasp-maps") / "last.h5";
  test::write_bytes(cut, bytes.substr(0, bytes.size() - 1));
  EXPECT_THROW(load_grasp_map(cut), FileError);
}

// Every flipped byte is either detected or lands in bytes the file does not use: a damaged file
// never loads as a different map.
TEST_F(GraspMapFileTest, CorruptedBytesAreDetectedNeverMisread) {
  const fs::path path = saved("flip.h5");
  const std::string bytes = read_file(path);
  // About 150 flips (writing each broken copy dominates the time), at an odd stride so they
  // land at every alignment.
  const std::size_t stride = bytes.size() / test::scaled_count(150, 5) | 1;
  std::size_t detected = 0, tried = 0;
  const fs::path broken = test::temp_dir("grasp-maps") / "broken.h5";
  for (std::size_t offset = 0; offset < bytes.size(); offset += stride) {
    std::string copy = bytes;
    copy[offset] = static_cast<char>(copy[offset] ^ 0x5a);
    test::write_bytes(broken, copy);
    ++tried;
    try {
      const GraspMap loaded = load_grasp_map(broken);
      EXPECT_TRUE(loaded == map_) << "a flip at byte " << offset << " changed the map silently";
    } catch (const FileError&) {
      ++detected;
    }
  }
  // Only the seal's padding is unchecked: everything after the first 512 bytes is hashed.
  EXPECT_GE(detected, tried - 512 / stride - 1) << detected << " of " << tried;
}

TEST_F(GraspMapFileTest, RefusesAnotherFormatVersion) {
  const fs::path path = saved("version.h5");
  std::string bytes = read_file(path);
  const std::string key = "format_version " + std::to_string(kGraspMapFormatVersion) + "\n";
  const std::size_t at = bytes.find(key);
  ASSERT_LT(at, 512u);
  static_assert(kGraspMapFormatVersion < 9, "the edit below writes one digit");
  bytes[at + key.size() - 2] = static_cast<char>('0' + kGraspMapFormatVersion + 1);
  test::write_bytes(path, bytes);
  expect_refused(path, "format version " + std::to_string(kGraspMapFormatVersion + 1) +
                           ", this graspmap reads 1 to " + std::to_string(kGraspMapFormatVersion));
}

// A file edited after writing (here its mu attribute, through HDF5 itself) no longer matches its
// seal: refused rather than used with parameters it was not built with.
TEST_F(GraspMapFileTest, RefusesAFileModifiedAfterWriting) {
  const fs::path path = saved("edited.h5");
  {
    const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    ASSERT_GE(file, 0);
    const hid_t attribute = H5Aopen(file, "mu", H5P_DEFAULT);
    ASSERT_GE(attribute, 0);
    const double mu = 0.9;
    ASSERT_GE(H5Awrite(attribute, H5T_NATIVE_DOUBLE, &mu), 0);
    H5Aclose(attribute);
    H5Fclose(file);
  }
  expect_refused(path, "checksum mismatch");
  std::string bytes = read_file(saved("extended.h5"));
  test::write_bytes(path, bytes + "tail");
  expect_refused(path, "truncated or extended");
}

TEST_F(GraspMapFileTest, RefusesFilesThatAreNotGraspMaps) {
  const fs::path dir = test::temp_dir("grasp-maps");
  expect_refused(dir / "missing.h5", "no such file");
  expect_refused(dir, "is a directory");
  test::write_bytes(dir / "text.h5", "not hdf5 at all\n");
  expect_refused(dir / "text.h5", "not a graspmap grasp map");
  test::write_bytes(dir / "empty.h5", "");
  expect_refused(dir / "empty.h5", "empty file");
  // A valid HDF5 file of something else.
  const fs::path other = dir / "other.h5";
  const hid_t file = H5Fcreate(other.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  ASSERT_GE(file, 0);
  H5Fclose(file);
  expect_refused(other, "not a graspmap grasp map");
}

// ---- hostile content behind a valid seal ----
// The seal detects damage, not intent: a file edited and resealed (as anyone can) must still be
// checked for values the planner cannot use.

void reseal(const fs::path& path, int version = kGraspMapFormatVersion) {
  test::reseal_grasp_map(path, version);
}

/// Replaces a root attribute with a scalar of `type` holding `value`, then reseals.
void replace_attribute(const fs::path& path, const char* name, hid_t type, const void* value) {
  const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  ASSERT_GE(file, 0);
  ASSERT_GE(H5Adelete(file, name), 0);
  const hid_t space = H5Screate(H5S_SCALAR);
  const hid_t attribute = H5Acreate2(file, name, type, space, H5P_DEFAULT, H5P_DEFAULT);
  ASSERT_GE(attribute, 0);
  ASSERT_GE(H5Awrite(attribute, type, value), 0);
  H5Aclose(attribute);
  H5Sclose(space);
  H5Fclose(file);
  reseal(path);
}

/// Replaces a root string attribute, stored as the current format does (fixed-length) unless
/// `variable`, then reseals.
void replace_string_attribute(const fs::path& path, const char* name, const std::string& value,
                              bool variable = false) {
  const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  ASSERT_GE(file, 0);
  test::write_string_attribute(file, name, value, variable);
  H5Fclose(file);
  reseal(path);
}

TEST_F(GraspMapFileTest, ResealedHugeFaceCountIsRefusedBeforeAllocating) {
  // 2^40 faces with 50 stored: the per-face arrays were allocated first (bad_alloc, exit 3).
  const fs::path path = saved("faces.h5");
  const std::uint64_t faces = std::uint64_t{1} << 40;
  replace_attribute(path, "num_faces", H5T_NATIVE_UINT64, &faces);
  expect_refused(path, "num_faces is 1099511627776 but faces/frequency holds 50 values");
}

TEST_F(GraspMapFileTest, ResealedParametersThePlannerCannotHaveAreRefused) {
  const fs::path nan_mu = saved("nan_mu.h5");
  const double nan = std::numeric_limits<double>::quiet_NaN();
  replace_attribute(nan_mu, "mu", H5T_NATIVE_DOUBLE, &nan);
  expect_refused(nan_mu, "mu must be a finite number >= 0");
  const fs::path edges = saved("edges.h5");
  const std::int32_t minus_five = -5;
  replace_attribute(edges, "friction_edges", H5T_NATIVE_INT32, &minus_five);
  expect_refused(edges, "friction_edges must be within [3, 1024], got -5");
  const fs::path metric = saved("metric.h5");
  replace_string_attribute(metric, "metric", "banana");
  expect_refused(metric, "unknown metric 'banana'");
  const fs::path gws = saved("gws.h5");
  replace_string_attribute(gws, "gws", "l2");
  expect_refused(gws, "unknown gws 'l2' (l1 or linf)");
  const fs::path ows = saved("ows.h5");
  replace_string_attribute(ows, "ows", "");
  expect_refused(ows, "unknown ows '' (cone or normal)");
  // Printed by map info as JSON, where nlohmann threw on it (internal error, exit 3).
  const fs::path hand = saved("hand.h5");
  replace_string_attribute(hand, "hand_name", "h\xff");
  expect_refused(hand, "attribute hand_name is not valid UTF-8 text (byte 1)");
}

// ---- format version 5 and the legacy versions 1-4 ----

// Version 5 stores every string attribute fixed-length, in the attribute itself: nothing of the
// file goes through HDF5's global heap, whose lengths HDF5 trusts.
TEST_F(GraspMapFileTest, VersionFiveStoresEveryStringFixedLength) {
  static_assert(kGraspMapFormatVersion == 5 && kFirstFixedTextGraspMapVersion == 5);
  GraspMapSamplerOptions tuned;
  tuned.frequency_feature = FrequencyFeature::PerUnitArea;
  map_.set_tuned_sampler(tuned);  // adds sampler_frequency_feature
  const fs::path path = saved("fixed.h5");
  EXPECT_EQ(read_file(path).rfind("graspmap grasp map\nformat_version 5\n", 0), 0u);
  EXPECT_EQ(grasp_map_file_version(path), 5);
  const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  ASSERT_GE(file, 0);
  std::vector<std::string> names = test::string_attribute_names(file);
  for (const std::string& name : names) {
    const hid_t attribute = H5Aopen(file, name.c_str(), H5P_DEFAULT);
    const hid_t type = H5Aget_type(attribute);
    EXPECT_EQ(H5Tis_variable_str(type), 0) << name;
    EXPECT_EQ(H5Tget_cset(type), H5T_CSET_UTF8) << name;
    H5Tclose(type);
    H5Aclose(attribute);
  }
  EXPECT_EQ(test::fixed_string_attribute(file, "hand_name"), map_.parameters().hand_name);
  EXPECT_EQ(test::fixed_string_attribute(file, "sampler_frequency_feature"), "per-area");
  H5Fclose(file);
  std::sort(names.begin(), names.end());
  EXPECT_EQ(names, (std::vector<std::string>{"format", "gws", "hand_name", "metric", "ows",
                                             "sampler_frequency_feature"}));
  const GraspMap loaded = load_grasp_map(path, mesh_);
  EXPECT_TRUE(loaded == map_);
  EXPECT_EQ(loaded.tuned_sampler(), map_.tuned_sampler());
}

// A version 5 file holding a variable-length string (made with the C API, resealed) is refused
// before HDF5 reads the string: H5Aread would follow it into the global heap. The structure
// check refuses it before HDF5 opens the file (Reader::string_attribute would refuse it too).
TEST_F(GraspMapFileTest, AVariableLengthStringInAVersionFiveFileIsRefusedUnread) {
  for (const char* name : {"format", "hand_name", "metric", "gws", "ows"}) {
    const fs::path path = saved(std::string("vlen_") + name + ".h5");
    const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    ASSERT_GE(file, 0);
    const std::string value = test::fixed_string_attribute(file, name);
    H5Fclose(file);
    replace_string_attribute(path, name, value, true);
    expect_refused(path, std::string("the file's HDF5 structure is damaged: the datatype of "
                                     "attribute ") +
                             name + " of / is variable-length");
    // The trusted path reads a version 5 file as strictly as the default one.
    EXPECT_THROW(load_trusted_grasp_map(path), FileError);
  }
}

// The version is the seal's: an attribute claiming another is refused (not read the other way).
TEST_F(GraspMapFileTest, AFormatVersionAttributeDifferentFromTheSealIsRefused) {
  const fs::path path = saved("mixed.h5");
  const std::int32_t four = 4;
  replace_attribute(path, "format_version", H5T_NATIVE_INT32, &four);
  expect_refused(path, "grasp map format version 4 behind a seal of 5");
}

// A legacy file (its strings variable-length, as versions 1-4 wrote them) is refused from its
// seal alone, naming the upgrade: HDF5 parses nothing of it.
TEST_F(GraspMapFileTest, LegacyFilesAreRefusedBeforeHdf5ParsesThemNamingTheUpgrade) {
  for (const int version : {1, 2, 3, 4}) {
    const fs::path path = saved("legacy" + std::to_string(version) + ".h5");
    test::make_legacy(path, version);
    EXPECT_EQ(grasp_map_file_version(path), version);
    expect_refused(path, "grasp map format version " + std::to_string(version) +
                             " stores its strings variable-length");
    expect_refused(path, "graspmap map upgrade " + path.string() + " NEW.h5");
  }
  // Proof that HDF5 is not reached: a legacy seal over bytes that are not HDF5 at all gets the
  // same message, not "not an HDF5 file".
  const fs::path garbage = test::temp_dir("grasp-maps") / "legacy-garbage.h5";
  test::write_bytes(garbage, std::string(512, '\0') + std::string(4096, '\x5a'));
  reseal(garbage, 4);
  expect_refused(garbage, "graspmap map upgrade");
}

/// Expects `a` and `b` to be the same map, field by field (operator== too), so a failure names
/// the statistic that differs.
void expect_same_map(const GraspMap& a, const GraspMap& b) {
  EXPECT_EQ(a.num_faces(), b.num_faces());
  EXPECT_EQ(a.mesh_hash(), b.mesh_hash());
  EXPECT_EQ(a.parameters(), b.parameters());
  EXPECT_EQ(a.grasps(), b.grasps());
  EXPECT_EQ(a.candidates(), b.candidates());
  EXPECT_EQ(a.attempts(), b.attempts());
  EXPECT_EQ(a.runs(), b.runs());
  EXPECT_EQ(a.frequency(), b.frequency());
  EXPECT_EQ(a.face_candidates(), b.face_candidates());
  EXPECT_EQ(a.min_quality(), b.min_quality());
  EXPECT_EQ(a.max_quality(), b.max_quality());
  EXPECT_EQ(a.quality_sum_fixed(), b.quality_sum_fixed());
  EXPECT_EQ(a.mean_quality(), b.mean_quality());
  EXPECT_EQ(a.tuned_sampler(), b.tuned_sampler());
  EXPECT_EQ(a.simplified_from(), b.simplified_from());
  EXPECT_TRUE(a == b);
}

// The support bound joined the tuned parameters within version 5: a tuned map written before
// it has no sampler_min_support_perplexity, and its parameters were found with the bound off.
TEST_F(GraspMapFileTest, TunedSupportBoundRoundTripsAndReadsAsOffWhenAbsent) {
  GraspMapSamplerOptions tuned;
  tuned.min_support_perplexity = 0.35;
  tuned.theta_mean_quality = 5.0;
  map_.set_tuned_sampler(tuned);
  const fs::path path = saved("support.h5");
  ASSERT_TRUE(load_grasp_map(path, mesh_).tuned_sampler().has_value());
  EXPECT_EQ(load_grasp_map(path, mesh_).tuned_sampler(), map_.tuned_sampler());
  const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  ASSERT_GE(file, 0);
  ASSERT_GE(H5Adelete(file, "sampler_min_support_perplexity"), 0);
  H5Fclose(file);
  test::reseal_grasp_map(path);
  const std::optional<GraspMapSamplerOptions> older = load_grasp_map(path, mesh_).tuned_sampler();
  ASSERT_TRUE(older.has_value());
  EXPECT_EQ(older->min_support_perplexity, 0.0);
  GraspMapSamplerOptions expected = tuned;
  expected.min_support_perplexity = 0.0;
  EXPECT_EQ(*older, expected);
}

// The upgrade reads a legacy file the user trusts and writes version 5: the same map, every
// per-face statistic exactly, then loadable by the default path.
TEST_F(GraspMapFileTest, UpgradeOfAVersionFourFileGivesTheSameMap) {
  GraspMapSamplerOptions tuned;
  tuned.theta_frequency = 3.5;
  tuned.frequency_feature = FrequencyFeature::PerUnitArea;
  map_.set_tuned_sampler(tuned);
  const TriangleMesh original = test::grid_mesh(8);
  map_.set_simplified_from(SimplifiedFrom{original.content_hash(), original.num_faces()});
  const fs::path dir = test::temp_dir("upgrade");
  const fs::path old = dir / "old4.h5", upgraded = dir / "new5.h5", direct = dir / "direct5.h5";
  save_grasp_map(map_, old);
  save_grasp_map(map_, direct);
  test::make_legacy(old, 4);
  expect_same_map(load_trusted_grasp_map(old), map_);
  EXPECT_EQ(upgrade_grasp_map(old, upgraded), 4);
  EXPECT_EQ(grasp_map_file_version(upgraded), 5);
  expect_same_map(load_grasp_map(upgraded, mesh_), map_);
  // The same bytes as the map saved by this version: nothing of the old layout is left.
  EXPECT_EQ(read_file(upgraded), read_file(direct));
  // In place: a crash would leave the old file or the new one (atomic write).
  EXPECT_EQ(upgrade_grasp_map(old, old), 4);
  expect_same_map(load_grasp_map(old), map_);
  // A version 5 file upgrades to itself.
  EXPECT_EQ(upgrade_grasp_map(old, old), 5);
  EXPECT_EQ(read_file(old), read_file(upgraded));
}

// Format version 1 (written before the quality conventions existed) has no gws and ows
// attributes; its qualities are all L1 / friction-cone ones, so it upgrades with those values.
TEST_F(GraspMapFileTest, VersionOneFilesUpgradeAsL1AndCone) {
  const fs::path path = saved("version1.h5");
  test::make_legacy(path, 1);
  EXPECT_EQ(upgrade_grasp_map(path, path), 1);
  const GraspMap loaded = load_grasp_map(path);
  EXPECT_EQ(loaded.parameters().gws, "l1");
  EXPECT_EQ(loaded.parameters().ows, "cone");
  expect_same_map(loaded, map_);
  // A version 2 file without them is damaged, not old.
  const fs::path missing = saved("missing_gws.h5");
  test::make_legacy(missing, 2);
  {
    const hid_t file = H5Fopen(missing.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    ASSERT_GE(file, 0);
    ASSERT_GE(H5Adelete(file, "gws"), 0);
    H5Fclose(file);
  }
  reseal(missing, 2);
  EXPECT_THROW(upgrade_grasp_map(missing, missing), FileError);
  // A legacy file is read its own way: a fixed-length string in it is refused too.
  const fs::path fixed = saved("fixed_in_4.h5");
  reseal(fixed, 4);
  try {
    upgrade_grasp_map(fixed, fixed);
    ADD_FAILURE() << "upgraded a version 5 file sealed as 4";
  } catch (const FileError& e) {
    EXPECT_NE(std::string(e.what()).find("attribute format is not a variable-length string"),
              std::string::npos)
        << e.what();
  }
}

TEST_F(GraspMapFileTest, QualityConventionsRoundTrip) {
  GraspMapParameters parameters = map_.parameters();
  EXPECT_EQ(parameters.gws, "l1");
  EXPECT_EQ(parameters.ows, "cone");
  parameters.gws = "linf";
  parameters.ows = "normal";
  const GraspMap map(mesh_, parameters);
  const fs::path path = test::temp_dir("grasp-maps") / "conventions.h5";
  save_grasp_map(map, path);
  EXPECT_EQ(load_grasp_map(path).parameters(), parameters);
  EXPECT_EQ(map_.parameters().difference(parameters), "gws l1 vs linf");
}

TEST_F(GraspMapFileTest, SavingIntoAMissingDirectoryFailsCleanly) {
  const fs::path path = test::temp_dir("grasp-maps") / "no" / "such" / "dir" / "map.h5";
  EXPECT_THROW(save_grasp_map(map_, path), FileError);
  EXPECT_FALSE(fs::exists(path));
}

}  // namespace
}  // namespace graspmap
