#pragma once

#include <string>

namespace graspmap {

/// The paper's own figures (Zacharias, Borst, Hirzinger; Pentium D 3 GHz), printed beside ours.
struct PaperFigures {
  double original_ms;
  double original_quality;
  double improved_ms;
  double improved_quality;
};

/// Table 1 (original vs grasp-map planner) for sphere, banana, martini and mug; false if the
/// object is not in the table.
bool paper_table1(const std::string& object, PaperFigures& figures);
/// Table 2 (original vs grasp map + capability map, reachable grasps, centre of the workspace).
bool paper_table2(const std::string& object, PaperFigures& figures);

}  // namespace graspmap
