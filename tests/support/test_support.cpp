#include "test_support.hpp"

#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdlib>
#include <vector>

namespace graspmap::test {

namespace fs = std::filesystem;

fs::path project_dir() {
  return fs::path(GRASPMAP_SOURCE_DIR);
}

fs::path shared_data_dir() {
  if (const char* env = std::getenv("GRASPMAP_SHARED_DATA")) return fs::path(env);
  return project_dir().parent_path() / "shared" / "data";
}

fs::path require_shared_data(const std::string& relative) {
  const fs::path path = shared_data_dir() / relative;
  if (fs::exists(path)) return path;
  if (std::getenv("CI") != nullptr) {
    ADD_FAILURE() << "CI is set but the shared data file is missing: " << path;
    return {};
  }
  return {};
}

namespace {
struct TempDirs {
  std::vector<fs::path> paths;
  ~TempDirs() {
    std::error_code ec;
    for (const auto& p : paths) fs::remove_all(p, ec);
  }
};
TempDirs& temp_dirs() {
  static TempDirs dirs;
  return dirs;
}
}  // namespace

fs::path temp_dir(const std::string& name) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  std::string unique = name;
  if (info != nullptr)
    unique = std::string(info->test_suite_name()) + "." + info->name() + "." + name;
  const fs::path dir =
      fs::temp_directory_path() / ("graspmap-test-" + std::to_string(::getpid())) / unique;
  std::error_code ec;
  fs::remove_all(dir, ec);
  fs::create_directories(dir);
  temp_dirs().paths.push_back(dir);
  return dir;
}

}  // namespace graspmap::test
