graspmap_add_module(capability
  SOURCES sphere_sampling.cpp voxel_grid.cpp reachability_sphere_map.cpp sphere_map_builder.cpp
          shape_fit.cpp capability_map.cpp map_file.cpp map_evaluation.cpp
          reachability_oracle.cpp arm_reachability_oracle.cpp glyph_export.cpp
  DEPENDS graspmap::core graspmap::hdf5 graspmap::mesh graspmap::kinematics)
