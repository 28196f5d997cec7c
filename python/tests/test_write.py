"""Writer: new files, every edit, save and read back; the same bytes as
the c3dtool edits."""
import os

import numpy as np
import pytest

import libc3d
from conftest import SAMPLES, readable, sample_id

ENCODINGS = [(p, s) for p in ("intel", "dec", "mips") for s in ("integer", "float")]


def build(frames=20, spf=4):
    f = libc3d.new(50.0, spf, gen_scale=0.5)
    assert f.add_point("LASI", "left asis") == 0
    assert f.add_point("RASI") == 1
    assert f.add_analog("FZ", "force", "N", offset=0, scale=2.0) == 0
    assert f.add_analog("EMG", unit="V", offset=2048, scale=0.001) == 1
    f.set_frame_count(frames)
    t = np.arange(frames, dtype=np.float32)
    xyz = np.stack([np.stack([t + 100, t * 2 + 200, np.full(frames, 1000.0, np.float32)], 1),
                    np.stack([t - 50, -t, t * 0.5], 1)], 1).astype(np.float32)
    xyz[3, 1] = np.nan  # invalid
    res = np.full((frames, 2), 1.5, np.float32)
    cam = np.full((frames, 2), 5, np.uint8)
    f.set_points(xyz, res, cam)
    raw = np.stack([np.arange(frames * spf) - 40, np.arange(frames * spf) * 3 + 2000], 1)
    f.set_analog_raw(raw.astype(np.float32))
    f.add_event("Foot Strike", 0.1, context="Left", description="heel", subject="S1")
    f.add_event("HS", 0.04, source="header")
    return f, xyz, res, cam, raw


def test_new_file_contents():
    f, xyz, res, cam, raw = build()
    with f:
        assert (f.point_count, f.analog_count, f.frames, f.first_frame) == (2, 2, 20, 1)
        assert f.point_rate == 50.0 and f.analog_rate == 200.0 and f.gen_scale == 0.5
        assert f.point_labels == ["LASI", "RASI"] and f.analog_units == ["N", "V"]
        np.testing.assert_array_equal(f.points, xyz)
        np.testing.assert_array_equal(f.residuals[f.residuals >= 0], 1.5)
        assert f.residuals[3, 1] == -1 and f.cameras[3, 1] == 0
        np.testing.assert_array_equal(f.analog_raw, raw)
        np.testing.assert_array_equal(f.analog[:, 0], (raw[:, 0] - 0) * 2.0 * 0.5)
        ev = f.events
        assert [(e.source, e.label) for e in ev] == [("header", "HS"), ("event", "Foot Strike")]
        assert ev[1].context == "Left" and ev[1].subject == "S1"
        assert int(f.params["POINT:USED"]) == 2
        assert f.params["POINT:LABELS"] == ["LASI", "RASI"]


@pytest.mark.parametrize("enc", ENCODINGS, ids=lambda e: "-".join(e))
def test_save_and_read_back(tmp_path, enc):
    f, xyz, res, cam, raw = build()
    path = tmp_path / "out.c3d"
    with f:
        f.save(path, processor=enc[0], storage=enc[1])
        data = f.to_bytes(processor=enc[0], storage=enc[1])
    assert path.read_bytes() == data
    with libc3d.open(path) as g:
        assert g.processor == enc[0] and g.storage == enc[1]
        assert g.diagnostics == []
        assert g.point_labels == ["LASI", "RASI"] and g.analog_labels == ["FZ", "EMG"]
        valid = ~np.isnan(xyz)
        assert np.isnan(g.points[3, 1]).all() and (np.isnan(g.points) == ~valid).all()
        if enc[1] == "float":
            np.testing.assert_array_equal(g.points, xyz)
        else:
            scale = abs(g.point_scale)
            assert np.nanmax(np.abs(g.points - xyz)) <= scale / 2 * 1.0001
        np.testing.assert_array_equal(g.analog_raw, raw)
        assert [e.label for e in g.events] == ["HS", "Foot Strike"]
        # saving again in the same encoding gives the same bytes
        assert g.to_bytes() == data


def test_unedited_save_is_identical(example_files, tmp_path):
    files = list(example_files.values()) + [p for p in SAMPLES if readable(p)]
    for path in files:
        data = open(path, "rb").read()
        with libc3d.open(path) as f:
            assert f.to_bytes() == data, path
    out = tmp_path / "copy.c3d"
    with libc3d.open(files[0]) as f:
        f.save(out)
    assert out.read_bytes() == open(files[0], "rb").read()


def test_set_params_types_and_shapes():
    f = libc3d.new(100.0)
    p = f.params
    f.set_param("TEST:F", 1.5)
    assert p.parameter("TEST:F").type == "float" and p.parameter("TEST:F").dimensions == ()
    f.set_param("TEST:I", [1, 2, 3])
    q = p.parameter("TEST:I")
    assert q.type == "int16" and q.dimensions == (3,) and q.value.tolist() == [1, 2, 3]
    m = np.array([[1, 2, 3], [4, 5, 6]], np.int16)
    f.set_param("TEST:M", m, description="a matrix")
    q = p.parameter("TEST:M")
    assert q.dimensions == (2, 3) and q.description == "a matrix"
    np.testing.assert_array_equal(q.value, m)
    f.set_param("TEST:ONE", np.array([7.0]))
    assert p.parameter("TEST:ONE").dimensions == (1,)
    f.set_param("TEST:B", np.array([1, 255], np.uint8))
    assert p.parameter("TEST:B").type == "byte" and p["TEST:B"].tolist() == [1, 255]
    f.set_param("TEST:U", [40000], type="int16")  # unsigned pattern
    assert p.parameter("TEST:U").value.view(np.uint16).tolist() == [40000]
    f.set_param("TEST:S", "hello")
    assert p["TEST:S"] == ["hello"] and p.parameter("TEST:S").dimensions == (5,)
    p["TEST:L"] = ["a", "bcd"]
    assert p["TEST:L"] == ["a", "bcd"] and p.parameter("TEST:L").dimensions == (3, 2)
    p["TEST"]["G"] = 2.5
    assert p["TEST:G"] == np.float32(2.5)
    # round trip of a parameter's own value keeps type and dimensions
    cur = p.parameter("TEST:M")
    f.set_param("TEST:M2", cur.value, type=cur.type)
    assert p.parameter("TEST:M2").dimensions == cur.dimensions
    with pytest.raises(libc3d.C3DError) as e:
        f.set_param("TEST:BAD", [70000, 1])
    assert e.value.code == libc3d.ERR_ENCODE
    with pytest.raises(libc3d.C3DError) as e:
        f.set_param("TEST:BAD", np.array([[1.5, 2]]), type="int16")
    assert e.value.code == libc3d.ERR_ENCODE
    with pytest.raises(libc3d.C3DError) as e:
        f.set_param("POINT:USED", 5)
    assert e.value.code == libc3d.ERR_MANAGED
    f.set_locked("TEST:F")
    assert p.parameter("TEST:F").locked
    f.set_description("TEST", "tests")
    assert p["TEST"].description == "tests"
    del p["TEST:F"]
    assert "TEST:F" not in p
    f.add_group("EMPTY", "nothing")
    assert p["EMPTY"].description == "nothing" and len(p["EMPTY"]) == 0
    with pytest.raises(libc3d.C3DError) as e:
        f.add_group("EMPTY")
    assert e.value.code == libc3d.ERR_EXISTS
    del p["EMPTY"]
    assert "EMPTY" not in p
    data = f.to_bytes()
    with libc3d.open(data) as g:
        np.testing.assert_array_equal(g.params["TEST:M"], m)
        assert g.params["TEST:L"] == ["a", "bcd"]
    f.close()


def test_points_channels_frames_events():
    f, xyz, res, cam, raw = build()
    with f:
        f.rename("LASI", "LASIS")
        f.rename_analog("EMG", "EMG1")
        f.set_point_description(0, "left")
        f.set_analog_unit("FZ", "kN")
        assert f.point_labels == ["LASIS", "RASI"] and f.analog_labels == ["FZ", "EMG1"]
        assert f.point_descriptions[0] == "left" and f.analog_units[0] == "kN"
        with pytest.raises(libc3d.C3DError) as e:
            f.rename("NOPE", "X")
        assert e.value.code == libc3d.ERR_NOT_FOUND
        with pytest.raises(libc3d.C3DError) as e:
            f.set_point_label(1, "LASIS")
        assert e.value.code == libc3d.ERR_EXISTS
        f.remove_point("LASIS")
        assert f.point_labels == ["RASI"]
        np.testing.assert_array_equal(f.points[:, 0], xyz[:, 1])
        f.remove_analog(0)
        assert f.analog_labels == ["EMG1"]
        np.testing.assert_array_equal(f.analog_raw[:, 0], raw[:, 1])
        f.cut(5, 14)  # the file's own numbering: frames 5..14
        assert f.frames == 10 and f.first_frame == 5  # numbering kept
        np.testing.assert_array_equal(f.points[:, 0], xyz[4:14, 1])
        f.set_first_frame(100)
        assert f.first_frame == 100 and f.last_frame == 109
        f.cut_frames(0, 5)
        assert f.frames == 5
        f.set_rates(100.0)
        assert f.point_rate == 100.0 and f.analog_rate == 400.0
        # events
        i = f.add_event("Foot Off", 0.3, context="Right")
        assert f.events[i].label == "Foot Off"
        f.set_event(i, time=0.25, description="toe")
        e = f.events[i]
        assert (e.label, e.time, e.description, e.context) == ("Foot Off", 0.25, "toe", "Right")
        f.remove_event(0)
        assert [e.label for e in f.events] == ["Foot Strike", "Foot Off"]
        with pytest.raises(libc3d.C3DError) as e:
            f.add_event("TOOLONG", 0.1, source="header")
        assert e.value.code == libc3d.ERR_RANGE
        with pytest.raises(libc3d.C3DError):
            f.remove_event(10)


def test_partial_data_edits():
    f, xyz, res, cam, raw = build()
    with f:
        f.set_points(np.zeros((2, 1, 3), np.float32), first_index=5, points=["RASI"])
        pts = f.points
        assert (pts[5:7, 1] == 0).all() and (pts[5:7, 0] == xyz[5:7, 0]).all()
        del pts
        f.set_analog_raw(np.full((3, 1), 7, np.float32), first_sample=10, channels=["EMG"])
        assert (f.analog_raw[10:13, 1] == 7).all()
        with pytest.raises(ValueError):
            f.set_points(np.zeros((2, 3, 3), np.float32))
        with pytest.raises(libc3d.C3DError) as e:
            f.set_points(np.zeros((30, 2, 3), np.float32))
        assert e.value.code == libc3d.ERR_RANGE


def test_analog_scaling_edits():
    f, xyz, res, cam, raw = build()
    with f:
        before = f.analog.copy()
        assert f.set_gen_scale(0.25, "keep_physical") == 0
        np.testing.assert_array_equal(f.analog, before)
        assert f.params["ANALOG:SCALE"].tolist() == [4.0, pytest.approx(0.002)]
        f.set_gen_scale(0.5, "rescale")
        np.testing.assert_array_equal(f.analog, before * 2)
        f.set_gen_scale(0.25, "rescale")
        n = f.set_channel_scale("FZ", 1.0, "keep_physical")
        assert n == 0 and (f.analog_raw[:, 0] == raw[:, 0] * 4).all()
        np.testing.assert_array_equal(f.analog[:, 0], before[:, 0])
        with pytest.raises(ValueError):
            f.set_channel_offset(0, 1.0, "sideways")
        f.set_channel_offset("EMG", 2000, "rescale")
        assert f.analog_scaling("EMG")[0] == 2000.0
        plan = f.plan_int_analog()
        assert len(plan) == 2 and all(isinstance(p, libc3d.IntAnalogPlan) for p in plan)
        assert all(isinstance(x, libc3d.Finding) for x in f.audit())


def test_make_int_analog_and_float_storage():
    f = libc3d.new(10.0, 2, storage="float")
    f.add_analog("A", scale=1.0)
    f.set_frame_count(4)
    f.set_analog_raw(np.array([[0.5], [1.0], [1.5], [2.0], [0, ], [-1], [3], [2.5]], np.float32))
    with pytest.raises(libc3d.C3DError) as e:
        f.save(os.devnull + "/x.c3d", storage="int")
    assert e.value.code in (libc3d.ERR_ENCODE, libc3d.ERR_IO)
    phys = f.analog.copy()
    f.make_int_analog(0.0)
    np.testing.assert_array_equal(f.analog, phys)
    assert (f.analog_raw == np.round(f.analog_raw)).all()
    data = f.to_bytes(storage="int")
    with libc3d.open(data) as g:
        np.testing.assert_array_equal(g.analog, phys)
    f.close()


def test_save_failure_leaves_nothing(tmp_path, example):
    with libc3d.open(example) as f:
        with pytest.raises(libc3d.C3DError) as e:
            f.save(tmp_path / "missing-dir" / "out.c3d")
        assert e.value.code == libc3d.ERR_IO
    assert os.listdir(tmp_path) == []


def test_save_hard_link_needs_break_links(tmp_path, example):
    a, b = tmp_path / "a.c3d", tmp_path / "b.c3d"
    a.write_bytes(b"old")
    os.link(a, b)
    with libc3d.open(example) as f:
        with pytest.raises(libc3d.C3DError) as e:
            f.save(a)
        assert e.value.code == libc3d.ERR_LINKED
        assert a.read_bytes() == b"old" and b.read_bytes() == b"old"
        f.save(a, break_links=True)
        assert a.read_bytes() == f.to_bytes() and b.read_bytes() == b"old"


# ---- the same edits as c3dtool give the same bytes ----------------------------


def cli_edit_cases(src, out):
    return [
        (["convert", src, out, "--processor", "dec", "--storage", "float"],
         lambda f: f.to_bytes(processor="dec", storage="float")),
        (["convert", src, out, "--processor", "mips"], lambda f: f.to_bytes(processor="mips")),
        (["cut", src, out, "--frames", "3:6"], lambda f: (f.cut(3, 6), f.to_bytes())[1]),
        (["rename", src, out, "LASI=LASIS", "EMG1=EMG"],
         lambda f: (f.rename("LASI", "LASIS"), f.rename("EMG1", "EMG"), f.to_bytes())[2]),
        (["events", src, "--add", "Toe Off@0.05:Left", "-o", out],
         lambda f: (f.add_event("Toe Off", 0.05, context="Left"), f.to_bytes())[1]),
        (["set", src, "ANALOG:DESCRIPTIONS=a,b", "-o", out],
         lambda f: (f.set_param("ANALOG:DESCRIPTIONS", ["a", "b"]), f.to_bytes())[1]),
        (["scale", src, out, "--keep-physical", "--gen-scale", "0.25"],
         lambda f: (f.set_gen_scale(0.25, "keep_physical"), f.to_bytes())[1]),
    ]


def test_edits_match_c3dtool(example_files, run_c3dtool, tmp_path):
    for (proc, storage), src in example_files.items():
        out = str(tmp_path / f"cli-{proc}-{storage}.c3d")
        for args, edit in cli_edit_cases(src, out):
            run_c3dtool(*args)
            with libc3d.open(src) as f:
                ours = edit(f)
            assert ours == open(out, "rb").read(), (args, proc, storage)
            os.unlink(out)


@pytest.mark.parametrize("path", SAMPLES[:12], ids=sample_id)
def test_convert_matches_c3dtool_samples(path, run_c3dtool, tmp_path):
    if not readable(path):
        pytest.skip("the library refuses this file")
    out = str(tmp_path / "out.c3d")
    r = run_c3dtool("convert", path, out, "--processor", "mips", "--storage", "float",
                    check=False)
    with libc3d.open(path) as f:
        try:
            ours = f.to_bytes(processor="mips", storage="float")
        except libc3d.C3DError as e:
            assert r.returncode == 1 and e.message in r.stderr.decode("utf-8", "replace")
            return
    assert r.returncode == 0
    assert ours == open(out, "rb").read()
