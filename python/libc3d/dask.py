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

import numpy as np
import pandas as pd

import dask
import dask.dataframe as dd

import libc3d

__all__ = ["read_metadata", "read_points", "read_analog", "read_forces", "expand_paths"]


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
    diagnostics (count) — the fields of c3d_get_info.  Files are opened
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


def _forces_one(path, errors, si, baseline, per_frame):
    f, _ = _open(path, errors)
    if f is None:
        return _empty(_FORCE_COLUMNS)
    frames = []
    with f:
        for plate in range(f.plate_count):
            try:
                s = f.forces(plate, si=si, baseline=baseline, per_frame=per_frame)
            except libc3d.C3DError:
                if errors == "raise":
                    raise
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


def read_forces(paths, si=False, baseline=True, per_frame=False, errors="raise"):
    """Long format, one row per file, plate and sample (per frame with
    per_frame=True): path, plate (0-based), sample, force_x..z,
    moment_x..z (about the plate origin), moment_lab_x..z, cop_x..z,
    free_moment — c3d_plate_forces in the lab frame.  Files without plates
    give no rows; errors="skip" also skips plates the library cannot model."""
    _check_errors(errors)
    parts = [dask.delayed(_forces_one)(p, errors, si, baseline, per_frame)
             for p in expand_paths(paths)]
    return _from_delayed(parts, _empty(_FORCE_COLUMNS))
