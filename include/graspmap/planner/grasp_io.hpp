#pragma once

#include <string>
#include <vector>

#include "graspmap/planner/grasp_planner.hpp"

namespace graspmap {

/// The funnel as a Markdown table: stage, in, out, percentage passed, seconds; then a list line
/// "- stage: name count, ..." per stage with event counters. (The JSON forms of grasps and
/// funnels, the grasps.jsonl and --stats layouts, are written by the command-line tool.)
std::string funnel_to_markdown(const std::vector<StageCount>& funnel);

}  // namespace graspmap
