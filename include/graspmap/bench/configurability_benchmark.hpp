#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "graspmap/planner/standard_planner.hpp"

namespace graspmap {

/// How far any hand-configuration step or kinematic prefilter could lift the original
/// planner's yield: the candidates that reach its hand configuration, configured by the planner
/// (its ranked assignments, one start each) and exhaustively (every finger assignment from
/// `starts` library starts, each converged hand checked for collision), and screened by finger
/// pair tables with no friction-cone slack (the strongest test on pair features alone).
struct ConfigurabilityOptions {
  std::string object = "sphere";
  std::string hand = "default";
  std::size_t candidates = 300;  ///< candidates reaching the hand configuration to examine
  int starts = 8;                ///< library starts per assignment in the exhaustive search
  std::uint64_t seed = 1;
  /// Stops drawing after this many attempts even if fewer candidates were found.
  std::uint64_t max_attempts = 10'000'000;
  PlannerSetup setup;
  /// Called now and then with a line of progress for a person.
  std::function<void(const std::string&)> on_progress;
  /// Throws InputError for values out of range.
  void validate() const;
};

struct ConfigurabilityResult {
  std::string object;
  std::string hand;
  int starts = 0;
  std::size_t assignments = 0;            ///< finger assignments per candidate (all of them)
  std::uint64_t attempts = 0;             ///< attempts drawn to find the candidates
  std::size_t candidates = 0;             ///< candidates reaching the hand configuration
  std::size_t planner_configured = 0;     ///< the planner's hand configuration accepted them
  std::size_t exhaustive_configured = 0;  ///< some assignment and start gave a collision-free hand
  /// Planner-configured candidates the exhaustive search missed (0 unless something is wrong:
  /// the exhaustive search repeats the planner's starts).
  std::size_t planner_only = 0;
  std::uint64_t exhaustive_calls = 0;      ///< configure() calls of the exhaustive search
  std::uint64_t exhaustive_successes = 0;  ///< of those, collision-free hands
  std::size_t strict_pairs_admitted = 0;   ///< candidates with an assignment the strict tables pass
  std::size_t strict_pairs_lost = 0;       ///< exhaustively configurable candidates they reject
  double planner_seconds = 0.0;            ///< the planner's hand configuration, all candidates
  double exhaustive_seconds = 0.0;
  /// Candidate hands found by the exhaustive search, for re-verification (at most one per
  /// candidate, in the candidate's contact order for that assignment).
  std::vector<std::vector<Contact>> configured_contacts;
  std::vector<HandConfiguration> configured_hands;
};

ConfigurabilityResult run_configurability_benchmark(const ConfigurabilityOptions& options);

/// A Markdown table of the results, one row per result.
std::string configurability_markdown(const std::vector<ConfigurabilityResult>& results);

}  // namespace graspmap
