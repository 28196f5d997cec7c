"""Nothing partial is silent (issue 14): a repaired file issues one
C3DWarning with c3dtool's text, strict=True refuses it, points with NaN or
infinite stored coordinates read invalid, and a path that cannot be read
raises the matching OSError (also a C3DError).  Files are made here from
the example (mkexample): a truncated copy and a copy with a NaN patched in."""
import math
import os
import struct
import warnings

import numpy as np
import pytest

import libc3d


def data_offset(data):
    """Byte offset of the data section (header word 9, POINT:DATA_START)."""
    return (struct.unpack_from("<H", data, 16)[0] - 1) * 512


@pytest.fixture()
def truncated(example, tmp_path):
    """The Intel integer example cut after 3 of its 10 frames."""
    data = open(example, "rb").read()
    with libc3d.open(example) as f:
        frame_bytes = (f.point_count * 4 + f.analog_count * f.samples_per_frame) * 2
    path = tmp_path / "cut.c3d"
    path.write_bytes(data[:data_offset(data) + 3 * frame_bytes + 5])
    return str(path)


def opened_with_warnings(source, **kw):
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        f = libc3d.open(source, **kw)
    return f, [w for w in caught if issubclass(w.category, libc3d.C3DWarning)]


def test_truncated_copy_warns_once(truncated):
    f, caught = opened_with_warnings(truncated)
    with f:
        assert f.frames == 3
        n = len(f.diagnostics)
        assert n >= 1
        assert any(d.name == "TRUNCATED_DATA" for d in f.diagnostics)
    assert len(caught) == 1
    assert issubclass(libc3d.C3DWarning, UserWarning)
    want = (f"{truncated}: {n} repair{'' if n == 1 else 's'}: data section holds 3 of 10 "
            f"frames; the rest is missing (c3dtool info {truncated} lists them)")
    assert str(caught[0].message) == want
    assert caught[0].filename == __file__  # points at the caller of open()


def test_clean_file_no_warning(example):
    f, caught = opened_with_warnings(example)
    f.close()
    assert caught == []


def test_same_text_as_c3dtool(truncated, run_c3dtool):
    r = run_c3dtool("points", truncated)
    _, caught = opened_with_warnings(truncated)
    line = r.stderr.decode().rstrip("\n")
    text = str(caught[0].message)
    assert text.startswith(truncated + ": ")
    assert line == f"c3dtool: {truncated}: warning: {text[len(truncated) + 2:]}"


def test_strict_refuses_repaired_file(truncated, example):
    with pytest.raises(libc3d.C3DError) as e:
        libc3d.open(truncated, strict=True)
    assert e.value.code == libc3d.ERR_TRUNCATED
    libc3d.open(example, strict=True).close()


def test_memory_warning_names_memory(truncated):
    data = open(truncated, "rb").read()
    f, caught = opened_with_warnings(data)
    f.close()
    assert len(caught) == 1 and str(caught[0].message).startswith("<memory>: ")


def patched_nan_example(example_files, tmp_path, value):
    """The Intel float example with LASI's y at frame 1 replaced by value."""
    data = bytearray(open(example_files[("intel", "float")], "rb").read())
    struct.pack_into("<f", data, data_offset(data) + 4, value)
    path = tmp_path / "nan.c3d"
    path.write_bytes(bytes(data))
    return str(path), bytes(data)


@pytest.mark.parametrize("value", [math.nan, math.inf, -math.inf])
def test_nonfinite_point_reads_invalid(example_files, tmp_path, value):
    path, data = patched_nan_example(example_files, tmp_path, value)
    with libc3d.open(example_files[("intel", "float")]) as clean:
        word4 = float(clean.point_word4[0, 0])
        assert clean.residuals[0, 0] > 0  # valid in the example
    f, caught = opened_with_warnings(path)
    with f:
        assert np.isnan(f.points[0, 0]).all()
        assert f.residuals[0, 0] == -1.0
        assert f.cameras[0, 0] == 0
        assert f.point_word4[0, 0] == word4          # the stored word
        assert not np.isnan(f.points[1, 0]).any()    # the next frame is untouched
        assert f.to_bytes() == data                  # lossless save
    assert len(caught) == 1
    assert "1 point record stored valid with NaN or infinite coordinates" in str(caught[0].message)


def test_missing_file_is_file_not_found(tmp_path):
    path = tmp_path / "nope.c3d"
    with pytest.raises(FileNotFoundError) as e:
        libc3d.open(path)
    assert isinstance(e.value, libc3d.C3DError)
    assert e.value.code == libc3d.ERR_IO
    assert e.value.errno == 2 and e.value.sys_errno == 2
    assert e.value.filename == str(path)
    assert str(e.value) == f"{path}: cannot open: No such file or directory"


def test_directory_is_a_directory(tmp_path):
    with pytest.raises(IsADirectoryError) as e:
        libc3d.open(tmp_path)
    assert isinstance(e.value, libc3d.C3DError)
    assert str(e.value).endswith("cannot open: Is a directory")


UNREADABLE = """
import os, sys, libc3d
if os.geteuid() == 0:
    os.setgid(65534)
    os.setuid(65534)   # root reads files of any mode: as nobody
try:
    libc3d.open(sys.argv[1])
except PermissionError as e:
    print("PermissionError", isinstance(e, libc3d.C3DError))
"""


def test_unreadable_is_permission_error(example, tmp_path):
    import subprocess
    import sys
    path = tmp_path / "locked.c3d"
    path.write_bytes(open(example, "rb").read())
    path.chmod(0)
    tmp_path.chmod(0o755)
    r = subprocess.run([sys.executable, "-c", UNREADABLE, str(path)], stdout=subprocess.PIPE,
                       stderr=subprocess.PIPE, env=dict(os.environ), timeout=120)
    assert r.stdout.decode().split() == ["PermissionError", "True"], r.stderr.decode()


def test_system_errors_pickle(tmp_path):
    import pickle
    with pytest.raises(FileNotFoundError) as e:
        libc3d.open(tmp_path / "nope.c3d")
    back = pickle.loads(pickle.dumps(e.value))
    assert type(back) is type(e.value) and str(back) == str(e.value)


# ---- one time base (issue 14, item 4) --------------------------------------

@pytest.fixture()
def late_trial(run_c3dtool, tmp_path):
    """A synth trial (100 Hz, 10 samples per frame) cut to frames 705-1044
    with an EVENT group event LHS at 7.18 s (frame 719) and a header event
    0.1 s after the first frame."""
    full, cut, late = tmp_path / "full.c3d", tmp_path / "cut.c3d", tmp_path / "late.c3d"
    run_c3dtool("synth", full, "--frames", "1044", "--points", "3", "--analog", "2")
    run_c3dtool("cut", full, cut, "--frames", "705:1044")
    run_c3dtool("events", cut, "--add", "LHS@7.18:Left", "-o", late)
    with libc3d.open(late) as f:
        f.add_event("HS", 0.1, source="header")
        f.save(str(late))
    return str(late)


def test_frame_times_capture_and_trial(late_trial):
    with libc3d.open(late_trial) as f:
        assert f.first_frame == 705 and f.frames == 340
        t = f.frame_times()
        assert t.shape == (340,) and t.dtype == np.float64
        assert t[0] == pytest.approx(7.04) and t[14] == pytest.approx(7.18)
        trial = f.frame_times("trial")
        assert trial[0] == 0.0 and trial[14] == pytest.approx(0.14)
        s = f.sample_times()
        assert s.shape == (3400,) and s[0] == pytest.approx(7.04) and s[10] == pytest.approx(7.05)
        assert f.sample_times("trial")[10] == pytest.approx(0.01)
        labels = [e.label for e in f.events]
        lhs, hs = labels.index("LHS"), labels.index("HS")
        cap, tri = f.event_times(), f.event_times("trial")
        # the EVENT group's time is a capture time: frame 719's row in both bases
        assert cap[lhs] == pytest.approx(t[14], abs=1e-6)
        assert tri[lhs] == pytest.approx(trial[14], abs=1e-6)
        # a header event counts from the first frame
        assert tri[hs] == pytest.approx(0.1, abs=1e-6)
        assert cap[hs] == pytest.approx(7.14, abs=1e-6)
        with pytest.raises(ValueError):
            f.frame_times("absolute")
