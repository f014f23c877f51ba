# The grasp map's core (statistics, HDF5 storage, biased sampler) needs only mesh and core (and
# core's HDF5 layer, graspmap::hdf5); the part that builds maps by running the planner is added
# once the planner module exists.
set(GRASPMAP_MAP_SOURCES grasp_map.cpp grasp_map_file.cpp grasp_map_sampler.cpp)
set(GRASPMAP_MAP_DEPENDS graspmap::mesh graspmap::hdf5 graspmap::core)
if(TARGET graspmap_planner AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/grasp_map_builder.cpp)
  list(APPEND GRASPMAP_MAP_SOURCES grasp_map_builder.cpp grasp_map_cache.cpp online_grasp_map.cpp)
  list(APPEND GRASPMAP_MAP_DEPENDS graspmap::planner)
else()
  message(STATUS "graspmap: map building skipped until the planner module exists")
endif()
graspmap_add_module(graspmap SOURCES ${GRASPMAP_MAP_SOURCES} DEPENDS ${GRASPMAP_MAP_DEPENDS})
if(TARGET graspmap_planner AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/grasp_map_builder.cpp)
  # Lets the CLI and the tests offer `map build` and the planner-backed checks.
  target_compile_definitions(graspmap_graspmap PUBLIC GRASPMAP_HAVE_MAP_BUILDER=1)
endif()
