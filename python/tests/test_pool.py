"""libc3d.Pool: files opened in turn decode into the arrays of files already
freed (c3d_pool); values equal an open without a pool; files outlive it."""
import gc

import numpy as np
import pytest

import libc3d

ARRAYS = ["points", "residuals", "cameras", "point_word4", "analog", "analog_raw"]


@pytest.fixture(scope="module")
def trial(run_c3dtool, tmp_path_factory):
    # arrays of 1 MiB and more: the ones a pool keeps
    path = tmp_path_factory.mktemp("pool") / "trial.c3d"
    run_c3dtool("synth", path, "--points", 40, "--frames", 10000, "--analog", 16,
                "--samples", 4)
    return str(path)


def same(f, g):
    for name in ARRAYS:
        a, b = getattr(f, name), getattr(g, name)
        assert a.shape == b.shape and a.tobytes() == b.tobytes(), name


def test_reused_in_turn(trial):
    pool = libc3d.Pool()
    with libc3d.open(trial) as ref:
        f = libc3d.open(trial, pool=pool)
        same(ref, f)
        first = pool.stats()
        assert first["reused"] == 0 and first["allocated"] >= 5
        address = f._address("analog")
        f.close()
        kept = pool.stats()
        assert kept["kept_blocks"] == first["allocated"] and kept["outstanding"] == 0
        with open(trial, "rb") as fh:
            g = libc3d.open(fh.read(), pool=pool)  # the memory door too
        same(ref, g)  # (derived arrays are made on first access)
        assert pool.stats()["reused"] == first["allocated"]
        assert g._address("analog") == address
        g.close()


def test_views_keep_blocks_out_of_the_pool(trial):
    pool = libc3d.Pool()
    f = libc3d.open(trial, pool=pool)
    points = f.points
    want = points.copy()
    f.close()  # deferred: the view is alive
    g = libc3d.open(trial, pool=pool)
    assert g._address("points") != points.ctypes.data
    assert np.array_equal(points, want, equal_nan=True)
    del points
    gc.collect()
    g.close()
    assert pool.stats()["outstanding"] == 0


def test_files_outlive_the_pool(trial):
    pool = libc3d.Pool(max_bytes=64 << 20)
    f = libc3d.open(trial, pool=pool)
    del pool
    gc.collect()
    with libc3d.open(trial) as ref:
        same(ref, f)
    f.close()


def test_bad_pool(trial):
    with pytest.raises(TypeError):
        libc3d.open(trial, pool=object())
    with pytest.raises(ValueError):
        libc3d.Pool(max_bytes=-1)
    with libc3d.open(trial, pool=None) as f:
        assert f.frames == 10000
