"""Builds libc3d._libc3d from python/src/*.c and the C library's sources.

The library's file list is read from src/CMakeLists.txt (set(C3D_SOURCES
...)), so this build and the CMake build always compile the same files.
Metadata is in pyproject.toml; see there for how to install.
"""
import os
import re
import sys
import sysconfig

from setuptools import Extension, setup


def requirements():
    """numpy and the Python headers, or one line saying what is missing."""
    where = sys.executable
    try:
        import numpy
    except ImportError:
        raise SystemExit(f"libc3d: numpy is not installed for {where} "
                         "(Debian: apt-get install python3-numpy; a venv: pip install numpy)")
    include = sysconfig.get_paths().get("include", "")
    if not os.path.isfile(os.path.join(include, "Python.h")):
        raise SystemExit(f"libc3d: no Python headers (Python.h) for {where} "
                         "(Debian: apt-get install python3-dev)")
    return numpy.get_include()

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)


def library_sources():
    cmake = os.path.join(ROOT, "src", "CMakeLists.txt")
    if not os.path.isfile(cmake):
        raise SystemExit(f"{cmake} not found: build from the libc3d source tree")
    with open(cmake) as fh:
        m = re.search(r"set\(\s*C3D_SOURCES\s+([^)]*)\)", fh.read())
    if not m:
        raise SystemExit("no set(C3D_SOURCES ...) in src/CMakeLists.txt")
    # setuptools wants paths relative to this directory
    return [os.path.join("..", "src", name) for name in m.group(1).split()]


BINDING = ["_libc3d.c", "file.c", "params.c", "edit.c", "save.c", "pool.c", "process.c"]

ext = Extension(
    "libc3d._libc3d",
    sources=[os.path.join("src", n) for n in BINDING] + library_sources(),
    include_dirs=[os.path.join("..", "include"), os.path.join("..", "src"), "src",
                  requirements()],
    define_macros=[("_POSIX_C_SOURCE", "200809L")],
    extra_compile_args=["-std=c11", "-Wall", "-Wextra"],
    libraries=["m"],
)

os.chdir(HERE)
setup(packages=["libc3d"], ext_modules=[ext])
