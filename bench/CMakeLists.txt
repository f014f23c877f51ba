# Google Benchmark binaries, one per module: bench_<module>, built in Release builds only.
# Run them with build/bin/bench_<module>; every figure goes into docs/BENCHMARKS.md.

if(TARGET graspmap_kinematics)
  add_executable(bench_kinematics bench_kinematics.cpp)
  target_link_libraries(bench_kinematics PRIVATE graspmap::kinematics benchmark::benchmark)
endif()

if(TARGET graspmap_capability)
  add_executable(bench_capability bench_capability.cpp)
  target_link_libraries(bench_capability PRIVATE graspmap::capability benchmark::benchmark)
endif()

if(TARGET graspmap_wrench)
  add_executable(bench_wrench bench_wrench.cpp)
  # The reference's internals (src/wrench) for the linf_reference rows.
  target_include_directories(bench_wrench PRIVATE ${PROJECT_SOURCE_DIR}/src/wrench)
  target_link_libraries(bench_wrench PRIVATE graspmap::wrench benchmark::benchmark)
endif()

if(TARGET graspmap_hand)
  add_executable(bench_hand bench_hand.cpp)
  target_include_directories(bench_hand PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
  target_link_libraries(bench_hand PRIVATE graspmap::hand benchmark::benchmark)
endif()

if(TARGET graspmap_grasp_map)
  add_executable(bench_graspmap bench_graspmap.cpp)
  target_link_libraries(bench_graspmap PRIVATE graspmap::grasp_map benchmark::benchmark)
endif()

if(TARGET graspmap_mesh)
  add_executable(bench_mesh bench_mesh.cpp)
  target_link_libraries(bench_mesh PRIVATE graspmap::mesh benchmark::benchmark)
endif()

if(TARGET graspmap_planner)
  add_executable(bench_planner bench_planner.cpp)
  target_link_libraries(bench_planner PRIVATE graspmap::planner benchmark::benchmark)
endif()
