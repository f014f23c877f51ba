graspmap_add_test(test_kinematics
  SOURCES test_kinematic_model.cpp test_srs_ik.cpp test_ur_ik.cpp test_spherical_wrist_ik.cpp test_panda_ik.cpp test_urdf_errors.cpp test_chain.cpp test_numeric_ik.cpp
  LIBS graspmap::kinematics
  STATISTICAL "NumericIk.AgreesWithAnalyticSolver:UrIk.AgreesWithTheNumericSolver:SphericalWristIk.AgreesWithTheNumericSolver:PandaIk.AgreesWithTheNumericSolver")
