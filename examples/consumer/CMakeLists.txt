# A project outside the graspmap tree that uses an installed graspmap:
#   cmake -S examples/consumer -B consumer-build -DCMAKE_PREFIX_PATH=/where/graspmap/is/installed
#   cmake --build consumer-build && consumer-build/graspmap_consumer
# `./graspmap.sh test` builds and runs it against a fresh install of the tree.
cmake_minimum_required(VERSION 3.25)
project(graspmap_consumer LANGUAGES CXX)

find_package(graspmap 0.1 REQUIRED)

add_executable(graspmap_consumer main.cpp)
target_compile_features(graspmap_consumer PRIVATE cxx_std_20)
target_link_libraries(graspmap_consumer PRIVATE graspmap::graspmap)
