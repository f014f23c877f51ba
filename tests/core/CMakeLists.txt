graspmap_add_test(test_core
  SOURCES test_random.cpp test_alias_table.cpp test_ball_tree.cpp test_atomic_file.cpp test_pose.cpp test_fnv1a.cpp test_small_cholesky.cpp
          test_text.cpp test_data_dir.cpp test_setup_profile.cpp test_work_group.cpp
          test_hdf5_structure_check.cpp
  LIBS graspmap::core graspmap::hdf5
  STATISTICAL "AliasTable.EmpiricalFrequenciesMatchProbabilities:Rng.UniformMomentsMatchTheory:Rng.BelowIsUniformOverItsRange")
