#include <gtest/gtest.h>

#include <filesystem>
#include <stdexcept>

#include "graspmap/core/atomic_file.hpp"
#include "graspmap/core/error.hpp"
#include "test_support.hpp"

namespace graspmap {
namespace {

namespace fs = std::filesystem;

TEST(AtomicFile, WritesAndReadsBack) {
  const fs::path dir = test::temp_dir("atomic");
  write_text_atomically(dir / "a.txt", "hello\n");
  EXPECT_EQ(read_file(dir / "a.txt"), "hello\n");
  write_text_atomically(dir / "a.txt", "second");
  EXPECT_EQ(read_file(dir / "a.txt"), "second");
}

TEST(AtomicFile, FailedWriteLeavesOldFileAndNoTemporary) {
  const fs::path dir = test::temp_dir("atomic");
  write_text_atomically(dir / "a.txt", "old");
  EXPECT_THROW(write_file_atomically(dir / "a.txt",
                                     [](const fs::path& temp) {
                                       write_text_atomically(temp, "partial");
                                       throw std::runtime_error("crash while writing");
                                     }),
               std::runtime_error);
  EXPECT_EQ(read_file(dir / "a.txt"), "old");
  int files = 0;
  for ([[maybe_unused]] const auto& entry : fs::directory_iterator(dir)) ++files;
  EXPECT_EQ(files, 1) << "the temporary file was removed";
}

TEST(AtomicFile, ClearErrors) {
  const fs::path dir = test::temp_dir("atomic");
  EXPECT_THROW(write_text_atomically(dir / "missing-dir" / "a.txt", "x"), FileError);
  EXPECT_THROW(write_text_atomically(dir, "x"), FileError);
  EXPECT_THROW(read_file(dir / "nope.txt"), FileError);
  EXPECT_THROW(read_file(dir), FileError);
}

}  // namespace
}  // namespace graspmap
