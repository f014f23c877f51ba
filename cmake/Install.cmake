# The installed package: libraries (export set graspmap-targets, namespace graspmap::), public
# headers, the shipped hands and arms under share/graspmap (found at run time relative to the
# installed libraries, core/data_dir.hpp), the graspmap command, and the CMake package files
# (find_package(graspmap)). The component io (graspmap::io: the static src/io and its headers in
# include/graspmap_io, export set graspmap-io-targets) is what the Python module links besides
# the library, for `GRASPMAP_PREFIX=... pip install .` (setup.py); the library does not use it.
include(CMakePackageConfigHelpers)
set(GRASPMAP_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/graspmap)

install(TARGETS graspmap_graspmap EXPORT graspmap-targets)
# Not distributed/: the MPI work group is the command line's, not part of the installed library.
install(DIRECTORY ${PROJECT_SOURCE_DIR}/include/graspmap DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
        PATTERN distributed EXCLUDE)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/data/hands ${PROJECT_SOURCE_DIR}/data/arms
        DESTINATION ${GRASPMAP_INSTALL_DATADIR})
install(TARGETS graspmap_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(EXPORT graspmap-targets NAMESPACE graspmap:: DESTINATION ${GRASPMAP_CMAKE_DIR}
        FILE graspmap-targets.cmake)
install(TARGETS graspmap_io EXPORT graspmap-io-targets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/src/io/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/graspmap_io
        FILES_MATCHING PATTERN *.hpp)
install(EXPORT graspmap-io-targets NAMESPACE graspmap:: DESTINATION ${GRASPMAP_CMAKE_DIR}
        FILE graspmap-io-targets.cmake)

configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/graspmap-config.cmake.in
  ${PROJECT_BINARY_DIR}/graspmap-config.cmake INSTALL_DESTINATION ${GRASPMAP_CMAKE_DIR})
# 0.x: a minor version may change the API, so only the same minor version is compatible.
write_basic_package_version_file(${PROJECT_BINARY_DIR}/graspmap-config-version.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/graspmap-config.cmake
              ${PROJECT_BINARY_DIR}/graspmap-config-version.cmake
        DESTINATION ${GRASPMAP_CMAKE_DIR})
