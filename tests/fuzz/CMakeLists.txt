# The fuzz targets (fuzz_targets.cpp), in two builds:
#  - the normal test builds (GRASPMAP_BUILD_TESTS): test_fuzz replays tests/fuzz/regressions/,
#    the inputs of past findings, through the same target functions (gcc, Release and ASan);
#  - the fuzz build (GRASPMAP_FUZZ, clang, `./graspmap.sh fuzz`): the libFuzzer binary
#    fuzz_graspmap and fuzz_seeds, which writes the generated part of the seed corpora.
add_library(graspmap_fuzz_targets STATIC fuzz_targets.cpp)
target_include_directories(graspmap_fuzz_targets PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(graspmap_fuzz_targets PUBLIC graspmap_cli_commands)
target_compile_definitions(graspmap_fuzz_targets PRIVATE GRASPMAP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_compile_options(graspmap_fuzz_targets PRIVATE ${GRASPMAP_WARNINGS})

if(GRASPMAP_FUZZ)
  # One libFuzzer binary for every target (GRASPMAP_FUZZ_TARGET names it): one link of the
  # instrumented libraries (7 s on the loaded build machine) instead of fourteen.
  add_executable(fuzz_graspmap fuzz_main.cpp)
  target_link_libraries(fuzz_graspmap PRIVATE graspmap_fuzz_targets)
  target_link_options(fuzz_graspmap PRIVATE -fsanitize=fuzzer)
  add_executable(fuzz_seeds fuzz_seeds.cpp)
  target_include_directories(fuzz_seeds PRIVATE ${PROJECT_SOURCE_DIR}/tests/support
                             ${PROJECT_SOURCE_DIR}/tests/grasp_map ${PROJECT_SOURCE_DIR}/tests/capability)
  target_link_libraries(fuzz_seeds PRIVATE graspmap_cli_commands)
endif()

if(GRASPMAP_BUILD_TESTS)
  graspmap_add_test(test_fuzz SOURCES test_fuzz_regressions.cpp LIBS graspmap_fuzz_targets)
endif()
