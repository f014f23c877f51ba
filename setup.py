"""Builds the Python package with CMake for `pip install --no-build-isolation .`, in one of two
modes:

- by default, the whole tree in build/pip: the library's shared modules, the extension and the
  shipped hands and arms all go inside the package folder (graspmap/lib, graspmap/share), where
  the extension's RPATH and the library's data lookup (core/data_dir.hpp) find them, so the
  installed package needs no other files;
- with GRASPMAP_PREFIX=P, the prefix `cmake --install` put graspmap into (this tree's version):
  only the extension, in build/pip-prefix (python/ configured as a project of its own, against
  P's CMake package). The package holds the extension and the pure-Python files; the extension's
  RPATH names P's library folder, and the library reads the shipped data from P/share/graspmap,
  so P must stay where it is.
"""

import glob
import os
import shutil
import subprocess
import sys

from setuptools import setup
from setuptools.command.build_ext import build_ext
from setuptools.dist import Distribution

ROOT = os.path.dirname(os.path.abspath(__file__))
PREFIX = os.environ.get("GRASPMAP_PREFIX", "")
BUILD = os.path.join(ROOT, "build", "pip-prefix" if PREFIX else "pip")


def installed_package(prefix):
    """The folder of graspmap's CMake package under `prefix` (lib/, lib64/ or lib/<triplet>/),
    so that CMake cannot pick up another installed graspmap instead."""
    found = sorted(glob.glob(os.path.join(prefix, "lib*", "cmake", "graspmap",
                                          "graspmap-config.cmake")) +
                   glob.glob(os.path.join(prefix, "lib", "*", "cmake", "graspmap",
                                          "graspmap-config.cmake")))
    if not found:
        sys.exit(f"GRASPMAP_PREFIX={prefix}: no lib/cmake/graspmap/graspmap-config.cmake there "
                 "(install graspmap with cmake --install BUILD --prefix PREFIX first)")
    return os.path.dirname(found[0])


class CMakeBuild(build_ext):
    def run(self):
        stage = os.path.join(BUILD, "stage")
        # ccache rewrites paths relative to the build folder, so build/pip, one level deeper
        # than build/, shares no entries with ./graspmap.sh build; a rebuild in build/pip (or
        # build/pip-prefix) does hit its own.
        env = dict(os.environ, CCACHE_BASEDIR=ROOT, CCACHE_NOHASHDIR="1")
        if PREFIX:
            # Only python/: the library comes from the installed package.
            package = installed_package(os.path.abspath(PREFIX))
            project = ["-S", os.path.join(ROOT, "python"), f"-Dgraspmap_DIR={package}"]
        else:
            # A build of its own: the whole library is compiled again.
            project = ["-S", ROOT, "-DGRASPMAP_PYTHON=ON", "-DGRASPMAP_BUILD_TESTS=OFF",
                       "-DGRASPMAP_BUILD_BENCHMARKS=OFF", "-DCMAKE_INSTALL_LIBDIR=graspmap/lib",
                       "-DCMAKE_INSTALL_DATADIR=graspmap/share"]
        subprocess.check_call([
            "cmake", *project, "-B", BUILD, "-G", "Ninja", "-DCMAKE_BUILD_TYPE=Release",
            f"-DPython3_EXECUTABLE={sys.executable}", f"-DCMAKE_INSTALL_PREFIX={stage}",
            "-DGRASPMAP_PYTHON_INSTALL_DIR=."], env=env)
        jobs = os.environ.get("GRASPMAP_JOBS", str(os.cpu_count() or 1))
        subprocess.check_call(["cmake", "--build", BUILD, "-j", jobs], env=env)
        shutil.rmtree(stage, ignore_errors=True)
        subprocess.check_call(["cmake", "--install", BUILD], env=env)
        target = os.path.join(self.build_lib, "graspmap")
        shutil.rmtree(target, ignore_errors=True)
        # The CMake package files and graspmap::io's static library are for C++ consumers of an
        # installed tree (and for the GRASPMAP_PREFIX build), not for Python.
        shutil.copytree(os.path.join(stage, "graspmap"), target,
                        ignore=shutil.ignore_patterns("cmake", "*.a"), symlinks=True)


class BinaryDistribution(Distribution):
    def has_ext_modules(self):  # the package holds compiled code: a platform wheel
        return True


os.makedirs(BUILD, exist_ok=True)
# setuptools' own folders go under the build folder too, not into the source tree or CMake's
# build/ (relative: pip runs setup.py in ROOT).
setup(packages=[], cmdclass={"build_ext": CMakeBuild}, distclass=BinaryDistribution,
      zip_safe=False,
      options={"build": {"build_base": os.path.join(os.path.relpath(BUILD, ROOT), "setuptools")},
               "egg_info": {"egg_base": os.path.relpath(BUILD, ROOT)}})
