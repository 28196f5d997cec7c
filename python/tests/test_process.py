"""Processing (c3d.h "Processing", docs/processing.md): the zero-lag
Butterworth against SciPy's filtfilt, File.filter and File.fill_gaps on
files made here (what they change and what they leave), and the accuracy of
the three fill methods on gaps cut out of complete real trajectories."""
import os

import numpy as np
import pytest

import libc3d

signal = pytest.importorskip("scipy.signal")


def noisy_walk(n, seed=1):
    rng = np.random.default_rng(seed)
    t = np.arange(n) / 100.0
    return 800.0 * np.sin(2 * np.pi * 0.9 * t) + np.cumsum(rng.normal(size=n)) + \
        3.0 * rng.normal(size=n)


@pytest.mark.parametrize("order", [1, 2, 3, 4])
@pytest.mark.parametrize("cutoff", [1.0, 6.0, 20.0, 45.0])
def test_filter_equals_scipy_filtfilt(order, cutoff):
    x = noisy_walk(500)
    b, a = signal.butter(order, cutoff / 50.0)
    want = signal.filtfilt(b, a, x)
    got = libc3d.filter(x, 100.0, cutoff, order)
    assert np.max(np.abs(got - want)) <= 1e-9 * np.max(np.abs(want))


@pytest.mark.parametrize("order", [6, 8])
def test_filter_high_orders_equal_scipy(order):
    # the transfer-function form loses digits for high orders at very low
    # cut-offs (SciPy's too); at 0.12 x Nyquist both agree
    x = noisy_walk(400)
    b, a = signal.butter(order, 6.0 / 50.0)
    want = signal.filtfilt(b, a, x)
    assert np.max(np.abs(libc3d.filter(x, 100.0, 6.0, order) - want)) <= 1e-9 * np.max(np.abs(want))


@pytest.mark.parametrize("n", [2, 5, 9, 10])
def test_filter_short_runs_pad_with_what_they_have(n):
    x = noisy_walk(n)
    b, a = signal.butter(2, 6.0 / 50.0)
    want = signal.filtfilt(b, a, x, padlen=min(9, n - 1))
    assert np.allclose(libc3d.filter(x, 100.0, 6.0, 2), want, rtol=1e-12, atol=1e-9)


def test_filter_columns_and_refusals():
    x = np.column_stack([noisy_walk(300, 1), noisy_walk(300, 2)])
    got = libc3d.filter(x, 100.0, 6.0)
    for k in range(2):
        assert np.array_equal(got[:, k], libc3d.filter(x[:, k], 100.0, 6.0))
    for bad in (50.0, 60.0, 0.0, -1.0):
        with pytest.raises(ValueError):
            libc3d.filter(x[:, 0], 100.0, bad)
    with pytest.raises(ValueError):
        libc3d.filter(x[:, 0], 100.0, 6.0, 9)
    with pytest.raises(ValueError):
        libc3d.filter(np.array([1.0, np.nan, 2.0]), 100.0, 6.0)


def make_file(frames=200, gaps=()):
    """A float file at 100 Hz: three points on smooth paths (point 0 with the
    given gaps), residuals 0.5 and camera masks 3 where valid, one channel."""
    f = libc3d.new(100.0, 4)
    for label in ("A", "B", "C"):
        f.add_point(label)
    f.add_analog("FZ", unit="N") if "unit" in libc3d.File.add_analog.__doc__ else f.add_analog("FZ")
    f.set_frame_count(frames)
    t = np.arange(frames) / 100.0
    xyz = np.zeros((frames, 3, 3), np.float32)
    for p in range(3):
        xyz[:, p, 0] = 500 * np.sin(2 * np.pi * 0.7 * t + p) + 40 * p
        xyz[:, p, 1] = 300 * np.cos(2 * np.pi * 0.5 * t) + 25 * p
        xyz[:, p, 2] = 900 + 60 * np.sin(2 * np.pi * 1.9 * t + 0.3 * p)
    for g0, g1 in gaps:
        xyz[g0:g1, 0] = np.nan
    res = np.full((frames, 3), 0.5, np.float32)
    cams = np.full((frames, 3), 3, np.uint8)
    f.set_points(xyz, res, cams)
    return f


def test_file_filter_runs_separately_and_marks_computed():
    f = make_file(gaps=[(80, 90)])
    before = f.points.copy()
    f.filter(6.0, 2, points=["A"])
    after = f.points
    assert np.isnan(after[80:90, 0]).all()            # the gap stays a gap
    for lo, hi in ((0, 80), (90, 200)):               # each run on its own
        for k in range(3):
            want = libc3d.filter(before[lo:hi, 0, k].astype(np.float64), 100.0, 6.0, 2)
            assert np.allclose(after[lo:hi, 0, k], want, rtol=0, atol=1e-3)
    assert (f.residuals[:80, 0] == 0).all() and (f.residuals[80:90, 0] == -1).all()
    assert np.array_equal(after[:, 1:], before[:, 1:])  # other points untouched
    assert (f.residuals[:, 1:] == 0.5).all()


def test_file_filter_analog_writes_raw_through_the_scaling():
    f = make_file()
    raw = np.zeros((f.frames * 4, 1), np.float32)
    raw[:, 0] = (np.arange(f.frames * 4) % 37).astype(np.float32) * 10
    f.set_analog_raw(raw)
    phys = f.analog.copy()
    f.filter(20.0, 2, analog=["FZ"])
    want = libc3d.filter(phys[:, 0], 400.0, 20.0, 2)
    assert np.allclose(f.analog[:, 0], want, rtol=1e-6, atol=1e-4)
    with pytest.raises(libc3d.C3DError):
        f.filter(250.0, analog="all")               # above the analog Nyquist


def test_fill_spline_changes_only_the_gap():
    f = make_file(gaps=[(50, 55), (100, 130), (0, 3), (195, 200)])
    before = f.points.copy()
    res_before = f.residuals.copy()
    cam_before = f.cameras.copy()
    r = f.fill_gaps("A", max_gap=10)
    assert r == libc3d.FillReport(gaps=2, gaps_filled=1, frames_filled=5, longest_left=30)
    after = f.points
    valid = ~np.isnan(before[:, 0, 0])
    assert np.array_equal(after[valid], before[valid])        # valid frames as they were
    assert np.array_equal(f.residuals[valid], res_before[valid])
    assert np.array_equal(f.cameras[valid], cam_before[valid])
    assert not np.isnan(after[50:55, 0]).any()
    assert (f.residuals[50:55, 0] == 0).all() and (f.cameras[50:55, 0] == 0).all()
    assert np.isnan(after[100:130, 0]).all() and np.isnan(after[:3, 0]).all()
    assert np.isnan(after[195:, 0]).all()


def test_fill_methods_need_their_source():
    f = make_file(gaps=[(50, 55)])
    with pytest.raises(ValueError):
        f.fill_gaps("A", method="pattern")
    with pytest.raises(libc3d.C3DError):
        f.fill_gaps("A", method="rigid", segment=["B"])   # fewer than three
    with pytest.raises(libc3d.C3DError):
        f.fill_gaps("A", method="rigid", segment=["B", "C", "A"])
    # the donor invalid over the gap: nothing filled
    pts = f.points.copy()
    pts[52, 1] = np.nan
    f.set_points(pts)
    r = f.fill_gaps("A", method="pattern", donor="B")
    assert r.gaps_filled == 0 and np.isnan(f.points[50:55, 0]).all()


def samples_dir():
    return os.environ.get("C3D_SAMPLES") or os.environ.get("C3D_SAMPLES_DEFAULT") or \
        os.path.join(os.path.dirname(__file__), "..", "..", "..", "shared", "c3d-samples")


# The accuracy of each method on gaps of 2-10 frames cut out of complete
# trajectories of a real trial: AlbertoREAL (sample_34, Xsens, 120 Hz, the
# set's cleanest trial of a walking person at about 100 Hz; sample_28's 100 Hz
# trials carry 6 mm of frame-to-frame noise, which no method can recover).
ACCURACY_FILE = ("sample_34", "AlbertoREAL.c3d")
ACCURACY_POINTS = ("pRightLatMalleolus", "pLeftToe", "pRightKneeLatEpicondyle",
                   "pLeftHeelFoot", "pRightRadialStyloid", "pPX")
LIMITS_MM = {"spline": 1.0, "rigid": 2.0, "pattern": 3.0}


def cut_and_fill(path, target, method, P0, **kw):
    errs = []
    for gap in range(2, 11):
        for start in range(40, 560, 53):
            f = libc3d.open(path)
            ti = f.point_index(target)
            pts = f.points.copy()
            truth = pts[start:start + gap, ti].copy()
            pts[start:start + gap, ti] = np.nan
            f.set_points(pts)
            r = f.fill_gaps(ti, method=method, **kw)
            assert r.gaps_filled == 1, (target, method, start, gap)
            got = f.points[start:start + gap, ti]
            errs.append(np.mean(np.sum((got - truth) ** 2, axis=1)))
            f.close()
    return float(np.sqrt(np.mean(errs)))


@pytest.mark.parametrize("method", ["spline", "rigid", "pattern"])
def test_fill_accuracy_on_a_real_trial(method):
    path = os.path.join(samples_dir(), *ACCURACY_FILE)
    if not os.path.isfile(path):
        pytest.skip("no sample files (set C3D_SAMPLES)")
    f = libc3d.open(path)
    P0 = f.points[:600].copy()
    labels = f.point_labels
    f.close()
    for target in ACCURACY_POINTS:
        ti = labels.index(target)
        # donor / segment: the markers whose distance to the target varies
        # least (those of its segment), as a user would pick them
        spread = sorted((np.std(np.linalg.norm(P0[:, j] - P0[:, ti], axis=1)), labels[j])
                        for j in range(len(labels)) if j != ti)
        kw = {}
        if method == "pattern":
            kw["donor"] = spread[0][1]
        elif method == "rigid":
            kw["segment"] = [name for _, name in spread[:4]]
        rms = cut_and_fill(path, target, method, P0, **kw)
        assert rms <= LIMITS_MM[method], (target, method, rms)


def test_detect_events_forces_and_markers_agree():
    path = os.path.join(samples_dir(), "sample_06", "newwalk.c3d")
    if not os.path.isfile(path):
        pytest.skip("no sample files (set C3D_SAMPLES)")
    f = libc3d.open(path)
    forces = f.detect_events()                       # plates: from the forces
    markers = libc3d.detect_events(f, "markers")
    assert [e.label for e in forces] == ["Foot Strike", "Foot Strike", "Foot Off", "Foot Off"]
    assert {e.context for e in forces} == {"Left", "Right"}
    for e in forces:
        assert e.plate in (1, 2) and abs(e.time - (e.frame - 1) / f.point_rate) < 1e-12
        near = [m.frame for m in markers if m.label == e.label and m.context == e.context]
        assert min(abs(m - e.frame) for m in near) <= 3
    assert all(m.plate == 0 and m.frame == int(m.frame) for m in markers)
    with pytest.raises(ValueError):
        f.detect_events("plates")
