# The Python module: a package `graspmap` (the extension _graspmap plus __init__.py and the type
# stubs) assembled in build/python/, so `PYTHONPATH=build/python python3 -c "import graspmap"`
# works from the build tree, and installed by `cmake --install` (or `pip install .`).

# python/ as a project of its own (`GRASPMAP_PREFIX=P pip install .`, setup.py): only the
# extension, against the graspmap installed in P (CMAKE_PREFIX_PATH) at this tree's version, which
# its sources must match; no library target and no tests.
if(CMAKE_CURRENT_SOURCE_DIR STREQUAL CMAKE_SOURCE_DIR)
  cmake_minimum_required(VERSION 3.25)
  file(STRINGS ${CMAKE_CURRENT_SOURCE_DIR}/../CMakeLists.txt graspmap_project_line
       REGEX "^project\\(graspmap VERSION ")
  string(REGEX MATCH "[0-9]+\\.[0-9]+\\.[0-9]+" graspmap_tree_version "${graspmap_project_line}")
  project(graspmap_python VERSION ${graspmap_tree_version} LANGUAGES CXX)
  set(CMAKE_CXX_STANDARD 20)
  set(CMAKE_CXX_STANDARD_REQUIRED ON)
  set(CMAKE_CXX_EXTENSIONS OFF)
  include(${CMAKE_CURRENT_SOURCE_DIR}/../cmake/Ccache.cmake)
  include(${CMAKE_CURRENT_SOURCE_DIR}/../cmake/GraspmapModule.cmake)  # GRASPMAP_WARNINGS
  find_package(graspmap ${graspmap_tree_version} EXACT REQUIRED COMPONENTS io)
  include(${CMAKE_CURRENT_SOURCE_DIR}/../cmake/FindGraspmapPython.cmake)
  if(NOT GRASPMAP_PYTHON_FOUND)
    message(FATAL_ERROR "the Python module needs python3-dev, python3-numpy and pybind11-dev")
  endif()
  set(GRASPMAP_PYTHON_STANDALONE ON)
  set(GRASPMAP_INSTALL ON)
  set(GRASPMAP_BUILD_TESTS OFF)
endif()

file(GLOB GRASPMAP_PYTHON_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
# NO_EXTRAS: no link-time optimisation (a thin layer gains nothing from it, and GCC 12's LTO
# links it serially and warns falsely about std::string copies).
pybind11_add_module(graspmap_python MODULE NO_EXTRAS ${GRASPMAP_PYTHON_SOURCES})
target_link_libraries(graspmap_python PRIVATE graspmap::graspmap graspmap::io)
target_compile_options(graspmap_python PRIVATE ${GRASPMAP_WARNINGS})
set(GRASPMAP_PYTHON_PACKAGE_DIR ${PROJECT_BINARY_DIR}/python/graspmap)
set_target_properties(graspmap_python PROPERTIES
  OUTPUT_NAME _graspmap
  LIBRARY_OUTPUT_DIRECTORY ${GRASPMAP_PYTHON_PACKAGE_DIR})

# The pure-Python parts of the package, copied next to the extension (configure_file re-runs
# when they change).
file(GLOB GRASPMAP_PYTHON_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/graspmap/*)
foreach(file ${GRASPMAP_PYTHON_FILES})
  get_filename_component(name ${file} NAME)
  configure_file(${file} ${GRASPMAP_PYTHON_PACKAGE_DIR}/${name} COPYONLY)
endforeach()

if(GRASPMAP_INSTALL)
  set(GRASPMAP_PYTHON_INSTALL_DIR
      lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/site-packages
      CACHE STRING "Folder (relative to the prefix) the Python package graspmap is installed in")
  if(GRASPMAP_PYTHON_STANDALONE)
    # Built on its own: the extension finds the libraries in the folder they are installed in.
    get_target_property(core_library graspmap::core LOCATION)
    cmake_path(GET core_library PARENT_PATH library_dir)
    set_target_properties(graspmap_python PROPERTIES INSTALL_RPATH "${library_dir}")
  else()
    # The installed extension finds the installed libraries relative to itself.
    cmake_path(SET package_dir NORMALIZE /prefix/${GRASPMAP_PYTHON_INSTALL_DIR}/graspmap)
    cmake_path(SET library_dir NORMALIZE /prefix/${CMAKE_INSTALL_LIBDIR})
    file(RELATIVE_PATH rpath ${package_dir} ${library_dir})
    set_target_properties(graspmap_python PROPERTIES INSTALL_RPATH "$ORIGIN/${rpath}")
  endif()
  install(TARGETS graspmap_python LIBRARY DESTINATION ${GRASPMAP_PYTHON_INSTALL_DIR}/graspmap)
  install(FILES ${GRASPMAP_PYTHON_FILES} DESTINATION ${GRASPMAP_PYTHON_INSTALL_DIR}/graspmap)
endif()

# The pytest suite, one CTest test per file, with the interpreter the module was built for.
if(GRASPMAP_BUILD_TESTS)
  file(GLOB GRASPMAP_PYTHON_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_*.py)
  foreach(test ${GRASPMAP_PYTHON_TESTS})
    get_filename_component(name ${test} NAME_WE)
    add_test(NAME python.${name}
             COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${test}
             WORKING_DIRECTORY ${PROJECT_BINARY_DIR})
    set_tests_properties(python.${name} PROPERTIES LABELS python TIMEOUT 900
      ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;GRASPMAP_CLI=$<TARGET_FILE:graspmap_cli>;GRASPMAP_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
  endforeach()
  # `GRASPMAP_PREFIX=... pip install .` in a fresh virtual environment against this build,
  # installed (tests/pip_install_test.sh): in the Release build only, the one a user installs.
  if(GRASPMAP_INSTALL AND CMAKE_BUILD_TYPE STREQUAL "Release")
    add_test(NAME python.pip_install
             COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tests/pip_install_test.sh
                     ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR} $<TARGET_FILE:graspmap_cli>)
    set_tests_properties(python.pip_install PROPERTIES LABELS python TIMEOUT 900
                         SKIP_RETURN_CODE 77)
  endif()
endif()
