#pragma once

// The diversity columns every planner comparison prints beside speed and quality (Table 1,
// Table 2, the sweep): each planner's palm-pose clusters and distinct faces, and the family
// recall of the biased planner against the uniform one (grasp_diversity.hpp).

#include <string>

#include "graspmap/planner/grasp_diversity.hpp"
#include "graspmap/planner/grasp_planner.hpp"

namespace graspmap {

struct DiversityComparison {
  GraspDiversity original;  ///< the uniform planner's run
  GraspDiversity improved;  ///< the biased (grasp-map) planner's run
  FamilyRecall recall;      ///< of `improved` against `original`, corrected by a second uniform run
  /// improved / original palm-pose clusters; 0 when the original has none.
  double cluster_ratio() const;
};

/// `second_original`: the uniform planner again with another seed, as many grasps.
DiversityComparison compare_diversity(const PlanResult& original, const PlanResult& improved,
                                      const PlanResult& second_original);

/// Markdown cells "| 49 / 192 | 15 / 8 | 0.31x | 0.450 |": clusters / faces of both planners,
/// the cluster ratio and the family recall ("-" when undefined).
std::string diversity_cells(const DiversityComparison& comparison);
/// The header cells matching diversity_cells ("| original clusters / faces | ... |").
std::string diversity_header(const std::string& original, const std::string& improved);

}  // namespace graspmap
