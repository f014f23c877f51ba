#pragma once

#include <cstddef>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

namespace graspmap::test {

/// The read-only third-party data folder (../shared/data beside the checkout, or
/// $GRASPMAP_SHARED_DATA). Tests that need it call require_shared_data(), which skips when the
/// folder is absent on a developer machine but fails when the CI variable is set.
std::filesystem::path shared_data_dir();
/// Returns shared_data_dir() / relative, or an empty path when the data is missing outside CI.
/// Inside CI (CI is set) a missing file is a test failure, never a skip.
std::filesystem::path require_shared_data(const std::string& relative);

/// A fresh, empty temporary directory for one test, removed at process exit.
std::filesystem::path temp_dir(const std::string& name);

/// True in the sanitizer build, where large statistical checks take smaller counts.
constexpr bool kSanitized =
#ifdef GRASPMAP_SANITIZED_BUILD
    true;
#else
    false;
#endif

/// `full` in the normal build, `full / divisor` (at least 1) under the sanitizers.
constexpr std::size_t scaled_count(std::size_t full, std::size_t divisor = 20) {
  return kSanitized ? (full / divisor > 0 ? full / divisor : 1) : full;
}

/// The project's root (for data/ shipped with the project).
std::filesystem::path project_dir();

/// What a command printed and how it ended.
struct CommandResult {
  int exit_code = -1;
  std::string out;
  std::string err;
};

/// Runs build/bin/graspmap with the arguments (each shell-quoted), no standard input, after the
/// shell commands `shell_prefix` (such as "ulimit -f 8;").
CommandResult run_cli(const std::vector<std::string>& args, const std::string& shell_prefix = "");

/// `s` in single quotes for /bin/sh.
std::string shell_quote(const std::string& s);

/// Writes bytes to a file (for tests that make broken input files).
void write_bytes(const std::filesystem::path& path, const std::string& bytes);

}  // namespace graspmap::test

/// Skips the test when the shared data is missing on a developer machine; fails in CI.
#define GRASPMAP_REQUIRE_SHARED(var, relative)                                       \
  const std::filesystem::path var = ::graspmap::test::require_shared_data(relative); \
  if (var.empty()) GTEST_SKIP() << "shared data missing: " << relative

/// Skips a test of the viewer page when the library was built without three.js (Debian's
/// libjs-three) on a developer machine; fails in CI, where `graspmap.sh deps` installs it.
#define GRASPMAP_REQUIRE_VIEWER()                                                           \
  if (!::graspmap::viewer_available()) {                                                    \
    if (std::getenv("CI") != nullptr) FAIL() << "CI is set but the viewer has no three.js"; \
    GTEST_SKIP() << "built without three.js (libjs-three)";                                 \
  }
