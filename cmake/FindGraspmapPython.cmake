# Finds the interpreter, headers and numpy the Python module is built for, and pybind11; sets
# GRASPMAP_PYTHON_FOUND. Debian's packages (python3-dev, python3-numpy, pybind11-dev) belong to
# the system interpreter, while the first python3 on PATH may be another one (pyenv, conda)
# without numpy: the system interpreter is preferred unless Python3_EXECUTABLE names another
# (a virtual environment's, as `pip install .` passes it).
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python interpreter of the module")
endif()
find_package(Python3 3.8 COMPONENTS Interpreter Development.Module NumPy QUIET)
set(GRASPMAP_PYTHON_FOUND OFF)
if(Python3_FOUND)
  find_package(pybind11 2.6 CONFIG QUIET)
  if(pybind11_FOUND)
    set(GRASPMAP_PYTHON_FOUND ON)
  endif()
endif()
if(NOT GRASPMAP_PYTHON_FOUND)
  message(STATUS "graspmap: Python module off (needs python3-dev, python3-numpy, pybind11-dev)")
endif()
