graspmap_add_test(test_kinematics
  SOURCES test_kinematic_model.cpp test_srs_ik.cpp
  LIBS graspmap::kinematics)
