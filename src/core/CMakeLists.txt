graspmap_add_module(core
  SOURCES alias_table.cpp atomic_file.cpp pose.cpp progress.cpp random.cpp text.cpp version.cpp
  DEPENDS Eigen3::Eigen Threads::Threads)
target_compile_definitions(graspmap_core PRIVATE GRASPMAP_VERSION_STRING="${PROJECT_VERSION}")

# The HDF5 layer of the file formats (capability and grasp maps): a library of its own, so only
# the modules that write HDF5 files link HDF5. The C API stays private to it.
find_package(HDF5 REQUIRED COMPONENTS C)
graspmap_add_module(hdf5 SOURCES hdf5_file.cpp DEPENDS graspmap::core)
target_link_libraries(graspmap_hdf5 PRIVATE HDF5::HDF5)
