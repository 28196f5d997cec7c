"""python/setup.py with an interpreter that lacks numpy: one line saying so
(the README's pip line goes through it), not a traceback."""
import os
import subprocess
import sys

SETUP = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "setup.py")

# numpy made unimportable, then setup.py run as pip's build backend would
HIDE_NUMPY = (
    "import runpy, sys; sys.modules['numpy'] = None; "
    "sys.argv = [sys.argv[1], '--name']; "
    "runpy.run_path(sys.argv[0], run_name='__main__')"
)


def test_setup_without_numpy_says_so_in_one_line():
    p = subprocess.run([sys.executable, "-c", HIDE_NUMPY, SETUP],
                       stdout=subprocess.PIPE, stderr=subprocess.PIPE, timeout=120)
    err = p.stderr.decode()
    assert p.returncode != 0
    assert "Traceback" not in err
    lines = [line for line in err.splitlines() if line.strip()]
    assert len(lines) == 1, err
    assert lines[0].startswith("libc3d: numpy is not installed for "), err
    assert "apt-get install python3-numpy" in lines[0]


def test_setup_with_numpy_names_the_package():
    p = subprocess.run([sys.executable, SETUP, "--name"], cwd=os.path.dirname(SETUP),
                       stdout=subprocess.PIPE, stderr=subprocess.PIPE, timeout=120)
    assert p.returncode == 0, p.stderr.decode()
    assert p.stdout.decode().split()[-1] == "libc3d"
