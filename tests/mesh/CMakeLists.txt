graspmap_add_test(test_mesh
  SOURCES test_triangle_mesh.cpp test_builtin_objects.cpp test_mesh_io.cpp test_bad_input.cpp
          test_face_sampler.cpp test_surface_locator.cpp test_distance_field.cpp
          test_mesh_simplification.cpp
  LIBS graspmap::mesh
  STATISTICAL "TriangleMesh.PointOnFaceIsUniform:FaceSampler.UniformDrawsEveryFaceEqually:FaceSampler.SurfaceSamplesCoverPartsByArea")
