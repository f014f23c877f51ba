find_package(HDF5 REQUIRED COMPONENTS C)
graspmap_add_test(test_capability
  SOURCES test_sphere_sampling.cpp test_shape_fit.cpp test_capability_map.cpp test_map_file.cpp
          test_arm_oracle.cpp test_warm_numeric.cpp test_glyph_export.cpp test_distributed_build.cpp
  LIBS graspmap::capability HDF5::HDF5
  STATISTICAL "RandomRotation.UniformOverSO3:ArmReachabilityOracle.CoarseMapOfTheDefaultArmAgreesWithIk")
