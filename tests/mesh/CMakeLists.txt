graspmap_add_test(test_mesh
  SOURCES test_triangle_mesh.cpp test_builtin_objects.cpp test_mesh_io.cpp test_bad_input.cpp
          test_face_sampler.cpp test_surface_locator.cpp test_distance_field.cpp
          test_mesh_simplification.cpp test_obj_reader.cpp
  LIBS graspmap::mesh
  STATISTICAL "TriangleMesh.PointOnFaceIsUniform:FaceSampler.UniformDrawsEveryFaceEqually:FaceSampler.SurfaceSamplesCoverPartsByArea")
# test_obj_reader.cpp compares the OBJ reader with Assimp through the module's internal readers.
target_include_directories(test_mesh PRIVATE ${PROJECT_SOURCE_DIR}/src/mesh)
