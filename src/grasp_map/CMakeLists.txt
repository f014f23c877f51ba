# Object-specific grasp maps: statistics, HDF5 storage, the biased sampler, and the map builder
# (which runs the planner).
graspmap_add_module(grasp_map
  SOURCES grasp_map.cpp grasp_map_file.cpp grasp_map_sampler.cpp grasp_map_builder.cpp
          grasp_map_cache.cpp online_grasp_map.cpp sampler_tuning.cpp
  DEPENDS graspmap::planner graspmap::mesh graspmap::hdf5 graspmap::core)
