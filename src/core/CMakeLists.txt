graspmap_add_module(core
  SOURCES alias_table.cpp atomic_file.cpp ball_tree.cpp data_dir.cpp pose.cpp progress.cpp random.cpp
          rigid_alignment.cpp setup_profile.cpp text.cpp work_group.cpp
          version.cpp
  DEPENDS Eigen3::Eigen Threads::Threads)
target_link_libraries(graspmap_core PRIVATE ${CMAKE_DL_LIBS})
# data_dir(): the installed data folder relative to the installed library's folder (computed
# from the install layout, so the installed tree can be moved), and the source tree's data/ as
# the build tree's fallback.
file(RELATIVE_PATH GRASPMAP_DATA_DIR_FROM_LIBRARY ${CMAKE_INSTALL_FULL_LIBDIR}
     ${CMAKE_INSTALL_PREFIX}/${GRASPMAP_INSTALL_DATADIR})
target_compile_definitions(graspmap_core PRIVATE GRASPMAP_VERSION_STRING="${PROJECT_VERSION}"
  GRASPMAP_DATA_DIR_FROM_LIBRARY="${GRASPMAP_DATA_DIR_FROM_LIBRARY}"
  GRASPMAP_BUILD_TREE_DATA_DIR="${PROJECT_SOURCE_DIR}/data")

# The HDF5 layer of the file formats (capability and grasp maps): a library of its own, so only
# the modules that write HDF5 files link HDF5. The C API stays private to it.
find_package(HDF5 REQUIRED COMPONENTS C)
graspmap_add_module(hdf5 SOURCES hdf5_file.cpp hdf5_structure_check.cpp DEPENDS graspmap::core)
target_link_libraries(graspmap_hdf5 PRIVATE HDF5::HDF5)
