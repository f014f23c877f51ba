graspmap_add_test(test_hand
  SOURCES test_hand_model.cpp test_hand_configurator.cpp test_hand_collision.cpp
          test_finger_pair_filter.cpp
  LIBS graspmap::hand)
