graspmap_add_test(test_core
  SOURCES test_random.cpp test_alias_table.cpp test_atomic_file.cpp test_pose.cpp
  LIBS graspmap::core)
