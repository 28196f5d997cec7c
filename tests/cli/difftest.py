#!/usr/bin/env python3
"""Tests of `c3dtool diff A B [--tolerance X] [--json]`.

    difftest.py files   C3DTOOL MKEXAMPLE WORK_DIR
    difftest.py samples C3DTOOL SAMPLES_DIR          (exit 77 = skipped)

files: a file against itself (status 0, nothing printed), against copies
in other encodings (`convert`: equal, only the encoding note), a copy with
a parameter changed (`set`) and every valid point's x moved by 0.01 (the
data section rewritten here byte by byte): equal within 0.05, different
at 0, the reported largest differences and frame counts checked against
values computed here from `points` output; integer storage against float
within half the scale; an added event, rescaled analog (max difference
from `analog` output), and two synth files of different sizes; the JSON
report parsed and checked; status 3 and one error line for a file that
cannot be read, 2 for usage errors.
forces (--forces): two plates; the file against itself equal; plate 2's
channel rescaled: plate 2 differs, plate 1 not, the largest differences
equal those of `c3dtool forces` of both files; a plate only one file has,
a plate the other cannot model; the "forces" key only with --forces.
samples: two different sample files differ; each equals its own copy in
another processor's encoding.
"""

import csv
import io
import json
import math
import os
import struct
import subprocess
import sys
from cliutil import PLAIN_ERROR, FILE_ERROR, USAGE_ERROR, expect_ok, fail, failures, run, samples_dir  # noqa: F401

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import forcestest  # noqa: E402  (its C3D writer and plate load model)


def diff(tool, a, b, status, tol=None):
    """Text and JSON reports of diff a b; both must give `status`."""
    extra = ['--tolerance', repr(tol)] if tol is not None else []
    rc, text, err = run(tool, ['diff', a, b] + extra)
    rcj, js, errj = run(tool, ['diff', a, b, '--json'] + extra)
    if rc != status or rcj != status or err or errj:
        fail('diff %s %s %r: status %d/%d (want %d), stderr %r %r'
             % (os.path.basename(a), os.path.basename(b), extra, rc, rcj, status,
                err, errj))
    try:
        report = json.loads(js)
    except ValueError:
        fail('diff --json %s %s: not JSON: %r' % (a, b, js[:200]))
        report = None
    if report is not None:
        check_schema(report, status)
    return text, report


def check_schema(r, status):
    keys = ['a', 'b', 'equal', 'tolerance', 'encoding', 'layout', 'header', 'parameters',
            'points', 'analog', 'events']
    if list(r.keys()) != keys:
        fail('JSON keys %r' % list(r.keys()))
        return
    if r['equal'] != (status == 0):
        fail('JSON equal %r with status %d' % (r['equal'], status))
    for f in r['encoding'] + r['layout'] + r['header']:
        if sorted(f.keys()) != ['a', 'b', 'field']:
            fail('JSON field entry %r' % f)
    p = r['parameters']
    if sorted(p.keys()) != ['changed', 'groups_only_a', 'groups_only_b', 'only_a', 'only_b']:
        fail('JSON parameters keys %r' % sorted(p.keys()))
    for c in p['changed']:
        if sorted(c.keys()) != ['max_abs', 'name', 'what'] or \
                not set(c['what']) <= {'type', 'dimensions', 'values', 'description'}:
            fail('JSON parameter entry %r' % c)
    if sorted(r['points'].keys()) != ['changed', 'compared', 'only_a', 'only_b']:
        fail('JSON points keys %r' % sorted(r['points'].keys()))
    for c in r['points']['changed']:
        if sorted(c.keys()) != ['first_frame', 'frames', 'label', 'max_abs',
                                'residual_max_abs', 'valid_only_a', 'valid_only_b']:
            fail('JSON point entry %r' % c)
    if sorted(r['analog'].keys()) != ['changed', 'compared', 'compared_values',
                                      'only_a', 'only_b']:
        fail('JSON analog keys %r' % sorted(r['analog'].keys()))
    for c in r['analog']['changed']:
        if sorted(c.keys()) != ['first_sample', 'label', 'max_abs', 'raw_max_abs',
                                'raw_samples', 'samples']:
            fail('JSON channel entry %r' % c)
    if sorted(r['events'].keys()) != ['only_a', 'only_b']:
        fail('JSON events keys %r' % sorted(r['events'].keys()))
    # the report is empty exactly when the files are equal
    empty = not (r['header'] or p['changed'] or p['only_a'] or p['only_b'] or
                 p['groups_only_a'] or p['groups_only_b'] or
                 r['points']['changed'] or r['points']['only_a'] or
                 r['points']['only_b'] or r['analog']['changed'] or
                 r['analog']['only_a'] or r['analog']['only_b'] or
                 r['events']['only_a'] or r['events']['only_b'])
    if empty != r['equal']:
        fail('JSON equal %r but report %s' % (r['equal'], 'empty' if empty else 'not empty'))


def kinds(text):
    """The kinds of the text report's lines ("points", "note: encoding",
    "note: layout")."""
    return [':'.join(line.split(':')[:2 if line.startswith('note:') else 1])
            for line in text.splitlines()]


def table(text):
    return list(csv.DictReader(io.StringIO(text)))


def num(cell):
    return float(cell) if cell != '' else math.nan


def as_f32(v):
    return v if math.isnan(v) else struct.unpack('<f', struct.pack('<f', v))[0]


def point_values(tool, path):
    """{label: [(frame, x, y, z) or None when invalid]}: the stored float32
    values (c3dtool's shortest text reads back to them as float32)."""
    out = {}
    for row in table(expect_ok(tool, ['points', path, '--layout', 'long'])):
        v = tuple(as_f32(num(row[k])) for k in ('x', 'y', 'z'))
        out.setdefault(row['label'], []).append(None if math.isnan(v[0]) else v)
    return out


def channel_values(tool, path):
    out = {}
    for row in table(expect_ok(tool, ['analog', path, '--layout', 'long'])):
        out.setdefault(row['label'], []).append(num(row['value']))
    return out


def info(tool, path):
    return json.loads(expect_ok(tool, ['info', path, '--json']))


# ---------------------------------------------------------------------------
# Every valid point's x moved, in an Intel float file, byte by byte.

def shift_x(src, dst, dx):
    data = bytearray(open(src, 'rb').read())
    npoints, analog_words = struct.unpack_from('<HH', data, 2)
    first, last = struct.unpack_from('<HH', data, 6)
    start = (struct.unpack_from('<H', data, 16)[0] - 1) * 512
    scale = struct.unpack_from('<f', data, 12)[0]
    assert data[1] == 0x50 and scale < 0, 'an Intel float file'
    frame_bytes = (npoints * 4 + analog_words) * 4
    moved = {}
    for f in range(last - first + 1):
        for p in range(npoints):
            at = start + f * frame_bytes + p * 16
            x, word4 = struct.unpack_from('<f12xf', data, at)[0], \
                struct.unpack_from('<f', data, at + 12)[0]
            if word4 < 0:   # invalid point (spec: negative fourth word)
                continue
            struct.pack_into('<f', data, at, x + dx)
            moved[p] = moved.get(p, 0) + 1
    open(dst, 'wb').write(bytes(data))
    return moved


def largest_x_change(before, after):
    """Per label: (largest |dx| over valid frames, frames where it moved)."""
    out = {}
    for label, frames in before.items():
        worst, count = 0.0, 0
        for u, v in zip(frames, after[label]):
            if u is None:
                continue
            d = max(abs(u[i] - v[i]) for i in range(3))
            if d > 0:
                count += 1
            worst = max(worst, d)
        out[label] = (worst, count)
    return out


def files(tool, mkexample, work):
    os.makedirs(work, exist_ok=True)
    example = os.path.join(work, 'example.c3d')
    subprocess.run([mkexample, example], check=True)

    # itself: status 0, nothing printed
    text, r = diff(tool, example, example, 0)
    if text != '':
        fail('diff of a file with itself printed %r' % text)
    if r and (r['encoding'] or r['points']['compared'] != info(tool, example)['frames']):
        fail('self diff JSON %r' % r)

    # other encodings: equal; the text report is only the encoding note
    for proc in ('mips', 'dec'):
        copy = os.path.join(work, 'example-%s.c3d' % proc)
        expect_ok(tool, ['convert', example, copy, '--processor', proc])
        text, r = diff(tool, example, copy, 0)
        if kinds(text) != ['note: encoding']:
            fail('%s copy: text report %r' % (proc, text))
        if r and {'field': 'processor', 'a': 'intel', 'b': proc} not in r['encoding']:
            fail('%s copy: encoding %r' % (proc, r['encoding']))

    # a synth float file; B: a parameter changed and every valid x + 0.01
    synth = os.path.join(work, 'synth.c3d')
    expect_ok(tool, ['synth', synth, '--points', '8', '--frames', '40', '--analog', '3',
                     '--samples', '2', '--storage', 'float', '--seed', '5'])
    base = os.path.join(work, 'base.c3d')
    expect_ok(tool, ['set', synth, 'SUBJECTS:HEIGHT=1.75', '-o', base])
    changed = os.path.join(work, 'changed-param.c3d')
    expect_ok(tool, ['set', base, 'SUBJECTS:HEIGHT=1.76', '-o', changed])
    shifted = os.path.join(work, 'shifted.c3d')
    moved = shift_x(changed, shifted, 0.01)
    expect = largest_x_change(point_values(tool, base), point_values(tool, shifted))
    text, r = diff(tool, base, shifted, 0, tol=0.05)
    if text != '':
        fail('slightly different within 0.05: printed %r' % text)
    text, r = diff(tool, base, shifted, 1, tol=0)
    if kinds(text) != ['parameters', 'points']:
        fail('slightly different at 0: text kinds %r (%r)' % (kinds(text), text))
    if r:
        names = [(c['name'], c['what']) for c in r['parameters']['changed']]
        if names != [('SUBJECTS:HEIGHT', ['values'])]:
            fail('changed parameters %r' % names)
        elif abs(r['parameters']['changed'][0]['max_abs'] - 0.01) > 1e-6:
            fail('SUBJECTS:HEIGHT max_abs %r' % r['parameters']['changed'][0]['max_abs'])
        got = dict((c['label'], c) for c in r['points']['changed'])
        for label, (worst, count) in expect.items():
            c = got.get(label)
            if count == 0:
                if c is not None:
                    fail('point %s unchanged but reported %r' % (label, c))
                continue
            if c is None or c['frames'] != count or abs(c['max_abs'] - worst) > 2e-6 or \
                    c['valid_only_a'] or c['valid_only_b']:
                fail('point %s: %r, want %d frames, max %r' % (label, c, count, worst))
        if sum(moved.values()) != sum(c for _, c in expect.values()):
            fail('moved %r, points output shows %r' % (moved, expect))
        if len(got) > 5 and ', and %d more' % (len(got) - 5) not in text:
            fail('the points line is not capped at 5 names: %r' % text)
    # the tolerance is the boundary: just below the smallest shift is
    # different, just above the largest is equal (parameter change 0.01)
    smallest = min(w for w, c in expect.values() if c)
    largest = max(w for w, c in expect.values() if c)
    diff(tool, base, shifted, 1, tol=smallest * 0.9)
    diff(tool, base, shifted, 0, tol=max(largest, 0.0100001) * 1.001)

    # integer storage: equal within half the scale (rounding), not at 0
    ints = os.path.join(work, 'synth-int.c3d')
    expect_ok(tool, ['convert', synth, ints, '--storage', 'int'])
    scale = abs(info(tool, ints)['point_scale'])
    text, r = diff(tool, synth, ints, 1, tol=0)
    if r and r['points']['changed']:
        worst = max(c['max_abs'] for c in r['points']['changed'])
        if not 0 < worst <= scale * 0.5 * (1 + 1e-3):
            fail('integer copy: largest difference %r for scale %r' % (worst, scale))
    diff(tool, synth, ints, 0, tol=scale)

    # an added event: only in B, with its time
    ev = os.path.join(work, 'event.c3d')
    expect_ok(tool, ['events', example, '--add', 'Jump@0.05:Left', '-o', ev])
    text, r = diff(tool, example, ev, 1)
    # (the EVENT group's parameters change with it)
    if 'events' not in kinds(text) or not set(kinds(text)) <= {'events', 'parameters',
                                                               'header'}:
        fail('added event: text %r' % text)
    if r and (r['events']['only_a'] or
              [(e['label'], e['context']) for e in r['events']['only_b']] != [('Jump', 'Left')]
              or abs(r['events']['only_b'][0]['time'] - 0.05) > 1e-6):
        fail('added event: %r' % r['events'])

    # analog rescaled: physical values change, raw samples do not
    resc = os.path.join(work, 'rescaled.c3d')
    expect_ok(tool, ['scale', example, resc, '--rescale', '--gen-scale', '2'])
    before, after = channel_values(tool, example), channel_values(tool, resc)
    text, r = diff(tool, example, resc, 1)
    if r:
        got = dict((c['label'], c) for c in r['analog']['changed'])
        for label in before:
            d = [abs(u - v) for u, v in zip(before[label], after[label])]
            n = sum(1 for x in d if x > 0)
            c = got.get(label)
            if n == 0:
                if c is not None:
                    fail('channel %s unchanged but reported %r' % (label, c))
            elif c is None or c['samples'] != n or c['raw_samples'] != 0 or \
                    abs(c['max_abs'] - max(d)) > 1e-7 * max(d):
                fail('channel %s: %r, want %d samples, max %r' % (label, c, n, max(d)))
        if [c['name'] for c in r['parameters']['changed']] != ['ANALOG:GEN_SCALE']:
            fail('rescaled: parameters %r' % r['parameters']['changed'])

    # very different: two synth files of different sizes
    small = os.path.join(work, 'small.c3d')
    expect_ok(tool, ['synth', small, '--points', '5', '--frames', '30', '--analog', '2',
                     '--seed', '9'])
    text, r = diff(tool, synth, small, 1)
    if r:
        header = dict((f['field'], (f['a'], f['b'])) for f in r['header'])
        if header.get('points') != (8, 5) or header.get('frames') != (40, 30):
            fail('synth 8x40 vs 5x30: header %r' % header)
        if sorted(r['points']['only_a']) != ['M006', 'M007', 'M008'] or \
                r['points']['compared'] != 30:
            fail('synth 8x40 vs 5x30: points %r' % r['points'])
        if r['analog']['compared_values'] is not False and \
                sorted(r['analog']['only_a']) != sorted(
                    set(channel_values(tool, synth)) - set(channel_values(tool, small))):
            fail('synth vs small: analog %r' % r['analog'])
    if len(text.splitlines()) != len(set(kinds(text))):
        fail('one line per kind of difference: %r' % text)

    # errors: an unreadable file is 3 (1 means different), usage errors 2
    for args, status, pattern in (
            (['diff', example, os.path.join(work, 'missing.c3d')], 3, PLAIN_ERROR),
            (['diff', os.path.join(work, 'missing.c3d'), example, '--json'], 3, PLAIN_ERROR),
            (['diff', example], 2, USAGE_ERROR),
            (['diff', example, example, '--tolerance', '-1'], 2, USAGE_ERROR),
            (['diff', example, example, '--tolerance', 'x'], 2, USAGE_ERROR)):
        rc, out, err = run(tool, args)
        lines = err.split('\n')
        if rc != status or out != '' or len(lines) != 2 or not pattern.match(lines[0]):
            fail('%r: status %d (want %d), stdout %r, stderr %r'
                 % (args, rc, status, out, err))
    notc3d = os.path.join(work, 'not.c3d')
    open(notc3d, 'wb').write(b'hello')
    rc, out, err = run(tool, ['diff', example, notc3d])
    if rc != 3 or not FILE_ERROR.match(err.strip()) or 'not.c3d' not in err:
        fail('diff with a non-C3D file: %d %r' % (rc, err))


def samples(tool, samples_dir, work):
    a = os.path.join(samples_dir, 'sample_01', 'Eb015pi.c3d')
    b = os.path.join(samples_dir, 'sample_10', 'TYPE-2.C3D')
    if not (os.path.exists(a) and os.path.exists(b)):
        print('SKIP: no sample files at %s' % samples_dir)
        return 77
    os.makedirs(work, exist_ok=True)
    text, r = diff(tool, a, b, 1)
    if r and not (r['header'] and r['points']['only_a'] and r['points']['only_b']):
        fail('two samples: %r' % text)
    for path in (a, b):
        copy = os.path.join(work, os.path.basename(path) + '-mips.c3d')
        expect_ok(tool, ['convert', path, copy, '--processor', 'mips'])
        text, r = diff(tool, path, copy, 0)
        if kinds(text) != ['note: encoding']:
            fail('%s in mips: %r' % (path, text))
    every_sample_converted(tool, samples_dir, work)
    return 0


def every_sample_converted(tool, samples_dir, work):
    """Every sample file equals its convert --processor mips copy: the
    layout parameters the writer repairs (POINT:FRAMES 500 -> 499 on a
    file holding 499 frames, ANALOG:FORMAT and POINT:RATE added, header
    analog_words 16 -> 112) are layout notes, their meaning compared (14
    of 61 files were reported different)."""
    copy = os.path.join(work, 'converted.c3d')
    n, noted = 0, []
    for folder in sorted(os.listdir(samples_dir)):
        d = os.path.join(samples_dir, folder)
        if not os.path.isdir(d):
            continue
        for name in sorted(os.listdir(d)):
            if not name.lower().endswith('.c3d'):
                continue
            path = os.path.join(d, name)
            rc, text, err = run(tool, ['convert', path, copy, '--processor', 'mips'])
            if rc != 0:
                continue  # a file convert refuses is convert's test
            n += 1
            rc, text, err = run(tool, ['diff', path, copy])
            if rc != 0 or set(kinds(text)) - {'note: encoding', 'note: layout'}:
                fail('%s/%s and its mips copy: status %d, %r' % (folder, name, rc, text))
            if 'note: layout' in text:
                noted.append('%s/%s' % (folder, name))
    dance = os.path.join(samples_dir, 'sample_13', 'Dance.c3d')
    if os.path.exists(dance):
        run(tool, ['convert', dance, copy, '--processor', 'mips'])
        text, r = diff(tool, dance, copy, 0)
        if r and {'field': 'POINT:FRAMES', 'a': 500, 'b': 499} not in r['layout']:
            fail('Dance.c3d and its copy: layout %r' % r['layout'])
    print('%d sample files equal their mips copies (%d with layout notes)' % (n, len(noted)))
    if n and not noted:
        fail('no sample file has a layout note (the repairs are not listed)')


FORCES_KEYS = ['compared', 'compared_values', 'changed', 'only_a', 'only_b', 'unusable_a',
               'unusable_b']


def diff_forces(tool, a, b, status):
    rc, text, err = run(tool, ['diff', a, b, '--forces'])
    rcj, js, errj = run(tool, ['diff', a, b, '--forces', '--json'])
    if rc != status or rcj != status or err or errj:
        fail('diff --forces %s %s: status %d/%d (want %d), stderr %r %r'
             % (os.path.basename(a), os.path.basename(b), rc, rcj, status, err, errj))
        return text, None
    r = json.loads(js)
    if list(r)[-1] != 'forces' or list(r['forces']) != FORCES_KEYS:
        fail('diff --forces --json: keys %r, forces keys %r' % (list(r), list(r.get('forces', {}))))
        return text, None
    return text, r['forces']


def plate_outputs(tool, path):
    rows = list(csv.reader(io.StringIO(expect_ok(tool, ['forces', path]))))
    head = rows[0]
    return [{h: (float(v) if v != '' else None) for h, v in zip(head, r)} for r in rows[1:]]


def largest(xs, ys, keys):
    m = 0.0
    for x, y in zip(xs, ys):
        for k in keys:
            if x[k] is not None and y[k] is not None:
                m = max(m, abs(x[k] - y[k]))
    return m


def forces(tool, work):
    plates = forcestest.plates_for_synth()
    a = os.path.join(work, 'plates-a.c3d')
    forcestest.make_file(a, plates, forcestest.synth_load, 6, 3)
    text, f = diff_forces(tool, a, a, 0)
    if text != '' or (f and (f['compared'] != 18 or f['changed'] or f['only_a'] or
                             f['unusable_a'] or not f['compared_values'])):
        fail('diff --forces of a file with itself: %r %r' % (text, f))
    rc, js, _ = run(tool, ['diff', a, a, '--json'])
    if rc != 0 or 'forces' in json.loads(js):
        fail('diff --json without --forces has a "forces" key')
    # plate 2's third channel (analog channel 9) scaled by 1.01
    b = os.path.join(work, 'plates-b.c3d')
    expect_ok(tool, ['scale', a, b, '--rescale', '--channel', '9', '--scale', '1.01'])
    text, f = diff_forces(tool, a, b, 1)
    line = [ln for ln in text.splitlines() if ln.startswith('forces: ')]
    if line != [] and not line[0].startswith('forces: 1 differ over 18 samples: plate 2 ('):
        fail('diff --forces, plate 2 rescaled: %r' % line)
    if not line:
        fail('diff --forces, plate 2 rescaled: no forces line in %r' % text)
    rc, plain, _ = run(tool, ['diff', a, b])
    if 'forces:' in plain:
        fail('diff without --forces printed a forces line')
    if f is not None:
        if [c['plate'] for c in f['changed']] != [2]:
            fail('diff --forces: changed plates %r, wanted [2]' % f['changed'])
        else:
            c = f['changed'][0]
            oa, ob = plate_outputs(tool, a), plate_outputs(tool, b)
            cols = {'force_max_abs': ['FP2_fx', 'FP2_fy', 'FP2_fz'],
                    'moment_max_abs': ['FP2_mx', 'FP2_my', 'FP2_mz'],
                    'cop_max_abs': ['FP2_copx', 'FP2_copy', 'FP2_copz'],
                    'free_moment_max_abs': ['FP2_tz']}
            want = dict((k, largest(oa, ob, v)) for k, v in cols.items())
            scale = dict((k, max([1.0] + [abs(r[c]) for r in oa + ob for c in v
                                          if r[c] is not None and not math.isnan(r[c])]))
                         for k, v in cols.items())
            differing = sum(1 for x, y in zip(oa, ob)
                            if any(x[k] != y[k] for k in x if k.startswith('FP2_')))
            for k, w in want.items():
                # the forces output is float32 text: within a float32 ulp of
                # the largest value compared (moments ~1e5 N mm: ~0.01)
                if w <= 0 or abs(c[k] - w) > 2.4e-7 * scale[k]:
                    fail('diff --forces: %s %r, forces output gives %r' % (k, c[k], w))
            if c['samples'] != differing:
                fail('diff --forces: %d samples differ, forces output %d'
                     % (c['samples'], differing))
    # within a tolerance above the largest difference: equal
    rc, _, _ = run(tool, ['diff', a, b, '--forces', '--tolerance', '100'])
    rcp, _, _ = run(tool, ['diff', a, b, '--tolerance', '100'])
    if rc != rcp:
        fail('diff --forces --tolerance 100: status %d, without --forces %d' % (rc, rcp))
    # one plate fewer; a plate that cannot be modelled
    c = os.path.join(work, 'plates-one.c3d')
    expect_ok(tool, ['set', a, 'FORCE_PLATFORM:USED=1', '-o', c])
    text, f = diff_forces(tool, a, c, 1)
    if f and (f['only_a'] != [2] or f['only_b'] != [] or f['changed']):
        fail('diff --forces, one plate fewer: %r' % f)
    if 'only in A: plate 2' not in text:
        fail('diff --forces, one plate fewer: %r' % text)
    d = os.path.join(work, 'plates-type5.c3d')
    expect_ok(tool, ['set', a, 'FORCE_PLATFORM:TYPE=2,5', '-o', d])
    text, f = diff_forces(tool, a, d, 1)
    if f and ([u['plate'] for u in f['unusable_b']] != [2] or f['unusable_a'] or f['changed']):
        fail('diff --forces, plate 2 of type 5: %r' % f)
    if 'unusable in B: plate 2 (' not in text:
        fail('diff --forces, plate 2 of type 5: %r' % text)


def main():
    if len(sys.argv) < 4:
        print(__doc__)
        return 2
    mode, tool = sys.argv[1], sys.argv[2]
    if mode == 'files' and len(sys.argv) == 5:
        files(tool, sys.argv[3], sys.argv[4])
        forces(tool, sys.argv[4])
    elif mode == 'samples' and len(sys.argv) == 5:
        if samples(tool, samples_dir(sys.argv[3]), sys.argv[4]) == 77:
            return 77
    else:
        print(__doc__)
        return 2
    if failures:
        print('%d failures' % len(failures))
        return 1
    print('ok')
    return 0


if __name__ == '__main__':
    sys.exit(main())
