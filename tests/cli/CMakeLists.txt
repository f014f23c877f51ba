graspmap_add_test(test_cli SOURCES test_cli_object.cpp LIBS graspmap::mesh)
target_include_directories(test_cli PRIVATE ${PROJECT_SOURCE_DIR}/tests/mesh)
add_dependencies(test_cli graspmap_cli)
