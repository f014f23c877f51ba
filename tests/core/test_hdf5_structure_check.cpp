// The strict pre-parser of sealed HDF5 files (hdf5::check_structure): a small file written by
// hdf5::Writer passes it; hand-damaged copies of it, resealed, are refused with the byte named
// before HDF5 opens them (without the check HDF5 divides by zero on the layout version, and
// trusts the sizes of the others).
#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "graspmap/core/atomic_file.hpp"
#include "graspmap/core/error.hpp"
#include "graspmap/core/hdf5_file.hpp"
#include "test_support.hpp"

namespace graspmap {
namespace {

namespace fs = std::filesystem;

constexpr hdf5::SealedFormat kFormat{"graspmap structure test", "test file", 1, 1, nullptr};

/// A file as the formats write them: string and numeric attributes of the root, a group with a
/// checksummed (chunked) dataset, a contiguous 2-D dataset.
fs::path written(const std::string& name) {
  const fs::path path = test::temp_dir("hdf5-structure") / name;
  {
    const auto held = hdf5::lock();
    hdf5::Writer out(path, path, hdf5::kSealBytes);
    out.string_attribute("format", kFormat.name);
    out.attribute<double>("scale", 0.5);
    out.attribute<std::int32_t>("count", 3);
    out.group("g");
    std::vector<double> values(100);
    for (std::size_t i = 0; i < values.size(); ++i) values[i] = static_cast<double>(i);
    out.dataset("g/checked", values, hdf5::Storage::checksummed);
    const std::vector<std::uint8_t> grid(12, 7);
    out.dataset("plain", grid, {4, 3}, hdf5::Storage::contiguous);
    out.close();
  }
  hdf5::write_seal(kFormat, path, path);
  return path;
}

/// The offset of the only occurrence of `pattern` in `bytes`.
std::size_t find_once(const std::string& bytes, const std::string& pattern) {
  const std::size_t at = bytes.find(pattern);
  EXPECT_NE(at, std::string::npos) << "pattern not in the file";
  EXPECT_EQ(bytes.find(pattern, at + 1), std::string::npos) << "pattern found twice";
  return at;
}

void put(std::string& bytes, std::size_t at, std::uint64_t value, int width) {
  for (int i = 0; i < width; ++i) bytes[at + i] = static_cast<char>(value >> (8 * i) & 0xff);
}

std::uint64_t get(const std::string& bytes, std::size_t at, int width) {
  std::uint64_t value = 0;
  for (int i = width - 1; i >= 0; --i)
    value = value << 8 | static_cast<unsigned char>(bytes[at + i]);
  return value;
}

/// A copy of the written file edited by `edit` (given the bytes, returning the byte the check
/// must name), resealed so that the seal passes.
struct Damaged {
  fs::path path;
  std::size_t at;
};

Damaged damaged(const std::string& name, const std::function<std::size_t(std::string&)>& edit) {
  const fs::path path = written(name);
  std::string bytes = read_file(path);
  const std::size_t at = edit(bytes);
  test::write_bytes(path, bytes);
  hdf5::write_seal(kFormat, path, path);
  EXPECT_EQ(hdf5::check_seal(kFormat, path), 1);
  return {path, at};
}

/// The check and the Reader (the readers' one way in) refuse `file` naming `what` at its byte.
void expect_refused(const Damaged& file, const std::string& what) {
  const std::string expected =
      "the file's HDF5 structure is damaged: " + what + " at byte " + std::to_string(file.at);
  try {
    hdf5::check_structure(file.path, hdf5::Text::fixed);
    ADD_FAILURE() << "accepted: " << file.path;
  } catch (const FileError& e) {
    EXPECT_EQ(e.problem(), expected);
  }
  const auto held = hdf5::lock();
  try {
    const hdf5::Reader in(file.path, "test file", hdf5::Text::fixed);
    ADD_FAILURE() << "opened: " << file.path;
  } catch (const FileError& e) {
    EXPECT_EQ(e.problem(), expected);
  }
}

// The layout message of the chunked dataset: its message header (type 8, 24 bytes, no flags),
// then version 3, class 2 (chunked), 2 dimensions (the dataset's 1 and the value size).
const std::string kChunkedLayout("\x08\x00\x18\x00\x00\x00\x00\x00\x03\x02\x02", 11);
// The contiguous one: version 3, class 1.
const std::string kContiguousLayout("\x08\x00\x18\x00\x00\x00\x00\x00\x03\x01", 10);

/// The byte of the root group's object header (the superblock's root entry names it).
std::size_t root_header(const std::string& bytes) {
  return static_cast<std::size_t>(hdf5::kSealBytes + get(bytes, hdf5::kSealBytes + 64, 8));
}

TEST(Hdf5StructureCheck, WhatTheWriterWritesPasses) {
  const fs::path path = written("good.h5");
  EXPECT_NO_THROW(hdf5::check_structure(path, hdf5::Text::fixed));
  EXPECT_NO_THROW(hdf5::check_structure(path, hdf5::Text::variable));
  const auto held = hdf5::lock();
  const hdf5::Reader in(path, "test file", hdf5::Text::fixed);
  EXPECT_EQ(in.dataset<double>("g/checked").size(), 100u);
  EXPECT_EQ(in.dataset<std::uint8_t>("plain", {4, 3}).size(), 12u);
  EXPECT_EQ(in.attribute<double>("scale"), 0.5);
}

// The class of the first fuzzing finding (SIGFPE in H5D__chunk_set_info): a layout message's
// version byte 3 -> 1, which HDF5 decodes in the old layout and divides by zero chunk sizes.
TEST(Hdf5StructureCheck, ALayoutMessageOfVersionOneIsRefused) {
  const Damaged file = damaged("layout1.h5", [](std::string& bytes) {
    const std::size_t at = find_once(bytes, kChunkedLayout) + 8;
    bytes[at] = 1;
    return at;
  });
  expect_refused(file, "the layout message of /g/checked has version 1 (graspmap writes 3)");
}

TEST(Hdf5StructureCheck, AZeroChunkDimensionIsRefused) {
  const Damaged file = damaged("chunk0.h5", [](std::string& bytes) {
    const std::size_t at = find_once(bytes, kChunkedLayout) + 8 + 11;  // the first chunk dim
    put(bytes, at, 0, 4);
    return at;
  });
  expect_refused(file,
                 "the layout message of /g/checked has a chunk dimension of 0 for a "
                 "dataset dimension of 100");
}

// The class of the heap-buffer-overflow and use-after-free under H5Aexists: a message whose size
// runs past the object header chunk it lies in.
TEST(Hdf5StructureCheck, AMessageOverrunningItsChunkIsRefused) {
  const Damaged file = damaged("overrun.h5", [](std::string& bytes) {
    // The attribute "scale": its name follows the message header and the attribute's own
    // 8-byte header.
    const std::size_t at = find_once(bytes, std::string("scale\0", 6)) - 16;
    EXPECT_EQ(get(bytes, at, 2), 0x000Cu) << "not an attribute message";
    put(bytes, at + 2, 0xFFF8, 2);
    return at;
  });
  expect_refused(file,
                 "a message of type 12 (65528 bytes) overruns the object header of /'s chunk");
}

TEST(Hdf5StructureCheck, AnAttributeValueOverrunningItsMessageIsRefused) {
  const Damaged file = damaged("attribute.h5", [](std::string& bytes) {
    const std::size_t attribute = find_once(bytes, std::string("count\0", 6)) - 8;
    // Its dataspace grown from scalar to 1-D of 1000 values: 4000 bytes in a 48-byte message.
    const std::size_t space = attribute + 8 + 8 + 16;
    EXPECT_EQ(get(bytes, space, 2), 1u) << "not a version-1 scalar dataspace";
    bytes[space + 1] = 1;
    put(bytes, space + 8, 1000, 8);
    put(bytes, attribute + 6, 16, 2);
    return space + 16;
  });
  expect_refused(file, "attribute count of /'s value overruns its message");
}

TEST(Hdf5StructureCheck, AnAddressPastTheEndOfTheFileIsRefused) {
  const Damaged file = damaged("address.h5", [](std::string& bytes) {
    const std::size_t at = find_once(bytes, kContiguousLayout) + 8 + 2;  // the data address
    put(bytes, at, bytes.size(), 8);
    return at;
  });
  expect_refused(file, "the data of /plain (12 bytes at address " +
                           std::to_string(read_file(file.path).size()) +
                           ") lies past the end of the file");
}

// The class of the 12 GB allocation in H5C_protect under H5O_protect: a header chunk HDF5 would
// load whole, larger than the file.
TEST(Hdf5StructureCheck, AHeaderChunkLargerThanTheFileIsRefused) {
  const Damaged file = damaged("chunk.h5", [](std::string& bytes) {
    const std::size_t at = root_header(bytes) + 8;
    put(bytes, at, 0xC0000000u, 4);
    return at;
  });
  expect_refused(file,
                 "the object header of / declares a chunk of 3221225472 bytes, past the "
                 "end of the file");
}

TEST(Hdf5StructureCheck, AWrongMessageCountIsRefused) {
  std::uint64_t count = 0;
  const Damaged file = damaged("count.h5", [&count](std::string& bytes) {
    const std::size_t at = root_header(bytes) + 2;
    count = get(bytes, at, 2) + 1;
    put(bytes, at, count, 2);
    return at;
  });
  expect_refused(file, "the object header of / holds " + std::to_string(count - 1) +
                           " messages, its count says " + std::to_string(count));
}

TEST(Hdf5StructureCheck, AnEndOfFileOtherThanTheFilesIsRefused) {
  const Damaged file = damaged("eof.h5", [](std::string& bytes) {
    bytes += std::string(8, '\0');
    return hdf5::kSealBytes + 40;
  });
  const std::uint64_t size = read_file(file.path).size();
  expect_refused(file, "end-of-file address " + std::to_string(size - 8) + " in a file of " +
                           std::to_string(size) + " bytes");
}

// A variable-length string (its text in the global heap, which H5Aread trusts) only where the
// caller allows it: the legacy grasp maps a user trusts.
TEST(Hdf5StructureCheck, AVariableLengthTypeIsRefusedUnlessAllowed) {
  const Damaged file = damaged("vlen.h5", [](std::string& bytes) {
    const std::size_t type = find_once(bytes, std::string("format\0", 7)) + 8;
    EXPECT_EQ(get(bytes, type, 1), 0x13u) << "not a version-1 string datatype";
    bytes[type] = 0x19;  // version 1, class 9 (variable-length)
    return type;
  });
  expect_refused(file,
                 "the datatype of attribute format of / is variable-length (graspmap "
                 "writes fixed-length strings)");
}

}  // namespace
}  // namespace graspmap
