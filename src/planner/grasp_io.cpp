#include "graspmap/planner/grasp_io.hpp"

#include <cstdio>

namespace graspmap {

std::string funnel_to_markdown(const std::vector<StageCount>& funnel) {
  std::string out = "| stage | in | out | passed | seconds |\n|---|---|---|---|---|\n";
  char line[300];
  for (const StageCount& s : funnel) {
    std::snprintf(line, sizeof line, "| %s | %llu | %llu | %.2f %% | %.3f |\n", s.stage.c_str(),
                  static_cast<unsigned long long>(s.in), static_cast<unsigned long long>(s.out),
                  s.in ? 100.0 * static_cast<double>(s.out) / static_cast<double>(s.in) : 0.0,
                  s.seconds);
    out += line;
  }
  // The stages' own event counts, one line per stage that has any.
  std::string notes;
  for (const StageCount& s : funnel) {
    if (s.counters.empty()) continue;
    notes += "- " + s.stage + ":";
    for (std::size_t c = 0; c < s.counters.size(); ++c)
      notes += (c ? ", " : " ") + s.counters[c].name + " " + std::to_string(s.counters[c].count);
    notes += "\n";
  }
  if (!notes.empty()) out += "\n" + notes;
  return out;
}

}  // namespace graspmap
