find_package(HDF5 REQUIRED COMPONENTS C)
graspmap_add_test(test_capability
  SOURCES test_sphere_sampling.cpp test_shape_fit.cpp test_capability_map.cpp test_map_file.cpp
  LIBS graspmap::capability HDF5::HDF5)
