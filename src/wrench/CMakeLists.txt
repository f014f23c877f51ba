find_package(Qhull REQUIRED CONFIG)
graspmap_add_module(wrench
  SOURCES contact.cpp contact_sampling.cpp wrench_set.cpp prefilter.cpp affine_simplex.cpp qhull_hull.cpp
          reference_quality.cpp expanding_polytope.cpp object_wrench_space.cpp quality.cpp
          surface_contact.cpp
  DEPENDS graspmap::mesh graspmap::core)
target_link_libraries(graspmap_wrench PRIVATE Qhull::qhull_r)
