"""Whole datasets of C3D files as Dask dataframes (python3-dask).

Each file is read by one task (one partition per file); a task opens the
file, builds a pandas DataFrame and closes it, so workers hold no handles
between tasks.  ``paths`` is a path (a file, a directory searched
recursively for *.c3d, or a glob pattern) or an iterable of paths.

>>> import libc3d.dask as c3dd
>>> meta = c3dd.read_metadata("/data/trials")           # one row per file
>>> pts = c3dd.read_points("/data/trials", errors="skip")
>>> pts.groupby("label").z.mean().compute()

errors="raise" (default): a file that cannot be read fails the computation
with C3DError.  errors="skip": that file gives no rows (read_metadata: a
row whose ``error`` column holds the message).
"""

import glob
import os
import warnings

import numpy as np
import pandas as pd

import dask
import dask.dataframe as dd

import libc3d

__all__ = ["read_metadata", "read_points", "read_analog", "read_forces", "read_catalogue",
           "expand_paths"]


def expand_paths(paths):
    """The sorted list of files `paths` names (see the module docstring)."""
    if isinstance(paths, (str, os.PathLike)):
        p = os.fspath(paths)
        if os.path.isdir(p):
            found = []
            for root, _dirs, files in os.walk(p):
                found += [os.path.join(root, n) for n in files if n.lower().endswith(".c3d")]
            return sorted(found)
        if any(c in p for c in "*?["):
            return sorted(glob.glob(p, recursive=True))
        return [p]
    return [os.fspath(p) for p in paths]


def _check_errors(errors):
    if errors not in ("raise", "skip"):
        raise ValueError(f"errors must be 'raise' or 'skip', not {errors!r}")


def _open(path, errors, params_only=False):
    try:
        return libc3d.open(path, params_only=params_only), None
    except libc3d.C3DError as e:
        if errors == "raise":
            raise
        return None, str(e)


# ---- metadata ----------------------------------------------------------------

_META_COLUMNS = [
    ("path", object), ("error", object), ("processor", object), ("storage", object),
    ("analog_format", object), ("frames", "Int64"), ("frames_declared", "Int64"),
    ("first_frame", "Int64"), ("last_frame", "Int64"), ("point_rate", "float64"),
    ("analog_rate", "float64"), ("points", "Int64"), ("analog_channels", "Int64"),
    ("samples_per_frame", "Int64"), ("events", "Int64"), ("force_plates", "Int64"),
    ("point_scale", "float64"), ("gen_scale", "float64"), ("point_units", object),
    ("file_size", "Int64"), ("diagnostics", "Int64"),
]


def _empty(columns):
    return pd.DataFrame({name: pd.Series([], dtype=dt) for name, dt in columns})


def _metadata_one(path, errors):
    # the summary needs no data values: header and parameters only
    f, error = _open(path, errors, params_only=True)
    row = {"path": path, "error": error or ""}
    if f is not None:
        with f:
            info = f.info()
            row.update({k: info[k] for k, _ in _META_COLUMNS if k in info})
            row["point_units"] = f.units
            row["diagnostics"] = len(f.diagnostics)
    df = pd.DataFrame([row], columns=[c for c, _ in _META_COLUMNS])
    return df.astype(dict(_META_COLUMNS))


def read_metadata(paths, errors="raise"):
    """One row per file: path, error ('' when read), processor, storage,
    analog_format, frames, frames_declared, first_frame, last_frame,
    point_rate, analog_rate, points, analog_channels, samples_per_frame,
    events, force_plates, point_scale, gen_scale, point_units, file_size,
    diagnostics (count) — the fields of c3d_file_info.  Files are opened
    params_only (no data value is decoded, as by c3dtool info): errors and
    diagnostics are those of the header, parameters and the data section's
    extent."""
    _check_errors(errors)
    parts = [dask.delayed(_metadata_one)(p, errors)
             for p in expand_paths(paths)]
    return _from_delayed(parts, _empty(_META_COLUMNS))


def _from_delayed(parts, meta):
    if not parts:
        return dd.from_pandas(meta, npartitions=1)
    return dd.from_delayed(parts, meta=meta, verify_meta=False)


# ---- points --------------------------------------------------------------------

_POINT_COLUMNS = [
    ("path", object), ("frame", "int64"), ("point", "int64"), ("label", object),
    ("x", "float32"), ("y", "float32"), ("z", "float32"), ("residual", "float32"),
    ("cameras", "uint8"),
]


def _points_one(path, errors):
    f, _ = _open(path, errors)
    if f is None:
        return _empty(_POINT_COLUMNS)
    with f:
        df = f.points_frame(layout="long")
    df.insert(0, "path", np.full(len(df), path, dtype=object))
    return df.astype(dict(_POINT_COLUMNS))


def read_points(paths, errors="raise"):
    """Long format, one row per file, frame and point: path, frame (the
    file's numbering), point (0-based), label, x, y, z (NaN when invalid),
    residual (-1 when invalid), cameras."""
    _check_errors(errors)
    parts = [dask.delayed(_points_one)(p, errors)
             for p in expand_paths(paths)]
    return _from_delayed(parts, _empty(_POINT_COLUMNS))


# ---- analog --------------------------------------------------------------------

def _analog_columns(raw):
    return [("path", object), ("sample", "int64"), ("channel", "int64"), ("label", object),
            ("value", "float32" if raw else "float64")]


def _analog_one(path, errors, raw):
    f, _ = _open(path, errors)
    if f is None:
        return _empty(_analog_columns(raw))
    with f:
        df = f.analog_frame(raw=raw, layout="long")
    df.insert(0, "path", np.full(len(df), path, dtype=object))
    return df.astype(dict(_analog_columns(raw)))


def read_analog(paths, raw=False, errors="raise"):
    """Long format, one row per file, sample and channel: path, sample
    (0-based), channel (0-based), label, value (physical, float64; raw=True:
    as stored, float32)."""
    _check_errors(errors)
    parts = [dask.delayed(_analog_one)(p, errors, raw)
             for p in expand_paths(paths)]
    return _from_delayed(parts, _empty(_analog_columns(raw)))


# ---- forces --------------------------------------------------------------------

_FORCE_COLUMNS = [("path", object), ("plate", "int64"), ("sample", "int64")] + [
    (f"{q}_{a}", "float64") for q in ("force", "moment", "moment_lab", "cop") for a in "xyz"
] + [("free_moment", "float64")]


def _forces_one(path, errors, si, baseline, per_frame, zero):
    f, _ = _open(path, errors)
    if f is None:
        return _empty(_FORCE_COLUMNS)
    frames = []
    with f:
        for plate in range(f.plate_count):
            try:
                s = f.forces(plate, si=si, baseline=baseline, per_frame=per_frame, zero=zero)
            except (libc3d.C3DError, ValueError) as e:
                # one unusable plate never blanks the file's others; the
                # text of c3dtool's warning line
                reason = getattr(e, "message", None) or str(e)
                if getattr(e, "param", ""):
                    reason += f" [{e.param}]"
                warnings.warn(f"{path}: plate {plate + 1} skipped: {reason}",
                              getattr(libc3d, "C3DWarning", UserWarning), stacklevel=2)
                continue
            cols = {"path": np.full(len(s), path, dtype=object),
                    "plate": np.full(len(s), plate, dtype=np.int64),
                    "sample": np.arange(len(s), dtype=np.int64)}
            for q in ("force", "moment", "moment_lab", "cop"):
                for k, a in enumerate("xyz"):
                    cols[f"{q}_{a}"] = s[q][:, k]
            cols["free_moment"] = s["free_moment"]
            frames.append(pd.DataFrame(cols))
    if not frames:
        return _empty(_FORCE_COLUMNS)
    return pd.concat(frames, ignore_index=True).astype(dict(_FORCE_COLUMNS))


def read_forces(paths, si=False, baseline=True, per_frame=False, errors="raise", zero=None):
    """Long format, one row per file, plate and sample (per frame with
    per_frame=True): path, plate (0-based), sample, force_x..z,
    moment_x..z (about the plate origin), moment_lab_x..z, cop_x..z,
    free_moment — c3d_plate_forces in the lab frame.  Files without plates
    give no rows; a plate the library cannot compute is left out with a
    warning naming it (the file's other plates are read); errors applies
    to files that cannot be opened.  zero: as File.forces (None, 'auto' or
    (A, B) frames in each file's numbering)."""
    _check_errors(errors)
    parts = [dask.delayed(_forces_one)(p, errors, si, baseline, per_frame, zero)
             for p in expand_paths(paths)]
    return _from_delayed(parts, _empty(_FORCE_COLUMNS))


# ---- the catalogue (c3dtool index, docs/catalogue.md) as Dask tables -----------

import hashlib as _hashlib
import json as _json
import math as _math
import time as _time

_CATALOGUE_COLUMNS = {
    "trials": [
        ("id", "Int64"), ("path", object), ("size", "Int64"), ("mtime", "float64"),
        ("mtime_ns", "Int64"), ("sha256", object), ("error", object), ("processor", object),
        ("storage", object), ("frames", "Int64"), ("frames_declared", "Int64"),
        ("first_frame", "Int64"), ("last_frame", "Int64"), ("point_rate", "float64"),
        ("analog_rate", "float64"), ("points", "Int64"), ("channels", "Int64"),
        ("samples_per_frame", "Int64"), ("plates", "Int64"), ("events", "Int64"),
        ("subjects", "Int64"), ("diagnostics", "Int64"), ("point_units", object),
        ("manufacturer_company", object), ("manufacturer_software", object),
        ("manufacturer_version", object), ("trial_start_field", "Int64"),
        ("trial_end_field", "Int64"), ("data_read", "Int64"), ("indexed_at", object)],
    "points": [("trial", "Int64"), ("idx", "Int64"), ("label", object),
               ("description", object), ("kind", object), ("unit", object),
               ("subject", object)],
    "channels": [("trial", "Int64"), ("idx", "Int64"), ("label", object),
                 ("description", object), ("unit", object), ("scale", "float64"),
                 ("offset", "float64"), ("gen_scale", "float64")],
    "events": [("trial", "Int64"), ("idx", "Int64"), ("label", object), ("context", object),
               ("description", object), ("subject", object), ("time", "float64"),
               ("frame", "Int64"), ("source", object)],
    "plates": [("trial", "Int64"), ("number", "Int64"), ("type", "Int64"), ("corners", object),
               ("origin", object), ("loaded", object), ("loaded_frames", "Int64"),
               ("error", object)],
    "diagnostics": [("trial", "Int64"), ("idx", "Int64"), ("code", object),
                    ("offset", "Int64"), ("message", object)],
    "parameters": [("trial", "Int64"), ("grp", object), ("name", object), ("type", object),
                   ("dims", object), ("value", object), ("description", object),
                   ("locked", "Int64")],
}

# |F| at or above it: the plate is loaded (c3dtool index's rule)
_LOAD_THRESHOLD_N = 10.0


def _g9(v):
    """A number as c3dtool writes it into the catalogue (%.9g; null for NaN
    and infinities in JSON)."""
    return "%.9g" % v if _math.isfinite(v) else "null"


def _json_str(s):
    """A JSON string escaped as c3dtool index escapes it (", \\ and control
    characters as \\u00XX)."""
    out = []
    for ch in s:
        if ch in '"\\':
            out.append("\\" + ch)
        elif ord(ch) < 0x20 or ord(ch) == 0x7F:
            out.append("\\u%04x" % ord(ch))
        else:
            out.append(ch)
    return '"' + "".join(out) + '"'


def _param_json(p):
    dims = list(p.dimensions)
    char = p.type == "char"
    scalar = len(dims) == 0 or (char and len(dims) == 1)
    if char:
        items = [_json_str(s) for s in p.value]
    else:
        items = [_g9(float(v)) for v in np.asarray(p.value).ravel(order="F")]
    if scalar:
        return items[0] if items else "null"
    return "[" + ",".join(items) + "]"


def _param_text(f, name):
    """GROUP:NAME as c3dtool index's trials columns hold it (strings joined
    by a space, numbers by a comma), or None."""
    if name not in f.params:
        return None
    p = f.params.parameter(name)
    if p.type == "char":
        return " ".join(p.value) if p.value else None
    values = np.asarray(p.value).ravel(order="F")
    return ",".join(_g9(float(v)) for v in values) if values.size else None


def _trial_field(f, name):
    if name not in f.params:
        return None
    p = f.params.parameter(name)
    if p.type == "char":
        return None
    v = [int(x) & 0xFFFF for x in np.asarray(p.value).ravel(order="F")]
    return (v[0] + 65536 * v[1] if len(v) > 1 else v[0]) if v else None


def _plate_loads(f, i):
    F = f.forces(i, per_frame=True)["force"]
    loaded = np.sqrt((F * F).sum(axis=1)) >= _LOAD_THRESHOLD_N if len(F) else np.zeros(0, bool)
    runs, k, n = [], 0, len(loaded)
    while k < n:
        if loaded[k]:
            s = k
            while k < n and loaded[k]:
                k += 1
            runs.append((f.first_frame + s, f.first_frame + k - 1))
        else:
            k += 1
    text = "[" + ",".join("[%d,%d]" % r for r in runs) + "]"
    return text, sum(b - a + 1 for a, b in runs)


def _triples(values):
    flat = [_g9(float(v)) for v in np.asarray(values, dtype=float).ravel()]
    return "[" + ",".join("[" + ",".join(flat[k:k + 3]) + "]" for k in range(0, len(flat), 3)) + "]"


def _catalogue_rows(f, tid, rows):
    info = f.info()
    subject_of = {}
    for s in f.subjects:
        for p in s["points"]:
            subject_of[p] = s["name"]
    kinds, units = f.point_kinds, f.point_units
    for i, label in enumerate(f.point_labels):
        rows["points"].append((tid, i + 1, label, f.point_descriptions[i], kinds[i], units[i],
                               subject_of.get(i)))
    for c, label in enumerate(f.analog_labels):
        off, scale, gen = f.analog_scaling(c)
        rows["channels"].append((tid, c + 1, label, f.analog_descriptions[c],
                                 f.analog_units[c], scale, off, gen))
    for k, e in enumerate(f.events):
        t = e.time
        if e.source == "header" and f.point_rate > 0 and f.first_frame > 0:
            t += (f.first_frame - 1) / f.point_rate   # capture time, EVENT:TIMES' base
        rows["events"].append((tid, k + 1, e.label, e.context, e.description, e.subject, t,
                               e.frame, "header" if e.source == "header" else "parameter"))
    for i in range(f.plate_count):
        try:
            p = f.plate(i)
        except libc3d.C3DError as e:
            ptype = None
            if "FORCE_PLATFORM:TYPE" in f.params:
                types = np.asarray(f.params["FORCE_PLATFORM:TYPE"]).ravel(order="F")
                ptype = int(types[i]) if i < types.size else None
            rows["plates"].append((tid, i + 1, ptype, None, None, None, None,
                                   e.message or str(e)))
            continue
        try:
            loads, nload = _plate_loads(f, i)
        except libc3d.C3DError:
            loads, nload = None, None
        rows["plates"].append((tid, i + 1, p.type, _triples(p.corners), _triples([p.origin]),
                               loads, nload, None))
    for k, d in enumerate(f.diagnostics):
        rows["diagnostics"].append((tid, k + 1, d.name, d.offset, d.message))
    for p in f.params.parameters():
        dims = "[" + ",".join(str(d) for d in p.dimensions) + "]"
        rows["parameters"].append((tid, p.group, p.name, p.type, dims, _param_json(p),
                                   p.description, int(bool(p.locked))))
    return info


def _catalogue_one(path, tid):
    """The catalogue rows of one file, {table: DataFrame}, by c3dtool index's
    rules: parameters only, the data too for a file with force plates."""
    rows = {t: [] for t in _CATALOGUE_COLUMNS}
    path = os.path.realpath(path)
    st = os.stat(path)
    with open(path, "rb") as fh:
        data = fh.read()
    trial = {"id": tid, "path": path, "size": st.st_size, "mtime": st.st_mtime_ns * 1e-9,
             "mtime_ns": st.st_mtime_ns, "sha256": _hashlib.sha256(data).hexdigest(),
             "indexed_at": _time.strftime("%Y-%m-%dT%H:%M:%SZ", _time.gmtime())}
    try:
        f = libc3d.open(data, params_only=True)
    except libc3d.C3DError as e:
        f = None
        trial["error"] = e.message if e.message else str(e)
        if e.message and e.offset is not None:
            trial["error"] = "%s (offset %d)" % (e.message, e.offset)
    data_read = False
    if f is not None and f.plate_count > 0:
        try:
            full = libc3d.open(data)
            f.close()
            f, data_read = full, True
        except libc3d.C3DError:
            pass
    if f is not None:
        with f:
            info = _catalogue_rows(f, tid, rows)
            trial.update({
                "processor": info["processor"],
                "storage": info["storage"],
                "frames": info["frames"], "frames_declared": info["frames_declared"],
                "first_frame": info["first_frame"], "last_frame": info["last_frame"],
                "point_rate": info["point_rate"], "analog_rate": info["analog_rate"],
                "points": info["points"], "channels": info["analog_channels"],
                "samples_per_frame": info["samples_per_frame"], "plates": f.plate_count,
                "events": info["events"], "subjects": len(f.subjects),
                "diagnostics": len(f.diagnostics), "point_units": f.units,
                "manufacturer_company": _param_text(f, "MANUFACTURER:COMPANY"),
                "manufacturer_software": _param_text(f, "MANUFACTURER:SOFTWARE"),
                "manufacturer_version": _param_text(f, "MANUFACTURER:VERSION"),
                "trial_start_field": _trial_field(f, "TRIAL:ACTUAL_START_FIELD"),
                "trial_end_field": _trial_field(f, "TRIAL:ACTUAL_END_FIELD"),
                "data_read": int(data_read)})
    rows["trials"].append(tuple(trial.get(c) for c, _ in _CATALOGUE_COLUMNS["trials"]))
    return {t: _table(t, r) for t, r in rows.items()}


def _table(name, rows):
    cols = _CATALOGUE_COLUMNS[name]
    df = pd.DataFrame(rows, columns=[c for c, _ in cols])
    return df.astype(dict(cols))


def read_catalogue(paths):
    """The tables of ``c3dtool index`` (docs/catalogue.md) as Dask dataframes,
    {table: dask.dataframe}, one partition per file, built by the workers
    (one task per file reads it once for every table).  A trial's ``id``
    (``trial`` in the other tables) is its place in the sorted list of
    files, from 1: the ids a new catalogue of the same files has.  A file
    that cannot be read is a trials row with its ``error``."""
    files = expand_paths(paths)
    parts = [dask.delayed(_catalogue_one)(p, k + 1) for k, p in enumerate(files)]
    out = {}
    for name, cols in _CATALOGUE_COLUMNS.items():
        pieces = [dask.delayed(_pick)(part, name) for part in parts]
        meta = _empty(cols)
        out[name] = dd.from_delayed(pieces, meta=meta) if pieces else dd.from_pandas(meta, 1)
    return out


def _pick(tables, name):
    return tables[name]

