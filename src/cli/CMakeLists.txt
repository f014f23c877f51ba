# The CLI is a thin layer: every file here only parses options and calls the library.
# One file per command, named after it: <command>_command.cpp, or <command>_commands.cpp for a
# command with subcommands (bench_table1_command.cpp and bench_reachability_commands.cpp hold
# subcommands of bench); each is registered from configure_app.cpp. The commands are a static
# library so that the option parser's fuzz target (tests/fuzz) parses with the same App as main.
file(GLOB GRASPMAP_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM GRASPMAP_CLI_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp)
add_library(graspmap_cli_commands STATIC ${GRASPMAP_CLI_SOURCES})
target_include_directories(graspmap_cli_commands PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(graspmap_cli_commands PUBLIC graspmap::graspmap graspmap_io graspmap_viewer
                                                   CLI11::CLI11)
target_compile_options(graspmap_cli_commands PRIVATE ${GRASPMAP_WARNINGS})
add_executable(graspmap_cli main.cpp)
set_target_properties(graspmap_cli PROPERTIES OUTPUT_NAME graspmap)
target_link_libraries(graspmap_cli PRIVATE graspmap_cli_commands)
# The installed command finds the installed libraries.
set_target_properties(graspmap_cli PROPERTIES INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
target_compile_options(graspmap_cli PRIVATE ${GRASPMAP_WARNINGS})
# Under mpirun or srun, map build and capmap build share the work between the ranks.
# (cli_common.cpp's work_group() picks the MPI group, so the commands' library carries it.)
if(GRASPMAP_MPI)
  target_link_libraries(graspmap_cli_commands PRIVATE graspmap_distributed)
  target_compile_definitions(graspmap_cli_commands PRIVATE GRASPMAP_WITH_MPI=1)
endif()
