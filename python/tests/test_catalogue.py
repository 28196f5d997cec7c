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
