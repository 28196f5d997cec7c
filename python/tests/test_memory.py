"""Zero-copy views, their lifetime rules, and memory released after close."""
import gc
import resource
import sys
import tracemalloc

import numpy as np
import pytest

import libc3d

ARRAYS = ["points", "residuals", "cameras", "point_word4", "analog", "analog_raw"]


def base_chain_reaches(arr, obj):
    b = arr
    for _ in range(10):
        b = getattr(b, "base", None)
        if b is obj:
            return True
        if b is None:
            return False
    return False


@pytest.mark.parametrize("name", ARRAYS)
def test_views_are_zero_copy(example, name):
    with libc3d.open(example) as f:
        a = getattr(f, name)
        assert not a.flags.owndata and not a.flags.writeable
        assert base_chain_reaches(a, f)
        assert isinstance(a.base, libc3d._libc3d.ArrayOwner) and a.base.file is f
        # the array's memory is the handle's own array
        assert a.ctypes.data == f._address(name) != 0
        b = getattr(f, name)
        assert a is not b and np.shares_memory(a, b)
        # slices of slices still pin the file
        s = a[1:][1:]
        assert np.shares_memory(s, a) and base_chain_reaches(s, f)
        with pytest.raises(ValueError):
            a[...] = 0  # read-only
        del a, b, s


def test_no_copy_is_made(tmp_path):
    # A file with 40 MB of analog data: a view costs no memory.
    f = libc3d.new(100.0, 10)
    for i in range(10):
        f.add_analog(f"A{i}", scale=1.0)
    f.set_frame_count(50000)
    f.analog  # the physical values are made on first access
    tracemalloc.start()
    try:
        before = tracemalloc.get_traced_memory()[0]
        views = [f.analog, f.analog_raw, f.analog]
        after = tracemalloc.get_traced_memory()[0]
    finally:
        tracemalloc.stop()
    assert views[0].nbytes == 500000 * 10 * 8
    assert after - before < 100_000, after - before
    del views
    f.close()


def test_view_keeps_file_alive(example):
    f = libc3d.open(example)
    pts = f.points
    expected = pts.copy()
    ref = sys.getrefcount(f)
    del f
    gc.collect()
    # the view still reads the handle's memory
    np.testing.assert_array_equal(pts, expected)
    owner = pts.base
    assert not owner.file._freed and ref >= 2


def test_close_is_deferred_while_views_live(example):
    f = libc3d.open(example)
    pts, ana = f.points, f.analog[:4]
    expected = pts.copy()
    f.close()
    assert f.closed and not f._freed and f._exports == 2
    with pytest.raises(ValueError):
        f.points
    np.testing.assert_array_equal(pts, expected)
    del pts
    assert not f._freed
    del ana
    assert f._freed and f._exports == 0


def test_edits_refused_while_views_live(example):
    with libc3d.open(example) as f:
        pts = f.points
        with pytest.raises(BufferError):
            f.add_point("NEW")
        with pytest.raises(BufferError):
            f.set_param("POINT:X", 1.0)
        with pytest.raises(BufferError):
            f.set_points(pts)  # the view itself as the source
        copy = pts.copy()
        del pts
        f.set_points(copy * 2)
        np.testing.assert_array_equal(f.points, copy * 2)


def test_with_block_and_view_outliving_it(example):
    with libc3d.open(example) as f:
        a = f.analog
    assert f.closed and not f._freed
    assert a.shape == (40, 2) and a[0, 0] == -50.0
    del a
    assert f._freed


def rss_kb():
    with open("/proc/self/statm") as fh:
        return int(fh.read().split()[1]) * resource.getpagesize() // 1024


def test_repeated_open_close_releases_memory(samples):
    # The largest sample file, opened and closed many times: neither the
    # traced allocations (the library allocates through PyMem_Raw*, which
    # tracemalloc sees) nor the resident set grow.
    import os
    path = max(samples, key=os.path.getsize)
    data = open(path, "rb").read()

    def cycle():
        with libc3d.open(data) as f:
            pts, ana = f.points, f.analog
            _ = f.params["POINT:LABELS"], f.events, f.diagnostics, f.point_labels
            total = float(np.nansum(pts)) + float(np.nansum(ana))
            del pts, ana
        return total

    for _ in range(5):
        cycle()
    gc.collect()
    tracemalloc.start()
    try:
        base = tracemalloc.get_traced_memory()[0]
        with libc3d.open(data) as f:
            held = tracemalloc.get_traced_memory()[0] - base
            nbytes = f.points.nbytes + f.analog.nbytes
        assert held >= nbytes  # the handle's arrays are seen while open
        for _ in range(20):
            cycle()
        gc.collect()
        grown = tracemalloc.get_traced_memory()[0] - base
    finally:
        tracemalloc.stop()
    assert grown < 64 * 1024, f"{grown} bytes still traced after 20 open/close"
    rss0 = rss_kb()
    for _ in range(100):
        cycle()
    gc.collect()
    rss1 = rss_kb()
    assert rss1 - rss0 < max(8 * 1024, 4 * len(data) // 1024), (rss0, rss1)


def test_repeated_failures_release_memory(example):
    data = open(example, "rb").read()[:300]  # inside the header
    for _ in range(3):
        with pytest.raises(libc3d.C3DError):
            libc3d.open(data)
    tracemalloc.start()
    try:
        base = tracemalloc.get_traced_memory()[0]
        for _ in range(200):
            try:
                libc3d.open(data)
            except libc3d.C3DError:
                pass
        gc.collect()
        grown = tracemalloc.get_traced_memory()[0] - base
    finally:
        tracemalloc.stop()
    assert grown < 16 * 1024, grown


def test_derived_arrays_made_on_first_access(tmp_path):
    # An open holds the stored values; the physical doubles (8 bytes a
    # sample, twice the raw floats) come with the first f.analog, once.
    f = libc3d.new(100.0, 10)
    for i in range(10):
        f.add_analog(f"A{i}", scale=0.5)
    f.set_frame_count(20000)
    path = tmp_path / "lazy.c3d"
    f.save(str(path))
    f.close()
    tracemalloc.start()
    try:
        with libc3d.open(str(path)) as g:
            opened = tracemalloc.get_traced_memory()[0]
            raw = g.analog_raw
            assert tracemalloc.get_traced_memory()[0] - opened < 100_000
            first = g.analog
            made = tracemalloc.get_traced_memory()[0] - opened
            again = g.analog
            assert tracemalloc.get_traced_memory()[0] - opened - made < 100_000
            assert made >= first.nbytes == 200000 * 10 * 8
            np.testing.assert_array_equal(first, raw.astype(np.float64) * 0.5)
            assert g._address("analog") == again.__array_interface__["data"][0]
            del raw, first, again
    finally:
        tracemalloc.stop()
