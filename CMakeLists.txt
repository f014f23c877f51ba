cmake_minimum_required(VERSION 3.25)
# C is enabled because find_package(HDF5 COMPONENTS C) needs it.
project(graspmap VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)

# Build-wide choices are made only when graspmap is the top-level project: under
# add_subdirectory or FetchContent the parent's build type, launchers and output folders stay.
if(PROJECT_IS_TOP_LEVEL)
  set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
  include(cmake/Ccache.cmake)
  if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
    set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
  endif()
  set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
  set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib)
  set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib)
endif()

option(GRASPMAP_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(GRASPMAP_BUILD_TESTS "Build the test suite" ${PROJECT_IS_TOP_LEVEL})
option(GRASPMAP_BUILD_BENCHMARKS "Build the Google Benchmark binaries" ${PROJECT_IS_TOP_LEVEL})
option(GRASPMAP_INSTALL "Install the library, headers, data and CMake package" ON)
option(GRASPMAP_FUZZ "Build the libFuzzer targets of tests/fuzz (clang; ./graspmap.sh fuzz)" OFF)

include(cmake/Dependencies.cmake)
include(cmake/GraspmapModule.cmake)

if(GRASPMAP_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
  add_compile_definitions(GRASPMAP_SANITIZED_BUILD=1)
endif()

if(GRASPMAP_FUZZ)
  # Coverage instrumentation and the sanitizers everywhere; libFuzzer's main only in fuzz_*.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
  add_compile_definitions(GRASPMAP_SANITIZED_BUILD=1)
endif()

# The library, one module per folder; each links only the modules below it.
foreach(module core mesh wrench kinematics capability hand planner grasp_map bench)
  add_subdirectory(src/${module})
endforeach()

# Umbrella target graspmap::graspmap: every module.
add_library(graspmap_graspmap INTERFACE)
add_library(graspmap::graspmap ALIAS graspmap_graspmap)
set_target_properties(graspmap_graspmap PROPERTIES EXPORT_NAME graspmap)
target_link_libraries(graspmap_graspmap INTERFACE ${GRASPMAP_MODULE_TARGETS})
add_library(graspmap_all ALIAS graspmap_graspmap)  # the umbrella's former name

# Map builds over MPI ranks (README, "Distributed builds"): the command line's src/distributed,
# on when Open MPI (or another MPI) is found. Never in the sanitizer or fuzz builds: MPI's own
# start-up allocations flood LeakSanitizer; the code the builds share with one process is tested
# there.
if(NOT GRASPMAP_SANITIZE AND NOT GRASPMAP_FUZZ)
  find_package(MPI QUIET COMPONENTS C)
endif()
option(GRASPMAP_MPI "Let map build and capmap build run across MPI ranks" ${MPI_C_FOUND})
if(GRASPMAP_MPI)
  find_package(MPI REQUIRED COMPONENTS C)
  add_subdirectory(src/distributed)
endif()

# The JSON forms of results, for the CLI and the tests only (not part of the library's API).
add_subdirectory(src/io)
add_subdirectory(src/viewer)
add_subdirectory(src/cli)

if(GRASPMAP_INSTALL)
  include(cmake/Install.cmake)
endif()

if(GRASPMAP_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
elseif(GRASPMAP_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

# The Python module `graspmap` (python/), on by default when pybind11 and the interpreter's
# headers and numpy are found. Never in the sanitizer build: an instrumented extension only
# loads into a Python started with the ASan runtime preloaded.
if(NOT GRASPMAP_SANITIZE AND NOT GRASPMAP_FUZZ)
  include(cmake/FindGraspmapPython.cmake)
endif()
option(GRASPMAP_PYTHON "Build the Python module graspmap (pybind11)" ${GRASPMAP_PYTHON_FOUND})
if(GRASPMAP_PYTHON)
  if(GRASPMAP_SANITIZE)
    message(FATAL_ERROR "GRASPMAP_PYTHON cannot be combined with GRASPMAP_SANITIZE")
  endif()
  add_subdirectory(python)
endif()

if(GRASPMAP_BUILD_BENCHMARKS AND NOT GRASPMAP_SANITIZE)
  add_subdirectory(bench)
endif()
