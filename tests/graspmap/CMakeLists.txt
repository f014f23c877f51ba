find_package(HDF5 REQUIRED COMPONENTS C)
set(GRASPMAP_MAP_TESTS test_grasp_map.cpp test_grasp_map_file.cpp test_grasp_map_sampler.cpp
    test_graspmap_cli.cpp)
if(TARGET graspmap_planner AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/test_grasp_map_builder.cpp)
  list(APPEND GRASPMAP_MAP_TESTS test_grasp_map_builder.cpp test_grasp_map_cache.cpp
       test_map_planner.cpp test_online_map.cpp)
endif()
graspmap_add_test(test_graspmap SOURCES ${GRASPMAP_MAP_TESTS} LIBS graspmap::graspmap HDF5::HDF5)
if(TARGET graspmap_planner)
  # The map planner's grasps are checked by the planner tests' independent verifier.
  target_include_directories(test_graspmap PRIVATE ${PROJECT_SOURCE_DIR}/tests/planner)
endif()
