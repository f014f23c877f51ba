graspmap_add_test(test_wrench
  SOURCES test_friction_cone.cpp test_theory.cpp test_prefilter.cpp test_backend_agreement.cpp
          test_conventions.cpp
  LIBS graspmap::wrench nlohmann_json::nlohmann_json
  STATISTICAL "BackendAgreement.*:Prefilter.NeverRejectsAForceClosureGrasp")
