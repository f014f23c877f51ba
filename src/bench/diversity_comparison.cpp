#include "graspmap/bench/diversity_comparison.hpp"

#include <cstdio>

namespace graspmap {

double DiversityComparison::cluster_ratio() const {
  return original.palm_pose_clusters == 0 ? 0.0
                                          : static_cast<double>(improved.palm_pose_clusters) /
                                                static_cast<double>(original.palm_pose_clusters);
}

DiversityComparison compare_diversity(const PlanResult& original, const PlanResult& improved,
                                      const PlanResult& second_original) {
  return {grasp_diversity(original.grasps), grasp_diversity(improved.grasps),
          family_recall(original.grasps, improved.grasps, second_original.grasps)};
}

std::string diversity_cells(const DiversityComparison& c) {
  char recall[32] = "-";
  if (c.recall.reference_share > 0.0)
    std::snprintf(recall, sizeof recall, "%.3f", c.recall.recall());
  char line[160];
  std::snprintf(line, sizeof line, " %zu / %zu | %zu / %zu | %.2fx | %s |",
                c.original.palm_pose_clusters, c.original.distinct_faces,
                c.improved.palm_pose_clusters, c.improved.distinct_faces, c.cluster_ratio(),
                recall);
  return line;
}

std::string diversity_header(const std::string& original, const std::string& improved) {
  return " " + original + " clusters / faces | " + improved +
         " clusters / faces | cluster ratio | family recall |";
}

}  // namespace graspmap
