graspmap_add_module(core
  SOURCES alias_table.cpp atomic_file.cpp pose.cpp progress.cpp random.cpp version.cpp
  DEPENDS Eigen3::Eigen Threads::Threads)
target_compile_definitions(graspmap_core PRIVATE GRASPMAP_VERSION_STRING="${PROJECT_VERSION}")
