if(NOT TARGET graspmap_hand OR NOT TARGET graspmap_wrench OR NOT TARGET graspmap_capability)
  message(STATUS "planner: skipped until the hand and wrench modules exist")
  return()
endif()
graspmap_add_module(planner
  SOURCES grasp_candidate.cpp planner_pipeline.cpp stages.cpp hand_aware_generation.cpp
          grasp_planner.cpp standard_planner.cpp grasp_io.cpp
          grasp_diversity.cpp reachability_stages.cpp workspace_placement.cpp
          original_surface.cpp
  DEPENDS graspmap::wrench graspmap::hand graspmap::capability)
