#pragma once

// Grasp-map files edited through HDF5's C API, as an older graspmap wrote them or as anyone can
// edit and reseal them, for the file and cache tests. The seal's format is written out here
// independently of the library's code.

#include <gtest/gtest.h>

#include <hdf5.h>

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "graspmap/core/atomic_file.hpp"
#include "graspmap/core/fnv1a.hpp"
#include "graspmap/grasp_map/grasp_map_file.hpp"
#include "test_support.hpp"

namespace graspmap::test {

/// Rewrites the 512-byte seal for the file's current bytes, as format `version`.
inline void reseal_grasp_map(const std::filesystem::path& path,
                             int version = kGraspMapFormatVersion) {
  std::string bytes = read_file(path);
  std::string seal = "graspmap grasp map\nformat_version " + std::to_string(version) + "\nbytes " +
                     std::to_string(bytes.size()) + "\nfnv1a64 " +
                     hex16(fnv1a(std::string_view(bytes).substr(512))) + "\n";
  seal.resize(512, '\0');
  bytes.replace(0, 512, seal);
  write_bytes(path, bytes);
}

/// The names of the root group's string attributes.
inline std::vector<std::string> string_attribute_names(hid_t file) {
  std::vector<std::string> names;
  H5Aiterate2(
      file, H5_INDEX_NAME, H5_ITER_INC, nullptr,
      [](hid_t location, const char* name, const H5A_info_t*, void* data) -> herr_t {
        const hid_t attribute = H5Aopen(location, name, H5P_DEFAULT);
        const hid_t type = H5Aget_type(attribute);
        if (H5Tget_class(type) == H5T_STRING)
          static_cast<std::vector<std::string>*>(data)->push_back(name);
        H5Tclose(type);
        H5Aclose(attribute);
        return 0;
      },
      &names);
  return names;
}

/// The value of a fixed-length string attribute (null-padded).
inline std::string fixed_string_attribute(hid_t file, const std::string& name) {
  const hid_t attribute = H5Aopen(file, name.c_str(), H5P_DEFAULT);
  const hid_t type = H5Aget_type(attribute);
  std::string value(H5Tget_size(type), '\0');
  EXPECT_GE(H5Aread(attribute, type, value.data()), 0) << name;
  H5Tclose(type);
  H5Aclose(attribute);
  return value.substr(0, value.find('\0'));
}

/// Replaces the root attribute `name` by a scalar string holding `value`: variable-length (in
/// HDF5's global heap, as format versions 1-4 stored every string) or fixed-length.
inline void write_string_attribute(hid_t file, const std::string& name, const std::string& value,
                                   bool variable) {
  if (H5Aexists(file, name.c_str()) > 0) {
    ASSERT_GE(H5Adelete(file, name.c_str()), 0);
  }
  const hid_t type = H5Tcopy(H5T_C_S1);
  H5Tset_size(type, variable ? H5T_VARIABLE : std::max<std::size_t>(value.size(), 1));
  H5Tset_cset(type, H5T_CSET_UTF8);
  const hid_t space = H5Screate(H5S_SCALAR);
  const hid_t attribute = H5Acreate2(file, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT);
  ASSERT_GE(attribute, 0);
  const char* text = value.c_str();
  std::string padded = value;
  padded.resize(std::max<std::size_t>(value.size(), 1), '\0');
  ASSERT_GE(H5Awrite(attribute, type, variable ? static_cast<const void*>(&text) : padded.data()),
            0);
  H5Aclose(attribute);
  H5Sclose(space);
  H5Tclose(type);
}

/// Rewrites a file of the current version as format `version` (1-4) wrote it: every string
/// attribute variable-length, `format_version` = `version`, no gws and ows in version 1; then
/// reseals it as that version. (The datasets of versions 1-2 stay: those readers ignore them.)
inline void make_legacy(const std::filesystem::path& path, int version) {
  const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  ASSERT_GE(file, 0);
  for (const std::string& name : string_attribute_names(file))
    write_string_attribute(file, name, fixed_string_attribute(file, name), true);
  if (version == 1) {
    ASSERT_GE(H5Adelete(file, "gws"), 0);
    ASSERT_GE(H5Adelete(file, "ows"), 0);
  }
  const hid_t attribute = H5Aopen(file, "format_version", H5P_DEFAULT);
  ASSERT_GE(attribute, 0);
  const std::int32_t stored = version;
  ASSERT_GE(H5Awrite(attribute, H5T_NATIVE_INT32, &stored), 0);
  H5Aclose(attribute);
  H5Fclose(file);
  reseal_grasp_map(path, version);
}

}  // namespace graspmap::test
