#!/usr/bin/env python3
"""Tests of `c3dtool rotations` and of the rotation lines of `c3dtool info`.

    rotationstest.py C3DTOOL WORK_DIR

C3D files written here byte by byte (Intel, float storage, spec sections
2-5 and 7.9): 3 point frames at 100 Hz, one point, and a ROTATION block of
2 segments at 200 Hz (RATIO 2, 6 rotation frames) after the point data,
with one invalid pose (reliability -1, NaN values).  Checks the pinned long
header, the wide header, frame numbering, --frames, every value against the
float32 the file holds, empty fields for the invalid pose, a file without
rotations, info's text and JSON lines, a conversion to DEC and MIPS read
back, and the usage errors.
"""

import csv
import io
import json
import math
import os
import struct
import subprocess
import sys

LONG_HEADER = ('frame,segment,label,r11,r21,r31,r12,r22,r32,r13,r23,r33,'
               'tx,ty,tz,reliability')
FIELDS = ['r11', 'r21', 'r31', 'r12', 'r22', 'r32', 'r13', 'r23', 'r33',
          'tx', 'ty', 'tz']
COLUMN_MAJOR = [0, 1, 2, 4, 5, 6, 8, 9, 10, 12, 13, 14]
LABELS = ['PELVIS', 'THIGH']
POINT_FRAMES, RATIO, SEGMENTS = 3, 2, 2

failures = []


def check(cond, msg):
    if not cond:
        failures.append(msg)
        print('FAIL: ' + msg)


def f32(v):
    return struct.unpack('<f', struct.pack('<f', v))[0]


def invalid(fr, s):
    return fr == 3 and s == 1


def pose(fr, s):
    """Column-major 4x4: a turn about z and a translation (float32)."""
    a = 0.1 * (fr + 1) + 0.7 * s
    c, n = math.cos(a), math.sin(a)
    m = [c, n, 0, 0, -n, c, 0, 0, 0, 0, 1, 0,
         12.5 * fr + s, -3.25 * fr - 1, 900 + 0.5 * s, 1]
    return [f32(v) for v in m]


def reliability(fr, s):
    return -1.0 if invalid(fr, s) else f32(0.125 * fr + s)


# ---- a C3D file, byte by byte --------------------------------------------

def record(name, gid, body, last=False):
    """A group (gid < 0) or parameter record; body follows the next word."""
    name = name.encode()
    nxt = 0 if last else 2 + len(body)
    return struct.pack('<bb', len(name), gid) + name + struct.pack('<h', nxt) + body


def group(name, gid, last=False):
    return record(name, -gid, b'\x00', last)


def param(name, gid, type_, dims, data, last=False):
    body = struct.pack('<bB', type_, len(dims)) + bytes(dims) + data + b'\x00'
    return record(name, gid, body, last)


def i16(v):
    return struct.pack('<h', v)


def flt(v):
    return struct.pack('<f', v)


def chars(items):
    width = max(len(x) for x in items)
    return [width, len(items)], b''.join(x.ljust(width).encode() for x in items)


def build(path, with_rotations=True):
    param_block, data_block = 2, 3
    data = b''
    for fr in range(POINT_FRAMES):
        data += struct.pack('<4f', 10.0 + fr, 20.0, 30.0, 0.0)
    data_blocks = (len(data) + 511) // 512
    rot_block = data_block + data_blocks
    recs = [group('POINT', 1),
            param('USED', 1, 2, [], i16(1)),
            param('SCALE', 1, 4, [], flt(-1.0)),
            param('RATE', 1, 4, [], flt(100.0)),
            param('DATA_START', 1, 2, [], i16(data_block)),
            param('FRAMES', 1, 2, [], i16(POINT_FRAMES))]
    dims, text = chars(['M1'])
    recs.append(param('LABELS', 1, -1, dims, text))
    recs += [group('ANALOG', 2), param('USED', 2, 2, [], i16(0))]
    if with_rotations:
        dims, text = chars(LABELS)
        recs += [group('ROTATION', 3),
                 param('USED', 3, 2, [], i16(SEGMENTS)),
                 param('DATA_START', 3, 2, [], i16(rot_block)),
                 param('RATE', 3, 4, [], flt(100.0 * RATIO)),
                 param('RATIO', 3, 2, [], i16(RATIO)),
                 param('FRAMES', 3, 2, [], i16(POINT_FRAMES * RATIO)),
                 param('LABELS', 3, -1, dims, text)]
    last = recs[-1]
    recs[-1] = last[:2 + last[0]] + b'\x00\x00' + last[4 + last[0]:]
    section = bytes([1, 0x50, 1, 84]) + b''.join(recs)
    assert len(section) <= 512
    section = section.ljust(512, b'\x00')
    header = bytearray(512)
    header[0], header[1] = param_block, 0x50
    struct.pack_into('<HHHHH', header, 2, 1, 0, 1, POINT_FRAMES, 0)
    struct.pack_into('<f', header, 12, -1.0)
    struct.pack_into('<HH', header, 16, data_block, 0)
    struct.pack_into('<f', header, 20, 100.0)
    blob = bytes(header) + section + data.ljust(512 * data_blocks, b'\x00')
    if with_rotations:
        rot = b''
        for fr in range(POINT_FRAMES * RATIO):
            for s in range(SEGMENTS):
                m = [math.nan] * 16 if invalid(fr, s) else pose(fr, s)
                rot += struct.pack('<17f', *m, reliability(fr, s))
        blob += rot.ljust((len(rot) + 511) // 512 * 512, b'\x00')
    with open(path, 'wb') as fh:
        fh.write(blob)


# ---- running the tool ------------------------------------------------------

def run(tool, *args):
    p = subprocess.run([tool] + list(args), capture_output=True, text=True)
    return p.returncode, p.stdout, p.stderr


def same(text, value):
    """%.9g text read back as float32 gives the stored float exactly."""
    return text != '' and f32(float(text)) == value


def check_long(out, frames, what):
    lines = out.splitlines()
    check(lines and lines[0] == LONG_HEADER, what + ': long header ' + repr(lines[:1]))
    rows = list(csv.reader(io.StringIO(out)))[1:]
    want = [(fr, s) for fr in frames for s in range(SEGMENTS)]
    check(len(rows) == len(want), '%s: %d rows, expected %d' % (what, len(rows), len(want)))
    for row, (fr, s) in zip(rows, want):
        check(len(row) == 16, what + ': row width %d' % len(row))
        check(row[0] == str(fr + 1) and row[1] == str(s + 1) and row[2] == LABELS[s],
              '%s: frame/segment/label %r' % (what, row[:3]))
        check(same(row[15], reliability(fr, s)), '%s: reliability %r' % (what, row[15]))
        if invalid(fr, s):
            check(all(v == '' for v in row[3:15]), what + ': invalid pose has values')
            continue
        m = pose(fr, s)
        for i, k in enumerate(COLUMN_MAJOR):
            check(same(row[3 + i], m[k]),
                  '%s: frame %d segment %d %s = %r, expected %.9g' %
                  (what, fr, s, FIELDS[i], row[3 + i], m[k]))


def main():
    if len(sys.argv) != 3:
        print(__doc__)
        return 2
    tool, work = sys.argv[1], sys.argv[2]
    os.makedirs(work, exist_ok=True)
    path = os.path.join(work, 'rotations.c3d')
    plain = os.path.join(work, 'no-rotations.c3d')
    build(path)
    build(plain, with_rotations=False)
    all_frames = range(POINT_FRAMES * RATIO)

    rc, out, err = run(tool, 'rotations', path, '--layout', 'long')
    check(rc == 0 and err == '', 'long: status %d %r' % (rc, err))
    check_long(out, all_frames, 'long')

    rc, out, err = run(tool, 'rotations', path, '--layout', 'long', '--frames', '2:3')
    check(rc == 0, '--frames: status %d' % rc)
    check_long(out, [1, 2], '--frames 2:3')
    rc, out, err = run(tool, 'rotations', path, '--layout', 'long', '--frames', '6:')
    check_long(out, [5], '--frames 6:')

    rc, out, err = run(tool, 'rotations', path)
    rows = list(csv.reader(io.StringIO(out)))
    want = ['frame'] + ['%s_%s' % (lab, c) for lab in LABELS for c in FIELDS + ['reliability']]
    check(rc == 0 and rows and rows[0] == want, 'wide header %r' % (rows[:1],))
    check(len(rows) == 1 + len(all_frames), 'wide: %d rows' % len(rows))
    for fr, row in zip(all_frames, rows[1:]):
        check(row[0] == str(fr + 1), 'wide frame %r' % row[0])
        for s in range(SEGMENTS):
            cells = row[1 + 13 * s:14 + 13 * s]
            check(same(cells[12], reliability(fr, s)), 'wide reliability')
            if not invalid(fr, s):
                m = pose(fr, s)
                check(all(same(cells[i], m[k]) for i, k in enumerate(COLUMN_MAJOR)),
                      'wide: frame %d segment %d values %r' % (fr, s, cells))

    rc, out, err = run(tool, 'rotations', plain, '--layout', 'long')
    check(rc == 1 and out == '' and err == 'c3dtool: %s: no rotations: the file has no '
          'ROTATION group with poses\n' % plain, 'no rotations: %d %r %r' % (rc, out, err))

    rc, out, err = run(tool, 'info', path)
    lines = out.splitlines()
    for want in ['rotation_segments: 2', 'rotation_rate: 200', 'rotation_ratio: 2',
                 'rotation_frames: 6', 'rotation: 1 PELVIS', 'rotation: 2 THIGH']:
        check(want in lines, 'info: no line %r' % want)
    check('diagnostics: 0' in lines and not any(l.startswith('diagnostic:') for l in lines), 'info: diagnostics %r' % out)
    rc, out, err = run(tool, 'info', plain)
    check(rc == 0 and 'rotation' not in out, 'info without rotations: %r' % out)
    rc, out, err = run(tool, 'info', path, '--json')
    try:
        rot = json.loads(out)['rotations']
        check(rot == {'segments': 2, 'rate': 200, 'ratio': 2, 'frames': 6, 'labels': LABELS},
              'info --json rotations %r' % rot)
    except (ValueError, KeyError) as e:
        check(False, 'info --json: %s in %r' % (e, out))

    # Through other encodings: the same table (DEC has no NaN: the invalid
    # pose is stored as zeros there, still invalid, so still empty).
    _, reference, _ = run(tool, 'rotations', path, '--layout', 'long')
    for proc in ['dec', 'mips']:
        conv = os.path.join(work, 'rotations-%s.c3d' % proc)
        rc, out, err = run(tool, 'convert', path, conv, '--processor', proc)
        check(rc == 0, 'convert %s: %d %r' % (proc, rc, err))
        rc, out, err = run(tool, 'rotations', conv, '--layout', 'long')
        check(rc == 0 and out == reference, 'rotations after convert to %s differ' % proc)

    for bad in [['--layout', 'tall'], ['--frames', '5:2'], ['--frames', 'x']]:
        rc, out, err = run(tool, 'rotations', path, *bad)
        check(rc == 2 and err.startswith('c3dtool: ') and out == '', 'usage %r: %d %r' % (bad, rc, err))
    rc, out, err = run(tool, 'rotations', os.path.join(work, 'missing.c3d'))
    check(rc == 1 and err.startswith('c3dtool: '), 'missing file: %d %r' % (rc, err))

    print('%d failure(s)' % len(failures))
    return 1 if failures else 0


if __name__ == '__main__':
    sys.exit(main())
