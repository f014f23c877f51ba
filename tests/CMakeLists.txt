include(GoogleTest)

add_library(graspmap_test_support STATIC support/test_support.cpp)
target_include_directories(graspmap_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_link_libraries(graspmap_test_support PUBLIC GTest::gtest nlohmann_json::nlohmann_json)
target_compile_definitions(graspmap_test_support PUBLIC
  GRASPMAP_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  GRASPMAP_CLI_PATH="$<TARGET_FILE:graspmap_cli>")

# One test binary per module; a module's tests live in tests/<module>/.
foreach(module core mesh wrench kinematics hand planner grasp_map capability bench cli viewer
               distributed fuzz)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
  endif()
endforeach()

# The viewer page in headless Chromium (label browser). It tests the page, not the C++, so it
# runs once, in the normal build; the sanitizer build leaves it out.
if(NOT GRASPMAP_SANITIZE)
  add_subdirectory(browser)
endif()
