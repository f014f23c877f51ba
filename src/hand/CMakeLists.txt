find_package(fcl REQUIRED)

graspmap_add_module(hand
  SOURCES hand_model.cpp posture_library.cpp finger_pair_filter.cpp hand_configuration.cpp
          hand_configurator.cpp configuration_refinement.cpp
          hand_collision.cpp scene_export.cpp clearance_proxies.cpp hand_diagnostics.cpp
  DEPENDS graspmap::kinematics graspmap::wrench graspmap::mesh graspmap::core)
target_link_libraries(graspmap_hand PRIVATE fcl nlohmann_json::nlohmann_json)
