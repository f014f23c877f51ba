graspmap_add_test(test_hand
  SOURCES test_hand_model.cpp test_hand_configurator.cpp test_hand_collision.cpp test_collision_reference.cpp
          test_finger_pair_filter.cpp test_posture_library.cpp test_hand_diagnostics.cpp
  LIBS graspmap::hand
  E2E "HandCli.*"
  STATISTICAL "FingerPairFilter.*NeverRejectsRealisableContacts")
# The posture library is internal to the hand module; its index is tested directly.
target_include_directories(test_hand PRIVATE ${PROJECT_SOURCE_DIR}/src/hand)
# The collision test compares the hand module's answers with FCL's on the whole object.
find_package(fcl REQUIRED)
target_link_libraries(test_hand PRIVATE fcl)
# The hand CLI's tests run the command-line tool.
if(TARGET graspmap_cli)
  add_dependencies(test_hand graspmap_cli)
endif()
