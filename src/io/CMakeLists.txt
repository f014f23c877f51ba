# The JSON forms of planner and benchmark results (grasps.jsonl, --stats, the benches' --out):
# internal to the command-line tool, the tests and the Python module, not part of
# graspmap::graspmap, so that no public header includes nlohmann/json. Installed only for the
# Python module built against an installed graspmap (find_package(graspmap COMPONENTS io),
# cmake/Install.cmake).
add_library(graspmap_io STATIC grasp_json.cpp bench_json.cpp contacts_json.cpp)
add_library(graspmap::io ALIAS graspmap_io)
target_include_directories(graspmap_io PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>
                                              $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/graspmap_io>)
target_link_libraries(graspmap_io PUBLIC graspmap::bench graspmap::planner
                                         nlohmann_json::nlohmann_json)
target_compile_options(graspmap_io PRIVATE ${GRASPMAP_WARNINGS})
set_target_properties(graspmap_io PROPERTIES POSITION_INDEPENDENT_CODE ON EXPORT_NAME io)
