#pragma once

// The benchmarks' results as plot pages, read from the JSON their --out writes (the layouts in
// the README's `graspmap bench` sections), so a page can be made from the run that just ended
// or from a saved file, and checked against that file.

#include <nlohmann/json.hpp>

#include "plot_page.hpp"

namespace graspmap {

/// `bench sweep`: the speed-up of the improved planner per placement as a heat map (distance
/// from the workspace centre upwards, rotation about the vertical axis across), and beside it
/// the mean reachability index around the object. InputError when the JSON is not a sweep's.
PlotPage sweep_plot(const nlohmann::json& sweep);

/// `bench table1`: bars of ms per grasp, mean quality and speed-up of the original and the
/// grasp-map planner per object, the paper's Table 1 beside them. InputError when the JSON is not
/// a table1's.
PlotPage table1_plot(const nlohmann::json& table1);

/// `bench table2`: as table1_plot for reachable grasps (the improved planner: grasp map +
/// capability map), the paper's Table 2 beside them.
PlotPage table2_plot(const nlohmann::json& table2);

}  // namespace graspmap
