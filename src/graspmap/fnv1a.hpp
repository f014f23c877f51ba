#pragma once

// FNV-1a 64 over bytes, private to the graspmap module: the file seal's checksum and the map
// cache's key. Stable across runs and platforms (it sees bytes, never pointers).

#include <cstdint>
#include <string_view>

namespace graspmap::graspmap_detail {

inline std::uint64_t fnv1a(std::string_view bytes) {
  std::uint64_t hash = 0xcbf29ce484222325ULL;
  for (const char c : bytes) {
    hash ^= static_cast<unsigned char>(c);
    hash *= 0x100000001b3ULL;
  }
  return hash;
}

}  // namespace graspmap::graspmap_detail
