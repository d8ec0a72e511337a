"""Builds formation._core with the project's CMake for `pip install .` (pyproject.toml)."""
import os
import subprocess
import sys

from setuptools import setup
from setuptools.command.build_py import build_py
from setuptools.dist import Distribution

ROOT = os.path.dirname(os.path.abspath(__file__))


class BuildWithCMake(build_py):
    """The pure-Python files as usual, and the extension module from CMake's build tree
    (FORMATION_BUILD_DIR, default build/: an existing build is reused)."""

    def run(self):
        super().run()
        build = os.environ.get("FORMATION_BUILD_DIR", os.path.join(ROOT, "build"))
        subprocess.check_call(["cmake", "-S", ROOT, "-B", build, "-DCMAKE_BUILD_TYPE=Release",
                               f"-DPython3_EXECUTABLE={sys.executable}"])
        subprocess.check_call(["cmake", "--build", build, "--target", "formation_python",
                               "-j", str(os.cpu_count() or 2)])
        built = os.path.join(build, "python", "formation")
        for name in os.listdir(built):
            if name.startswith("_core") and name.endswith(".so"):
                self.copy_file(os.path.join(built, name),
                               os.path.join(self.build_lib, "formation", name))


class BinaryDistribution(Distribution):
    def has_ext_modules(self):
        return True


setup(cmdclass={"build_py": BuildWithCMake}, distclass=BinaryDistribution)
