// The shipped data folder: $GRASPMAP_DATA_DIR first, else the installed copy or (here, in a
// build tree) the source tree's data/.
#include "graspmap/core/data_dir.hpp"

#include <cstdlib>
#include <filesystem>

#include <gtest/gtest.h>

namespace graspmap {
namespace {

TEST(DataDir, EnvironmentOverridesAndOtherwiseTheShippedHandsAreFound) {
  const char* saved = std::getenv("GRASPMAP_DATA_DIR");
  const std::string previous = saved ? saved : "";
  ::setenv("GRASPMAP_DATA_DIR", "/some/where", 1);
  EXPECT_EQ(data_dir(), std::filesystem::path("/some/where"));
  ::setenv("GRASPMAP_DATA_DIR", "", 1);  // empty counts as unset
  EXPECT_TRUE(std::filesystem::exists(data_dir() / "hands" / "default" / "hand.json"));
  ::unsetenv("GRASPMAP_DATA_DIR");
  EXPECT_TRUE(std::filesystem::exists(data_dir() / "hands" / "default" / "hand.json"));
  EXPECT_TRUE(std::filesystem::exists(data_dir() / "arms" / "iiwa14.urdf"));
  if (saved) ::setenv("GRASPMAP_DATA_DIR", previous.c_str(), 1);
}

}  // namespace
}  // namespace graspmap
