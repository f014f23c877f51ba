#pragma once

#include <string>
#include <vector>

namespace graspmap {

/// The paper's own figures (Zacharias, Borst, Hirzinger; Pentium D 3 GHz), printed beside ours.
struct PaperFigures {
  double original_ms;
  double original_quality;
  double improved_ms;
  double improved_quality;

  /// original_ms / improved_ms, 0 unless both are positive and finite.
  double speedup() const;
  /// improved_quality / original_quality, 0 unless both are positive and finite.
  double quality_ratio() const;
};

/// numerator / denominator, 0 unless both are positive and finite (a planner without grasps has
/// an infinite time per grasp and no quality).
double positive_ratio(double numerator, double denominator);

/// The built-in objects (builtin_object_names) the paper's tables have figures for, in the
/// library's order: sphere, banana, martini, mug. The benchmarks' default objects.
const std::vector<std::string>& paper_objects();

/// Table 1 (original vs grasp-map planner) for sphere, banana, martini and mug; false if the
/// object is not in the table.
bool paper_table1(const std::string& object, PaperFigures& figures);
/// Table 2 (original vs grasp map + capability map, reachable grasps, centre of the workspace).
bool paper_table2(const std::string& object, PaperFigures& figures);

}  // namespace graspmap
