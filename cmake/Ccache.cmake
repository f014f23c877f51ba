# ccache only speeds up rebuilds (graspmap.sh and setup.py point its base directory at the source
# tree, so clones in other folders share the cache); the build is the same without it. Included
# by a top-level project only (CMakeLists.txt, python/CMakeLists.txt built on its own).
find_program(GRASPMAP_CCACHE ccache)
if(GRASPMAP_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_C_COMPILER_LAUNCHER ${GRASPMAP_CCACHE})
  set(CMAKE_CXX_COMPILER_LAUNCHER ${GRASPMAP_CCACHE})
endif()
