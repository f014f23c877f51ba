graspmap_add_test(test_wrench
  SOURCES test_friction_cone.cpp test_theory.cpp test_prefilter.cpp test_backend_agreement.cpp
  LIBS graspmap::wrench)
