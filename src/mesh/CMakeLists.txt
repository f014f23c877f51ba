graspmap_add_module(mesh
  SOURCES triangle_mesh.cpp mesh_cleaning.cpp mesh_io.cpp face_sampler.cpp builtin_objects.cpp
          mesh_builder.cpp mesh_prescan.cpp surface_locator.cpp distance_field.cpp face_bvh.cpp
          mesh_simplification.cpp obj_reader.cpp
  DEPENDS graspmap::core)
target_link_libraries(graspmap_mesh PRIVATE assimp::assimp nlohmann_json::nlohmann_json
                      meshoptimizer::meshoptimizer)
