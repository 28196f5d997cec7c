"""Force plates on files made here (issue 14): the baseline options
(zero=None / 'auto' / (A, B)), the warning of a file without a baseline,
and the Dask reader skipping an unusable plate, not the whole file."""
import warnings

import numpy as np
import pytest

import libc3d

FRAMES, SPF, RATE = 40, 2, 100.0   # 0.1 s = 10 frames
OFFSET = (25.0, 22.0, -71.0)       # what the unloaded plate reads (plate axes)


def plate_raw(frame, s):
    """FX FY FZ MX MY MZ of a level type-2 plate: unloaded frames 0-11
    (noise 2 N) and 28-39 (noise 0.2 N), loaded between (plate z points
    down: -700 N is 700 N up)."""
    k = frame * SPF + s
    noise = ((k * 7) % 5 / 2.0 - 1.0) * (2.0 if frame < 12 else 0.2)
    fz = -700.0 if 12 <= frame < 28 else noise
    return [OFFSET[0], OFFSET[1], OFFSET[2] + fz, fz * 10.0, -fz * 20.0, 0.0]


def make(tmp_path, name, types=(2,), zero=(0, 0), first_frame=1):
    f = libc3d.new(RATE, SPF, storage="float")
    n = len(types)
    for k in range(n):
        for c in ("FX", "FY", "FZ", "MX", "MY", "MZ"):
            f.add_analog(f"{c}{k + 1}", unit="N")
    f.set_frame_count(FRAMES)
    f.set_first_frame(first_frame)
    raw = np.array([plate_raw(fr, s) * n for fr in range(FRAMES) for s in range(SPF)],
                   dtype=np.float32)
    f.set_analog_raw(raw)
    f.params["FORCE_PLATFORM:USED"] = np.int16(n)
    f.params["FORCE_PLATFORM:TYPE"] = np.array(types, dtype=np.int16)
    f.params["FORCE_PLATFORM:CHANNEL"] = np.array(
        [[6 * k + j + 1 for k in range(n)] for j in range(6)], dtype=np.int16)
    corners = np.zeros((3, 4, n))
    for k in range(n):   # plate x = lab x, plate y = lab -y, plate z = lab -z
        x0 = 600.0 * k
        corners[:, :, k] = [[x0 + 200, x0 - 200, x0 - 200, x0 + 200],
                            [-300, -300, 300, 300], [0, 0, 0, 0]]
    f.params["FORCE_PLATFORM:CORNERS"] = corners.astype(np.float32)
    f.params["FORCE_PLATFORM:ORIGIN"] = np.array([[0.0, 0.0, -40.0]] * n,
                                                 dtype=np.float32).T
    if zero is not None:
        f.params["FORCE_PLATFORM:ZERO"] = np.array(zero, dtype=np.int16)
    path = tmp_path / name
    f.save(str(path))
    return str(path)


def test_no_baseline_warns(tmp_path):
    path = make(tmp_path, "zero00.c3d")
    with libc3d.open(path) as f:
        with pytest.warns(UserWarning, match=r"plate 1 reads 71 N unloaded \(frames \d+:\d+\)"):
            s = f.forces(0)
        # lab z = -plate z: the offset reads 71 N up on the unloaded plate
        np.testing.assert_allclose(s["force"][70], [25.0, -22.0, 71.0], atol=0.25)
        assert f.plate_baseline(0) is None
        with warnings.catch_warnings():
            warnings.simplefilter("error")
            f.forces(0, baseline=False)      # asked for no baseline: no warning
            f.forces(0, zero="auto")


def test_zero_auto_and_frames(tmp_path):
    path = make(tmp_path, "zero00-101.c3d", first_frame=101)
    with libc3d.open(path) as f:
        b = f.plate_baseline(0, zero="auto")
        assert isinstance(b, libc3d.PlateBaseline)
        a, z = b.frames
        assert z - a == 9 and 129 <= a and z <= 140, b.frames   # the quiet end
        np.testing.assert_allclose(b.force, [25.0, -22.0, 71.0], atol=0.25)
        assert abs(b.normal_force - 71.0) < 0.25
        auto = f.forces(0, zero="auto")
        np.testing.assert_allclose(auto["force"][[0, 70]], 0.0, atol=2.5)
        np.testing.assert_allclose(auto["force"][40], [0.0, 0.0, 700.0], atol=0.25)
        # the same as the window given in the file's numbering
        same = f.forces(0, zero=b.frames)
        np.testing.assert_array_equal(same["force"], auto["force"])
        early = f.forces(0, zero=(101, 110), per_frame=True)
        assert len(early) == FRAMES
        np.testing.assert_allclose(early["force"][35], 0.0, atol=2.5)
        assert f.plate_baseline(0, zero=(101, 110)).frames == (101, 110)
        for bad in ((1, 10), (135, 141), (110, 101), "bogus", 5):
            with pytest.raises(ValueError):
                f.forces(0, zero=bad)


def test_dask_skips_a_bad_plate(tmp_path):
    dd = pytest.importorskip("libc3d.dask")
    path = make(tmp_path, "type5.c3d", types=(2, 5), zero=None)
    with pytest.warns(UserWarning, match=r"plate 2 skipped: plate type 5 is not supported \[FORCE_PLATFORM:TYPE\]$"):
        df = dd.read_forces([path], zero="auto").compute(scheduler="sync")
    assert sorted(set(df.plate)) == [0]
    with libc3d.open(path) as f:
        s = f.forces(0, zero="auto")
        np.testing.assert_array_equal(df.force_z.to_numpy(), s["force"][:, 2])
        with pytest.raises(libc3d.C3DError) as e:
            f.forces(1)
        assert e.value.code == libc3d.ERR_UNSUPPORTED
