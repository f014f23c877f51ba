#include "graspmap/core/data_dir.hpp"

#include <dlfcn.h>

#include <cstdlib>
#include <system_error>

// GRASPMAP_DATA_DIR_FROM_LIBRARY: the installed data folder relative to the installed library's
// folder (e.g. "../share/graspmap"); GRASPMAP_BUILD_TREE_DATA_DIR: the source tree's data/.
#if !defined(GRASPMAP_DATA_DIR_FROM_LIBRARY) || !defined(GRASPMAP_BUILD_TREE_DATA_DIR)
#error "the build defines GRASPMAP_DATA_DIR_FROM_LIBRARY and GRASPMAP_BUILD_TREE_DATA_DIR"
#endif

namespace graspmap {

namespace fs = std::filesystem;

namespace {

/// The folder of the file (shared library, or the executable it is linked into) holding this
/// function; empty when the loader cannot tell.
fs::path library_folder() {
  Dl_info info{};
  if (dladdr(reinterpret_cast<void*>(&library_folder), &info) == 0 || info.dli_fname == nullptr ||
      *info.dli_fname == '\0')
    return {};
  std::error_code error;
  const fs::path file = fs::canonical(info.dli_fname, error);
  return error ? fs::path() : file.parent_path();
}

}  // namespace

fs::path data_dir() {
  if (const char* env = std::getenv("GRASPMAP_DATA_DIR"); env != nullptr && *env != '\0')
    return fs::path(env);
  if (const fs::path folder = library_folder(); !folder.empty()) {
    const fs::path installed = (folder / GRASPMAP_DATA_DIR_FROM_LIBRARY).lexically_normal();
    std::error_code error;
    if (fs::is_directory(installed, error)) return installed;
  }
  return fs::path(GRASPMAP_BUILD_TREE_DATA_DIR);
}

}  // namespace graspmap
