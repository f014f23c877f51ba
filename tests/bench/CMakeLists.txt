if(NOT TARGET graspmap_bench)
  return()
endif()
graspmap_add_test(test_bench SOURCES test_table1.cpp test_configurability.cpp LIBS graspmap::bench graspmap_io)
# The configurability benchmark's hands are checked by the planner tests' independent verifier.
target_include_directories(test_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests/planner)
