find_package(HDF5 REQUIRED COMPONENTS C)
graspmap_add_test(test_capability
  SOURCES test_sphere_sampling.cpp test_shape_fit.cpp test_capability_map.cpp test_map_file.cpp
          test_arm_oracle.cpp test_glyph_export.cpp test_capmap_cli.cpp
  LIBS graspmap::capability HDF5::HDF5)
# The CLI tests run the graspmap binary.
add_dependencies(test_capability graspmap_cli)
