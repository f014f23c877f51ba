"""Builds the Python package with CMake for `pip install --no-build-isolation .`.

The library's shared modules, the extension and the shipped hands and arms all go inside the
package folder (graspmap/lib, graspmap/share), where the extension's RPATH and the library's
data lookup (core/data_dir.hpp) find them, so the installed package needs no other files.
"""

import os
import shutil
import subprocess
import sys

from setuptools import setup
from setuptools.command.build_ext import build_ext
from setuptools.dist import Distribution

ROOT = os.path.dirname(os.path.abspath(__file__))


class CMakeBuild(build_ext):
    def run(self):
        build = os.path.join(ROOT, "build", "pip")
        stage = os.path.join(build, "stage")
        # A build of its own: the whole library is compiled again (ccache rewrites paths relative
        # to the build folder, so build/pip, one level deeper than build/, shares no entries
        # with ./graspmap.sh build; a rebuild in build/pip does hit its own).
        env = dict(os.environ, CCACHE_BASEDIR=ROOT, CCACHE_NOHASHDIR="1")
        subprocess.check_call([
            "cmake", "-S", ROOT, "-B", build, "-G", "Ninja", "-DCMAKE_BUILD_TYPE=Release",
            f"-DPython3_EXECUTABLE={sys.executable}", "-DGRASPMAP_PYTHON=ON",
            "-DGRASPMAP_BUILD_TESTS=OFF", "-DGRASPMAP_BUILD_BENCHMARKS=OFF",
            f"-DCMAKE_INSTALL_PREFIX={stage}", "-DCMAKE_INSTALL_LIBDIR=graspmap/lib",
            "-DCMAKE_INSTALL_DATADIR=graspmap/share", "-DGRASPMAP_PYTHON_INSTALL_DIR=."], env=env)
        jobs = os.environ.get("GRASPMAP_JOBS", str(os.cpu_count() or 1))
        subprocess.check_call(["cmake", "--build", build, "-j", jobs], env=env)
        shutil.rmtree(stage, ignore_errors=True)
        subprocess.check_call(["cmake", "--install", build], env=env)
        target = os.path.join(self.build_lib, "graspmap")
        shutil.rmtree(target, ignore_errors=True)
        # The CMake package files are for C++ consumers of an installed tree, not for Python.
        shutil.copytree(os.path.join(stage, "graspmap"), target,
                        ignore=shutil.ignore_patterns("cmake"), symlinks=True)


class BinaryDistribution(Distribution):
    def has_ext_modules(self):  # the package holds compiled code: a platform wheel
        return True


os.makedirs(os.path.join(ROOT, "build", "pip"), exist_ok=True)
# setuptools' own folders go under build/pip too, not into the source tree or CMake's build/.
setup(packages=[], cmdclass={"build_ext": CMakeBuild}, distclass=BinaryDistribution,
      zip_safe=False,
      options={"build": {"build_base": os.path.join("build", "pip", "setuptools")},
               "egg_info": {"egg_base": os.path.join("build", "pip")}})
