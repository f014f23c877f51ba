#include "graspmap/core/progress.hpp"

#include <unistd.h>

#include <cstdio>

namespace graspmap {

namespace {
std::string format_duration(double seconds) {
  if (!(seconds >= 0.0) || seconds > 1e7) return "--:--";
  const auto total = static_cast<long>(seconds + 0.5);
  char buffer[32];
  if (total >= 3600)
    std::snprintf(buffer, sizeof buffer, "%ld:%02ld:%02ld", total / 3600, (total / 60) % 60,
                  total % 60);
  else
    std::snprintf(buffer, sizeof buffer, "%02ld:%02ld", total / 60, total % 60);
  return buffer;
}
}  // namespace

ProgressBar::ProgressBar(std::string label, std::uint64_t total, bool enabled)
    : label_(std::move(label)), total_(total), enabled_(enabled) {}

ProgressBar::ProgressBar(std::string label, std::uint64_t total)
    : ProgressBar(std::move(label), total, stderr_is_terminal()) {}

ProgressBar::~ProgressBar() {
  finish();
}

bool ProgressBar::stderr_is_terminal() {
  return isatty(STDERR_FILENO) == 1;
}

void ProgressBar::advance(std::uint64_t n) {
  const std::uint64_t done = done_.fetch_add(n, std::memory_order_relaxed) + n;
  if (!enabled_) return;
  const auto now_ms = static_cast<std::int64_t>(clock_.seconds() * 1000.0);
  std::int64_t due = next_draw_ms_.load(std::memory_order_relaxed);
  if (now_ms < due) return;
  if (!next_draw_ms_.compare_exchange_strong(due, now_ms + 200)) return;
  draw(done, false);
}

void ProgressBar::set(std::uint64_t done) {
  const std::uint64_t before = done_.load();
  if (done > before) advance(done - before);
}

void ProgressBar::finish() {
  if (finished_) return;
  finished_ = true;
  if (enabled_) draw(done_.load(), true);
}

void ProgressBar::draw(std::uint64_t done, bool final) {
  std::lock_guard<std::mutex> lock(draw_mutex_);
  const double elapsed = clock_.seconds();
  const double fraction =
      total_ > 0 ? static_cast<double>(done) / static_cast<double>(total_) : 1.0;
  constexpr int kWidth = 30;
  const int filled = static_cast<int>(kWidth * (fraction > 1.0 ? 1.0 : fraction));
  std::string bar(static_cast<std::size_t>(filled), '#');
  bar.resize(kWidth, '.');
  const double rate = elapsed > 0.0 ? static_cast<double>(done) / elapsed : 0.0;
  const double left = rate > 0.0 && done < total_ ? static_cast<double>(total_ - done) / rate : 0.0;
  std::fprintf(stderr, "\r%s [%s] %llu/%llu %5.1f%% %s elapsed, %s left   ", label_.c_str(),
               bar.c_str(), static_cast<unsigned long long>(done),
               static_cast<unsigned long long>(total_), 100.0 * fraction,
               format_duration(elapsed).c_str(), format_duration(left).c_str());
  if (final) std::fputc('\n', stderr);
  std::fflush(stderr);
}

}  // namespace graspmap
