#pragma once

#include <atomic>
#include <cstdint>
#include <mutex>
#include <string>

#include "graspmap/core/timing.hpp"

namespace graspmap {

/// A progress bar on stderr with rate and estimated time left.
///
/// It draws only when stderr is a terminal (or when forced), at most a few times per second, so
/// it is safe to call advance() from many threads in a hot loop.
class ProgressBar {
 public:
  ProgressBar(std::string label, std::uint64_t total, bool enabled);
  ProgressBar(std::string label, std::uint64_t total);  ///< enabled iff stderr is a terminal
  ~ProgressBar();
  ProgressBar(const ProgressBar&) = delete;
  ProgressBar& operator=(const ProgressBar&) = delete;

  void advance(std::uint64_t n = 1);
  void set(std::uint64_t done);
  /// Draws the final state and a newline (called by the destructor if not called before).
  void finish();

  static bool stderr_is_terminal();

 private:
  void draw(std::uint64_t done, bool final);

  std::string label_;
  std::uint64_t total_;
  bool enabled_;
  bool finished_ = false;
  std::atomic<std::uint64_t> done_{0};
  std::atomic<std::int64_t> next_draw_ms_{0};
  std::mutex draw_mutex_;
  Stopwatch clock_;
};

}  // namespace graspmap
