"""Builds fingerforge._core with the project's own CMake (docs/python.md "Installing").

The extension is one CMake target, `fingerforge_python`, configured with FINGERFORGE_PYTHON=ON
in a persistent build folder (build/python, or $FINGERFORGE_PY_BUILD_DIR) so that a repeat
`pip install` is incremental, and compiled through ccache when it is installed (the project's
CMake makes it the launcher; CCACHE_BASEDIR and CCACHE_NOHASHDIR make its hits independent of
the checkout's path). $FINGERFORGE_PY_JOBS sets the parallel jobs (default 2).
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


def project_version() -> str:
    # One version for the library and the package: project(... VERSION x.y.z) in CMakeLists.txt.
    text = (ROOT / "CMakeLists.txt").read_text(encoding="utf-8")
    return re.search(r"project\(fingerforge\s+VERSION\s+([0-9.]+)", text).group(1)


class CMakeExtension(Extension):
    def __init__(self, name: str) -> None:
        super().__init__(name, sources=[])


class CMakeBuild(build_ext):
    def build_extension(self, ext: Extension) -> None:
        build_dir = Path(os.environ.get("FINGERFORGE_PY_BUILD_DIR", ROOT / "build" / "python")).resolve()
        env = dict(os.environ)
        env.setdefault("CCACHE_BASEDIR", str(ROOT))
        env.setdefault("CCACHE_NOHASHDIR", "1")
        configure = [
            "cmake", "-S", str(ROOT), "-B", str(build_dir),
            "-DFINGERFORGE_PYTHON=ON",
            "-DFINGERFORGE_BUILD_TESTS=OFF",
            "-DFINGERFORGE_BUILD_BENCH=OFF",
            "-DCMAKE_BUILD_TYPE=Release",
            f"-DPython_EXECUTABLE={sys.executable}",
        ]
        if not (build_dir / "CMakeCache.txt").exists() and shutil.which("ninja"):
            configure += ["-G", "Ninja"]  # the presets' generator; an existing tree keeps its own
        subprocess.run(configure, check=True, env=env)
        jobs = os.environ.get("FINGERFORGE_PY_JOBS", "2")
        subprocess.run(["cmake", "--build", str(build_dir), "--target", "fingerforge_python", "-j", jobs],
                       check=True, env=env)
        built = sorted((build_dir / "python").glob("_core*.so"))
        if not built:
            raise RuntimeError(f"fingerforge: the build left no _core*.so in {build_dir / 'python'}")
        dest = Path(self.get_ext_fullpath(ext.name))
        dest.parent.mkdir(parents=True, exist_ok=True)
        shutil.copyfile(built[0], dest)


setup(
    version=project_version(),
    ext_modules=[CMakeExtension("fingerforge._core")],
    cmdclass={"build_ext": CMakeBuild},
    zip_safe=False,
)
