# graspmap_add_module(NAME SOURCES src... DEPENDS targets...)
# Defines the shared library graspmap_NAME (graspmap::NAME, exported as graspmap::NAME) with the
# public include dir and warnings, installs it into the export set graspmap-targets, and records
# it in GRASPMAP_MODULE_TARGETS for the umbrella target graspmap::graspmap. DEPENDS are public
# (the module's headers use them); a module links its third-party libraries PRIVATE itself.
include(GNUInstallDirs)
# The shipped data (data/hands, data/arms) in an installed tree.
set(GRASPMAP_INSTALL_DATADIR ${CMAKE_INSTALL_DATADIR}/graspmap)
set(GRASPMAP_MODULE_TARGETS "" CACHE INTERNAL "")
set(GRASPMAP_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Wconversion
    -Wno-sign-conversion)

function(graspmap_add_module name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPENDS" ${ARGN})
  set(target graspmap_${name})
  add_library(${target} SHARED ${ARG_SOURCES})
  add_library(graspmap::${name} ALIAS ${target})
  target_include_directories(${target} PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
                                              $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(${target} PUBLIC ${ARG_DEPENDS})
  target_compile_options(${target} PRIVATE ${GRASPMAP_WARNINGS})
  set_target_properties(${target} PROPERTIES
    POSITION_INDEPENDENT_CODE ON
    EXPORT_NAME ${name}
    VERSION ${PROJECT_VERSION}
    SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR}
    # The installed libraries find each other next to themselves.
    INSTALL_RPATH "$ORIGIN")
  install(TARGETS ${target} EXPORT graspmap-targets
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
    RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  set(GRASPMAP_MODULE_TARGETS ${GRASPMAP_MODULE_TARGETS} ${target} CACHE INTERNAL "")
endfunction()

# graspmap_add_test(NAME SOURCES src... LIBS targets... [E2E filter] [STATISTICAL filter])
# One GoogleTest binary per module; every TEST becomes its own CTest test, labelled by kind:
#   e2e          the tests matching the E2E filter (gtest --gtest_filter syntax): they run the
#                graspmap command or a whole benchmark;
#   statistical  the tests matching STATISTICAL: distributions and agreement over many random
#                samples;
#   unit         every other test, with a short timeout.
# `ctest -L unit` runs the quick ones; `./graspmap.sh test` runs every label.
if(GRASPMAP_SANITIZE)
  set(GRASPMAP_UNIT_TIMEOUT 900)  # ASan + UBSan run the planner tests several times slower
else()
  set(GRASPMAP_UNIT_TIMEOUT 300)
endif()
function(graspmap_add_test name)
  cmake_parse_arguments(ARG "" "E2E;STATISTICAL" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} graspmap_test_support GTest::gtest_main)
  target_compile_options(${name} PRIVATE ${GRASPMAP_WARNINGS})
  set(others "")
  foreach(kind E2E STATISTICAL)
    if(ARG_${kind})
      string(TOLOWER ${kind} label)
      gtest_discover_tests(${name} DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60
                           TEST_FILTER "${ARG_${kind}}" PROPERTIES LABELS ${label} TIMEOUT 1500)
      string(APPEND others ":${ARG_${kind}}")
    endif()
  endforeach()
  if(others STREQUAL "")
    set(unit_filter "*")
  else()
    string(SUBSTRING "${others}" 1 -1 others)
    set(unit_filter "-${others}")
  endif()
  gtest_discover_tests(${name} DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60
                       TEST_FILTER "${unit_filter}"
                       PROPERTIES LABELS unit TIMEOUT ${GRASPMAP_UNIT_TIMEOUT})
endfunction()
