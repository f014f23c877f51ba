if(NOT TARGET graspmap_planner)
  return()
endif()
graspmap_add_test(test_planner SOURCES test_planner.cpp LIBS graspmap::planner)
