# URDF parsing with urdfdom (not kdl_parser, whose CMake config needs ROS 2's ament).
find_package(urdfdom REQUIRED)
# TinyXML (v1), which urdfdom itself parses with, for the checks made before urdfdom runs.
find_library(GRASPMAP_TINYXML_LIBRARY tinyxml REQUIRED)

# The default arm is compiled in from data/arms/iiwa14.urdf, so the library needs no data path.
set(default_arm_urdf ${PROJECT_SOURCE_DIR}/data/arms/iiwa14.urdf)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${default_arm_urdf})
file(READ ${default_arm_urdf} GRASPMAP_DEFAULT_ARM_URDF_TEXT)
configure_file(default_arm_urdf.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/default_arm_urdf.cpp @ONLY)

graspmap_add_module(kinematics
  SOURCES kinematic_model.cpp urdf_loader.cpp kinematic_chain.cpp ik_solver.cpp ik_math.cpp srs_ik_solver.cpp ur_ik_solver.cpp panda_ik_solver.cpp
          spherical_wrist_ik_solver.cpp
          numeric_ik_solver.cpp fk_seed_table.cpp arm_model.cpp ${CMAKE_CURRENT_BINARY_DIR}/default_arm_urdf.cpp
  DEPENDS graspmap::core Eigen3::Eigen)
# urdfdom and TinyXML stay private: no public header includes them.
target_link_libraries(graspmap_kinematics PRIVATE ${urdfdom_LIBRARIES} ${GRASPMAP_TINYXML_LIBRARY})
target_include_directories(graspmap_kinematics PRIVATE ${urdfdom_INCLUDE_DIRS})
