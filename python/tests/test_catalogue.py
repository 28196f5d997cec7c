"""libc3d.catalogue: the tables of a catalogue made by c3dtool index, as
DataFrames equal to what SQLite holds."""
import os
import sqlite3
import subprocess

import pytest

import libc3d

pd = pytest.importorskip("pandas")


def make_catalogue(tmp_path):
    tool = os.environ.get("C3DTOOL")
    mk = os.environ.get("MKEXAMPLE")
    if not tool or not mk:
        pytest.skip("C3DTOOL / MKEXAMPLE not set (run through ctest)")
    lab = tmp_path / "lab"
    lab.mkdir()
    subprocess.run([mk, str(lab / "a.c3d")], check=True)
    subprocess.run([tool, "synth", str(lab / "b.c3d"), "--points", "4", "--frames", "20"],
                   check=True)
    (lab / "c.c3d").write_bytes(b"not a c3d file")
    cat = tmp_path / "cat.sqlite"
    p = subprocess.run([tool, "index", str(lab), "-o", str(cat)], stdout=subprocess.PIPE,
                       stderr=subprocess.PIPE)
    if p.returncode != 0 and b"without SQLite" in p.stderr:
        pytest.skip("c3dtool built without SQLite")
    assert p.returncode == 0, p.stderr
    assert p.stdout.decode().startswith("3 added, 0 updated, 0 removed, 0 unchanged")
    return cat


def test_tables_equal_sqlite(tmp_path):
    cat = make_catalogue(tmp_path)
    tables = libc3d.catalogue(str(cat))
    assert set(tables) == {"trials", "points", "channels", "events", "plates", "diagnostics",
                           "parameters"}
    con = sqlite3.connect(str(cat))
    for name, df in tables.items():
        rows = con.execute("SELECT * FROM %s" % name).fetchall()
        assert len(df) == len(rows), name
    trials = tables["trials"].set_index("path")
    a = trials.loc[str((tmp_path / "lab" / "a.c3d").resolve())]
    assert a["frames"] == 10 and a["points"] == 3 and a["events"] == 3
    bad = trials.loc[str((tmp_path / "lab" / "c.c3d").resolve())]
    assert isinstance(bad["error"], str) and bad["error"]
    ev = tables["events"]
    assert list(ev[ev.trial == a["id"]].sort_values("idx")["frame"]) == \
        [e.frame for e in libc3d.open(str(tmp_path / "lab" / "a.c3d")).events]


def test_subset_and_errors(tmp_path):
    cat = make_catalogue(tmp_path)
    only = libc3d.catalogue(str(cat), ["points"])
    assert list(only) == ["points"] and len(only["points"]) == 3 + 4
    with pytest.raises(ValueError):
        libc3d.catalogue(str(cat), ["nope"])
    with pytest.raises(FileNotFoundError):
        libc3d.catalogue(str(tmp_path / "missing.sqlite"))


def _sqlite_tables(cat):
    con = sqlite3.connect(str(cat))
    try:
        return {name: pd.read_sql_query("SELECT * FROM %s" % name, con)
                for name in ("trials", "points", "channels", "events", "plates", "diagnostics",
                             "parameters")}
    finally:
        con.close()


def _normalised(df, name):
    """Rows as comparable tuples: JSON text parsed, NaN/None as None, floats
    rounded to float32 precision where both sides hold the same float32."""
    import json
    out = []
    for row in df.itertuples(index=False):
        cells = []
        for col, v in zip(df.columns, row):
            if col == "indexed_at":
                continue
            if v is None or (isinstance(v, float) and v != v) or v is pd.NA:
                cells.append(None)
            elif col in ("corners", "origin", "loaded", "value", "dims") and isinstance(v, str):
                cells.append(json.dumps(json.loads(v)))
            elif hasattr(v, "item"):
                cells.append(v.item())
            else:
                cells.append(v)
        out.append(tuple(cells))
    return sorted(out, key=repr)


def test_dask_tables_equal_sqlite(tmp_path):
    pytest.importorskip("dask.dataframe")
    import libc3d.dask as c3dd
    cat = make_catalogue(tmp_path)
    tool = os.environ["C3DTOOL"]
    lab = tmp_path / "lab"
    # a file with force plates and events from the samples when present
    samples = os.environ.get("C3D_SAMPLES") or os.environ.get("C3D_SAMPLES_DEFAULT", "")
    extra = os.path.join(samples, "sample_01", "Eb015pi.c3d")
    if os.path.isfile(extra):
        import shutil
        shutil.copy(extra, lab / "d.c3d")
        subprocess.run([tool, "index", str(lab), "-o", str(cat)], check=True,
                       stdout=subprocess.PIPE)
        cat2 = tmp_path / "fresh.sqlite"
        subprocess.run([tool, "index", str(lab), "-o", str(cat2)], check=True,
                       stdout=subprocess.PIPE)
        cat = cat2
    got = c3dd.read_catalogue(str(lab))
    want = _sqlite_tables(cat)
    for name, ddf in got.items():
        a = _normalised(ddf.compute(), name)
        b = _normalised(want[name], name)
        assert a == b, name
    assert len(want["trials"]) >= 3


def test_dask_tables_equal_sqlite_on_samples(tmp_path):
    """The whole sample folder (vendor quirks, Latin-1 labels, unusable
    plates): the Dask tables equal what c3dtool index wrote."""
    pytest.importorskip("dask.dataframe")
    import libc3d.dask as c3dd
    tool = os.environ.get("C3DTOOL")
    samples = os.environ.get("C3D_SAMPLES") or os.environ.get("C3D_SAMPLES_DEFAULT", "")
    if not tool:
        pytest.skip("C3DTOOL not set (run through ctest)")
    if not os.path.isdir(samples):
        pytest.skip("no sample files (set C3D_SAMPLES)")
    cat = tmp_path / "samples.sqlite"
    p = subprocess.run([tool, "index", samples, "-o", str(cat)], stdout=subprocess.PIPE,
                       stderr=subprocess.PIPE)
    if p.returncode != 0 and b"without SQLite" in p.stderr:
        pytest.skip("c3dtool built without SQLite")
    assert p.returncode == 0, p.stderr
    want = _sqlite_tables(cat)
    got = c3dd.read_catalogue(samples)
    for name, ddf in got.items():
        assert _normalised(ddf.compute(), name) == _normalised(want[name], name), name
    assert len(want["trials"]) > 40 and len(want["plates"]) > 40
