find_package(HDF5 REQUIRED COMPONENTS C)
graspmap_add_test(test_grasp_map
  SOURCES test_grasp_map.cpp test_grasp_map_file.cpp test_grasp_map_sampler.cpp
          test_grasp_map_builder.cpp test_grasp_map_build_ranks.cpp test_grasp_map_cache.cpp
          test_map_planner.cpp test_online_map.cpp test_sampler_tuning.cpp
  LIBS graspmap::grasp_map graspmap_io HDF5::HDF5
  E2E "OnlineGraspMapCli.*:MapPlannerTest.*:MapPlanner.Cli*"
  STATISTICAL "GraspMapSampler.EmpiricalFrequenciesMatchProbabilities:SamplerTuning.BeatsTheDefaultsOnTheMugOnHeldApartSeeds")
