#include "graspmap/core/setup_profile.hpp"

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <mutex>
#include <string>

namespace graspmap {

namespace {

/// A "Vm...:  N kB" line of /proc/self/status, in MB.
double status_mb(const char* key) {
  std::ifstream status("/proc/self/status");
  std::string line;
  const std::string prefix = std::string(key) + ":";
  while (std::getline(status, line))
    if (line.compare(0, prefix.size(), prefix) == 0)
      return std::strtod(line.c_str() + prefix.size(), nullptr) / 1024.0;
  return 0.0;
}

struct ProfileState {
  std::mutex mutex;
  std::vector<SetupStepCost> steps;
  double peak_mb = 0.0;  ///< the largest peak seen before a reset of the kernel's peak
  double note_threshold = 1.0;
  bool force_notes = false;
};

ProfileState& state() {
  static ProfileState instance;
  return instance;
}

bool notes_shown(const ProfileState& s) {
  return s.note_threshold >= 0.0 && (s.force_notes || isatty(STDERR_FILENO) == 1);
}

}  // namespace

double resident_mb() {
  return status_mb("VmRSS");
}

double peak_resident_mb() {
  return status_mb("VmHWM");
}

double process_cpu_seconds() {
  timespec t{};
  if (clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t) != 0) return 0.0;
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

void SetupProfile::reset() {
  ProfileState& s = state();
  std::lock_guard<std::mutex> lock(s.mutex);
  s.steps.clear();
}

std::vector<SetupStepCost> SetupProfile::steps() {
  ProfileState& s = state();
  std::lock_guard<std::mutex> lock(s.mutex);
  return s.steps;
}

double SetupProfile::peak_rss_mb() {
  ProfileState& s = state();
  std::lock_guard<std::mutex> lock(s.mutex);
  return std::max(s.peak_mb, peak_resident_mb());
}

void SetupProfile::set_note_threshold(double seconds, bool force) {
  ProfileState& s = state();
  std::lock_guard<std::mutex> lock(s.mutex);
  s.note_threshold = seconds;
  s.force_notes = force;
}

void SetupProfile::record(SetupStepCost cost) {
  ProfileState& s = state();
  std::lock_guard<std::mutex> lock(s.mutex);
  s.peak_mb = std::max(s.peak_mb, cost.peak_rss_mb);
  if (notes_shown(s) && cost.seconds > s.note_threshold)
    std::fprintf(stderr, "graspmap: %s: %.2f s, %.0f MB peak\n", cost.name.c_str(), cost.seconds,
                 cost.peak_rss_mb);
  s.steps.push_back(std::move(cost));
}

namespace {
/// Steps running on this thread (nested ones included).
thread_local int open_steps = 0;
}  // namespace

SetupStep::SetupStep(std::string name) : name_(std::move(name)), nested_(open_steps++ > 0) {
  if (nested_) return;
  ProfileState& s = state();
  {
    std::lock_guard<std::mutex> lock(s.mutex);
    s.peak_mb = std::max(s.peak_mb, peak_resident_mb());
  }
  // "5" resets the peak resident set size to the current one (Linux 4.0 and later); where it
  // cannot be written the step's peak is the process's so far, still an upper bound.
  if (std::FILE* file = std::fopen("/proc/self/clear_refs", "w")) {
    std::fputs("5", file);
    std::fclose(file);
  }
  cpu_start_ = process_cpu_seconds();
  clock_.restart();
}

SetupStep::~SetupStep() {
  --open_steps;
  if (nested_) return;
  SetupStepCost cost;
  cost.name = std::move(name_);
  cost.seconds = clock_.seconds();
  cost.cpu_seconds = process_cpu_seconds() - cpu_start_;
  cost.rss_mb = resident_mb();
  cost.peak_rss_mb = std::max(peak_resident_mb(), cost.rss_mb);
  SetupProfile::record(std::move(cost));
}

}  // namespace graspmap
