#!/usr/bin/env python3
"""Tests of `c3dtool export` (TRC, MOT/STO, CSV, JSON; MAT has mattest.py).

    exporttest.py synth   C3DTOOL MKEXAMPLE GOLDEN_DIR WORK_DIR
    exporttest.py samples C3DTOOL SAMPLES_DIR WORK_DIR   (exit 77 = skipped)

synth   : the example file of build/mkexample (tests/support/EXAMPLE.md) in
          every encoding and a two-plate file written by forcestest.py's
          independent C3D writer.  TRC and MOT files are read back by the
          reader below (the layout OpenSim's TRCFileAdapter and storage
          reader take) and checked against values computed here from the
          example's formulas and from the plates' known loads: units (mm and
          m), --rotate (zup-to-yup: z into y, y into -z; explicit axes),
          --frames, --points, --channels, --rate point, missing markers; the
          headers against tests/golden/export-*; CSV against c3dtool
          points/analog/forces; JSON against the example's parameters and
          events; error cases (unknown format, bad --rotate, unwritable
          output: no partial file left, an existing target untouched).
samples : TRC and MOT of sample_10's plate files against c3dtool points
          and forces; TRC markers only by default, --all-points, of
          sample_03 (model outputs named in POINT:ANGLES ...).
"""

import csv
import io
import json
import math
import os
import subprocess
import sys
from cliutil import NO_SUCH_FILE, FILE_ERROR, USAGE_ERROR, expect_error, expect_silent, fail, failures, run  # noqa: F401

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import forcestest  # noqa: E402  (its C3D writer and plate load model)

ENCODINGS = [(p, s) for p in ('intel', 'dec', 'mips') for s in ('int', 'float')]
LABELS = ['LASI', 'RASI', 'LHEE']

def read_text(path):
    with open(path, 'rb') as fh:
        data = fh.read()
    if b'\r' in data:
        fail('%s: CR in the output' % path)
    return data.decode('utf-8')

# c3dtool prints float32 values (the shortest text that reads back to the
# float32 nearest): within a float32 ulp, 1.2e-7 relative
F32 = 1.2e-7


def number(cell):
    return None if cell == '' else float(cell)


def close(got, want, tol):
    if want is None:
        return got is None
    return got is not None and abs(got - want) <= tol


# ---------------------------------------------------------------------------
# Readers, written from OpenSim's file descriptions (not from c3dtool).

def read_trc(path):
    """The TRC as OpenSim's TRCFileAdapter reads it: returns (meta, labels,
    rows), rows = [(frame, time, [xyz or None per marker])]."""
    lines = read_text(path).split('\n')
    if lines[-1] != '':
        fail('%s: no final newline' % path)
    lines = lines[:-1]
    if not lines[0].startswith('PathFileType\t4\t(X/Y/Z)\t'):
        fail('%s: line 1 %r' % (path, lines[0]))
    keys = [k for k in lines[1].split('\t') if k]
    values = [v for v in lines[2].split('\t') if v]
    want_keys = ['DataRate', 'CameraRate', 'NumFrames', 'NumMarkers', 'Units',
                 'OrigDataRate', 'OrigDataStartFrame', 'OrigNumFrames']
    if keys != want_keys or len(values) != len(keys):
        fail('%s: metadata keys %r values %r' % (path, keys, values))
        return {}, [], []
    meta = dict(zip(keys, values))
    n = int(meta['NumMarkers'])
    labels = [c for c in lines[3].split('\t') if c]
    if labels[:2] != ['Frame#', 'Time'] or len(labels) != n + 2:
        fail('%s: label line %r' % (path, lines[3]))
    xyz = [c for c in lines[4].split('\t') if c]
    if xyz != ['%s%d' % (a, i) for i in range(1, n + 1) for a in 'XYZ']:
        fail('%s: coordinate line %r' % (path, lines[4]))
    if lines[5] != '':
        fail('%s: line 6 is not blank' % path)
    rows = []
    for line in lines[6:]:
        cells = line.split('\t')
        # OpenSim's tokenizer drops one trailing empty field: a row has
        # 2 + 3n cells whether or not it ends in a tab
        if cells and cells[-1] == '':
            cells = cells[:-1]
        if len(cells) != 2 + 3 * n:
            fail('%s: row %r has %d cells, wanted %d' % (path, line, len(cells), 2 + 3 * n))
            return meta, labels[2:], rows
        markers = []
        for m in range(n):
            c = cells[2 + 3 * m:5 + 3 * m]
            if c == ['', '', '']:
                markers.append(None)
            else:
                markers.append([float(v) for v in c])
        rows.append((int(cells[0]), float(cells[1]), markers))
    if len(rows) != int(meta['NumFrames']):
        fail('%s: %d rows, NumFrames %s' % (path, len(rows), meta['NumFrames']))
    return meta, labels[2:], rows


def read_storage(path):
    """An OpenSim storage file: returns (header dict, name, columns, rows)."""
    lines = read_text(path).split('\n')[:-1]
    try:
        end = lines.index('endheader')
    except ValueError:
        fail('%s: no endheader' % path)
        return {}, '', [], []
    header = {}
    for line in lines[1:end]:
        if '=' in line:
            k, v = line.split('=', 1)
            header[k] = v
    columns = lines[end + 1].split('\t')
    rows = []
    for line in lines[end + 2:]:
        cells = line.split('\t')
        if len(cells) != len(columns):
            fail('%s: row %r has %d cells, %d columns' % (path, line, len(cells),
                                                        len(columns)))
            return header, lines[0], columns, rows
        rows.append([float(c) for c in cells])  # NaN spelled out, never empty
    if header.get('nRows') != str(len(rows)) or \
            header.get('nColumns') != str(len(columns)):
        fail('%s: nRows %s nColumns %s for %d rows, %d columns' % (
            path, header.get('nRows'), header.get('nColumns'), len(rows), len(columns)))
    if header.get('version') != '1' or header.get('inDegrees') != 'no':
        fail('%s: header %r' % (path, header))
    if columns[0] != 'time':
        fail('%s: first column %r' % (path, columns[0]))
    return header, lines[0], columns, rows


def parse_csv(text):
    rows = list(csv.reader(io.StringIO(text, newline='')))
    return rows[0], rows[1:]


# ---------------------------------------------------------------------------
# The example file's values (tests/support/EXAMPLE.md).

def example_point(p, f):
    """mm, lab frame; None when invalid (LHEE in frames 3 and 4)."""
    if p == 2 and f in (3, 4):
        return None
    return [100.0 * (p + 1) + f, 200.0 + 10 * p - 0.5 * f, 1000.0 + 2.5 * f]


def example_analog(c, s):
    return (10 * s - 50) * 2.0 * 0.5 if c == 0 else 3 * (s % 7) * 0.001 * 0.5


def rotate(axes, v):
    """axes: three strings like 'x', '-z': output component i = that lab axis."""
    out = []
    for a in axes:
        sign = -1.0 if a.startswith('-') else 1.0
        out.append(sign * v['xyz'.index(a[-1])])
    return out


def check_trc_values(tool, path, work, extra, points, frames, factor, axes, unit):
    out = os.path.join(work, 'values.trc')
    if not expect_silent(tool, ['export', path, out] + extra):
        return
    meta, labels, rows = read_trc(out)
    what = 'export %s %s' % (os.path.basename(path), ' '.join(extra))
    if labels != [LABELS[p] for p in points]:
        fail('%s: labels %r' % (what, labels))
    if meta.get('Units') != unit or meta.get('DataRate') != '100' or \
            meta.get('OrigDataStartFrame') != str(frames[0] + 1) or \
            meta.get('OrigNumFrames') != '10':
        fail('%s: metadata %r' % (what, meta))
    if [r[0] for r in rows] != [f + 1 for f in frames]:
        fail('%s: Frame# %r, wanted %r' % (what, [r[0] for r in rows],
                                          [f + 1 for f in frames]))
        return
    for (frame, time, markers), f in zip(rows, frames):
        if abs(time - f / 100.0) > 1e-12:
            fail('%s: frame %d time %r' % (what, frame, time))
        for m, p in zip(markers, points):
            want = example_point(p, f)
            if want is not None:
                want = rotate(axes, [c * factor for c in want])
            if (want is None) != (m is None) or (want is not None and any(
                    abs(g - w) > 1e-6 * max(1.0, abs(w)) for g, w in zip(m, want))):
                fail('%s: frame %d %s = %r, wanted %r' % (what, frame, LABELS[p], m, want))
                return


def test_trc(tool, examples, golden, work):
    for enc, path in examples.items():
        out = os.path.join(work, 'example.trc')
        if not expect_silent(tool, ['export', path, out]):
            continue
        head = ''.join(read_text(out).splitlines(True)[:6])
        with open(os.path.join(golden, 'export-trc-header.txt')) as fh:
            if head != fh.read():
                fail('export %s example.trc: header differs from '
                     'tests/golden/export-trc-header.txt: %r' % (enc, head))
        check_trc_values(tool, path, work, [], [0, 1, 2], range(10), 1.0,
                         ['x', 'y', 'z'], 'mm')
    path = examples[('intel', 'int')]
    frames = list(range(10))
    check_trc_values(tool, path, work, ['--units', 'm'], [0, 1, 2], frames,
                     0.001, ['x', 'y', 'z'], 'm')
    check_trc_values(tool, path, work, ['--units=mm'], [0, 1, 2], frames,
                     1.0, ['x', 'y', 'z'], 'mm')
    # zup-to-yup: (x, y, z) -> (x, z, -y): z moves into y, y into -z
    check_trc_values(tool, path, work, ['--rotate', 'zup-to-yup'], [0, 1, 2],
                     frames, 1.0, ['x', 'z', '-y'], 'mm')
    check_trc_values(tool, path, work, ['--rotate', 'x,z,-y', '--units', 'm'],
                     [0, 1, 2], frames, 0.001, ['x', 'z', '-y'], 'm')
    check_trc_values(tool, path, work, ['--rotate', '-y,x,z'], [0, 1, 2],
                     frames, 1.0, ['-y', 'x', 'z'], 'mm')
    check_trc_values(tool, path, work, ['--rotate', 'yup-to-zup'], [0, 1, 2],
                     frames, 1.0, ['x', '-z', 'y'], 'mm')
    check_trc_values(tool, path, work, ['--rotate', 'none'], [0, 1, 2],
                     frames, 1.0, ['x', 'y', 'z'], 'mm')
    # selection and range; the last marker missing in frames 3 and 4
    check_trc_values(tool, path, work, ['--frames', '3:6', '--points', 'RASI,lhee'],
                     [1, 2], range(2, 6), 1.0, ['x', 'y', 'z'], 'mm')
    check_trc_values(tool, path, work, ['--frames', '4:5', '--points', '3'],
                     [2], range(3, 5), 1.0, ['x', 'y', 'z'], 'mm')
    check_trc_values(tool, path, work, ['--frames', '9:'], [0, 1, 2],
                     range(8, 10), 1.0, ['x', 'y', 'z'], 'mm')
    # the same values as c3dtool points prints
    out = os.path.join(work, 'points.trc')
    if expect_silent(tool, ['export', path, out]):
        _, _, rows = read_trc(out)
        rc, text, _ = run(tool, ['points', path])
        _, csv_rows = parse_csv(text)
        for (frame, time, markers), r in zip(rows, csv_rows):
            got = [c for m in markers for c in (m if m else [None] * 3)]
            want = [number(c) for c in r[2:]]
            if str(frame) != r[0] or got != want:
                fail('export TRC frame %d differs from c3dtool points: %r %r' % (
                    frame, got, want))
                break


def test_mot_analog(tool, examples, golden, work):
    for enc, path in examples.items():
        out = os.path.join(work, 'example.mot')
        if not expect_silent(tool, ['export', path, out, '--analog']):
            continue
        head = ''.join(read_text(out).splitlines(True)[:7])
        with open(os.path.join(golden, 'export-mot-analog-header.txt')) as fh:
            if head != fh.read():
                fail('export %s example.mot --analog: header differs from '
                     'tests/golden/export-mot-analog-header.txt: %r' % (enc, head))
        _, _, columns, rows = read_storage(out)
        for s, r in enumerate(rows):
            want = [s / 400.0, example_analog(0, s), example_analog(1, s)]
            if any(abs(g - w) > 1e-6 for g, w in zip(r, want)):
                fail('export %s --analog: sample %d %r, wanted %r' % (enc, s, r, want))
                break
    path = examples[('intel', 'int')]
    out = os.path.join(work, 'sel.sto')
    if expect_silent(tool, ['export', path, out, '--analog', '--channels', 'EMG1',
                        '--frames', '2:3']):
        _, _, columns, rows = read_storage(out)
        want = [[s / 400.0, example_analog(1, s)] for s in range(4, 12)]
        if columns != ['time', 'EMG1'] or len(rows) != 8 or any(
                abs(g - w) > F32 * max(1.0, abs(w)) for r, wr in zip(rows, want)
                for g, w in zip(r, wr)):
            fail('export --analog --channels EMG1 --frames 2:3: %r %r' % (columns, rows))
    out = os.path.join(work, 'frames.mot')
    if expect_silent(tool, ['export', path, out, '--analog', '--rate', 'point']):
        _, _, columns, rows = read_storage(out)
        for f, r in enumerate(rows):
            want = [f / 100.0] + [sum(example_analog(c, 4 * f + j) for j in range(4)) / 4
                                  for c in (0, 1)]
            if any(abs(g - w) > F32 * max(1.0, abs(w)) for g, w in zip(r, want)):
                fail('export --analog --rate point: frame %d %r, wanted %r' % (f, r, want))
                break
        if len(rows) != 10:
            fail('export --analog --rate point: %d rows' % len(rows))


def plate_columns(nplates):
    cols = ['time']
    for k in range(nplates):
        cols += ['%sground_force_%s' % ('%d_' % k if k else '', c)
                 for c in ('vx', 'vy', 'vz', 'px', 'py', 'pz')]
    for k in range(nplates):
        cols += ['%sground_torque_%s' % ('%d_' % k if k else '', c) for c in 'xyz']
    return cols


def expected_plate_row(plate, load, length, axes, threshold=10.0):
    """force (N), point (length), torque (N x length) of one plate, rotated;
    zeros while the plate is unloaded (normal force under threshold N)."""
    F, u, v, Tn = load
    want = forcestest.expected(plate, F, u, v, Tn, length=length, threshold=threshold)
    if want[6] is None:
        return [0.0] * 6, [0.0] * 3
    n = [-plate['R'][i][2] for i in range(3)]   # outward normal, lab
    torque = [Tn * length * n[i] for i in range(3)]
    return rotate(axes, want[0:3]) + rotate(axes, want[6:9]), rotate(axes, torque)


def check_mot_forces(tool, path, work, plates, frames, spf, extra, length, axes,
                     select=None, threshold=10.0):
    """select: the 0-based plates --plates asks for, in its order (plate 1
    alone is never unloaded at the default threshold)."""
    out = os.path.join(work, 'plates.mot')
    what = 'export plates.c3d %s' % ' '.join(extra)
    if not expect_silent(tool, ['export', path, out] + extra):
        return
    select = list(range(len(plates))) if select is None else select
    _, _, columns, rows = read_storage(out)
    if columns != plate_columns(len(select)):
        fail('%s: columns %r' % (what, columns))
        return
    if len(rows) != frames * spf:
        fail('%s: %d rows' % (what, len(rows)))
        return
    unloaded = 0
    for s, r in enumerate(rows):
        # the time as the float32 c3dtool prints: within one float32 ulp
        if abs(r[0] - s / (100.0 * spf)) > 1.2e-7 * (s / (100.0 * spf)):
            fail('%s: sample %d time %r' % (what, s, r[0]))
            return
        forces, torques = [], []
        for k in select:
            fp, t = expected_plate_row(plates[k], forcestest.synth_load(k, s), length, axes,
                                       threshold)
            forces += fp
            torques += t
            unloaded += fp == [0.0] * 6
        want = [s / (100.0 * spf)] + forces + torques
        for c, (g, w) in enumerate(zip(r, want)):
            col = columns[c]
            tol = 1e-3 if '_v' in col else 1e-3 * length if '_p' in col else 0.05 * length
            if abs(g - w) > tol:
                fail('%s: sample %d %s = %r, wanted %r' % (what, s, col, g, w))
                return
    if unloaded == 0 and (select != [0] or threshold > 10.0):
        fail('%s: no unloaded sample was checked' % what)


def check_plate_options(tool, path, work, plates, frames, spf):
    # csv --forces --plates 2: plate 2's columns under its own number
    out = os.path.join(work, 'plate2.csv')
    if expect_silent(tool, ['export', path, out, '--forces', '--plates', '2',
                            '--threshold', '600']):
        rows = list(csv.reader(io.StringIO(read_text(out))))
        if not rows or not rows[0][2].startswith('FP2_') or any(h.startswith('FP1_')
                                                                 for h in rows[0]):
            fail('export --forces --plates 2: header %r' % rows[:1])
        elif len(rows) != 1 + frames * spf:
            fail('export --forces --plates 2: %d rows' % len(rows))
        else:
            cx = rows[0].index('FP2_copx')
            for s, r in enumerate(rows[1:]):
                F, u, v, Tn = forcestest.synth_load(1, s)
                w = forcestest.expected(plates[1], F, u, v, Tn, threshold=600.0)
                if (r[cx] == '') != (w[6] is None):
                    fail('export --forces --threshold 600: sample %d copx %r, wanted %r'
                         % (s, r[cx], w[6]))
                    break
    # a plate the library cannot model: left out with one warning line
    # naming it (issue 14); the file is the one --plates 1 writes
    bad = os.path.join(work, 'plates-bad.c3d')
    rc, _, err = run(tool, ['set', path, 'FORCE_PLATFORM:TYPE=2,5', '-o', bad])
    if rc != 0:
        fail('set FORCE_PLATFORM:TYPE=2,5: status %d %r' % (rc, err))
        return
    skipped, only1 = os.path.join(work, 'bad.mot'), os.path.join(work, 'bad1.mot')
    rc, _, err = run(tool, ['export', bad, skipped])
    want = ('c3dtool: %s: warning: plate 2 skipped: plate type 5 is not supported '
            '[FORCE_PLATFORM:TYPE]\n' % bad)
    if rc != 0 or want not in err or any(
            not l.startswith('c3dtool: %s: warning: ' % bad) for l in err.splitlines()):
        fail('export with an unusable plate 2: status %d, stderr %r' % (rc, err))
    elif expect_silent(tool, ['export', bad, only1, '--plates', '1']) and \
            read_text(skipped).replace('bad.mot', 'bad1.mot') != read_text(only1):
        fail('export with an unusable plate 2 differs from --plates 1')
    rc, _, err = run(tool, ['export', bad, os.path.join(work, 'bad2.mot'), '--plates', '2'])
    if rc != 1 or 'no usable force plate: plate 2: plate type 5 is not supported' not in err \
            or os.path.exists(os.path.join(work, 'bad2.mot')):
        fail('export --plates 2 (unusable): status %d, stderr %r' % (rc, err))
    check_mot_forces(tool, bad, work, plates, frames, spf, ['--plates', '1'], 0.001,
                     ['x', 'y', 'z'], select=[0])
    for args in (['--plates', '3'], ['--plates', '0'], ['--plates', '1,1'],
                 ['--plates', '1,'], ['--plates', ''], ['--threshold', '0'],
                 ['--threshold', '-5'], ['--threshold', 'x'], ['--threshold', 'inf']):
        expect_error(tool, ['export', path, os.path.join(work, 'x.mot')] + args, 2)
    for args in (['--analog', '--plates', '1'], ['--threshold', '20']):
        target = 'x.csv' if args[0] != '--analog' else 'x.mot'
        expect_error(tool, ['export', path, os.path.join(work, target)] + args, 2)
    expect_error(tool, ['export', path, os.path.join(work, 'x.trc'), '--plates', '1'], 2)


def test_mot_forces(tool, golden, work):
    plates = forcestest.plates_for_synth()
    frames, spf = 5, 3
    path = os.path.join(work, 'plates.c3d')
    forcestest.make_file(path, plates, forcestest.synth_load, frames, spf)
    out = os.path.join(work, 'plates.mot')
    if expect_silent(tool, ['export', path, out]):
        head = ''.join(read_text(out).splitlines(True)[:7])
        with open(os.path.join(golden, 'export-mot-forces-header.txt')) as fh:
            if head != fh.read():
                fail('export plates.mot: header differs from '
                     'tests/golden/export-mot-forces-header.txt: %r' % head)
    # default: m and N m; --units mm; rotations
    check_mot_forces(tool, path, work, plates, frames, spf, [], 0.001, ['x', 'y', 'z'])
    check_mot_forces(tool, path, work, plates, frames, spf, ['--units', 'mm'], 1.0,
                     ['x', 'y', 'z'])
    check_mot_forces(tool, path, work, plates, frames, spf, ['--rotate', 'zup-to-yup'],
                     0.001, ['x', 'z', '-y'])
    check_mot_forces(tool, path, work, plates, frames, spf,
                     ['--rotate', 'y,z,x', '--format', 'sto'], 0.001, ['y', 'z', 'x'])
    # --plates: the second plate alone (unprefixed), both in reverse order;
    # --threshold 600 N: samples between 10 and 600 N written as unloaded
    check_mot_forces(tool, path, work, plates, frames, spf, ['--plates', '2'], 0.001,
                     ['x', 'y', 'z'], select=[1])
    check_mot_forces(tool, path, work, plates, frames, spf, ['--plates', '2,1'], 0.001,
                     ['x', 'y', 'z'], select=[1, 0])
    check_mot_forces(tool, path, work, plates, frames, spf, ['--threshold', '600'], 0.001,
                     ['x', 'y', 'z'], threshold=600.0)
    check_plate_options(tool, path, work, plates, frames, spf)
    # --rate point: one row per frame, the frame's outputs averaged by the
    # library (c3dtool forces --point-rate --si), rotated here
    out = os.path.join(work, 'frames.mot')
    if expect_silent(tool, ['export', path, out, '--rate', 'point', '--rotate', 'zup-to-yup',
                        '--frames', '2:4']):
        _, _, columns, rows = read_storage(out)
        rc, text, _ = run(tool, ['forces', path, '--point-rate', '--si'])
        header, csv_rows = parse_csv(text)
        csv_rows = csv_rows[1:4]
        if len(rows) != 3:
            fail('export --rate point --frames 2:4: %d rows' % len(rows))
        for r, c in zip(rows, csv_rows):
            v = {h: number(x) for h, x in zip(header, c)}
            want = [v['time']]
            torques = []
            for k in range(len(plates)):
                pre = 'FP%d_' % (k + 1)
                if v[pre + 'copx'] is None:
                    want += [0.0] * 6
                    torques += [0.0] * 3
                    continue
                want += rotate(['x', 'z', '-y'], [v[pre + a] for a in ('fx', 'fy', 'fz')])
                want += rotate(['x', 'z', '-y'], [v[pre + a] for a in ('copx', 'copy', 'copz')])
                n = [-plates[k]['R'][i][2] for i in range(3)]
                torques += rotate(['x', 'z', '-y'], [v[pre + 'tz'] * n[i] for i in range(3)])
            want += torques
            if any(abs(g - w) > 1e-6 * max(1.0, abs(w)) for g, w in zip(r, want)):
                fail('export --rate point: row %r, wanted %r' % (r, want))
                break
    # CSV --forces without rotation and units: c3dtool forces, byte for byte
    out = os.path.join(work, 'plates.csv')
    if expect_silent(tool, ['export', path, out, '--forces']):
        rc, text, _ = run(tool, ['forces', path])
        if read_text(out) != text:
            fail('export --forces CSV differs from c3dtool forces')
    # with --rotate and --units m: force, moment, CoP rotated, tz kept
    if expect_silent(tool, ['export', path, out, '--forces', '--rotate', 'zup-to-yup',
                        '--units', 'm']):
        header, rows = parse_csv(read_text(out))
        rc, text, _ = run(tool, ['forces', path, '--si'])
        _, ref = parse_csv(text)
        for r, c in zip(rows, ref):
            got = [number(x) for x in r]
            base = [number(x) for x in c]
            want = base[:2]
            for k in range(len(plates)):
                b = base[2 + 10 * k:12 + 10 * k]
                for part in (b[0:3], b[3:6], b[6:9]):
                    want += part if part[0] is None else rotate(['x', 'z', '-y'], part)
                want.append(b[9])
            if not all(close(g, w, 2 * F32 * max(1.0, abs(w)) if w is not None else 0)
                       for g, w in zip(got, want)):
                fail('export --forces --rotate --units m: %r, wanted %r' % (got, want))
                break
    # MOT of a file without plates: one error line, nothing written
    return path


def test_csv_json(tool, examples, work):
    path = examples[('intel', 'int')]
    out = os.path.join(work, 'example.csv')
    for extra, ref in ((['--frames', '3:5', '--points', 'LHEE,1'],
                        ['points', path, '--frames', '3:5', '--points', 'LHEE,1']),
                       ([], ['points', path]),
                       (['--analog'], ['analog', path]),
                       (['--analog', '--channels', 'emg1,1'],
                        ['analog', path, '--channels', 'emg1,1'])):
        if expect_silent(tool, ['export', path, out] + extra):
            rc, text, _ = run(tool, ref)
            if read_text(out) != text:
                fail('export %s differs from c3dtool %s' % (' '.join(extra), ' '.join(ref)))
    if expect_silent(tool, ['export', path, out, '--units', 'm', '--rotate', 'zup-to-yup']):
        header, rows = parse_csv(read_text(out))
        for f, r in enumerate(rows):
            for p in range(3):
                want = example_point(p, f)
                want = [None] * 3 if want is None else \
                    rotate(['x', 'z', '-y'], [c * 0.001 for c in want])
                got = [number(c) for c in r[2 + 3 * p:5 + 3 * p]]
                if not all(close(g, w, 2 * F32 * max(1e-3, abs(w)) if w is not None else 0)
                           for g, w in zip(got, want)):
                    fail('export CSV --units m --rotate: frame %d %s %r, wanted %r' % (
                        f + 1, LABELS[p], got, want))
    out = os.path.join(work, 'example.json')
    if expect_silent(tool, ['export', path, out, '--frames', '2:4', '--points', 'RASI']):
        doc = json.loads(read_text(out))
        meta = doc['metadata']
        for k, v in (('frames', 10), ('first_frame', 1), ('last_frame', 10),
                     ('point_rate', 100), ('analog_rate', 400), ('points', 3),
                     ('analog_channels', 2), ('point_units', 'mm'),
                     ('processor', 'intel'), ('storage', 'integer')):
            if meta.get(k) != v:
                fail('export JSON metadata %s = %r, wanted %r' % (k, meta.get(k), v))
        if doc['export'] != {'first_frame': 2, 'last_frame': 4, 'frames': 3,
                             'points': ['RASI'], 'channels': ['FZ1', 'EMG1']}:
            fail('export JSON selection %r' % doc['export'])
        params = {(p['group'], p['name']): p for p in doc['parameters']}
        for key, values in ((('POINT', 'LABELS'), LABELS),
                            (('ANALOG', 'SCALE'), [2.0, 0.001]),
                            (('ANALOG', 'OFFSET'), [0, 2048]),
                            (('EVENT', 'TIMES'), [0, 0.02, 0, 0.07]),
                            (('MANUFACTURER', 'SOFTWARE'), ['mkexample'])):
            got = params.get(key, {}).get('values')
            if got is None or len(got) != len(values) or any(
                    (g != w) if isinstance(w, str) else abs(g - w) > 1e-6
                    for g, w in zip(got, values)):
                fail('export JSON %s:%s values %r, wanted %r' % (key[0], key[1], got, values))
        p = params.get(('POINT', 'LABELS'), {})
        if p.get('type') != 'char' or p.get('dimensions') != [4, 3] or p.get('locked') is not False:
            fail('export JSON POINT:LABELS %r' % p)
        if params.get(('ANALOG', 'DESCRIPTIONS'), {}).get('values') != ['vertical force', 'emg']:
            fail('export JSON ANALOG:DESCRIPTIONS %r' % params.get(('ANALOG', 'DESCRIPTIONS')))
        rc, text, _ = run(tool, ['params', path, '--json'])
        if len(doc['parameters']) != len(json.loads(text)['parameters']):
            fail('export JSON: %d parameters, params --json %d' % (
                len(doc['parameters']), len(json.loads(text)['parameters'])))
        events = [(e['source'], e['label'], e['context'], round(e['time'], 6), e['frame'])
                  for e in doc['events']]
        if events != [('header', 'RHS1', '', 0.03, 4),
                      ('parameter', 'Foot Strike', 'Right', 0.02, 3),
                      ('parameter', 'Foot Off', 'Left', 0.07, 8)]:
            fail('export JSON events %r' % events)


def test_errors(tool, examples, plates_path, work):
    path = examples[('intel', 'int')]
    expect_error(tool, ['export', path, os.path.join(work, 'x.xyz')], 2, 'format')
    expect_error(tool, ['export', path, os.path.join(work, 'noext')], 2, 'format')
    expect_error(tool, ['export', path, os.path.join(work, 'x.trc'), '--format', 'bvh'], 2,
                 'format')
    for bad in ('x,x,z', 'x,y,-z', 'x,y', 'x,y,z,x', 'up', 'x,y,w', ''):
        expect_error(tool, ['export', path, os.path.join(work, 'x.trc'), '--rotate', bad], 2,
                     '--rotate')
    expect_error(tool, ['export', path, os.path.join(work, 'x.trc'), '--units', 'km'], 2)
    expect_error(tool, ['export', path, os.path.join(work, 'x.trc'), '--analog'], 2)
    expect_error(tool, ['export', path, os.path.join(work, 'x.csv'), '--all-points'], 2)
    expect_error(tool, ['export', path, os.path.join(work, 'x.mot'), '--forces'], 2)
    expect_error(tool, ['export', path, os.path.join(work, 'x.csv'), '--forces',
                        '--analog'], 2)
    expect_error(tool, ['export', path, os.path.join(work, 'x.mot'), '--rate', 'fast'], 2)
    expect_error(tool, ['export', path, os.path.join(work, 'x.mat'), '--mat-version', '6'],
                 2)
    expect_error(tool, ['export', path, os.path.join(work, 'x.trc'), '--points', 'NOPE'], 1,
                 "no point 'NOPE'", offset=False)
    expect_error(tool, ['export', path, os.path.join(work, 'x.csv'), '--channels', '9'], 1, offset=False)
    expect_error(tool, ['export', os.path.join(work, 'missing.c3d'),
                        os.path.join(work, 'x.trc')], 1, contains=NO_SUCH_FILE, offset=False)
    # unwritable output: no file and no temporary file left, the target untouched
    for target in (os.path.join(work, 'no-such-dir', 'x.trc'),
                   os.path.join(path, 'x.trc')):
        expect_error(tool, ['export', path, target], 1)
        if os.path.exists(target):
            fail('export to %s left a file' % target)
    folder = os.path.join(work, 'folder.trc')       # rename over a directory fails
    os.makedirs(folder, exist_ok=True)
    expect_error(tool, ['export', path, folder], 1, 'folder.trc')
    existing = os.path.join(work, 'existing.mot')
    with open(existing, 'w') as fh:
        fh.write('keep me\n')
    expect_error(tool, ['export', path, existing], 1, 'no force plates')
    with open(existing) as fh:
        if fh.read() != 'keep me\n':
            fail('a failed export changed the existing target')
    left = [n for n in os.listdir(work) if '.tmp-' in n]
    if left:
        fail('temporary files left behind: %r' % left)
    # an export replaces an existing target
    if expect_silent(tool, ['export', plates_path, existing]):
        if not read_text(existing).startswith('existing.mot\nversion=1\n'):
            fail('export did not replace the existing target')


def test_synth(tool, mkexample, golden, work):
    os.makedirs(work, exist_ok=True)
    examples = {}
    for proc, storage in ENCODINGS:
        path = os.path.join(work, 'example-%s-%s.c3d' % (proc, storage))
        if subprocess.run([mkexample, path, '--processor', proc,
                           '--storage', storage]).returncode != 0:
            print('cannot run %s' % mkexample)
            sys.exit(1)
        examples[(proc, storage)] = path
    test_trc(tool, examples, golden, work)
    test_mot_analog(tool, examples, golden, work)
    plates_path = test_mot_forces(tool, golden, work)
    test_csv_json(tool, examples, work)
    test_errors(tool, examples, plates_path, work)


# ---------------------------------------------------------------------------

def test_samples(tool, samples, work):
    if not os.path.isdir(samples):
        print('SKIP: no sample directory %s (set C3D_SAMPLES)' % samples)
        sys.exit(77)
    os.makedirs(work, exist_ok=True)
    paths = [os.path.join(samples, 'sample_10', n)
             for n in ('TYPE-2.C3D', 'TYPE-3.c3d', 'TYPE-4.C3D')]
    paths = [p for p in paths if os.path.exists(p)]
    if not paths:
        print('SKIP: sample_10 is not in %s' % samples)
        sys.exit(77)
    for path in paths:
        name = os.path.basename(path)
        out = os.path.join(work, name + '.mot')
        if not expect_silent(tool, ['export', path, out, '--rotate', 'zup-to-yup']):
            continue
        _, _, columns, rows = read_storage(out)
        rc, text, _ = run(tool, ['forces', path, '--si'])
        header, ref = parse_csv(text)
        nplates = (len(header) - 2) // 10
        if columns != plate_columns(nplates) or len(rows) != len(ref):
            fail('export %s MOT: %d columns for %d plates, %d rows for %d' % (
                name, len(columns), nplates, len(rows), len(ref)))
            continue
        loaded = 0
        for r, c in zip(rows, ref):
            v = [number(x) for x in c]
            want = [v[1]]
            for k in range(nplates):
                b = v[2 + 10 * k:12 + 10 * k]
                if b[6] is None:
                    want += [0.0] * 6
                else:
                    want += rotate(['x', 'z', '-y'], b[0:3]) + rotate(['x', 'z', '-y'], b[6:9])
                    loaded += 1
            got = r[:1 + 6 * nplates]
            if any(abs(g - w) > 1e-6 * max(1.0, abs(w)) for g, w in zip(got, want)):
                fail('export %s MOT: row %r, wanted %r' % (name, got, want))
                break
            # the torque: free moment along the normal, so |torque| = |tz|
            for k in range(nplates):
                t = r[1 + 6 * nplates + 3 * k:4 + 6 * nplates + 3 * k]
                tz = v[11 + 10 * k] or 0.0
                if abs(math.sqrt(sum(x * x for x in t)) - abs(tz)) > 1e-6 * max(1.0, abs(tz)):
                    fail('export %s MOT: torque %r, free moment %r' % (name, t, tz))
                    break
        if loaded == 0:
            fail('export %s MOT: no loaded plate sample' % name)
        # the markers in m, Y up, against c3dtool points
        out = os.path.join(work, name + '.trc')
        if not expect_silent(tool, ['export', path, out, '--units', 'm', '--rotate',
                                'zup-to-yup']):
            continue
        meta, labels, rows = read_trc(out)
        rc, text, _ = run(tool, ['points', path])
        header, ref = parse_csv(text)
        if meta.get('Units') != 'm' or len(labels) * 3 + 2 != len(header) or \
                len(rows) != len(ref):
            fail('export %s TRC: %r, %d labels, %d rows' % (name, meta, len(labels), len(rows)))
            continue
        for (frame, time, markers), c in zip(rows, ref):
            v = [number(x) for x in c]
            if str(frame) != c[0] or abs(time - v[1]) > F32 * max(1.0, abs(v[1])):
                fail('export %s TRC: frame %d time %r, points %r' % (name, frame, time, c[:2]))
                break
            for m, k in zip(markers, range(len(labels))):
                p = v[2 + 3 * k:5 + 3 * k]
                want = None if p[0] is None else rotate(['x', 'z', '-y'], [x * 0.001 for x in p])
                if (m is None) != (want is None) or (m is not None and any(
                        abs(g - w) > 2 * F32 * max(1e-3, abs(w)) for g, w in zip(m, want))):
                    # both sides float32 texts (of mm, then of m): two roundings
                    fail('export %s TRC: frame %d %s %r, wanted %r' % (name, frame,
                                                                     labels[k], m, want))
                    break
        print('%s: %d plates, %d TRC rows' % (name, nplates, len(rows)))
    test_kinds(tool, samples, work)


def test_kinds(tool, samples, work):
    """TRC markers only by default: a file whose POINT:ANGLES, FORCES,
    MOMENTS, POWERS and SCALARS name model outputs (sample_03)."""
    path = os.path.join(samples, 'sample_03', 'gait-pig.c3d')
    if not os.path.exists(path):
        print('sample_03/gait-pig.c3d absent: point kinds not checked')
        return
    named = set()
    for lst in ('ANGLES', 'FORCES', 'MOMENTS', 'POWERS', 'SCALARS'):
        rc, text, _ = run(tool, ['get', path, 'POINT:' + lst])
        if rc == 0:
            named |= {l.strip().upper() for l in text.split('\n') if l.strip()}
    rc, text, _ = run(tool, ['points', path, '--frames', '1:3'])
    header, ref = parse_csv(text)
    labels = [h[:-2] for h in header[2::3]]
    markers = [l for l in labels if l.upper() not in named]
    if not named or len(markers) == len(labels):
        fail('sample_03: no model outputs found in the kind lists')
        return
    out = os.path.join(work, 'kinds.trc')
    if expect_silent(tool, ['export', path, out, '--frames', '1:3']):
        _, got, _ = read_trc(out)
        if got != markers:
            fail('export gait-pig.c3d TRC: %d points %r..., wanted the %d markers' % (
                len(got), got[:3], len(markers)))
    if expect_silent(tool, ['export', path, out, '--frames', '1:3', '--all-points',
                        '--units', 'm', '--rotate', 'zup-to-yup']):
        _, got, rows = read_trc(out)
        if got != labels:
            fail('export gait-pig.c3d TRC --all-points: %d points, wanted %d' % (
                len(got), len(labels)))
            return
        # markers converted and rotated; model outputs (angles...) as stored
        for (frame, time, values), c in zip(rows, ref):
            v = [number(x) for x in c]
            for k, label in enumerate(labels):
                p = v[2 + 3 * k:5 + 3 * k]
                if p[0] is None:
                    want = None
                elif label.upper() in named:
                    want = p
                else:
                    want = rotate(['x', 'z', '-y'], [x * 0.001 for x in p])
                m = values[k]
                if (m is None) != (want is None) or (m is not None and any(
                        abs(g - w) > 2 * F32 * max(1e-3, abs(w)) for g, w in zip(m, want))):
                    fail('export gait-pig.c3d --all-points: frame %d %s %r, wanted %r' % (
                        frame, label, m, want))
                    return
    if expect_silent(tool, ['export', path, out, '--points', labels[-1] + ',' + markers[0]]):
        _, got, _ = read_trc(out)
        if got != [labels[-1], markers[0]]:
            fail('export gait-pig.c3d --points: %r' % got)
    print('sample_03 gait-pig: %d markers of %d points' % (len(markers), len(labels)))


def main(argv):
    if len(argv) == 6 and argv[1] == 'synth':
        test_synth(argv[2], argv[3], argv[4], argv[5])
    elif len(argv) == 5 and argv[1] == 'samples':
        test_samples(argv[2], os.environ.get('C3D_SAMPLES') or argv[3], argv[4])
    else:
        print(__doc__)
        return 2
    if failures:
        print('%d failure(s)' % len(failures))
        return 1
    print('all passed')
    return 0


if __name__ == '__main__':
    sys.exit(main(sys.argv))
