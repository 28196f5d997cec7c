"""Fixtures for the libc3d binding tests.

Environment (set by ctest, see python/CMakeLists.txt):
  PYTHONPATH           build/python (the package under test)
  C3DTOOL, MKEXAMPLE   build/c3dtool and build/mkexample
  C3D_SAMPLES          the c3d.org sample files (overrides C3D_SAMPLES_DEFAULT,
                       the configured directory; else ../shared/c3d-samples)
Tests that need a missing piece are skipped.
"""
import codecs
import os
import sys as _sys
import subprocess

import pytest

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(os.path.dirname(HERE))
_sys.path.insert(0, os.path.join(REPO, "tests", "golden"))
import make_golden as _golden  # noqa: E402  (cli_number_text in Python)

numpy = pytest.importorskip("numpy")
libc3d = pytest.importorskip("libc3d")


def _cli_byte(err):
    # c3dtool's rule for text that is not UTF-8: each such byte is Latin-1.
    return err.object[err.start:err.start + 1].decode("latin-1"), err.start + 1


codecs.register_error("c3d-latin1", _cli_byte)


def cli_text(data):
    """c3dtool output bytes -> str with the library's string rule."""
    return data.decode("utf-8", errors="c3d-latin1")


def _tool(env, default):
    path = os.environ.get(env) or os.path.join(REPO, "build", default)
    return path if os.path.isfile(path) and os.access(path, os.X_OK) else None


def samples_dir():
    for d in (os.environ.get("C3D_SAMPLES"), os.environ.get("C3D_SAMPLES_DEFAULT"),
              os.path.join(REPO, "..", "shared", "c3d-samples")):
        if d and os.path.isdir(d):
            return os.path.abspath(d)
    return None


def sample_files():
    d = samples_dir()
    if d is None:
        return []
    out = []
    for root, _dirs, files in os.walk(d):
        out += [os.path.join(root, n) for n in files if n.lower().endswith(".c3d")]
    return sorted(out)


SAMPLES = sample_files()


def sample_id(path):
    d = samples_dir()
    return os.path.relpath(path, d) if d else path


@pytest.fixture(scope="session")
def c3dtool():
    tool = _tool("C3DTOOL", "c3dtool")
    if tool is None:
        pytest.skip("no c3dtool (set C3DTOOL or build it)")
    return tool


@pytest.fixture(scope="session")
def run_c3dtool(c3dtool):
    def run(*args, check=True):
        r = subprocess.run([c3dtool, *map(str, args)], capture_output=True)
        if check and r.returncode != 0:
            raise AssertionError(f"c3dtool {' '.join(map(str, args))}: {r.stderr.decode()!r}")
        return r
    return run


@pytest.fixture(scope="session")
def mkexample():
    tool = _tool("MKEXAMPLE", "mkexample")
    if tool is None:
        pytest.skip("no mkexample (set MKEXAMPLE or build it)")
    return tool


EXAMPLE_VARIANTS = [(p, s) for p in ("intel", "dec", "mips") for s in ("integer", "float")]


@pytest.fixture(scope="session")
def example_files(mkexample, tmp_path_factory):
    """{(processor, storage): path} of the six encodings of the example."""
    d = tmp_path_factory.mktemp("examples")
    out = {}
    for proc, storage in EXAMPLE_VARIANTS:
        path = d / f"example-{proc}-{storage}.c3d"
        subprocess.run([mkexample, str(path), "--processor", proc, "--storage", storage],
                       check=True)
        out[(proc, storage)] = str(path)
    return out


@pytest.fixture(scope="session")
def example(example_files):
    return example_files[("intel", "integer")]


@pytest.fixture(scope="session")
def samples():
    if not SAMPLES:
        pytest.skip("no sample files (set C3D_SAMPLES)")
    return SAMPLES


def readable(path):
    """True when the library opens the file."""
    try:
        libc3d.open(path).close()
        return True
    except libc3d.C3DError:
        return False


def cli_number(v):
    """c3dtool's number text (tools/format.c, cli_number_text): the one
    Python copy of the rule is tests/golden/make_golden.py's g9."""
    return _golden.g9(v)