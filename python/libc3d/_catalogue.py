"""The catalogue of ``c3dtool index`` (docs/catalogue.md) as pandas
DataFrames."""
import os
import sqlite3

TABLES = ("trials", "points", "channels", "events", "plates", "diagnostics", "parameters")


def catalogue(path, tables=TABLES):
    """{table: pandas.DataFrame} of the catalogue at path, read through a
    read-only connection (an index run may be writing meanwhile: each table
    is read in one transaction and holds whole trials only)."""
    import pandas as pd

    if not os.path.isfile(path):
        raise FileNotFoundError(2, "no catalogue", path)
    unknown = [t for t in tables if t not in TABLES]
    if unknown:
        raise ValueError("not a catalogue table: %s" % ", ".join(unknown))
    con = sqlite3.connect("file:%s?mode=ro" % path, uri=True, timeout=30)
    try:
        return {t: pd.read_sql_query("SELECT * FROM %s" % t, con) for t in tables}
    finally:
        con.close()
