"""libc3d.dask over the sample corpus with a 2-worker LocalCluster
(skipped without python3-dask / python3-distributed)."""
import os

import numpy as np
import pytest

import libc3d

pytest.importorskip("pandas")
pytest.importorskip("dask.dataframe")
distributed = pytest.importorskip("distributed")

import libc3d.dask as c3dd  # noqa: E402

# tornado (under distributed 2022.12) warns about its own event loop use
pytestmark = pytest.mark.filterwarnings("ignore::DeprecationWarning")


@pytest.fixture(scope="module")
def client():
    # processes=True: two real worker processes (they import libc3d through
    # the inherited PYTHONPATH); no dashboard.
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=None, silence_logs=40) as cluster, \
            distributed.Client(cluster) as c:
        yield c


@pytest.fixture(scope="module")
def corpus():
    from conftest import SAMPLES, samples_dir
    if not SAMPLES:
        pytest.skip("no sample files (set C3D_SAMPLES)")
    return samples_dir(), SAMPLES


def direct(path, params_only=False):
    try:
        return libc3d.open(path, params_only=params_only)
    except libc3d.C3DError:
        return None


def test_read_metadata(client, corpus):
    root, files = corpus
    df = c3dd.read_metadata(root, errors="skip")
    assert df.npartitions == len(files)
    meta = df.compute().set_index("path")
    assert sorted(meta.index) == files
    for p in files:
        row = meta.loc[p]
        f = direct(p, params_only=True)  # read_metadata decodes no data
        if f is None:
            assert row.error != ""
            continue
        with f:
            info = f.info()
            assert row.error == ""
            for k in ("frames", "points", "analog_channels", "force_plates", "first_frame"):
                assert row[k] == info[k], (p, k)
            assert row.point_rate == info["point_rate"] or np.isnan(info["point_rate"])
            assert row.processor == info["processor"] and row.point_units == f.units
            assert row.diagnostics == len(f.diagnostics)


def test_read_points_and_analog(client, corpus):
    root, files = corpus
    small = [p for p in files if os.path.getsize(p) < 400_000][:12]
    pts = c3dd.read_points(small, errors="skip")
    ana = c3dd.read_analog(small, errors="skip")
    assert pts.npartitions == len(small) and ana.npartitions == len(small)
    per_file = pts.groupby("path").size().compute()
    sums = ana.groupby("path").value.sum().compute()
    zsum = pts.groupby("path").z.sum().compute()
    for p in small:
        f = direct(p)
        if f is None:
            assert p not in per_file.index
            continue
        with f:
            n = f.frames * f.point_count
            assert per_file.get(p, 0) == n
            if f.analog.size:
                assert sums[p] == pytest.approx(float(np.nansum(f.analog)), rel=1e-9, abs=1e-6)
            if n:
                assert zsum[p] == pytest.approx(float(np.nansum(f.points[:, :, 2], dtype=np.float64)),
                                                rel=1e-5, abs=1e-3)
    one = pts[pts.path == small[0]].compute()
    with libc3d.open(small[0]) as f:
        assert list(one.columns) == ["path", "frame", "point", "label", "x", "y", "z",
                                     "residual", "cameras"]
        np.testing.assert_array_equal(one.x.to_numpy(), f.points[:, :, 0].ravel())


def test_read_forces(client, corpus):
    root, files = corpus
    plated = []
    for p in files:
        f = direct(p)
        if f is not None:
            with f:
                if f.plate_count and os.path.getsize(p) < 700_000:
                    plated.append(p)
    plated = plated[:6]
    if not plated:
        pytest.skip("no small sample with force plates")
    df = c3dd.read_forces(plated, errors="skip").compute()
    for p in plated:
        with libc3d.open(p) as f:
            for i in range(f.plate_count):
                try:
                    s = f.forces(i)
                except libc3d.C3DError:
                    assert len(df[(df.path == p) & (df.plate == i)]) == 0
                    continue
                part = df[(df.path == p) & (df.plate == i)]
                np.testing.assert_array_equal(part.force_z.to_numpy(), s["force"][:, 2])
                np.testing.assert_array_equal(part.free_moment.to_numpy(), s["free_moment"])


def test_errors_raise(client, tmp_path):
    bad = tmp_path / "bad.c3d"
    bad.write_bytes(b"\x02\x50" + bytes(100))
    with pytest.raises(libc3d.C3DError) as e:
        c3dd.read_metadata([str(bad)]).compute()
    assert e.value.code == libc3d.ERR_TRUNCATED
    row = c3dd.read_metadata([str(bad)], errors="skip").compute().iloc[0]
    assert row.error and row.path == str(bad)
    assert len(c3dd.read_points([str(bad)], errors="skip").compute()) == 0
    with pytest.raises(ValueError):
        c3dd.read_points([str(bad)], errors="ignore")
