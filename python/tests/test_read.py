"""Reading: the binding gives exactly what the library (through c3dtool)
gives, on the six encodings of the example and on every sample file."""
import csv
import io
import json
import math
import os

import numpy as np
import pytest

import libc3d
from conftest import cli_number, EXAMPLE_VARIANTS, SAMPLES, cli_text, readable, sample_id


def fmt(v):
    """c3dtool's number format (shortest float32 text), NaN as an empty cell."""
    v = float(v)
    return "" if math.isnan(v) else cli_number(v)


def fmt_all(values):
    return ["" if v != v else cli_number(v) for v in np.asarray(values, dtype=np.float64).ravel().tolist()]


# ---------------------------------------------------------------------------
# The example file: known values (tests/support/EXAMPLE.md)
# ---------------------------------------------------------------------------


@pytest.mark.parametrize("variant", EXAMPLE_VARIANTS, ids=lambda v: "-".join(v))
def test_example_values(example_files, variant):
    with libc3d.open(example_files[variant]) as f:
        assert f.processor == variant[0]
        assert f.storage == variant[1]
        assert (f.point_count, f.analog_count, f.frames, f.first_frame) == (3, 2, 10, 1)
        assert (f.point_rate, f.analog_rate, f.samples_per_frame) == (100.0, 400.0, 4)
        assert f.point_labels == ["LASI", "RASI", "LHEE"]
        assert f.point_descriptions == ["left asis", "right asis", "left heel"]
        assert f.analog_labels == ["FZ1", "EMG1"]
        assert f.analog_units == ["N", "V"]
        assert f.units == "mm"
        pts = f.points
        assert pts.shape == (10, 3, 3) and pts.dtype == np.float32
        assert pts.flags.c_contiguous and not pts.flags.writeable
        assert f.residuals.shape == (10, 3) and f.cameras.dtype == np.uint8
        assert f.analog.shape == (40, 2) and f.analog.dtype == np.float64
        assert f.analog_raw.shape == (40, 2) and f.analog_raw.dtype == np.float32
        # physical = (raw - OFFSET) * SCALE * GEN_SCALE, computed by the library
        raw = f.analog_raw.astype(np.float64)
        off = f.params["ANALOG:OFFSET"].astype(np.float64)
        scale = f.params["ANALOG:SCALE"].astype(np.float64)
        gen = float(f.params["ANALOG:GEN_SCALE"])
        np.testing.assert_array_equal(f.analog, (raw - off) * scale * gen)
        # EVENT:TIMES is float (2, 2): minutes, seconds per event
        times = f.params.parameter("EVENT:TIMES")
        assert times.type == "float" and times.dimensions == (2, 2)
        assert times.value.shape == (2, 2)
        assert times.value[1, 1] == np.float32(0.07)
        assert [e.label for e in f.events] == ["RHS1", "Foot Strike", "Foot Off"]
        assert f.events[0].source == "header" and f.events[1].source == "event"
        assert f.diagnostics == []
        assert f.info()["file_size"] == (2048 if variant[1] == "integer" else 2560)


def test_open_sources(example):
    data = open(example, "rb").read()
    with open(example, "rb") as fh:
        sources = [example, os.fsencode(example).decode(), data, bytearray(data),
                   memoryview(data), fh]
        import pathlib
        sources.append(pathlib.Path(example))
        for src in sources:
            with libc3d.open(src) as f:
                assert f.point_labels == ["LASI", "RASI", "LHEE"]
                assert f.points.shape == (10, 3, 3)


def test_params_access(example):
    with libc3d.open(example) as f:
        p = f.params
        np.testing.assert_array_equal(p["ANALOG:SCALE"], np.array([2.0, 0.001], np.float32))
        np.testing.assert_array_equal(p["ANALOG"]["SCALE"], p["ANALOG:SCALE"])
        np.testing.assert_array_equal(p["analog:scale"], p["ANALOG:SCALE"])  # case-insensitive
        assert p["POINT:LABELS"] == ["LASI", "RASI", "LHEE"]
        assert p["POINT:UNITS"] == ["mm"]
        used = p.parameter("POINT:USED")
        assert used.type == "int16" and used.dimensions == () and used.value.shape == ()
        assert int(used.value) == 3 and used.value.dtype == np.int16
        assert used.locked is False and used.description == "" and used.offset > 512
        labels = p.parameter("POINT:LABELS")
        assert labels.type == "char" and labels.dimensions == (4, 3)
        g = p["POINT"]
        assert g.name == "POINT" and g.id == 1 and g.description == "3D point data"
        assert g.locked is False
        assert "USED" in g and "NOPE" not in g
        assert list(g)[:2] == ["USED", "SCALE"]
        assert g.parameter("RATE").value == np.float32(100.0)
        assert "ANALOG:SCALE" in p and "ANALOG" in p and "NOPE:X" not in p and "NOPE" not in p
        with pytest.raises(KeyError):
            p["NOPE:X"]
        with pytest.raises(KeyError):
            p["NOPE"]
        assert len(p) == len(list(p)) == len(p.parameters())
        assert [g.name for g in p.groups()][:4] == ["POINT", "ANALOG", "FORCE_PLATFORM", "EVENT"]
        recs = p.records()
        assert isinstance(recs[0], libc3d.Group) and recs[1].full_name == "POINT:USED"


def test_header(example):
    with libc3d.open(example) as f:
        h = f.header()
        assert h["key"] == 0x50 and h["parameter_block"] == 2
        assert (h["points"], h["analog_words"], h["first_frame"], h["last_frame"]) == (3, 8, 1, 10)
        assert h["event_count"] == 1 and h["event_labels"][0] == "RHS1"
        assert len(h["raw"]) == 512 and h["raw"][1] == 0x50


def test_index_and_scaling(example):
    with libc3d.open(example) as f:
        assert f.point_index("rasi") == 1
        assert f.analog_index("EMG1") == 1
        with pytest.raises(libc3d.C3DError) as e:
            f.point_index("NOPE")
        assert e.value.code == libc3d.ERR_NOT_FOUND and e.value.name == "NOT_FOUND"
        assert f.analog_scaling("EMG1") == (2048.0, float(np.float32(0.001)), 0.5)
        cs = f.channel_scaling(0)
        assert cs.label == "FZ1" and cs.unit == "N" and cs.factor == 1.0 and cs.bits == 16
        f32 = f.analog_f32()
        assert f32.dtype == np.float32 and f32.shape == (40, 2)
        np.testing.assert_array_equal(f32, f.analog.astype(np.float32))
        np.testing.assert_array_equal(f.analog_f32(4, 2, ["EMG1"]),
                                      f.analog[4:6, 1:2].astype(np.float32))


def test_closed_file(example):
    f = libc3d.open(example)
    f.close()
    f.close()  # twice is fine
    assert f.closed
    for attr in ("points", "analog", "point_labels", "frames", "events", "params"):
        with pytest.raises(ValueError):
            getattr(f, attr) if attr != "params" else f.params["POINT:USED"]
    with pytest.raises(ValueError):
        with f:
            pass
    assert "closed" in repr(f)


def test_params_only(example):
    with libc3d.open(example, params_only=True) as f:
        assert f.point_labels == ["LASI", "RASI", "LHEE"]
        with pytest.raises(libc3d.C3DError) as e:
            f.points
        assert e.value.code == libc3d.ERR_NO_DATA


# ---------------------------------------------------------------------------
# Against c3dtool, on the examples and the samples
# ---------------------------------------------------------------------------

def all_files(example_files):
    return list(example_files.values()) + [p for p in SAMPLES if readable(p)]


def cli_json(run_c3dtool, *args):
    return json.loads(cli_text(run_c3dtool(*args).stdout))


def check_info(f, run_c3dtool, path):
    j = cli_json(run_c3dtool, "info", path, "--json")
    info = f.info()
    assert j["processor"] == info["processor"]
    assert j["storage"] == info["storage"]  # one spelling: c3d_storage_name
    assert j["analog_format"] == info["analog_format"]
    for k in ("frames", "frames_declared", "first_frame", "last_frame", "points",
              "analog_channels", "samples_per_frame", "events", "force_plates"):
        assert j[k] == info[k], k
    for k in ("point_rate", "analog_rate", "point_scale", "gen_scale"):
        assert (j[k] if j[k] is not None else float("nan")) == pytest.approx(
            float(fmt(info[k]) or "nan"), nan_ok=True), k
        if j[k] is not None:
            assert cli_number(j[k]) == fmt(info[k]) or float(fmt(info[k])) == j[k]
    assert j["point_units"] == f.units
    # info lists every repair, those of the data values too (the warning
    # line of a repaired file sends the user to it): a full open's
    diags = f.diagnostics
    assert len(j["diagnostics"]) == len(diags)
    for jd, d in zip(j["diagnostics"], diags):
        assert jd["code"] == d.code and jd["offset"] == d.offset and jd["message"] == d.message
        assert jd["name"] == d.name.lower()


def param_cli_name(p, f):
    return f"{p.group}:{p.name}" if p.group else f"#{p.group_id}:{p.name}"


def check_params(f, run_c3dtool, path):
    j = cli_json(run_c3dtool, "params", path, "--json")
    groups = f.params.groups()
    assert len(j["groups"]) == len(groups)
    for jg, g in zip(j["groups"], groups):
        assert (jg["name"], jg["id"], jg["locked"], jg["description"], jg["offset"]) == \
            (g.name, g.id, g.locked, g.description, g.offset)
    params = f.params.parameters()
    assert len(j["parameters"]) == len(params)
    for jp, p in zip(j["parameters"], params):
        assert jp["name"] == param_cli_name(p, f) == p.full_name
        assert jp["parameter"] == p.name and jp["group_id"] == p.group_id
        assert jp["type"] == p.type and tuple(jp["dimensions"]) == p.dimensions
        assert jp["locked"] == p.locked and jp["description"] == p.description
        assert jp["offset"] == p.offset
        if p.type == "char":
            assert jp["values"] == p.value
        else:
            # values in file order = Fortran order of the array
            ours = p.value.ravel(order="F").tolist()
            assert len(jp["values"]) == len(ours)
            for a, b in zip(jp["values"], ours):
                if a is None:
                    assert not math.isfinite(b)
                elif p.type == "float":
                    assert np.float32(a) == np.float32(b) or fmt(b) == cli_number(a)
                else:
                    assert a == b


def points_cli(run_c3dtool, f, path, *args):
    # --frames given explicitly: `c3dtool points` without it prints no rows
    # for a file whose first frame is 0 (sample_30/emgwl.c3d; an overflow in
    # tools/cmd_points.c, hi - first_frame + 1 with hi = UINT64_MAX).
    frames = ("--frames", f"{f.first_frame}:{f.last_frame}") if f.frames else ()
    return cli_text(run_c3dtool("points", path, *frames, *args).stdout).split("\n")


def check_points(f, run_c3dtool, path):
    if f.point_count == 0 or f.frames == 0:  # an empty table: an error with its reason
        r = run_c3dtool("points", path, check=False)
        assert r.returncode == 1 and b"no " in r.stderr
        return
    out = points_cli(run_c3dtool, f, path)
    header = next(csv.reader([out[0]]))
    labels = f.point_labels
    assert header[:2] == ["frame", "time"]
    assert header[2:] == [f"{l}_{a}" for l in labels for a in "XYZ"]
    rows = [r for r in out[1:] if r]
    pts = f.points
    assert len(rows) == f.frames
    flat = pts.reshape(pts.shape[0], -1)
    for i, row in enumerate(rows):
        cells = row.split(",")
        assert cells[0] == str(f.first_frame + i)
        assert cells[2:] == fmt_all(flat[i]), f"frame {f.first_frame + i}"
    # long layout: residuals and cameras
    out = points_cli(run_c3dtool, f, path, "--layout", "long")
    rows = list(csv.reader([r for r in out[1:] if r]))
    res, cam = f.residuals.ravel(), f.cameras.ravel()
    assert len(rows) == res.size
    assert [r[6] for r in rows] == fmt_all(res)
    assert [int(r[7]) for r in rows] == cam.tolist()


def check_analog(f, run_c3dtool, path):
    if f.analog_count == 0 or f.frames * f.samples_per_frame == 0:  # an error, no table
        r = run_c3dtool("analog", path, check=False)
        assert r.returncode == 1 and b"no analog" in r.stderr
        return
    for args, data in ((("--physical",), f.analog), (("--raw",), f.analog_raw)):
        out = cli_text(run_c3dtool("analog", path, *args).stdout).split("\n")
        header = next(csv.reader([out[0]]))
        assert header == ["sample", "time"] + f.analog_labels
        rows = [r for r in out[1:] if r]
        assert len(rows) == data.shape[0]
        for i, row in enumerate(rows):
            cells = row.split(",")
            assert cells[0] == str(i)
            assert cells[2:] == fmt_all(data[i]), f"sample {i} {args}"


def check_events(f, run_c3dtool, path):
    out = cli_text(run_c3dtool("events", path).stdout)
    rows = list(csv.reader(io.StringIO(out)))
    assert rows[0] == ["source", "label", "context", "time", "frame", "description"]
    evs = f.events
    assert len(rows) - 1 == len(evs)
    # times in the capture base of every output (header events moved by the
    # first frame's time), the same as the binding's event_times()
    for r, e, t in zip(rows[1:], evs, f.event_times()):
        assert r == [e.source, e.label, e.context, fmt(t), str(e.frame), e.description]


def check_audit(f, run_c3dtool, path):
    j = cli_json(run_c3dtool, "audit", path, "--json")
    ours = f.audit()
    assert len(j) == len(ours)
    for jf, a in zip(j, ours):
        assert jf["code"] == a.name and jf["message"] == a.message
        assert jf["channel"] == (None if a.channel < 0 else a.channel + 1)
        for k, v in a.values.items():
            assert k in jf and (jf[k] is None or cli_number(jf[k]) == fmt(v) or jf[k] == v), k


CHECKS = [check_info, check_params, check_points, check_analog, check_events, check_audit]


@pytest.mark.parametrize("check", CHECKS, ids=lambda c: c.__name__[6:])
def test_same_as_cli_examples(example_files, run_c3dtool, check):
    for path in example_files.values():
        with libc3d.open(path) as f:
            check(f, run_c3dtool, path)


@pytest.mark.parametrize("path", SAMPLES, ids=sample_id)
def test_same_as_cli_samples(path, run_c3dtool):
    try:
        f = libc3d.open(path)
    except libc3d.C3DError as e:
        # the CLI refuses the file too, with the same message and offset
        r = run_c3dtool("info", path, check=False)
        assert r.returncode == 1
        assert cli_text(r.stderr).strip().endswith(f"{e.message} (offset {e.offset})")
        return
    with f:
        for check in CHECKS:
            check(f, run_c3dtool, path)


def test_strict_open_samples(samples):
    """strict=True refuses exactly the files with diagnostics."""
    for path in samples:
        try:
            with libc3d.open(path) as f:
                lenient = len(f.diagnostics)
        except libc3d.C3DError:
            continue
        if lenient:
            with pytest.raises(libc3d.C3DError):
                libc3d.open(path, strict=True)
        else:
            libc3d.open(path, strict=True).close()


def test_params_keys_all_indexable(example):
    """A parameter whose group record is missing is yielded as "#ID:NAME";
    that key must index like every other (dict(params.items()) works)."""
    with open(example, "rb") as fh:
        data = bytearray(fh.read())
    with libc3d.open(bytes(data)) as f:
        p = f.params.parameter("POINT:DESCRIPTIONS")
    assert data[p.offset + 1] == p.group_id  # the record's group id byte
    data[p.offset + 1] = 99  # no group 99
    with libc3d.open(bytes(data)) as f:
        keys = list(f.params)
        assert "#99:DESCRIPTIONS" in keys
        assert "#99:DESCRIPTIONS" in f.params
        assert list(f.params["#99:descriptions"]) == list(p.value)
        d = dict(f.params.items())
        assert len(d) == len(set(k.upper() for k in keys))
        assert all(k in f.params for k in keys)
        with pytest.raises(KeyError):
            f.params["#98:DESCRIPTIONS"]
        with pytest.raises(KeyError):
            f.params["#x:DESCRIPTIONS"]


@pytest.mark.skipif(not any(s.endswith("TYPE-2.C3D") for s in SAMPLES), reason="no sample files")
def test_params_keys_type2_sample():
    path = next(s for s in SAMPLES if s.endswith("TYPE-2.C3D"))
    with libc3d.open(path) as f:
        orphans = [k for k in f.params if k.startswith("#")]
        assert len(orphans) == 9
        d = dict(f.params.items())
        assert all(k in d for k in orphans)
