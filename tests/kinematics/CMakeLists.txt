graspmap_add_test(test_kinematics
  SOURCES test_kinematic_model.cpp test_srs_ik.cpp test_ur_ik.cpp test_panda_ik.cpp test_urdf_errors.cpp test_chain.cpp test_numeric_ik.cpp
  LIBS graspmap::kinematics)

# The arm subcommands, run through build/bin/graspmap (separate binary: it needs the whole CLI).
graspmap_add_test(test_kinematics_cli SOURCES test_arm_cli.cpp LIBS graspmap::kinematics)
target_link_libraries(test_kinematics_cli PRIVATE nlohmann_json::nlohmann_json)
add_dependencies(test_kinematics_cli graspmap_cli)
