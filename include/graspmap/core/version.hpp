#pragma once

namespace graspmap {

/// The library version (semantic versioning).
const char* version();

}  // namespace graspmap
