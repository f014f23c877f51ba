# The JSON forms of planner and benchmark results (grasps.jsonl, --stats, the benches' --out):
# internal to the command-line tool and the tests, not installed, so that no public header
# includes nlohmann/json.
add_library(graspmap_io STATIC grasp_json.cpp bench_json.cpp contacts_json.cpp)
target_include_directories(graspmap_io PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(graspmap_io PUBLIC graspmap::bench graspmap::planner
                                         nlohmann_json::nlohmann_json)
target_compile_options(graspmap_io PRIVATE ${GRASPMAP_WARNINGS})
set_target_properties(graspmap_io PROPERTIES POSITION_INDEPENDENT_CODE ON)
