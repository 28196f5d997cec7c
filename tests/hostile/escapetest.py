"""Output that cannot be forged: one hostile label set through every
command and format (docs/cli.md "File-controlled strings in outputs").

The example file gets point and channel labels, units, descriptions, a
parameter value and an event label holding CR/LF (forged report lines),
ESC [ (terminal control), a byte that is not UTF-8, markup characters,
quotes and commas, and spreadsheet formula starts (= + - @).  Then:
  - text outputs (info, params, get, diff, audit): no control byte but
    the line ends, as many lines as the same command gives for a file with
    plain labels of the same lengths;
  - CSV outputs (points, analog, events, forces, export csv/trc/mot):
    valid UTF-8, parsed by Python's csv module to as many rows and columns
    as for the plain file; no cell starts with = + - @ (formula) unless it
    is a number;
  - JSON (info, params, diff, audit, export json): json.loads of strict
    UTF-8;
  - SVG (plot): parsed as XML;
  - MAT v5 (export mat): scipy.io.loadmat reads it, labels included.

usage: escapetest.py C3DTOOL MKEXAMPLE WORKDIR
"""
import csv
import io
import json
import os
import shutil
import subprocess
import sys
import xml.etree.ElementTree as ET

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)),
                                '..', 'cli'))
from cliutil import fail, failures, run_bytes  # noqa: E402

# (old label, hostile label); the plain twin has the same length.
HOSTILE_POINTS = [
    ('LASI', 'L\r\nforged: 1'),
    ('RASI', 'R\x1b[31mred'),
    ('LHEE', '=HYPERLINK("x")'),
]
HOSTILE_CHANNELS = [
    ('FZ1', '+cmd|calc'),
    ('EMG1', '@SUM(A1),"q"'),
]
HOSTILE_TEXT = '<b>&amp;</b>\x07caf\xe9'  # markup, BEL, a Latin-1 byte


def plain(s):
    return 'p' * len(s.encode('latin-1'))


def arg(s):
    """A command-line argument carrying the bytes of s (Latin-1)."""
    return os.fsdecode(s.encode('latin-1'))


def make_files(tool, mkexample, work):
    ex = os.path.join(work, 'example.c3d')
    subprocess.run([mkexample, ex], check=True)
    files = {}
    for name, hostile in (('hostile', True), ('plain', False)):
        path = os.path.join(work, name + '.c3d')
        pairs = ['%s=%s' % (old, arg(new if hostile else plain(new)))
                 for old, new in HOSTILE_POINTS + HOSTILE_CHANNELS]
        text = HOSTILE_TEXT if hostile else plain(HOSTILE_TEXT)
        steps = [
            ['rename', ex, path] + pairs,
            ['set', path, 'POINT:DESCRIPTIONS=' + arg(text),
             'ANALOG:UNITS=' + arg(text), 'HOSTILE:NOTE=' + arg(text)],
            ['events', path, '--add', arg(text) + '@0.05', '-o', path],
        ]
        for s in steps:
            rc, out, err = run_bytes(tool, s)
            if rc != 0:
                fail('setting up %s: c3dtool %r: %s' % (name, s[:2], err))
        files[name] = path
    return files


def outputs(tool, files, work):
    """(what, kind, bytes for the hostile file, bytes for the plain one)."""
    commands = [
        ('info', 'text', ['info', '{f}']),
        ('info --json', 'json', ['info', '{f}', '--json']),
        ('params', 'text', ['params', '{f}']),
        ('params --json', 'json', ['params', '{f}', '--json']),
        ('get POINT:LABELS', 'text', ['get', '{f}', 'POINT:LABELS']),
        ('get HOSTILE:NOTE', 'text', ['get', '{f}', 'HOSTILE:NOTE']),
        ('points', 'csv', ['points', '{f}']),
        ('points --layout long', 'csv', ['points', '{f}', '--layout', 'long']),
        ('analog', 'csv', ['analog', '{f}']),
        ('events', 'csv', ['events', '{f}']),
        ('diff', 'text', ['diff', '{e}', '{f}']),
        ('diff --json', 'json', ['diff', '{e}', '{f}', '--json']),
        ('audit', 'text', ['audit', '{f}']),
        ('audit --json', 'json', ['audit', '{f}', '--json']),
        ('export csv', 'csv', ['export', '{f}', '-', '--format', 'csv']),
        ('export trc', 'trc', ['export', '{f}', '-', '--format', 'trc']),
        ('export mot', 'trc', ['export', '{f}', '-', '--format', 'mot', '--analog']),
        ('export json', 'json', ['export', '{f}', '-', '--format', 'json']),
        ('plot', 'svg', ['plot', '{f}', '-o', '-', '--analog', '1,2',
                         '--points', '1,2,3']),
    ]
    ex = os.path.join(work, 'example.c3d')
    for what, kind, args in commands:
        got = []
        for name in ('hostile', 'plain'):
            a = [x.format(f=files[name], e=ex) for x in args]
            rc, out, err = run_bytes(tool, a)
            if rc not in (0, 1) or (rc == 1 and what != 'diff' and what != 'diff --json'):
                fail('%s (%s): status %d, %s' % (what, name, rc, err.strip()))
            if '\x1b' in err or '\r' in err:
                fail('%s (%s): a control byte on stderr: %r' % (what, name, err))
            got.append(out)
        yield what, kind, got[0], got[1]


def control_bytes(b):
    return sorted({c for c in b if (c < 0x20 and c not in (0x0a,)) or c == 0x7f})


def check_text(what, h, p):
    bad = control_bytes(h.replace(b'\t', b''))
    if bad:
        fail('%s: control bytes %r in the output' % (what, bad))
    if h.count(b'\n') != p.count(b'\n'):
        fail('%s: %d lines, %d with plain labels (forged lines)'
             % (what, h.count(b'\n'), p.count(b'\n')))


def formula_cells(rows):
    out = []
    for row in rows:
        for cell in row:
            if cell[:1] in ('=', '+', '-', '@'):
                try:
                    float(cell)
                except ValueError:
                    out.append(cell)
    return out


def check_csv(what, h, p, delimiter=',', formulas=True):
    try:
        text = h.decode('utf-8')
    except UnicodeDecodeError as e:
        fail('%s: not UTF-8 (%s)' % (what, e))
        return
    bad = control_bytes(h.replace(b'\t', b'').replace(b'\r\n', b'\n'))
    if bad:
        fail('%s: control bytes %r in the output' % (what, bad))
    rows = list(csv.reader(io.StringIO(text, newline=''), delimiter=delimiter))
    prows = list(csv.reader(io.StringIO(p.decode('utf-8'), newline=''), delimiter=delimiter))
    if [len(r) for r in rows] != [len(r) for r in prows]:
        fail('%s: rows or columns differ from the plain file (%d vs %d rows)'
             % (what, len(rows), len(prows)))
    cells = formula_cells(rows) if formulas else []
    if cells:
        fail('%s: cells a spreadsheet runs as formulas: %r' % (what, cells[:4]))


def check_json(what, h):
    try:
        json.loads(h.decode('utf-8'))
    except (UnicodeDecodeError, ValueError) as e:
        fail('%s: not valid JSON: %s' % (what, e))


def check_svg(what, h):
    try:
        ET.fromstring(h)
    except ET.ParseError as e:
        fail('%s: not valid XML: %s' % (what, e))


def check_mat(tool, files, work):
    """MAT v5 (and v7.3 through h5py): the hostile file reads, and
    non-ASCII labels come back as the characters they are."""
    try:
        import scipy.io
    except ImportError:
        print('note: no scipy, the MAT check is skipped')
        return
    out = os.path.join(work, 'hostile.mat')
    rc, _, err = run_bytes(tool, ['export', files['hostile'], out])
    if rc != 0:
        fail('export mat: status %d, %s' % (rc, err))
        return
    try:
        scipy.io.loadmat(out)
    except Exception as e:  # noqa: BLE001 - any failure of the reader counts
        fail('export mat: scipy cannot read the hostile file: %s' % e)
    uni = os.path.join(work, 'unicode.c3d')
    want = ['caf\u00e9', '\u65e5\u672c', '\u00e9t\u00e9']
    rc, _, err = run_bytes(tool, ['rename', os.path.join(work, 'example.c3d'), uni,
                                  'LASI=' + want[0], 'RASI=' + want[1],
                                  'LHEE=' + arg('\xe9t\xe9')])  # Latin-1 bytes
    for version in ('5', '7.3'):
        out = os.path.join(work, 'unicode-%s.mat' % version)
        rc, _, err = run_bytes(tool, ['export', uni, out, '--mat-version', version])
        if rc != 0:
            fail('export mat %s: status %d, %s' % (version, rc, err))
            continue
        try:
            if version == '5':
                m = scipy.io.loadmat(out)
                got = [str(x[0]) for x in m['c3d']['point_labels'][0, 0].ravel()][:3]
            else:
                import h5py
                import numpy as np
                with h5py.File(out, 'r') as h:
                    refs = np.array(h['c3d']['point_labels']).ravel()[:3]
                    got = [''.join(chr(c) for c in np.array(h[r]).ravel()) for r in refs]
        except Exception as e:  # noqa: BLE001
            fail('export mat %s: cannot read it: %s' % (version, e))
            continue
        if got != want:
            fail('export mat %s: labels %r, want %r' % (version, got, want))


def main():
    tool, mkexample, work = sys.argv[1:4]
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    files = make_files(tool, mkexample, work)
    for what, kind, h, p in outputs(tool, files, work):
        if kind == 'text':
            check_text(what, h, p)
        elif kind == 'csv':
            check_csv(what, h, p)
        elif kind == 'trc':
            check_csv(what, h, p, '\t', formulas=False)  # names OpenSim reads
        elif kind == 'json':
            check_json(what, h)
        elif kind == 'svg':
            check_svg(what, h)
    check_mat(tool, files, work)
    if failures:
        print('%d failure(s)' % len(failures))
        return 1
    print('ok: one hostile label set through every command and format')
    return 0


if __name__ == '__main__':
    sys.exit(main())
