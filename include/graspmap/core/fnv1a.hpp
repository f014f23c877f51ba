#pragma once

// FNV-1a 64, the project's one content hash: file seals and content hashes, cache keys, model
// fingerprints. It sees bytes (never pointers), so values are stable across runs and platforms
// with IEEE doubles; files and caches are keyed on them, so the values must never change
// (tests/core/test_fnv1a.cpp pins them).

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>
#include <string_view>

#include <Eigen/Geometry>

namespace graspmap {

/// Incremental FNV-1a 64.
class Fnv1a {
 public:
  static constexpr std::uint64_t kOffsetBasis = 0xcbf29ce484222325ULL;
  static constexpr std::uint64_t kPrime = 0x100000001b3ULL;

  /// Feeds raw bytes.
  void bytes(const void* data, std::size_t size) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (std::size_t i = 0; i < size; ++i) {
      state_ ^= p[i];
      state_ *= kPrime;
    }
  }
  /// The value's 8 bytes as stored (-0.0 and +0.0 differ).
  void add(double value) { bytes(&value, sizeof value); }
  void add(std::uint64_t value) { bytes(&value, sizeof value); }
  /// The length (as a uint64) then the characters, so concatenations do not collide.
  void add(std::string_view text) {
    add(static_cast<std::uint64_t>(text.size()));
    bytes(text.data(), text.size());
  }
  void add(const Eigen::Vector3d& v) {
    for (int i = 0; i < 3; ++i) add(v[i]);
  }
  /// The upper three rows of the matrix, row by row.
  void add(const Eigen::Isometry3d& t) {
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 4; ++c) add(t.matrix()(r, c));
  }
  std::uint64_t value() const { return state_; }

 private:
  std::uint64_t state_ = kOffsetBasis;
};

/// FNV-1a 64 of a byte string.
inline std::uint64_t fnv1a(std::string_view bytes) {
  Fnv1a hash;
  hash.bytes(bytes.data(), bytes.size());
  return hash.value();
}

/// A hash as 16 lower-case hex digits (leading zeros kept), as files and cache names show it.
inline std::string hex16(std::uint64_t value) {
  char buffer[17];
  std::snprintf(buffer, sizeof buffer, "%016llx", static_cast<unsigned long long>(value));
  return buffer;
}

}  // namespace graspmap
