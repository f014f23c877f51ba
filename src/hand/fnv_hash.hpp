#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string_view>

#include <Eigen/Geometry>

namespace graspmap::hand_detail {

/// FNV-1a 64 over raw bytes (stable across runs with IEEE doubles), for HandModel::fingerprint.
class Fnv1a {
 public:
  void bytes(const void* data, std::size_t size) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (std::size_t i = 0; i < size; ++i) {
      state_ ^= p[i];
      state_ *= 0x100000001b3ULL;
    }
  }
  void add(double value) { bytes(&value, sizeof value); }
  void add(std::uint64_t value) { bytes(&value, sizeof value); }
  void add(std::string_view text) {
    add(static_cast<std::uint64_t>(text.size()));
    bytes(text.data(), text.size());
  }
  void add(const Eigen::Vector3d& v) {
    for (int i = 0; i < 3; ++i) add(v[i]);
  }
  void add(const Eigen::Isometry3d& t) {
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 4; ++c) add(t.matrix()(r, c));
  }
  std::uint64_t value() const { return state_; }

 private:
  std::uint64_t state_ = 0xcbf29ce484222325ULL;
};

}  // namespace graspmap::hand_detail
