# The command-line tool's own tests, one file per command group: they run build/bin/graspmap and
# check its JSON output, exit status and messages (label e2e).
find_package(HDF5 REQUIRED COMPONENTS C)
graspmap_add_test(test_cli
  SOURCES test_cli_object.cpp test_cli_quality.cpp test_cli_arm.cpp test_cli_capmap.cpp
          test_cli_map.cpp test_cli_options.cpp
  LIBS graspmap::graspmap HDF5::HDF5
  E2E "*")
# The grasp-map fixtures shared with the module's tests.
target_include_directories(test_cli PRIVATE ${PROJECT_SOURCE_DIR}/tests/grasp_map)
add_dependencies(test_cli graspmap_cli)
