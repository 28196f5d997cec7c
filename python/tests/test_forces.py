"""Force platforms: plate models and forces equal c3dtool's output."""
import numpy as np
import pytest

import libc3d
from conftest import cli_number, SAMPLES, cli_text, sample_id


def fmt_all(values):
    return ["" if v != v else cli_number(v) for v in np.asarray(values, np.float64).ravel().tolist()]


def plated_samples():
    out = []
    for p in SAMPLES:
        try:
            with libc3d.open(p) as f:
                if f.plate_count:
                    out.append(p)
        except libc3d.C3DError:
            pass
    return out


PLATED = plated_samples()


def our_rows(f, plate, s, per_frame):
    first = f.first_frame if per_frame else 0
    rows = []
    for i in range(len(s)):
        vals = np.concatenate([s["force"][i], s["moment"][i], s["cop"][i], [s["free_moment"][i]]])
        rows.append(",".join([str(first + i), str(plate + 1)] + fmt_all(vals)))
    return rows


@pytest.mark.parametrize("path", PLATED, ids=sample_id)
@pytest.mark.parametrize("opts", [(), ("--point-rate",), ("--si",)], ids=lambda o: o[0][2:] if o else "plain")
def test_forces_match_c3dtool(path, opts, run_c3dtool):
    r = run_c3dtool("forces", path, "--layout", "long", *opts, check=False)
    kw = {"per_frame": "--point-rate" in opts, "si": "--si" in opts}
    with libc3d.open(path) as f:
        results, errors = [], []
        for i in range(f.plate_count):
            try:
                plate = f.plate(i)
                assert isinstance(plate, libc3d.Plate)
                assert plate.corners.shape == (4, 3) and plate.axes.shape == (3, 3)
                assert all(0 <= c < f.analog_count for c in plate.channels)
                results.append(our_rows(f, i, f.forces(i, **kw), kw["per_frame"]))
            except libc3d.C3DError as e:
                errors.append(e)
        if r.returncode != 0:
            assert errors, cli_text(r.stderr)
            assert any(e.message in cli_text(r.stderr) for e in errors)
            return
        assert not errors
        lines = [l for l in cli_text(r.stdout).split("\n")[1:] if l]
        # c3dtool interleaves plates per sample: sample 0 plate 1, 2, ...
        expect = [row for group in zip(*results) for row in group]
        assert lines == expect


def test_forces_structure_and_options():
    if not PLATED:
        pytest.skip("no sample with force plates")
    with libc3d.open(PLATED[0]) as f:
        i = next(k for k in range(f.plate_count) if _ok(f, k))
        s = f.forces(i)
        assert s.dtype.names == ("force", "moment", "moment_lab", "cop", "free_moment")
        assert s.dtype.itemsize == 13 * 8 and s.shape == (f.frames * f.samples_per_frame,)
        assert s["force"].shape == (len(s), 3)
        part = f.forces(i, first=10, count=5)
        np.testing.assert_array_equal(part["force"], s["force"][10:15])
        si = f.forces(i, si=True)
        np.testing.assert_array_equal(si["force"], s["force"])
        pf = f.forces(i, per_frame=True)
        assert len(pf) == f.frames
        nb = f.forces(i, baseline=False, cop_threshold=50.0)
        assert len(nb) == len(s)
        with pytest.raises(libc3d.C3DError) as e:
            f.forces(i, first=len(s) + 1, count=1)
        assert e.value.code == libc3d.ERR_RANGE
        with pytest.raises(libc3d.C3DError):
            f.forces(f.plate_count)


def _ok(f, k):
    try:
        f.plate(k)
        return True
    except libc3d.C3DError:
        return False
