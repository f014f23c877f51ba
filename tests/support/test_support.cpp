#include "test_support.hpp"

#include <gtest/gtest.h>

#include <unistd.h>

#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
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

std::string shell_quote(const std::string& s) {
  std::string quoted = "'";
  for (char c : s) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return quoted + "'";
}
namespace {
std::string slurp(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}
}  // namespace

CommandResult run_cli(const std::vector<std::string>& args, const std::string& shell_prefix) {
  static int counter = 0;
  const fs::path dir = fs::temp_directory_path() / ("graspmap-cli-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path out = dir / ("out" + std::to_string(counter) + ".txt");
  const fs::path err = dir / ("err" + std::to_string(counter++) + ".txt");
  std::string command = shell_prefix + shell_quote(GRASPMAP_CLI_PATH);
  for (const auto& a : args) command += " " + shell_quote(a);
  command += " </dev/null >" + shell_quote(out.string()) + " 2>" + shell_quote(err.string());
  const int status = std::system(command.c_str());
  CommandResult result;
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  result.out = slurp(out);
  result.err = slurp(err);
  std::error_code ec;
  fs::remove(out, ec);
  fs::remove(err, ec);
  return result;
}

void write_bytes(const fs::path& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

}  // namespace graspmap::test
