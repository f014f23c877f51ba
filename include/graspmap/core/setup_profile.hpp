#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "graspmap/core/timing.hpp"

namespace graspmap {

/// Resident memory of this process in MB: now, and the peak since the process started (or since
/// the last SetupProfile step reset it). Zero where /proc is not available.
double resident_mb();
double peak_resident_mb();
/// CPU seconds of the whole process (every thread) since it started.
double process_cpu_seconds();

/// One set-up step's cost: wall and CPU seconds, resident memory after it, and the peak resident
/// memory while it ran.
struct SetupStepCost {
  std::string name;
  double seconds = 0.0;
  double cpu_seconds = 0.0;
  double rss_mb = 0.0;
  double peak_rss_mb = 0.0;
};

/// The process-wide record of the set-up steps (mesh load, cleaning, distance field, ...), for
/// `plan --stats` and the notes on stderr. The steps are few and coarse (a dozen per
/// command), so one mutex-guarded list serves; the library records into it whether or not anyone
/// reads it.
class SetupProfile {
 public:
  /// Forgets the steps recorded so far.
  static void reset();
  static std::vector<SetupStepCost> steps();
  /// Peak resident memory over the whole process (the steps' peaks and the current peak).
  static double peak_rss_mb();
  /// Steps longer than this print "graspmap: NAME: S s, M MB peak" on stderr when it ends, if
  /// stderr is a terminal or `force`; 1 s by default. A negative value silences them.
  static void set_note_threshold(double seconds, bool force = false);

  static void record(SetupStepCost cost);
};

/// Times one set-up step from construction to destruction and records it in SetupProfile. The
/// process's peak resident memory is reset at the start (Linux: /proc/self/clear_refs), so each
/// step's peak is its own.
///
/// A step that starts while another runs on the same thread is part of that one: it is neither
/// recorded on its own nor resets the peak the enclosing step measures. (The Allegro hand's 22
/// link meshes are read inside four steps, which listed about 260 entries of "pre-scan", "read"
/// and "cleaning" and cut the enclosing steps' peaks to what followed the last read.)
class SetupStep {
 public:
  explicit SetupStep(std::string name);
  ~SetupStep();
  SetupStep(const SetupStep&) = delete;
  SetupStep& operator=(const SetupStep&) = delete;

 private:
  std::string name_;
  Stopwatch clock_;
  double cpu_start_ = 0.0;
  bool nested_ = false;  ///< started inside another step of this thread: not recorded
};

}  // namespace graspmap
