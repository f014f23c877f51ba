#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "graspmap/bench/paper_figures.hpp"
#include "graspmap/planner/standard_planner.hpp"

namespace graspmap {

/// What every benchmark over several objects takes: the objects (built-in names or mesh files;
/// by default the paper's), the hand, the seed and the planner set-up. Each benchmark's options
/// derive from it and say what the seed seeds.
struct BenchmarkOptions {
  std::vector<std::string> objects = paper_objects();
  std::string hand = "default";  ///< "default", "allegro" or a hand descriptor file
  std::uint64_t seed = 1;
  PlannerSetup setup;
};

}  // namespace graspmap
