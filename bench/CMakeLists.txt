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
