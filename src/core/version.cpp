#include "graspmap/core/version.hpp"

namespace graspmap {

const char* version() {
  return GRASPMAP_VERSION_STRING;
}

}  // namespace graspmap
