graspmap_add_test(test_wrench
  SOURCES test_friction_cone.cpp test_theory.cpp test_prefilter.cpp test_backend_agreement.cpp
          test_quality_cli.cpp test_conventions.cpp
  LIBS graspmap::wrench nlohmann_json::nlohmann_json)
# The CLI tests run the real binary.
add_dependencies(test_wrench graspmap_cli)
