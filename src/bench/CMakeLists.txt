# The paper's experiments as library code, shared by the CLI's `graspmap bench` and the tests.
if(NOT TARGET graspmap_planner)
  return()
endif()
graspmap_add_module(bench
  SOURCES paper_figures.cpp planner_benchmark.cpp sampler_benchmark.cpp table1_benchmark.cpp
          configurability_benchmark.cpp
          reachability_benchmark.cpp pooled_placements.cpp diversity_comparison.cpp
  DEPENDS graspmap::planner graspmap::grasp_map)
