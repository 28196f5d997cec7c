#!/usr/bin/env python3
"""Tests of `c3dtool forces` and of the plate lines of `c3dtool info`.

    forcestest.py synth   C3DTOOL WORK_DIR
    forcestest.py samples C3DTOOL SAMPLES_DIR     (exit 77 = skipped)

synth   : C3D files written here, byte by byte (Intel, float storage), with
          a type-2 and a type-3 plate rotated and translated in the lab and
          loaded with known forces at known points plus a known free
          moment; the channels come from the plate equations.  Checks the
          exact CSV layouts (header rows, sample/frame numbering, plate
          numbering, empty cells, %.9g numbers), the values against the
          load, --plate, --point-rate, --si, the error contract, info's
          plate lines (text and JSON); truncated and byte-mutated copies
          succeed or give one error line.
samples : forces (both layouts, --point-rate) on every real sample file
          with force plates: status 0 with well-formed CSV, or exactly one
          error line; info's plate entries match FORCE_PLATFORM:USED.
"""

import csv
import io
import json
import math
import os
import re
import struct
import sys
import cliutil  # noqa: E402
from cliutil import number, NO_SUCH_FILE, FILE_ERROR, USAGE_ERROR, expect_error, expect_ok, fail, failures, run  # noqa: F401

NUMBER = re.compile(r'^-?(?:[0-9]+(?:\.[0-9]*)?|\.[0-9]+)(?:e[-+][0-9]+)?$')
LONG_HEADER = 'sample,plate,fx,fy,fz,mx,my,mz,copx,copy,copz,tz'
WARNING = re.compile(r'^c3dtool: .+: warning: [^\n]+$')
BASELINE_NOTE = re.compile(r'^c3dtool: .+: plate [0-9]+ baseline: frames [0-9]+:[0-9]+ '
                           r'\(--zero auto; [^\n]+ N unloaded\)$')
COLUMNS = ['fx', 'fy', 'fz', 'mx', 'my', 'mz', 'copx', 'copy', 'copz', 'tz']

# ---------------------------------------------------------------------------
# A small C3D writer (Intel, float storage), independent of the library.

def f32(v):
    return struct.unpack('<f', struct.pack('<f', v))[0]


class Param:
    def __init__(self, name, kind, dims, values, desc=''):
        self.name, self.kind, self.dims, self.values, self.desc = \
            name, kind, dims, values, desc

    def data(self):
        if self.kind == 'char':
            return b''.join(s.encode().ljust(self.dims[0], b' ')
                            for s in self.values)
        fmt = {'int16': '<h', 'float': '<f', 'byte': '<B'}[self.kind]
        return b''.join(struct.pack(fmt, v) for v in self.values)


def record_param(gid, p):
    name = p.name.encode()
    t = {'char': -1, 'byte': 1, 'int16': 2, 'float': 4}[p.kind]
    body = struct.pack('<bB', t, len(p.dims)) + bytes(p.dims) + p.data() + \
        bytes([len(p.desc)]) + p.desc.encode()
    return name, gid, body


def serialize(groups):
    records = []
    for gi, (gname, params) in enumerate(groups, 1):
        records.append((gname.encode(), -gi, bytes([0])))
        for p in params:
            records.append(record_param(gi, p))
    section = bytearray()
    for i, (name, gid, tail) in enumerate(records):
        offset = 0 if i == len(records) - 1 else 2 + len(tail)
        section += struct.pack('<bb', len(name), gid) + name + \
            struct.pack('<h', offset) + tail
    blocks = (4 + len(section) + 511) // 512
    block = bytes([1, 0x50, blocks, 84]) + section
    return block + bytes(blocks * 512 - len(block)), blocks


def write_c3d(path, groups, data_start_param, frames, first_frame, point_rate,
              spf, analog):
    """groups: [(name, [Param])]; data_start_param: the POINT:DATA_START
    Param (its value is filled in here); analog: [sample][channel]."""
    _, blocks = serialize(groups)
    data_start = 2 + blocks
    data_start_param.values = [data_start]
    param_block, _ = serialize(groups)
    nch = len(analog[0]) if analog else 0
    header = bytearray(512)
    header[0] = 2
    header[1] = 0x50

    def word(n, v):
        struct.pack_into('<H', header, 2 * (n - 1), v)
    word(2, 0)
    word(3, nch * spf)
    word(4, first_frame)
    word(5, first_frame + frames - 1)
    struct.pack_into('<f', header, 2 * 6, -1.0)
    word(9, data_start)
    word(10, spf)
    struct.pack_into('<f', header, 2 * 10, point_rate)
    data = bytearray()
    for s in range(frames * spf):
        data += struct.pack('<%df' % nch, *analog[s])
    data += bytes((-len(data)) % 512)
    with open(path, 'wb') as fh:
        fh.write(bytes(header) + param_block + bytes(data))


def make_file(path, plates, loads, frames, spf, first_frame=1, types=None,
              point_rate=100.0, units='mm', zero=(0, 0), channel_rows=None,
              labels=None):
    """plates: list of dicts (type, R, centre, half, origin, optional bias:
    added to each output); loads(k, s) gives (F_lab, u, v, Tn); returns the
    channel matrix.  channel_rows: CHANNEL with that many rows, each column
    that many consecutive channels (as EVaRT writes it); labels: the
    channel labels (default CH1, CH2, ...)."""
    nsamples = frames * spf
    outs = []
    for k, p in enumerate(plates):
        bias = p.get('bias', [0.0] * 8)
        outs.append([[v + b for v, b in zip(plate_outputs(p, *loads(k, s)), bias)]
                     for s in range(nsamples)])
    nch = sum(len(o[0]) for o in outs)
    analog = [[f32(v) for o in outs for v in o[s]] for s in range(nsamples)]
    rows = max(len(o[0]) for o in outs)
    channels, first = [], 1
    for o in outs:
        n = len(o[0])
        channels += list(range(first, first + n)) + [0] * (rows - n)
        first += n
    if channel_rows:
        rows = channel_rows
        channels = list(range(1, rows * len(plates) + 1))
    corners, origins = [], []
    for p in plates:
        for qx, qy in ((1, 1), (-1, 1), (-1, -1), (1, -1)):
            corners += [f32(c) for c in surface_point(p, qx * p['half'][0],
                                                      qy * p['half'][1])]
        origins += p['stored_origin']
    labels = labels or ['CH%d' % (i + 1) for i in range(nch)]
    np_ = len(plates)
    data_start = Param('DATA_START', 'int16', [], [0])
    point = [Param('USED', 'int16', [], [0]),
             Param('SCALE', 'float', [], [-1.0]),
             Param('RATE', 'float', [], [point_rate]),
             data_start,
             Param('FRAMES', 'int16', [], [frames]),
             Param('UNITS', 'char', [len(units)], [units])]
    analogp = [Param('USED', 'int16', [], [nch]),
               Param('RATE', 'float', [], [point_rate * spf]),
               Param('GEN_SCALE', 'float', [], [1.0]),
               Param('SCALE', 'float', [nch], [1.0] * nch),
               Param('OFFSET', 'int16', [nch], [0] * nch),
               Param('LABELS', 'char', [max(4, max(len(l) for l in labels)), nch], labels),
               Param('UNITS', 'char', [1, nch], ['N'] * nch)]
    fp = [Param('USED', 'int16', [], [np_]),
          Param('TYPE', 'int16', [np_], types or [p['type'] for p in plates]),
          Param('ZERO', 'int16', [2], list(zero)),
          Param('CHANNEL', 'int16', [rows, np_], channels),
          Param('CORNERS', 'float', [3, 4, np_], corners),
          Param('ORIGIN', 'float', [3, np_], origins)]
    write_c3d(path, [('POINT', point), ('ANALOG', analogp), ('FORCE_PLATFORM', fp)],
              data_start, frames, first_frame, point_rate, spf, analog)
    return analog


# ---------------------------------------------------------------------------
# Plate equations (docs/forces.md) and the expected outputs from the load.

def cross(a, b):
    return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2],
            a[0] * b[1] - a[1] * b[0]]


def rot_apply(R, v):   # R[i][k]: lab component i of plate axis k
    return [sum(R[i][k] * v[k] for k in range(3)) for i in range(3)]


def rot_apply_t(R, v):
    return [sum(R[i][k] * v[i] for i in range(3)) for k in range(3)]


def rotation_z(angle, tilt):
    c, s = math.cos(angle), math.sin(angle)
    ct, st = math.cos(tilt), math.sin(tilt)
    # plate z points into the plate (lab -Z for a level plate)
    Rx = [[1, 0, 0], [0, -1, 0], [0, 0, -1]]        # x kept, y and z flipped
    Rt = [[1, 0, 0], [0, ct, -st], [0, st, ct]]
    Rz = [[c, -s, 0], [s, c, 0], [0, 0, 1]]

    def mul(A, B):
        return [[sum(A[i][k] * B[k][j] for k in range(3)) for j in range(3)]
                for i in range(3)]
    return mul(Rz, mul(Rt, Rx))


def surface_point(p, u, v):
    w = rot_apply(p['R'], [u, v, 0])
    return [p['centre'][i] + w[i] for i in range(3)]


def origin_to_centre(p):
    o = p['origin']
    return [0, 0, o[2]] if p['type'] == 3 else list(o)


def plate_outputs(p, F_lab, u, v, Tn):
    F = rot_apply_t(p['R'], F_lab)
    r = origin_to_centre(p)
    q = [r[0] + u, r[1] + v, r[2]]
    M = cross(q, F)
    M[2] += -Tn
    if p['type'] == 2:
        return F + M
    a, b = p['origin'][0], p['origin'][1]
    S, U, V, W = F[2], M[0] / b, M[1] / a, 0.02 * F[2]
    fz = [(S + U - V + W) / 4, (S + U + V - W) / 4, (S - U + V + W) / 4,
          (S - U - V - W) / 4]
    s_ = 0.1 * F[0]
    fx12, fx34 = (F[0] - s_) / 2, (F[0] + s_) / 2
    h = (M[2] - b * s_) / a
    return [fx12, fx34, (F[1] + h) / 2, (F[1] - h) / 2] + fz


def expected(p, F_lab, u, v, Tn, length=1.0, threshold=10.0):
    P = surface_point(p, u, v)
    n = [-p['R'][i][2] for i in range(3)]
    rl = rot_apply(p['R'], origin_to_centre(p))
    O = [p['centre'][i] - rl[i] for i in range(3)]
    d = [P[i] - O[i] for i in range(3)]
    m = cross(d, F_lab)
    moment = [(m[i] + Tn * n[i]) * length for i in range(3)]
    fz = sum(F_lab[i] * p['R'][i][2] for i in range(3))
    if abs(fz) < threshold:
        cop, tz = [None] * 3, None
    else:
        cop, tz = [x * length for x in P], Tn * length
    return list(F_lab) + moment + cop + [tz]


# ---------------------------------------------------------------------------

def parse_csv(text, what):
    rows = list(csv.reader(io.StringIO(text, newline='')))
    if not rows:
        fail('%s: no output' % what)
        return [], []
    if '\r' in text:
        fail('%s: CR in output' % what)
    width = len(rows[0])
    for i, r in enumerate(rows):
        if len(r) != width:
            fail('%s: row %d has %d fields, the header %d' % (what, i + 1, len(r), width))
            break
    return rows[0], rows[1:]


def cell(text):
    if text == '':
        return None
    if not NUMBER.match(text):
        raise ValueError(text)
    return float(text)


def check_number_format(rows, what, skip=0):
    for r in rows:
        for c in r[skip:]:
            if c != '' and (not NUMBER.match(c) or number(float(c)) != c):
                fail('%s: %r is not in c3dtool\'s shortest number form' % (what, c))
                return


def close(got, want, tol):
    if want is None:
        return got is None
    return got is not None and abs(got - want) <= tol


def plates_for_synth():
    p1 = {'type': 2, 'R': rotation_z(0.5, 0.02), 'centre': [250.0, 300.0, 2.0],
          'half': [232.0, 254.0], 'origin': [1.5, -0.75, -40.0]}
    p2 = {'type': 3, 'R': rotation_z(-1.2, -0.01), 'centre': [900.0, 320.0, 0.5],
          'half': [200.0, 300.0], 'origin': [120.0, 200.0, -50.0]}
    # plate 1's ORIGIN is stored with the known sign error (positive z)
    p1['stored_origin'] = [-x for x in p1['origin']]
    p2['stored_origin'] = list(p2['origin'])
    return [p1, p2]


def synth_load(k, s):
    ph = 0.41 * s + 1.7 * k
    if k == 1 and s % 5 == 0:           # plate 2 unloaded now and then
        return [0.0, 0.0, 0.0], 0.0, 0.0, 0.0
    F = [60 * math.sin(ph), -40 * math.cos(ph), 600 + 150 * math.sin(0.6 * ph)]
    return F, 120 * math.sin(0.3 * ph), -90 * math.cos(0.2 * ph), 2500 * math.sin(ph)


def check_values(tool, path, plates, frames, spf, first_frame, extra, length):
    nsamples = frames * spf
    what = 'forces %s %s' % (os.path.basename(path), ' '.join(extra))
    out = expect_ok(tool, ['forces', path, '--layout', 'long'] + extra)
    header, rows = parse_csv(out, what)
    if ','.join(header) != LONG_HEADER:
        fail('%s: header %r' % (what, ','.join(header)))
    check_number_format(rows, what)
    point_rate = '--point-rate' in extra
    nrows = frames if point_rate else nsamples
    if len(rows) != nrows * len(plates):
        fail('%s: %d rows, wanted %d' % (what, len(rows), nrows * len(plates)))
        return
    for i, r in enumerate(rows):
        row, k = divmod(i, len(plates))
        want_number = first_frame + row if point_rate else row
        if r[0] != str(want_number) or r[1] != str(k + 1):
            fail('%s: row %d starts %s,%s, wanted %d,%d' % (what, i + 1, r[0], r[1],
                                                            want_number, k + 1))
            return
        if point_rate:
            continue  # averaged: checked against the per-sample rows below
        got = [cell(c) for c in r[2:]]
        want = expected(plates[k], *synth_load(k, row), length=length)
        scale = max(abs(x) for x in want[:6] if x is not None)
        for c, (g, w) in enumerate(zip(got, want)):
            tol = (1e-5 * scale + 1e-6) if c < 6 else (1e-3 * length if c < 9 else 0.05 * length)
            if not close(g, w, tol):
                fail('%s: sample %d plate %d %s = %r, wanted %r' % (
                    what, row, k + 1, COLUMNS[c], g, w))
                return


def test_synth(tool, work):
    os.makedirs(work, exist_ok=True)
    plates = plates_for_synth()
    frames, spf, first_frame = 5, 3, 11
    path = os.path.join(work, 'plates.c3d')
    make_file(path, plates, synth_load, frames, spf, first_frame=first_frame)

    # the values, both units
    check_values(tool, path, plates, frames, spf, first_frame, [], 1.0)
    check_values(tool, path, plates, frames, spf, first_frame, ['--si'], 0.001)
    check_values(tool, path, plates, frames, spf, first_frame, ['--point-rate'], 1.0)

    # wide = long, reshaped; the exact header; time column
    wide = expect_ok(tool, ['forces', path])
    long_ = expect_ok(tool, ['forces', path, '--layout=long'])
    wh, wrows = parse_csv(wide, 'forces wide')
    _, lrows = parse_csv(long_, 'forces long')
    want_header = ['sample', 'time'] + ['FP%d_%s' % (k, c) for k in (1, 2) for c in COLUMNS]
    if wh != want_header:
        fail('forces wide: header %r' % ','.join(wh))
    check_number_format(wrows, 'forces wide')
    # capture time: sample 0 is frame first_frame, at (first_frame - 1) / 100 s
    origin = (first_frame - 1) / 100.0
    for s, r in enumerate(wrows):
        if r[0] != str(s) or r[1] != number(origin + s / 300.0):
            fail('forces wide: row %d starts %r' % (s + 1, r[:2]))
            break
        for k in range(2):
            if r[2 + 10 * k:12 + 10 * k] != lrows[2 * s + k][2:]:
                fail('forces wide row %d plate %d differs from the long layout' % (s, k + 1))
    # empty cells where plate 2 is unloaded (sample 0, 5, ...), numbers else
    if wrows and (wrows[0][18:22] != ['', '', '', ''] or wrows[0][12] == ''):
        fail('forces wide: sample 0 of plate 2 should have empty CoP/tz and a force')
    if wrows and '' in wrows[1]:
        fail('forces wide: sample 1 has empty cells: %r' % wrows[1])

    # --plate, --point-rate numbering in wide
    out = expect_ok(tool, ['forces', path, '--plate', '2', '--point-rate'])
    h, rows = parse_csv(out, 'forces --plate 2 --point-rate')
    if h != ['sample', 'time'] + ['FP2_%s' % c for c in COLUMNS]:
        fail('forces --plate 2: header %r' % ','.join(h))
    if [r[0] for r in rows] != [str(first_frame + i) for i in range(frames)] or \
            [r[1] for r in rows] != [number(origin + i / 100.0) for i in range(frames)]:
        fail('forces --point-rate: sample/time columns %r' % [r[:2] for r in rows])
    # --point-rate = mean of the frame's samples (force and moment)
    per = [lrows[2 * s + 1][2:8] for s in range(frames * spf)]
    for i, r in enumerate(rows):
        for c in range(6):
            mean = sum(float(per[i * spf + j][c]) for j in range(spf)) / spf
            if abs(float(r[2 + c]) - mean) > 1e-5 * max(1.0, abs(mean)):
                fail('forces --point-rate frame %d %s: %s, mean of samples %r' % (
                    first_frame + i, COLUMNS[c], r[2 + c], mean))
                break
    out = expect_ok(tool, ['forces', path, '--plate=1', '--layout', 'long'])
    _, rows = parse_csv(out, 'forces --plate 1 --layout long')
    if len(rows) != frames * spf or any(r[1] != '1' for r in rows):
        fail('forces --plate 1 --layout long: %d rows, plates %r' % (
            len(rows), sorted(set(r[1] for r in rows))))

    # errors: usage (status 2) and file errors (status 1, one line)
    for args in (['--plate', '0'], ['--plate', 'x'], ['--plate', '-1'],
                 ['--plate'], ['--layout', 'tall'], ['--bogus'], ['--si=yes']):
        expect_error(tool, ['forces', path] + args, 2)
    expect_error(tool, ['forces', path, '--plate', '3'], 1, contains='no force plate 3')
    expect_error(tool, ['forces', os.path.join(work, 'missing.c3d')], 1, contains=NO_SUCH_FILE,
                 offset=False)

    bad = os.path.join(work, 'type5.c3d')
    make_file(bad, plates, synth_load, 2, 1, types=[2, 5])
    # plate 2 unusable: left out with one warning line, plate 1 computed
    out, warnings = run_warned(tool, ['forces', bad])
    if warnings != ['c3dtool: %s: warning: plate 2 skipped: plate type 5 is not '
                    'supported [FORCE_PLATFORM:TYPE]' % bad]:
        fail('forces with an unusable plate 2: warnings %r' % warnings)
    if out != expect_ok(tool, ['forces', bad, '--plate', '1']):
        fail('forces with an unusable plate 2 differs from --plate 1')
    expect_error(tool, ['forces', bad, '--plate', '2'], 1,
                 contains='no usable force plate: plate 2: plate type 5 is not supported '
                          '[FORCE_PLATFORM:TYPE]')
    out = expect_ok(tool, ['forces', bad, '--plate', '1', '--layout', 'long'])
    if len(out.strip().split('\n')) != 3:
        fail('forces --plate 1 on a file whose plate 2 is unusable: %r' % out[:200])
    furlong = os.path.join(work, 'furlong.c3d')
    make_file(furlong, plates, synth_load, 2, 1, units='fl')
    expect_error(tool, ['forces', furlong, '--si'], 1,
                 contains='no usable force plate: plate 1: POINT:UNITS')
    expect_ok(tool, ['forces', furlong])
    zero = os.path.join(work, 'zero-beyond.c3d')
    make_file(zero, plates, synth_load, 2, 1, zero=(5, 9))
    expect_error(tool, ['forces', zero], 1, contains='[FORCE_PLATFORM:ZERO]')

    # no plates: the header row only
    none = os.path.join(work, 'noplates.c3d')
    make_file(none, plates, synth_load, 2, 1)
    with open(none, 'rb') as fh:
        data = bytearray(fh.read())
    i = data.index(b'USED', data.index(b'FORCE_PLATFORM'))
    struct.pack_into('<h', data, i + 4 + 2 + 2, 0)   # name, next, type+dims -> value
    with open(none, 'wb') as fh:
        fh.write(data)
    for extra in ([], ['--layout', 'long']):  # an empty selection: an error with its reason
        expect_error(tool, ['forces', none] + extra, 1, offset=False,
                     contains='no force plates (FORCE_PLATFORM:USED is 0)')

    test_info(tool, path, bad, plates)
    test_plate_repairs(tool, work)
    test_zero(tool, work)
    test_damaged(tool, path, work)


def evart_plates():
    """Types 3, 3, 2, 2: 8 + 8 + 6 + 6 = 28 channels."""
    p1, p2 = plates_for_synth()
    plates = []
    for k, base in enumerate((p2, p2, p1, p1)):
        p = dict(base)
        p['centre'] = [base['centre'][0] + 700.0 * k, base['centre'][1], base['centre'][2]]
        plates.append(p)
    return plates


def check_long_values(tool, path, plates, numbers, args, what, tol=1e-5, rows_per_plate=2):
    """forces --layout long of `numbers` (1-based plates, in output order)
    against the load; returns the warning lines."""
    out, warnings = run_warned(tool, ['forces', path, '--layout', 'long'] + args)
    _, rows = parse_csv(out, what)
    if len(rows) != rows_per_plate * len(numbers):
        fail('%s: %d rows, wanted %d' % (what, len(rows), rows_per_plate * len(numbers)))
        return warnings
    for i, r in enumerate(rows):
        s, k = divmod(i, len(numbers))
        n = numbers[k]
        want = expected(plates[n - 1], *synth_load(n - 1, s))
        got = [cell(c) for c in r[2:]]
        if r[1] != str(n):
            fail('%s: row %d is plate %s, wanted %d' % (what, i + 1, r[1], n))
        for c, (g, w) in enumerate(zip(got, want)):
            scale = max(abs(x) for x in want[:6] if x is not None)
            t = tol * scale + 1e-6 if c < 6 else (1e-3 if c < 9 else 0.05)
            if not close(g, w, t):
                fail('%s: sample %d plate %d %s = %r, wanted %r' % (what, s, n, COLUMNS[c], g, w))
                return warnings
    return warnings


def test_plate_repairs(tool, work):
    """Issue 14 item 2 on files made here: an EVaRT-like CHANNEL, labels
    that do not confirm it, Kistler a/b stored negative, --plate lists."""
    plates = evart_plates()
    labels = ['F%dC%d' % (k + 1, j + 1) for k, n in enumerate((8, 8, 6, 6)) for j in range(n)]
    evart = os.path.join(work, 'evart.c3d')
    make_file(evart, plates, synth_load, 2, 1, channel_rows=6, labels=labels)
    # every plate on its own channels: plates 3 and 4 read ~600 N, not
    # the channels of plates 2 and 3
    check_long_values(tool, evart, plates, [1, 2, 3, 4], [], 'forces evart.c3d')
    info = expect_ok(tool, ['info', evart])
    if 'FORCE_PLATFORM:CHANNEL has 6 rows, fewer than the plate types need; the 4 ' \
            "plates' outputs laid end to end from channel 1 (28 channels)" not in info:
        fail('info evart.c3d: no CHANNEL diagnostic: %r' % info[-800:])
    for k, chans in enumerate(('1,2,3,4,5,6,7,8', '9,10,11,12,13,14,15,16',
                               '17,18,19,20,21,22', '23,24,25,26,27,28')):
        if 'plate: %d type %d channels %s ' % (k + 1, plates[k]['type'], chans) not in info:
            fail('info evart.c3d: plate %d channels, wanted %s' % (k + 1, chans))

    # labels that name no plate: plates 1 and 2 skipped, 3 and 4 computed
    plain = os.path.join(work, 'evart-plain.c3d')
    make_file(plain, plates, synth_load, 2, 1, channel_rows=6)
    out, warnings = run_warned(tool, ['forces', plain])
    want = ['c3dtool: %s: warning: plate %d skipped: first dimension is smaller than the '
            "plate type's output count [FORCE_PLATFORM:CHANNEL]" % (plain, k) for k in (1, 2)]
    if [w for w in warnings if 'skipped' in w] != want:
        fail('forces evart-plain.c3d: warnings %r' % warnings)
    header = out.split('\n', 1)[0].split(',')
    if header != ['sample', 'time'] + ['FP%d_%s' % (k, c) for k in (3, 4) for c in COLUMNS]:
        fail('forces evart-plain.c3d: header %r' % header)
    expect_error(tool, ['forces', plain, '--plate', '1,2'], 1,
                 contains='no usable force plate: plate 1: first dimension is smaller than '
                          "the plate type's output count [FORCE_PLATFORM:CHANNEL]; plate 2: ")
    for target, extra in (('plain.mot', []), ('plain.csv', ['--forces'])):
        rc, _, err = run(tool, ['export', plain, os.path.join(work, target)] + extra)
        if rc != 0 or err.count('warning: plate') != 2:
            fail('export %s with plates 1-2 unusable: status %d %r' % (target, rc, err))
    rc, _, err = run(tool, ['plot', plain, '-o', os.path.join(work, 'plain.svg'), '--forces'])
    svg = read_file(os.path.join(work, 'plain.svg')) if rc == 0 else ''
    if rc != 0 or err.count('warning: plate') != 2 or 'Plate 3 force' not in svg or \
            'Plate 1 force' in svg:
        fail('plot --forces with plates 1-2 unusable: status %d %r' % (rc, err))

    # Kistler a, b stored negative: |a|, |b|, the same values as stored positive
    kistler = [dict(p) for p in plates_for_synth()]
    kistler[1]['stored_origin'] = [-120.0, -200.0, -50.0]
    kpath = os.path.join(work, 'kistler-negative.c3d')
    make_file(kpath, kistler, synth_load, 4, 2)
    # the CoP as with a, b positive (a negative sign would mirror it)
    check_long_values(tool, kpath, kistler, [1, 2], [], 'forces kistler-negative.c3d',
                      rows_per_plate=8)
    info = expect_ok(tool, ['info', kpath])
    if 'FORCE_PLATFORM:ORIGIN of plate 2 (type 3) has a negative sensor offset ' \
            '(a -120, b -200); |a| 120, |b| 200 used' not in info or \
            'origin 120,200,-50' not in info:
        fail('info kistler-negative.c3d: %r' % info[-600:])

    # --plate lists, in the order given
    path = os.path.join(work, 'plates.c3d')
    out = expect_ok(tool, ['forces', path, '--plate', '2,1'])
    h, rows = parse_csv(out, 'forces --plate 2,1')
    if h != ['sample', 'time'] + ['FP%d_%s' % (k, c) for k in (2, 1) for c in COLUMNS]:
        fail('forces --plate 2,1: header %r' % h)
    one = parse_csv(expect_ok(tool, ['forces', path, '--plate', '1']), '--plate 1')[1]
    two = parse_csv(expect_ok(tool, ['forces', path, '--plate', '2']), '--plate 2')[1]
    if [r[2:12] for r in rows] != [r[2:] for r in two] or \
            [r[12:] for r in rows] != [r[2:] for r in one]:
        fail('forces --plate 2,1: columns differ from --plate 2 and --plate 1')
    for bad in ('1,1', '1,', ',1', '1;2', '0,1'):
        expect_error(tool, ['forces', path, '--plate', bad], 2)
    expect_error(tool, ['forces', path, '--plate', '1,3'], 1, contains='no force plate 3')


def rest_load(k, s):
    """Frames of 2 samples: unloaded frames 1-12 (noise 2 N) and 29-40
    (noise 0.2 N), loaded 13-28."""
    frame = s // 2
    if 12 <= frame < 28:
        return synth_load(0, s)
    noise = ((s * 7) % 5 / 2.0 - 1.0) * (2.0 if frame < 12 else 0.2)
    return [0.0, 0.0, noise], 0.0, 0.0, 0.0


def test_zero(tool, work):
    """Issue 14 item 3: ZERO 0,0 and a type-2 plate reading (25, 22, -71) N
    in plate axes while unloaded."""
    plate = plates_for_synth()[0]
    plate['bias'] = [25.0, 22.0, -71.0, 0.0, 0.0, 0.0]
    plates = [plate]
    path = os.path.join(work, 'zero00.c3d')
    make_file(path, plates, rest_load, 40, 2, zero=(0, 0))
    offset = rot_apply(plate['R'], [25.0, 22.0, -71.0])

    def rows_of(args):
        out, warnings = run_warned(tool, ['forces', path, '--layout', 'long'] + args)
        return [[cell(c) for c in r[2:]] for r in parse_csv(out, 'forces ' + ' '.join(args))[1]], \
            warnings

    # no baseline: the offset in every sample, and one warning naming the plate
    rows, warnings = rows_of([])
    w = [l for l in warnings if 'unloaded' in l]
    if len(w) != 1 or not re.match(
            r'^c3dtool: .+: warning: plate 1 reads 71 N unloaded \(frames (\d+):(\d+)\) and '
            r'FORCE_PLATFORM:ZERO is 0,0: no baseline removed \(see --zero\)$', w[0]):
        fail('forces zero00.c3d: warnings %r' % warnings)
    F, u, v, Tn = rest_load(0, 70)
    if not all(close(rows[70][i], F[i] + offset[i], 0.25) for i in range(3)):
        fail('forces zero00.c3d sample 70: force %r, wanted load + offset' % rows[70][:3])

    # --zero auto: the quiet window at the end, reported; the load comes back
    rows, warnings = rows_of(['--zero', 'auto'])
    m = [re.match(r'^c3dtool: .+: plate 1 baseline: frames (\d+):(\d+) \(--zero auto; 71 N '
                  r'unloaded\)$', l) for l in run(tool, ['forces', path, '--zero', 'auto'])[2]
         .splitlines()]
    m = [x for x in m if x]
    if len(m) != 1 or not (29 <= int(m[0].group(1)) and int(m[0].group(2)) <= 40 and
                           int(m[0].group(2)) - int(m[0].group(1)) == 9):
        fail('forces --zero auto: report %r' % run(tool, ['forces', path, '--zero', 'auto'])[2])
    for s_ in (0, 30, 40, 79):
        F, u, v, Tn = rest_load(0, s_)
        want = expected(plate, F, u, v, Tn)
        if not all(close(rows[s_][i], want[i], 0.25) for i in range(3)) or \
                (want[6] is not None and not close(rows[s_][6], want[6], 1.0)) or \
                (want[6] is None and rows[s_][6] is not None):
            fail('forces --zero auto sample %d: %r, wanted %r' % (s_, rows[s_], want))
    if any('unloaded (frames' in l for l in warnings):
        fail('forces --zero auto: the no-baseline warning is given: %r' % warnings)

    # --zero A:B in the file's numbering (a file starting at frame 101)
    late = os.path.join(work, 'zero00-101.c3d')
    make_file(late, plates, rest_load, 40, 2, zero=(0, 0), first_frame=101)
    out, warnings = run_warned(tool, ['forces', late, '--zero', '130:139', '--layout', 'long'])
    frames_ = [[cell(c) for c in r[2:]] for r in parse_csv(out, '--zero 130:139')[1]]
    if warnings or not all(close(frames_[50][i], rest_load(0, 50)[0][i], 0.25) for i in range(3)):
        fail('forces --zero 130:139: %r %r' % (warnings, frames_[50][:3]))
    out = expect_ok(tool, ['forces', late, '--zero', '101:110', '--layout', 'long'])
    r = [cell(c) for c in parse_csv(out, '--zero 101:110')[1][50][2:5]]
    if not all(close(r[i], rest_load(0, 50)[0][i], 2.5) for i in range(3)):
        fail('forces --zero 101:110 sample 50: %r' % r)
    expect_error(tool, ['forces', late, '--zero', '1:10'], 1,
                 contains="--zero 1:10 is outside the file's frames 101:140")
    expect_error(tool, ['forces', late, '--zero', '135:141'], 1, contains='outside')
    for bad in ('5', 'auto2', '10:5', ':5', '5:', '0:5', 'a:b', ''):
        expect_error(tool, ['forces', path, '--zero', bad], 2)
    # no window: 5 frames at 100 Hz are shorter than 0.1 s; a plate loaded
    # throughout (600 +- 150 N over 40 frames) cannot be told from an offset
    short = os.path.join(work, 'plates.c3d')
    expect_error(tool, ['forces', short, '--zero', 'auto'], 1,
                 contains='no usable force plate: plate 1: the trial is shorter than the 0.1 s '
                          'baseline window; plate 2: the trial is shorter')
    loaded = os.path.join(work, 'loaded.c3d')
    make_file(loaded, plates, lambda k, s_: synth_load(0, s_), 40, 2)
    expect_error(tool, ['forces', loaded, '--zero', 'auto'], 1,
                 contains='plate 1: no unloaded baseline window: the plate is loaded '
                          'throughout the trial')
    if run_warned(tool, ['forces', loaded])[1]:
        fail('forces loaded.c3d: a no-baseline warning for a plate loaded throughout')

    # export and plot take the same option, with the same values
    csv_path = os.path.join(work, 'zero.csv')
    rc, _, err = run(tool, ['export', path, csv_path, '--forces', '--zero', 'auto'])
    if rc != 0 or 'plate 1 baseline: frames' not in err:
        fail('export --forces --zero auto: status %d %r' % (rc, err))
    else:
        exp = parse_csv(read_file(csv_path), 'export --zero auto')[1]
        fz = [r[2:] for r in parse_csv(run(tool, ['forces', path, '--zero', 'auto'])[1],
                                       'forces --zero auto')[1]]
        if [r[2:12] for r in exp] != [r[:10] for r in fz]:
            fail('export --forces --zero auto differs from forces --zero auto')
    rc, _, err = run(tool, ['export', path, os.path.join(work, 'zero.mot'), '--zero', '1:10'])
    if rc != 0 or 'warning' in err:
        fail('export mot --zero 1:10: status %d %r' % (rc, err))
    expect_error(tool, ['export', path, os.path.join(work, 'x.trc'), '--zero', 'auto'], 2)
    svg = os.path.join(work, 'zero.svg')
    rc, _, err = run(tool, ['plot', path, '-o', svg, '--forces', '--zero', 'auto'])
    if rc != 0 or 'plate 1 baseline: frames' not in err:
        fail('plot --forces --zero auto: status %d %r' % (rc, err))
    expect_error(tool, ['plot', path, '-o', svg, '--zero', 'auto'], 2)


def read_file(path):
    with open(path, encoding='utf-8') as fh:
        return fh.read()


def test_damaged(tool, path, work):
    """Truncated copies and byte mutations of the parameter section: forces
    and info either succeed or print one error line; never a crash."""
    import random
    with open(path, 'rb') as fh:
        data = fh.read()
    rng = random.Random(1234)
    variants = [data[:n] for n in (600, 1024, 1500, 2000, len(data) - 700)]
    for _ in range(100):
        b = bytearray(data)
        for _ in range(rng.randint(1, 4)):
            b[rng.randrange(512, 1536)] = rng.randrange(256)
        variants.append(bytes(b))
    damaged = os.path.join(work, 'damaged.c3d')
    for i, v in enumerate(variants):
        with open(damaged, 'wb') as fh:
            fh.write(v)
        for args in (['forces', damaged], ['forces', damaged, '--point-rate', '--layout', 'long'],
                     ['info', damaged], ['info', damaged, '--json']):
            rc, out, err = run(tool, args)
            if check_outcome('c3dtool %s (variant %d)' % (' '.join(args), i), damaged, rc, err) \
                    and rc == 0 and '--json' in args:
                try:
                    json.loads(out)
                except ValueError as e:
                    fail('info --json on variant %d: invalid JSON: %s' % (i, e))


def g9(v):
    """c3dtool's number text (the shortest that reads back as float32)."""
    return number(v)


def test_info(tool, path, bad, plates):
    out = expect_ok(tool, ['info', path])
    lines = out.rstrip('\n').split('\n')
    keys = [l.split(':', 1)[0] for l in lines]
    if keys[:18] != ['processor', 'storage', 'analog_format', 'frames',
                     'frames_declared', 'first_frame', 'last_frame', 'point_rate',
                     'analog_rate', 'points', 'analog_channels', 'samples_per_frame',
                     'events', 'force_plates', 'point_scale', 'gen_scale',
                     'point_units', 'diagnostics']:
        fail('info: the summary keys changed: %r' % keys[:18])
    plate_lines = [l for l in lines if l.startswith('plate: ')]
    if lines[-len(plate_lines):] != plate_lines or len(plate_lines) != 2:
        fail('info: wanted two plate lines at the end, got %r' % lines[-3:])
        return
    want = []
    first = 1
    for k, p in enumerate(plates):
        n = 6 if p['type'] == 2 else 8
        corners = ' '.join(','.join(g9(f32(c)) for c in surface_point(p, qx * p['half'][0], qy * p['half'][1]))
                           for qx, qy in ((1, 1), (-1, 1), (-1, -1), (1, -1)))
        line = 'plate: %d type %d channels %s corners %s origin %s' % (
            k + 1, p['type'], ','.join(str(c) for c in range(first, first + n)), corners,
            ','.join(g9(f32(o)) for o in p['origin']))
        if p['stored_origin'][2] > 0:
            line += ' origin_repaired'
        want.append(line)
        first += n
    for got, w in zip(plate_lines, want):
        if got != w:
            fail('info plate line:\n  got  %r\n  want %r' % (got, w))
    doc = json.loads(expect_ok(tool, ['info', path, '--json']))
    if list(doc)[-2:] != ['diagnostics', 'plates'] or len(doc['plates']) != 2:
        fail('info --json: wanted "plates" after "diagnostics": %r' % list(doc)[-3:])
    else:
        p1 = doc['plates'][0]
        if (p1['plate'] != 1 or p1['type'] != 2 or p1['channels'] != [1, 2, 3, 4, 5, 6] or
                len(p1['corners']) != 4 or p1['origin_repaired'] is not True or
                doc['plates'][1]['origin_repaired'] is not False):
            fail('info --json plate 1: %r' % p1)
    out = expect_ok(tool, ['info', bad])
    if 'plate: 2 unusable: plate type 5 is not supported [FORCE_PLATFORM:TYPE]\n' not in out:
        fail('info on a type-5 plate: %r' % out[-200:])
    doc = json.loads(expect_ok(tool, ['info', bad, '--json']))
    if doc['plates'][1] != {'plate': 2, 'error': 'plate type 5 is not supported',
                            'param': 'FORCE_PLATFORM:TYPE'}:
        fail('info --json on a type-5 plate: %r' % doc['plates'][1])


# ---------------------------------------------------------------------------

def run_warned(tool, args):
    """stdout and the warning lines of a run that must succeed with
    nothing but warning lines on stderr."""
    rc, out, err = run(tool, args)
    lines = [l for l in err.splitlines() if not BASELINE_NOTE.match(l)]
    if rc != 0 or any(not WARNING.match(l) for l in lines):
        fail('c3dtool %s: status %d, stderr %r' % (' '.join(args), rc, err[:500]))
    return out, lines


def check_outcome(what, path, rc, err):
    if rc == 0 and all(l.startswith('c3dtool: %s: warning: ' % path)
                       for l in err.splitlines()):
        return True
    lines = err.split('\n')
    if (rc == 1 and len(lines) == 2 and lines[1] == '' and
            (FILE_ERROR.match(lines[0]) or lines[0].endswith(': no force plates '
                                                              '(FORCE_PLATFORM:USED is 0)')) and
            lines[0].startswith('c3dtool: %s: ' % path)):
        return True
    fail('%s: status %d, stderr %r' % (what, rc, err[:500]))
    return False


def test_samples(tool, samples):
    if not os.path.isdir(samples):
        print('SKIP: no sample directory %s (set C3D_SAMPLES)' % samples)
        sys.exit(77)
    paths = cliutil.sample_files(samples)
    runs = 0
    for path in paths:
        rc, out, err = run(tool, ['info', path, '--json'])
        if rc != 0:
            continue
        doc = json.loads(out)
        if len(doc.get('plates', [])) != doc['force_plates']:
            fail('info --json %s: %d plate entries, force_plates %d' % (
                path, len(doc.get('plates', [])), doc['force_plates']))
        rc, out, _ = run(tool, ['info', path])
        if sum(1 for l in out.split('\n') if l.startswith('plate: ')) != doc['force_plates']:
            fail('info %s: plate lines do not match force_plates' % path)
        if doc['force_plates'] == 0:
            continue
        for extra in ([], ['--layout', 'long'], ['--point-rate']):
            args = ['forces', path] + extra
            rc, out, err = run(tool, args)
            runs += 1
            if not check_outcome('c3dtool ' + ' '.join(args), path, rc, err) or rc != 0:
                continue
            header, rows = parse_csv(out, 'c3dtool ' + ' '.join(args))
            check_number_format(rows, 'c3dtool ' + ' '.join(args))
            if extra == ['--layout', 'long'] and ','.join(header) != LONG_HEADER:
                fail('%s: long header %r' % (path, header))
    print('%d sample files, %d forces runs' % (len(paths), runs))


def main(argv):
    if len(argv) == 4 and argv[1] == 'synth':
        test_synth(argv[2], argv[3])
    elif len(argv) == 4 and argv[1] == 'samples':
        test_samples(argv[2], os.environ.get('C3D_SAMPLES') or argv[3])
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
