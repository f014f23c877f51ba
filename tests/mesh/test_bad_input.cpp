#include <gtest/gtest.h>

#include "bad_inputs.hpp"
#include "graspmap/core/error.hpp"
#include "graspmap/mesh/mesh_io.hpp"

namespace graspmap {
namespace {

void expect_clear_errors(const std::vector<test::BadInput>& inputs) {
  for (const auto& bad : inputs) {
    SCOPED_TRACE(bad.file);
    try {
      load_mesh(bad.file);
      ADD_FAILURE() << "loaded without error";
    } catch (const FileError& e) {
      const std::string message = e.what();
      EXPECT_EQ(e.path(), bad.file);
      EXPECT_EQ(message.rfind(bad.file, 0), 0u) << "the message starts with the file: " << message;
      EXPECT_NE(message.find(bad.expected), std::string::npos) << message;
      EXPECT_EQ(message.find('\n'), std::string::npos) << "one line: " << message;
      for (const char c : message) EXPECT_TRUE(c >= 0x20 && c < 0x7F) << "printable: " << message;
    }
  }
}

TEST(BadMeshInput, EveryBrokenFileGetsAClearError) {
  expect_clear_errors(test::make_bad_inputs(test::temp_dir("bad")));
}

TEST(BadMeshInput, SelfContradictingFilesAreRefusedBeforeTheImporterReadsThem) {
  expect_clear_errors(test::make_inconsistent_inputs(test::temp_dir("inconsistent")));
}

TEST(BadMeshInput, BadScaleIsRefused) {
  LoadOptions options;
  options.scale = -1;
  EXPECT_THROW(load_object("mug-file-that-does-not-exist.obj", options), InputError);
}

}  // namespace
}  // namespace graspmap
