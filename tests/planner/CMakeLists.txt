if(NOT TARGET graspmap_planner)
  return()
endif()
graspmap_add_test(test_planner SOURCES test_planner.cpp test_reachability.cpp test_clearance.cpp
  test_hand_aware.cpp test_simplified_planning.cpp
  LIBS graspmap::planner graspmap_io
  E2E "PlanCli.*:HandAware.Cli*:Reachability.PlanCli*:Reachability.BenchTable2AndSweep*"
  STATISTICAL "HandAware.GraspsCoverEveryRegionTheUniformPlannerReaches")
# The reachability tests run the graspmap binary (plan --arm --capmap --object-pose).
add_dependencies(test_planner graspmap_cli)
