#pragma once

#include <filesystem>

namespace graspmap {

/// The folder of the data the library ships (`hands/`, `arms/`), in this order:
/// - `$GRASPMAP_DATA_DIR` when it is set and not empty;
/// - the installed copy, `share/graspmap` of the prefix the library is installed in, found at run
///   time from the location of the library file itself (so an installed tree can be moved);
/// - otherwise, in a build tree, the source tree's `data/` folder.
std::filesystem::path data_dir();

}  // namespace graspmap
