"""The extension repmon._repmon built by CMake: setuptools calls build_ext, which configures
the project in the build folder setuptools gives it (tests, benchmarks and fuzzers off, the
running interpreter as the Python), builds the target `_repmon` and puts the library where
setuptools packs it. The version is the CMake project's, so repmon.__version__ equals
`repmon --version`. CMAKE_ARGS adds arguments to the configure step (a compiler launcher, say);
REPMON_BUILD_JOBS sets the parallel build jobs (default: the machine's cores)."""
import os
import re
import shlex
import shutil
import subprocess
import sys
from pathlib import Path

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext

ROOT = Path(__file__).resolve().parent


def project_version():
    text = (ROOT / "CMakeLists.txt").read_text()
    match = re.search(r"project\(repmon\s+VERSION\s+([0-9.]+)", text)
    if not match:
        raise RuntimeError("setup.py: no `project(repmon VERSION x.y.z` in CMakeLists.txt")
    return match.group(1)


class CMakeBuild(build_ext):
    def build_extension(self, ext):
        if shutil.which("cmake") is None:
            raise RuntimeError("setup.py: cmake is needed (scripts/setup.sh installs it)")
        build = Path(self.build_temp).resolve() / "cmake"
        target = Path(self.get_ext_fullpath(ext.name)).resolve()
        configure = [
            "cmake", "-S", str(ROOT), "-B", str(build), "-DCMAKE_BUILD_TYPE=Release",
            "-DREPMON_BUILD_TESTS=OFF", "-DREPMON_BUILD_BENCHMARKS=OFF",
            "-DREPMON_BUILD_FUZZERS=OFF", "-DREPMON_BUILD_PYTHON=ON",
            f"-DREPMON_PYTHON_EXECUTABLE={sys.executable}",
        ] + shlex.split(os.environ.get("CMAKE_ARGS", ""))
        jobs = os.environ.get("REPMON_BUILD_JOBS", str(os.cpu_count() or 1))
        subprocess.run(configure, check=True)
        subprocess.run(["cmake", "--build", str(build), "--target", "_repmon", "-j", jobs],
                       check=True)
        built = list((build / "python" / "repmon").glob("_repmon*" + Path(target).suffix))
        if len(built) != 1:
            raise RuntimeError(f"setup.py: expected one built _repmon in {build}, found {built}")
        target.parent.mkdir(parents=True, exist_ok=True)
        shutil.copyfile(built[0], target)


# setuptools' own folders go to build-pip/ (ignored by git), apart from the CMake build in build/
# and out of python/, where egg_info would otherwise write its metadata.
PIP_BUILD = ROOT / "build-pip"
PIP_BUILD.mkdir(exist_ok=True)

setup(
    version=project_version(),
    options={"build": {"build_base": str(PIP_BUILD)}, "egg_info": {"egg_base": str(PIP_BUILD)}},
    ext_modules=[Extension("repmon._repmon", sources=[])],
    cmdclass={"build_ext": CMakeBuild},
)
