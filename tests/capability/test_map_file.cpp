#include <gtest/gtest.h>

#include <hdf5.h>

#include <fstream>
#include <limits>
#include <vector>

#include "capability_fixtures.hpp"
#include "graspmap/capability/map_file.hpp"
#include "graspmap/capability/sphere_map_builder.hpp"
#include "graspmap/core/atomic_file.hpp"
#include "graspmap/core/error.hpp"
#include "graspmap/core/fnv1a.hpp"
#include "test_support.hpp"

namespace graspmap {
namespace {

namespace fs = std::filesystem;

class MapFileTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    MapSettings settings;
    settings.voxel_edge = 0.1;
    settings.points = 70;  // not a multiple of 8 or 64: exercises the partial last byte and word
    settings.rolls = 2;
    spheres_ = new ReachabilitySphereMap(build_sphere_map(test::tilted_cone_oracle(), settings));
    map_ = new CapabilityMap(CapabilityMap::fit(*spheres_));
  }
  static void TearDownTestSuite() {
    delete map_;
    delete spheres_;
  }
  fs::path saved(const std::string& name) {
    const fs::path path = test::temp_dir("maps") / name;
    save_capability_file(path, *spheres_, *map_);
    return path;
  }
  /// Expects a FileError whose message contains `words`.
  static void expect_refused(const fs::path& path, const std::string& words) {
    try {
      load_capability_map(path);
      ADD_FAILURE() << "loaded a broken file: " << path;
    } catch (const FileError& e) {
      EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
    }
  }
  static ReachabilitySphereMap* spheres_;
  static CapabilityMap* map_;
};
ReachabilitySphereMap* MapFileTest::spheres_ = nullptr;
CapabilityMap* MapFileTest::map_ = nullptr;

TEST_F(MapFileTest, RoundTripKeepsEverything) {
  const fs::path path = saved("arm.h5");
  const ReachabilitySphereMap spheres = load_sphere_map(path);
  EXPECT_TRUE(spheres == *spheres_);
  const CapabilityMap map = load_capability_map(path);
  EXPECT_TRUE(map.header().difference(map_->header()).empty())
      << map.header().difference(map_->header());
  EXPECT_EQ(map.header().reach.radius, map_->header().reach.radius);
  ASSERT_EQ(map.size(), map_->size());
  for (std::size_t v = 0; v < map.size(); ++v) {
    EXPECT_EQ(map.shape(v).kind, map_->shape(v).kind);
    EXPECT_EQ(map.shape(v).axis, map_->shape(v).axis);
    EXPECT_EQ(map.shape(v).angle, map_->shape(v).angle);
    EXPECT_EQ(map.sfe(v), map_->sfe(v));
    EXPECT_EQ(map.reachability_index(v), map_->reachability_index(v));
  }
  EXPECT_EQ(map.mean_sfe(), map_->mean_sfe());
  // No temporary file is left beside the target.
  std::size_t files = 0;
  for (const auto& entry : fs::directory_iterator(path.parent_path()))
    files += entry.is_regular_file();
  EXPECT_EQ(files, 1u);
}

TEST_F(MapFileTest, CheckpointIsNotAMap) {
  const fs::path path = test::temp_dir("maps") / "partial.h5";
  save_checkpoint(path, *spheres_);
  expect_refused(path, "checkpoint");
  EXPECT_TRUE(load_sphere_map(path, true) == *spheres_);
}

TEST_F(MapFileTest, MissingAndNonHdf5FilesAreRefused) {
  const fs::path dir = test::temp_dir("bad");
  expect_refused(dir / "none.h5", "no such file");
  write_text_atomically(dir / "text.h5", "this is not an HDF5 file\n");
  expect_refused(dir / "text.h5", "not a graspmap capability map (no capability-map header)");
  expect_refused(dir, "is a directory, not a capability map");
  write_text_atomically(dir / "empty.h5", "");
  expect_refused(dir / "empty.h5", "empty file, not a capability map");
}

/// Rewrites the 512-byte seal for the file's current bytes (the format of the seal, written out
/// here independently of the library's code).
void reseal(const fs::path& path, int version = kCapabilityFormatVersion) {
  std::string bytes = read_file(path);
  std::string seal = "graspmap capability map\nformat_version " + std::to_string(version) +
                     "\nbytes " + std::to_string(bytes.size()) + "\nfnv1a64 " +
                     hex16(fnv1a(std::string_view(bytes).substr(512))) + "\n";
  seal.resize(512, '\0');
  bytes.replace(0, 512, seal);
  write_text_atomically(path, bytes);
}

// Version 2 seals the file like the grasp map: HDF5 parses nothing of a damaged file (a damaged
// global heap of a version 1 file crashed HDF5 inside H5HG_read, tests/fuzz/regressions).
TEST_F(MapFileTest, TheSealIsCheckedBeforeHdf5ReadsTheFile) {
  const fs::path path = saved("sealed.h5");
  const std::string bytes = read_file(path);
  ASSERT_GT(bytes.size(), 600u);
  EXPECT_EQ(bytes.rfind("graspmap capability map\nformat_version 2\nbytes " +
                            std::to_string(bytes.size()) + "\nfnv1a64 " +
                            hex16(fnv1a(std::string_view(bytes).substr(512))) + "\n",
                        0),
            0u);
  // One flipped bit anywhere after the seal, in the HDF5 superblock, in the middle and in the
  // last byte; the sphere map and the checkpoint reader check it too.
  for (const std::size_t at :
       {std::size_t{512}, std::size_t{515}, bytes.size() / 2, bytes.size() - 1}) {
    std::string flipped = bytes;
    flipped[at] = static_cast<char>(flipped[at] ^ 0x04);
    const fs::path damaged = path.parent_path() / ("flipped" + std::to_string(at) + ".h5");
    write_text_atomically(damaged, flipped);
    expect_refused(damaged, "corrupted file (checksum mismatch)");
    EXPECT_THROW(load_sphere_map(damaged, true), FileError);
  }
  // The seal itself damaged, of another version, or the file cut or extended.
  std::string edited = bytes;
  edited.replace(edited.find("bytes"), 5, "bytez");
  write_text_atomically(path.parent_path() / "header.h5", edited);
  expect_refused(path.parent_path() / "header.h5", "damaged capability-map header");
  write_text_atomically(path.parent_path() / "newer.h5", bytes);
  reseal(path.parent_path() / "newer.h5", 3);
  expect_refused(path.parent_path() / "newer.h5",
                 "capability map format version 3, this graspmap reads 2");
  write_text_atomically(path.parent_path() / "longer.h5", bytes + "x");
  expect_refused(path.parent_path() / "longer.h5",
                 "truncated or extended file: " + std::to_string(bytes.size() + 1) +
                     " bytes, the header says " + std::to_string(bytes.size()));
}

// A version 1 file (no seal: HDF5 from byte 0) cannot be checked before HDF5 parses it, so it is
// refused unread, with the advice to rebuild it.
TEST_F(MapFileTest, UnsealedVersion1FilesAreRefusedUnread) {
  // An HDF5 file as version 1 wrote it: no user block, HDF5's signature at byte 0.
  const fs::path unsealed = test::temp_dir("maps") / "unsealed.h5";
  const hid_t file = H5Fcreate(unsealed.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  ASSERT_GE(file, 0);
  H5Fclose(file);
  ASSERT_EQ(read_file(unsealed).substr(0, 8), std::string("\x89HDF\r\n\x1a\n", 8));
  expect_refused(unsealed, "an HDF5 file without a seal: a capability map of format version 1");
  expect_refused(unsealed, "rebuild it with 'graspmap capmap build'");
  EXPECT_THROW(load_sphere_map(unsealed, true), FileError);
}

TEST_F(MapFileTest, TruncatedFilesAreRefused) {
  const fs::path path = saved("arm.h5");
  const std::string bytes = read_file(path);
  for (double keep : {0.9, 0.5, 0.1}) {
    const fs::path cut = path.parent_path() / ("cut" + std::to_string(keep) + ".h5");
    const auto length = static_cast<std::size_t>(keep * static_cast<double>(bytes.size()));
    write_text_atomically(cut, std::string_view(bytes).substr(0, length));
    EXPECT_THROW(load_capability_map(cut), FileError) << keep;
  }
}

/// The file offset of a contiguous dataset's raw data.
haddr_t data_offset(const fs::path& path, const char* dataset) {
  const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  const hid_t set = H5Dopen2(file, dataset, H5P_DEFAULT);
  const haddr_t offset = H5Dget_offset(set);
  H5Dclose(set);
  H5Fclose(file);
  return offset;
}

TEST_F(MapFileTest, FlippedDataBytesAreDetected) {
  for (const char* dataset : {"reachability", "shape_axis", "sfe", "voxel_status"}) {
    const fs::path path = saved(std::string(dataset) + ".h5");
    const haddr_t offset = data_offset(path, dataset);
    ASSERT_NE(offset, HADDR_UNDEF);
    std::string bytes = read_file(path);
    bytes[offset + 5] = static_cast<char>(bytes[offset + 5] ^ 0x10);
    write_text_atomically(path, bytes);
    expect_refused(path, "corrupted file (checksum mismatch)");
    // Resealed (as anyone can), the content hash still catches the damage.
    reseal(path);
    expect_refused(path, "content hash mismatch: the map data is corrupted");
  }
}

/// Rewrites one attribute of a saved map with the HDF5 API (a file made by another tool).
void overwrite_attribute(const fs::path& path, const char* name, hid_t type, const void* values) {
  const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  const hid_t attribute = H5Aopen(file, name, H5P_DEFAULT);
  H5Awrite(attribute, type, values);
  H5Aclose(attribute);
  H5Fclose(file);
  reseal(path);
}

void overwrite_int_attribute(const fs::path& path, const char* name, int value) {
  overwrite_attribute(path, name, H5T_NATIVE_INT, &value);
}

/// Reads a whole dataset of a saved map as T.
template <class T>
std::vector<T> read_all(hid_t file, const char* name, hid_t type) {
  const hid_t set = H5Dopen2(file, name, H5P_DEFAULT);
  const hid_t space = H5Dget_space(set);
  std::vector<T> values(static_cast<std::size_t>(H5Sget_simple_extent_npoints(space)));
  H5Dread(set, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data());
  H5Sclose(space);
  H5Dclose(set);
  return values;
}

/// Sets one double of dataset `name` (shape_axis or shape_angle) or one float (sfe) of a saved
/// map and stores the content hash of the changed data, as a tool that knows the format would:
/// the file passes every integrity check and only the values can be refused.
void rewrite_value(const fs::path& path, const char* name, std::size_t index, double value) {
  const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  auto status = read_all<std::uint8_t>(file, "voxel_status", H5T_NATIVE_UINT8);
  auto packed = read_all<std::uint8_t>(file, "reachability", H5T_NATIVE_UINT8);
  auto type = read_all<std::uint8_t>(file, "shape_type", H5T_NATIVE_UINT8);
  auto axis = read_all<double>(file, "shape_axis", H5T_NATIVE_DOUBLE);
  auto angle = read_all<double>(file, "shape_angle", H5T_NATIVE_DOUBLE);
  auto reach_index = read_all<float>(file, "reachability_index", H5T_NATIVE_FLOAT);
  auto sfe = read_all<float>(file, "sfe", H5T_NATIVE_FLOAT);
  const std::string changed = name;
  if (changed == "shape_axis") axis.at(index) = value;
  if (changed == "shape_angle") angle.at(index) = value;
  if (changed == "sfe") sfe.at(index) = static_cast<float>(value);
  const bool is_float = changed == "sfe";
  const hid_t set = H5Dopen2(file, name, H5P_DEFAULT);
  H5Dwrite(set, is_float ? H5T_NATIVE_FLOAT : H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT,
           is_float                  ? static_cast<const void*>(sfe.data())
           : changed == "shape_axis" ? static_cast<const void*>(axis.data())
                                     : static_cast<const void*>(angle.data()));
  H5Dclose(set);
  Fnv1a hash;  // the order of map_file.cpp's content_hash
  auto add = [&hash](const auto& values) {
    hash.bytes(values.data(), values.size() * sizeof(values[0]));
  };
  add(status);
  add(packed);
  add(type);
  add(axis);
  add(angle);
  add(reach_index);
  add(sfe);
  const std::string text = hex16(hash.value());
  H5Adelete(file, "content_hash");
  const hid_t string_type = H5Tcopy(H5T_C_S1);  // fixed-length, as version 2 stores strings
  H5Tset_size(string_type, text.size());
  H5Tset_strpad(string_type, H5T_STR_NULLPAD);
  H5Tset_cset(string_type, H5T_CSET_UTF8);
  const hid_t scalar = H5Screate(H5S_SCALAR);
  const hid_t attribute =
      H5Acreate2(file, "content_hash", string_type, scalar, H5P_DEFAULT, H5P_DEFAULT);
  H5Awrite(attribute, string_type, text.data());
  H5Aclose(attribute);
  H5Sclose(scalar);
  H5Tclose(string_type);
  H5Fclose(file);
  reseal(path);
}

TEST_F(MapFileTest, EmptyVoxelsCarryNoNaN) {
  std::size_t empty = map_->shapes().size();
  for (std::size_t v = 0; v < map_->shapes().size() && empty == map_->shapes().size(); ++v)
    if (map_->shape(v).kind == ShapeKind::empty) empty = v;
  ASSERT_LT(empty, map_->shapes().size()) << "the test map has no empty voxel";
  // What the library writes for an empty voxel: the default axis, angle 0, SFE 0, index 0.
  EXPECT_EQ(map_->shape(empty).axis, Eigen::Vector3d::UnitZ());
  EXPECT_EQ(map_->shape(empty).angle, 0.0);
  EXPECT_EQ(map_->sfe(empty), 0.0f);
  EXPECT_EQ(map_->reachability_index(empty), 0.0f);
  const fs::path intact = saved("rehashed.h5");
  rewrite_value(intact, "shape_angle", empty, 0.0);  // the same value: the rewrite itself is sound
  EXPECT_NO_THROW(load_capability_map(intact));
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::string voxel = "voxel " + std::to_string(empty) + ": ";
  const fs::path axis = saved("nan-axis.h5");
  rewrite_value(axis, "shape_axis", 3 * empty + 1, nan);
  expect_refused(axis, voxel + "the shape axis is not a unit vector");
  const fs::path angle = saved("nan-angle.h5");
  rewrite_value(angle, "shape_angle", empty, nan);
  expect_refused(angle, voxel + "the shape axis is not a unit vector or its angle");
  const fs::path sfe = saved("nan-sfe.h5");
  rewrite_value(sfe, "sfe", empty, nan);
  expect_refused(sfe, voxel + "its reachability index or shape fit error is not a finite");
}

TEST_F(MapFileTest, OtherFormatVersionsAndInconsistentParametersAreRefused) {
  const fs::path newer = saved("newer.h5");
  overwrite_int_attribute(newer, "format_version", 3);  // behind a seal of version 2
  expect_refused(newer, "capability map format version 3, this graspmap reads 2");
  const fs::path points = saved("points.h5");
  overwrite_int_attribute(points, "points", 71);
  expect_refused(points, "sphere_directions has the wrong shape");
  const fs::path rolls = saved("rolls.h5");
  overwrite_int_attribute(rolls, "rolls", 0);
  expect_refused(rolls, "rolls");
}

// Version 2 stores its strings fixed-length, in the attribute: a variable-length one (read
// through HDF5's global heap, whose damaged lengths crashed H5Aread) is refused unread: by the
// structure check, before HDF5 opens the file.
TEST_F(MapFileTest, VariableLengthStringsAreRefusedUnread) {
  const fs::path path = saved("vlen.h5");
  const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  ASSERT_GE(file, 0);
  H5Adelete(file, "content");
  const hid_t type = H5Tcopy(H5T_C_S1);
  H5Tset_size(type, H5T_VARIABLE);
  const hid_t scalar = H5Screate(H5S_SCALAR);
  const hid_t attribute = H5Acreate2(file, "content", type, scalar, H5P_DEFAULT, H5P_DEFAULT);
  const char* value = "complete";
  H5Awrite(attribute, type, &value);
  H5Aclose(attribute);
  H5Sclose(scalar);
  H5Tclose(type);
  H5Fclose(file);
  reseal(path);
  expect_refused(path, "the datatype of attribute content of / is variable-length");
}

TEST_F(MapFileTest, HugeDeclaredGridIsRefusedBeforeAllocating) {
  // grid_dims 4000^3 = 64 G voxels: refused from the header alone.
  const fs::path path = saved("huge.h5");
  const int dims[3] = {4000, 4000, 4000};
  overwrite_attribute(path, "grid_dims", H5T_NATIVE_INT, dims);
  expect_refused(path, "too large");
}

TEST_F(MapFileTest, NonFiniteReachSphereIsRefused) {
  const fs::path path = saved("reach.h5");
  const double nan = std::numeric_limits<double>::quiet_NaN();
  overwrite_attribute(path, "reach_radius", H5T_NATIVE_DOUBLE, &nan);
  expect_refused(path, "reach sphere (reach_center, reach_radius) is not finite");
}

TEST_F(MapFileTest, DatasetsThatDeclareDataTheFileDoesNotHoldAreRefused) {
  // A dataset of the right shape whose storage was never written: HDF5 reads fill values, and a
  // declared 64 M-voxel grid made us allocate gigabytes for a file of a few kilobytes.
  const fs::path path = saved("unwritten.h5");
  const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  const hid_t old = H5Dopen2(file, "reachability", H5P_DEFAULT);
  const hid_t space = H5Dget_space(old);
  H5Dclose(old);
  H5Ldelete(file, "reachability", H5P_DEFAULT);
  const hid_t properties = H5Pcreate(H5P_DATASET_CREATE);
  H5Pset_alloc_time(properties, H5D_ALLOC_TIME_LATE);
  const hid_t set =
      H5Dcreate2(file, "reachability", H5T_STD_U8LE, space, H5P_DEFAULT, properties, H5P_DEFAULT);
  ASSERT_GE(set, 0);
  H5Dclose(set);
  H5Pclose(properties);
  H5Sclose(space);
  H5Fclose(file);
  reseal(path);
  expect_refused(path, "dataset reachability claims more values than the file holds");
}

TEST(SphereMapRestore, RefusesBitsOfVoxelsThatWereNotSampled) {
  MapHeader header;
  header.grid = VoxelGrid(Eigen::Vector3d::Zero(), 0.1, {1, 1, 2});
  header.points = 70;
  header.rolls = 1;
  ReachabilitySphereMap map(header);
  // Two words per voxel; voxel 1 is outside the reach yet claims point 3.
  EXPECT_THROW(map.restore({1, 2}, {1, 0, 8, 0}), InputError);
  // Point 70 (bit 6 of the second word) does not exist.
  EXPECT_THROW(map.restore({1, 1}, {0, std::uint64_t{1} << 6, 0, 0}), InputError);
  map.restore({1, 1}, {1, std::uint64_t{1} << 5, 0, 0});
  EXPECT_EQ(map.reachable_count(0), 2);
  EXPECT_TRUE(map.point_reachable(0, 69));
}

TEST_F(MapFileTest, MapOfAnotherArmIsRefused) {
  const fs::path path = saved("arm.h5");
  const CapabilityMap map = load_capability_map(path);
  OracleDescription other = test::tilted_cone_oracle().description();
  EXPECT_NO_THROW(require_same_arm(path, map.header(), other));
  other.model_hash = "0123456789abcdef";
  EXPECT_THROW(require_same_arm(path, map.header(), other), FileError);
  other = test::tilted_cone_oracle().description();
  other.tip_link = "wrist";
  EXPECT_THROW(require_same_arm(path, map.header(), other), FileError);
}

}  // namespace
}  // namespace graspmap
