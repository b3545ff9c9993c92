"""Builds the Python module `deconflict` for `pip install .` (pyproject.toml
describes the package): its compiled part, deconflict._deconflict, and the
library's modules (the pagmo, Ceres, NLopt and MPI adapters, which go into
deconflict/modules/) come from a CMake build's target python_package.

Without DECONFLICT_BUILD_DIR, CMake configures a Release build of its own
for this interpreter, without tests or benchmarks, in build-pip/ of the
source folder, and builds that target there. DECONFLICT_BUILD_DIR=DIR takes
a CMake build configured already (scripts/setup.sh's build/) and builds the
target there: nothing when it is up to date; setuptools' own files then go
into DIR/pip. CMAKE_BUILD_PARALLEL_LEVEL=N builds on N cores (default: all).
"""

import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext

ROOT = Path(__file__).resolve().parent
GIVEN_BUILD = os.environ.get("DECONFLICT_BUILD_DIR")
if GIVEN_BUILD and not (Path(GIVEN_BUILD) / "CMakeCache.txt").exists():
    sys.exit(f"DECONFLICT_BUILD_DIR={GIVEN_BUILD}: not a configured CMake build")
BUILD_BASE = Path(GIVEN_BUILD).resolve() / "pip" if GIVEN_BUILD else ROOT / "build-pip"


def version():
    """The project's version, as CMakeLists.txt's project() states it."""
    text = (ROOT / "CMakeLists.txt").read_text(encoding="utf-8")
    return re.search(r"project\(deconflict VERSION ([0-9.]+)", text).group(1)


def configured_build(temp):
    """The CMake build to take the package from, configured."""
    if GIVEN_BUILD:
        return Path(GIVEN_BUILD).resolve()
    build = Path(temp).resolve() / "cmake"
    subprocess.run(["cmake", "-S", str(ROOT), "-B", str(build), "-DCMAKE_BUILD_TYPE=Release",
                    "-DDECONFLICT_BUILD_TESTS=OFF", "-DDECONFLICT_BUILD_BENCH=OFF",
                    f"-DPython3_EXECUTABLE={sys.executable}"], check=True)
    return build


class CMakeBuild(build_ext):
    """Builds the target python_package and copies its files into the package."""

    def build_extension(self, ext):
        build = configured_build(self.build_temp)
        listing = build / "python" / "pip_files.txt"  # written when CMake configures the module
        if not listing.exists():
            sys.exit(f"{build}: the build has no Python module (CMake says why when it configures; "
                     "Debian needs python3-dev and pybind11-dev)")
        jobs = os.environ.get("CMAKE_BUILD_PARALLEL_LEVEL") or str(os.cpu_count() or 1)
        subprocess.run(["cmake", "--build", str(build), "--target", "python_package", "-j", jobs], check=True)
        module, *modules = listing.read_text(encoding="utf-8").splitlines()
        target = Path(self.get_ext_fullpath(ext.name))
        target.parent.mkdir(parents=True, exist_ok=True)
        shutil.copy2(module, target)
        folder = target.parent / "modules"
        folder.mkdir(exist_ok=True)
        for path in modules:
            shutil.copy2(path, folder / Path(path).name)


BUILD_BASE.mkdir(parents=True, exist_ok=True)
setup(version=version(), ext_modules=[Extension("deconflict._deconflict", sources=[])],
      cmdclass={"build_ext": CMakeBuild},
      options={"build": {"build_base": str(BUILD_BASE)}, "egg_info": {"egg_base": str(BUILD_BASE)}})
