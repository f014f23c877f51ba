# The viewer page's writer (src/viewer): its data block decoded independently, the page's
# structure and errors; `graspmap view` on the real binary (label e2e). The page in a browser is
# tests/browser (label browser).
find_package(HDF5 REQUIRED COMPONENTS C)
graspmap_add_test(test_viewer
  SOURCES test_viewer.cpp test_cli_view.cpp test_plots.cpp test_cli_plots.cpp
  LIBS graspmap_viewer graspmap::graspmap HDF5::HDF5
  E2E "ViewCli.*:PlotCli.*")
target_include_directories(test_viewer PRIVATE ${PROJECT_SOURCE_DIR}/tests/grasp_map)
add_dependencies(test_viewer graspmap_cli)
