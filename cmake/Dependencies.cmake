# Every dependency comes from a Debian 12 package (installed by graspmap.sh).
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(assimp REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)
# Debian's libmeshoptimizer-dev ships a CMake package (target meshoptimizer::meshoptimizer).
find_package(meshoptimizer 0.18 REQUIRED)
find_package(Threads REQUIRED)
if(GRASPMAP_BUILD_TESTS)
  find_package(GTest REQUIRED)
endif()
if(GRASPMAP_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
endif()
# Later modules find their own packages (Qhull, FCL, urdfdom, HDF5) in their CMakeLists,
# so a module that is not built does not require its dependency.
