#!/usr/bin/env python3
"""Tests of `c3dtool export IN OUT.mat` (MAT v5 and v7.3).

    mattest.py files   C3DTOOL MKEXAMPLE WORK_DIR
    mattest.py samples C3DTOOL SAMPLES_DIR WORK_DIR    (exit 77 = skipped)

Each file is exported as v5 (read back with scipy.io.loadmat) and v7.3
(read back with h5py, skipped without it); every array of the c3d struct
is compared with what other c3dtool commands print for the same file:
points and residuals with `points --layout long`, analog with `analog
--layout long` (physical and --raw), forces with `forces --layout long`,
events with `events`, rates with `info --json`, parameters with `params
--json` (names mapped by the documented rule, implemented here again).
files: the example file and a synth file, a selection (--frames,
--points, --channels, --rotate, --units) checked against the full export
transformed here, and the error contract.  Skipped (77) when c3dtool was
built without libmatio or scipy is missing (Debian: python3-scipy).
"""

import csv
import io
import json
import math
import os
import subprocess
import sys
from cliutil import FILE_ERROR, USAGE_ERROR, expect_error, expect_ok, fail, failures, run, samples_dir  # noqa: F401

# scipy and h5py come from Debian's python3 (python3-scipy, python3-h5py):
# another interpreter without them hands over to it.
try:
    import numpy as np
    import scipy.io
except ImportError:
    if os.path.exists('/usr/bin/python3') and \
            os.path.realpath(sys.executable) != os.path.realpath('/usr/bin/python3') and \
            not os.environ.get('MATTEST_REEXEC'):
        os.environ['MATTEST_REEXEC'] = '1'
        os.execv('/usr/bin/python3', ['/usr/bin/python3'] + sys.argv)
    print('SKIP: scipy (python3-scipy) is not installed')
    sys.exit(77)
try:
    import h5py
except ImportError:
    h5py = None

NO_MATIO = 'MAT export needs libmatio'

# ---------------------------------------------------------------------------
# Reading a .mat back into plain Python: dict (1 x 1 struct), list of dicts
# (struct array), list (cell, column-major order), str (char), ndarray.

def from_scipy(x):
    if isinstance(x, str):
        return x
    if x.dtype.names is not None:
        items = [dict((n, from_scipy(e[n])) for n in x.dtype.names)
                 for e in x.ravel(order='F')]
        return items[0] if x.shape == (1, 1) else items
    if x.dtype == object:
        return [from_scipy(e) for e in x.ravel(order='F')]
    if x.dtype.kind == 'U':
        return ''.join(x.ravel(order='F')) if x.size else ''
    return x


def h5_class(node):
    c = node.attrs.get('MATLAB_class')
    return c.decode() if isinstance(c, bytes) else c


def from_h5(f, node):
    cls = h5_class(node)
    if isinstance(node, h5py.Group):
        fields = [k for k in node.keys()]
        first = node[fields[0]] if fields else None
        # a struct array: each field a dataset of references, no class
        if first is not None and isinstance(first, h5py.Dataset) and \
                h5_class(first) is None and first.dtype == h5py.ref_dtype:
            n = first.size
            return [dict((k, from_h5(f, f[node[k][()].T.ravel(order='F')[i]]))
                         for k in fields) for i in range(n)]
        return dict((k, from_h5(f, node[k])) for k in fields)
    empty = node.attrs.get('MATLAB_empty', 0)
    if cls == 'struct':
        return []
    if cls == 'char':
        if empty:
            return ''
        data = np.array(node[()]).T
        return ''.join(chr(c) for c in data.ravel(order='F'))
    if cls == 'cell':
        if empty:
            return []
        refs = np.array(node[()]).T
        return [from_h5(f, f[r]) for r in refs.ravel(order='F')]
    if empty:
        return np.zeros(tuple(int(d) for d in node[()]))
    return np.array(node[()]).T


def load_mat(path, version):
    if version == '5':
        m = scipy.io.loadmat(path, squeeze_me=False, struct_as_record=True)
        return from_scipy(m['c3d'])
    with h5py.File(path, 'r') as f:
        return from_h5(f, f['c3d'])


# ---------------------------------------------------------------------------
# What the other commands say.

def num(cell):
    return float(cell) if cell != '' else math.nan


def table(text):
    return list(csv.DictReader(io.StringIO(text)))


def same32(a, b):
    """Equal as float32 (the %.9g of a float32 reads back to it)."""
    a = np.float32(a)
    b = np.float32(b)
    return (np.isnan(a) and np.isnan(b)) or a == b


def close(a, b, rel=1e-7, absolute=1e-9):
    if math.isnan(a) or math.isnan(b):
        return math.isnan(a) and math.isnan(b)
    return abs(a - b) <= absolute + rel * max(abs(a), abs(b))


def matlab_shape(shape):
    """MATLAB drops trailing singleton dimensions beyond the second."""
    shape = list(shape)
    while len(shape) > 2 and shape[-1] == 1:
        shape.pop()
    return tuple(shape)


def valid_name(name, taken):
    """docs/cli.md: [A-Za-z0-9_] kept, others '_', 'x' before a name not
    starting with a letter, 63 characters, _2, _3 ... for a taken name."""
    out = ''.join(c if (c.isascii() and (c.isalnum() or c == '_')) else '_'
                  for c in name)
    if not (name[:1].isascii() and name[:1].isalpha()):
        out = 'x' + out
    out = out[:63]
    base, k = out, 2
    while out in taken:
        suffix = '_%d' % k
        out = base[:63 - len(suffix)] + suffix
        k += 1
    taken.add(out)
    return out


class Expected:
    """The file as the other c3dtool commands print it."""

    def __init__(self, tool, path):
        self.info = json.loads(expect_ok(tool, ['info', path, '--json']))
        self.points = table(expect_ok(tool, ['points', path, '--layout', 'long']))
        self.analog = table(expect_ok(tool, ['analog', path, '--layout', 'long']))
        self.raw = table(expect_ok(tool, ['analog', path, '--raw', '--layout', 'long']))
        self.events = table(expect_ok(tool, ['events', path]))
        self.params = json.loads(expect_ok(tool, ['params', path, '--json']))
        self.forces = []
        if self.info['force_plates'] > 0:
            rc, out, err = run(tool, ['forces', path, '--layout', 'long'])
            if rc == 0:
                self.forces = table(out)


def check_points(name, c3d, exp, rows, picks, axes, factor):
    info = exp.info
    npts = info['points']
    pts, res = c3d['points'], c3d['residuals']
    if pts.shape != matlab_shape((len(rows), 3, len(picks))) and \
            not (pts.size == 0 and len(rows) * len(picks) == 0):
        fail('%s: points shape %r for %d frames, %d points'
             % (name, pts.shape, len(rows), len(picks)))
        return
    pts = pts.reshape((len(rows), 3, len(picks)), order='F')
    res = res.reshape((len(rows), len(picks)), order='F')
    bad = 0
    for r, row in enumerate(rows):
        for k, p in enumerate(picks):
            line = exp.points[row * npts + p]
            lab = [num(line['x']), num(line['y']), num(line['z'])]
            want = [sum(axes[i][j] * lab[j] for j in range(3)) * factor
                    for i in range(3)]
            for c in range(3):
                if factor == 1 and axes == IDENTITY:
                    ok = same32(want[c], pts[r, c, k])
                else:
                    ok = close(want[c], pts[r, c, k], 1e-6)
                if not ok and bad < 5:
                    fail('%s: point %s frame row %d axis %d: %r, want %r'
                         % (name, line['label'], row, c, pts[r, c, k], want[c]))
                bad += not ok
            rv = num(line['residual'])
            wr = rv if rv < 0 else rv * factor
            if not close(wr, res[r, k], 1e-6) and bad < 5:
                fail('%s: residual %s row %d: %r, want %r'
                     % (name, line['label'], row, res[r, k], wr))
                bad += 1
    labels = [exp.points[p]['label'] for p in picks] if exp.points else []
    if rows and c3d['point_labels'] != labels:
        fail('%s: point_labels %r, want %r' % (name, c3d['point_labels'], labels))


def check_analog(name, c3d, exp, samples, chans):
    nch = exp.info['analog_channels']
    for key, rows_, exact in (('analog', exp.analog, False), ('analog_raw', exp.raw, True)):
        a = c3d[key]
        if a.size == 0 and len(samples) * len(chans) == 0:
            continue
        if a.shape != (len(samples), len(chans)):
            fail('%s: %s shape %r, want %r' % (name, key, a.shape,
                                                (len(samples), len(chans))))
            continue
        bad = 0
        for i, s in enumerate(samples):
            for k, ch in enumerate(chans):
                cell = rows_[s * nch + ch]['value']
                # c3dtool prints the float32 nearest a double: within half a
                # float32 ulp (6e-8 relative)
                ok = same32(num(cell), a[i, k]) if exact else close(num(cell), a[i, k], 1.2e-7)
                if not ok and bad < 5:
                    fail('%s: %s sample %d channel %d: %r, want %r'
                         % (name, key, s, ch + 1, a[i, k], cell))
                bad += not ok
    labels = [exp.analog[c]['label'] for c in chans] if exp.analog else []
    if samples and c3d['analog_labels'] != labels:
        fail('%s: analog_labels %r, want %r' % (name, c3d['analog_labels'], labels))
    units = analog_units(exp)
    if len(c3d['analog_units']) != len(chans) or \
            any(c3d['analog_units'][k] != units[ch] for k, ch in enumerate(chans)):
        fail('%s: analog_units %r' % (name, c3d['analog_units']))


def analog_units(exp):
    n = exp.info['analog_channels']
    for p in exp.params['parameters']:
        if p['name'].upper() == 'ANALOG:UNITS' and p['type'] == 'char':
            vals = list(p['values']) + [''] * n
            return vals[:n]
    return [''] * n


def check_forces(name, c3d, exp, samples, axes, factor):
    plates = c3d['forces']
    if isinstance(plates, dict):
        plates = [plates]
    nplates = exp.info['force_plates']
    if len(plates) != nplates:
        fail('%s: %d force plates, want %d' % (name, len(plates), nplates))
        return
    if not exp.forces:
        return
    rows = {}
    for line in exp.forces:
        rows[(int(line['sample']), int(line['plate']))] = line
    bad = 0
    for p, plate in enumerate(plates):
        if int(np.asarray(plate['plate']).ravel()[0]) != p + 1:
            fail('%s: forces element %d is plate %r' % (name, p + 1, plate['plate']))
        if plate['error'] != '':
            continue
        for key, cols, scale in (('force', ('fx', 'fy', 'fz'), 1.0),
                                 ('moment', ('mx', 'my', 'mz'), factor),
                                 ('cop', ('copx', 'copy', 'copz'), factor)):
            arr = plate[key]
            if arr.shape != (len(samples), 3):
                fail('%s: plate %d %s shape %r' % (name, p + 1, key, arr.shape))
                bad += 1
                continue
            for i, s in enumerate(samples):
                lab = [num(rows[(s, p + 1)][c]) for c in cols]
                want = [sum(axes[a][j] * lab[j] for j in range(3)) * scale
                        for a in range(3)]
                for c in range(3):
                    if not close(want[c], arr[i, c], 4e-7, 1e-6) and bad < 5:
                        fail('%s: plate %d %s sample %d axis %d: %r, want %r'
                             % (name, p + 1, key, s, c, arr[i, c], want[c]))
                        bad += 1
        fm = plate['free_moment']
        for i, s in enumerate(samples):
            want = num(rows[(s, p + 1)]['tz']) * factor
            if not close(want, fm[i, 0], 4e-7, 1e-6) and bad < 5:
                fail('%s: plate %d free_moment sample %d: %r, want %r'
                     % (name, p + 1, s, fm[i, 0], want))
                bad += 1


def check_events(name, c3d, exp):
    ev = c3d['events']
    n = len(exp.events)
    if len(ev['label']) != n or len(ev['context']) != n:
        fail('%s: %d event labels, want %d' % (name, len(ev['label']), n))
        return
    for k, line in enumerate(exp.events):
        if ev['label'][k] != line['label'] or ev['context'][k] != line['context']:
            fail('%s: event %d %r/%r, want %r/%r' % (name, k, ev['label'][k],
                                                     ev['context'][k], line['label'],
                                                     line['context']))
        if not close(num(line['time']), ev['time'].ravel()[k], 1.2e-7) or \
                int(line['frame']) != ev['frame'].ravel()[k]:
            fail('%s: event %d time/frame %r/%r, want %s/%s'
                 % (name, k, ev['time'].ravel()[k], ev['frame'].ravel()[k],
                    line['time'], line['frame']))


def check_params(name, c3d, exp):
    groups = exp.params['groups']
    first_group = {}
    for g in groups:
        first_group.setdefault(g['id'], g)
    taken = set()
    group_field = {}
    for g in groups:
        if first_group[g['id']] is g:
            group_field[g['id']] = valid_name(g['name'], taken)
    if set(c3d['parameters'].keys()) != set(group_field.values()):
        fail('%s: parameter groups %r, want %r'
             % (name, sorted(c3d['parameters'].keys()), sorted(group_field.values())))
        return
    taken_in = dict((gid, set()) for gid in group_field)
    count = 0
    for p in exp.params['parameters']:
        gid = p['group_id']
        if gid not in group_field:
            continue
        field = valid_name(p['parameter'], taken_in[gid])
        got = c3d['parameters'][group_field[gid]].get(field)
        where = '%s: parameter %s (field %s.%s)' % (name, p['name'], group_field[gid], field)
        if got is None:
            fail(where + ' missing')
            continue
        count += 1
        dims = p['dimensions']
        if p['type'] == 'char':
            if len(dims) <= 1:
                want = p['values'][0] if p['values'] else ''
                if isinstance(want, list):
                    want = want[0] if want else ''
                if got != want:
                    fail('%s: %r, want %r' % (where, got, want))
            elif got != list(p['values']):
                fail('%s: %r, want %r' % (where, got, p['values']))
            continue
        shape = (1, 1) if not dims else (1, dims[0]) if len(dims) == 1 else tuple(dims)
        if np.prod(shape) != 0 and matlab_shape(got.shape) != matlab_shape(shape):
            fail('%s: shape %r, want %r' % (where, got.shape, shape))
            continue
        vals = got.ravel(order='F')
        want = [math.nan if v is None else v for v in p['values']]
        if len(vals) != len(want) or not all(close(float(a), float(b), 1e-7, 0)
                                              for a, b in zip(vals, want)):
            fail('%s: %r, want %r' % (where, vals[:8], want[:8]))
    return count


IDENTITY = [[1, 0, 0], [0, 1, 0], [0, 0, 1]]


def check_export(tool, name, path, mat, version, exp, rows=None, picks=None,
                 chans=None, axes=IDENTITY, factor=1.0, unit=None):
    info = exp.info
    rows = list(range(info['frames'])) if rows is None else rows
    picks = list(range(info['points'])) if picks is None else picks
    chans = list(range(info['analog_channels'])) if chans is None else chans
    spf = info['samples_per_frame']
    samples = [r * spf + s for r in rows for s in range(spf)]
    c3d = load_mat(mat, version)
    want_fields = ['points', 'residuals', 'point_labels', 'point_units', 'point_rate',
                   'first_frame', 'analog', 'analog_raw', 'analog_labels',
                   'analog_units', 'analog_rate', 'events', 'forces', 'parameters']
    if sorted(c3d.keys()) != sorted(want_fields):
        fail('%s: fields %r' % (name, sorted(c3d.keys())))
        return
    for key, want in (('point_rate', info['point_rate']), ('analog_rate', info['analog_rate']),
                      ('first_frame', info['first_frame'] + (rows[0] if rows else 0))):
        if c3d[key].shape != (1, 1) or not close(float(c3d[key][0, 0]), want, 1e-8):
            fail('%s: %s %r, want %r' % (name, key, c3d[key], want))
    want_unit = unit if unit is not None else info['point_units']
    if c3d['point_units'] != want_unit:
        fail('%s: point_units %r, want %r' % (name, c3d['point_units'], want_unit))
    check_points(name, c3d, exp, rows, picks, axes, factor)
    check_analog(name, c3d, exp, samples, chans)
    check_forces(name, c3d, exp, samples, axes, factor)
    check_events(name, c3d, exp)
    return check_params(name, c3d, exp)


def versions():
    return ['5', '7.3'] if h5py is not None else ['5']


def export_all(tool, path, work, tag, extra=()):
    """Exports path in every version; returns [(version, mat path)]."""
    out = []
    for v in versions():
        mat = os.path.join(work, '%s-v%s.mat' % (tag, v.replace('.', '')))
        expect_ok(tool, ['export', path, mat, '--mat-version', v] + list(extra))
        out.append((v, mat))
    return out


def matio_missing(tool, path, work):
    rc, out, err = run(tool, ['export', path, os.path.join(work, 'probe.mat')])
    return rc != 0 and NO_MATIO in err


def whole_file(tool, path, work, tag):
    exp = Expected(tool, path)
    for v, mat in export_all(tool, path, work, tag):
        n = check_export(tool, '%s v%s' % (tag, v), path, mat, v, exp)
        print('%s v%s: %d frames, %d points, %d channels, %d plates, %s parameters'
              % (tag, v, exp.info['frames'], exp.info['points'],
                 exp.info['analog_channels'], exp.info['force_plates'], n))


def odd_names(tool, path, work):
    """Names MATLAB would refuse: MY-GRP:2ND.PARAM and MY-GRP:2ND_PARAM
    become MY_GRP.x2ND_PARAM and MY_GRP.x2ND_PARAM_2 (in file order)."""
    odd = os.path.join(work, 'odd.c3d')
    expect_ok(tool, ['set', path, 'MY-GRP:2ND.PARAM=5', 'MY-GRP:2ND_PARAM=6', '-o', odd])
    whole_file(tool, odd, work, 'odd')
    for v in versions():
        c3d = load_mat(os.path.join(work, 'odd-v%s.mat' % v.replace('.', '')), v)
        group = c3d['parameters'].get('MY_GRP', {})
        got = dict((k, float(group[k][0, 0])) for k in sorted(group))
        if got != {'x2ND_PARAM': 5.0, 'x2ND_PARAM_2': 6.0}:
            fail('odd names v%s: parameters.MY_GRP %r' % (v, got))


def selection(tool, path, work):
    """--frames 3:6 --points RASI,LASI --channels 2 --rotate zup-to-yup
    --units m against the full file's values transformed here."""
    exp = Expected(tool, path)
    first = exp.info['first_frame']
    labels = [exp.points[p]['label'] for p in range(exp.info['points'])]
    picks = [labels.index('RASI'), labels.index('LASI')]
    zup_to_yup = [[1, 0, 0], [0, 0, 1], [0, -1, 0]]  # (x, z, -y)
    extra = ['--frames', '%d:%d' % (first + 2, first + 5), '--points', 'RASI,LASI',
             '--channels', '2', '--rotate', 'zup-to-yup', '--units', 'm']
    for v, mat in export_all(tool, path, work, 'selection', extra):
        check_export(tool, 'selection v%s' % v, path, mat, v, exp, rows=[2, 3, 4, 5],
                     picks=picks, chans=[1], axes=zup_to_yup, factor=0.001, unit='m')


def errors(tool, path, work):
    expect_error(tool, ['export', path, os.path.join(work, 'no-such-dir', 'x.mat')],
                 1)
    expect_error(tool, ['export', path, os.path.join(work, 'x.mat'), '--mat-version', '6'],
                 2)
    expect_error(tool, ['export', path, os.path.join(work, 'x.mat'), '--rate', 'point'],
                 2)
    # every export went through a temporary file renamed over the target
    left = [f for f in os.listdir(work) if '.tmp-' in f]
    if left:
        fail('temporary files left: %r' % left)


def main():
    if len(sys.argv) < 4:
        print(__doc__)
        return 2
    mode, tool = sys.argv[1], sys.argv[2]
    if mode == 'files':
        mkexample, work = sys.argv[3], sys.argv[4]
        os.makedirs(work, exist_ok=True)
        example = os.path.join(work, 'example.c3d')
        subprocess.run([mkexample, example], check=True)
        if matio_missing(tool, example, work):
            print('SKIP: c3dtool was built without libmatio')
            return 77
        whole_file(tool, example, work, 'example')
        synth = os.path.join(work, 'synth.c3d')
        expect_ok(tool, ['synth', synth, '--points', '7', '--frames', '60',
                         '--analog', '5', '--samples', '3', '--seed', '11'])
        whole_file(tool, synth, work, 'synth')
        odd_names(tool, example, work)
        selection(tool, example, work)
        errors(tool, example, work)
    elif mode == 'samples':
        samples, work = samples_dir(sys.argv[3]), sys.argv[4]
        if not os.path.isdir(samples):
            print('SKIP: no sample files at %s' % samples)
            return 77
        os.makedirs(work, exist_ok=True)
        picked = ['sample_01/Eb015pi.c3d', 'sample_02/dec_real.c3d',
                  'sample_08/TESTAPI.c3d', 'sample_10/TYPE-2.C3D']
        found = [p for p in picked if os.path.exists(os.path.join(samples, p))]
        if not found:
            print('SKIP: none of %r under %s' % (picked, samples))
            return 77
        if matio_missing(tool, os.path.join(samples, found[0]), work):
            print('SKIP: c3dtool was built without libmatio')
            return 77
        for p in found:
            whole_file(tool, os.path.join(samples, p), work,
                       p.replace('/', '-').rsplit('.', 1)[0])
    else:
        print(__doc__)
        return 2
    if h5py is None:
        print('note: h5py (python3-h5py) missing: v7.3 not checked')
    if failures:
        print('%d failures' % len(failures))
        return 1
    print('ok')
    return 0


if __name__ == '__main__':
    sys.exit(main())
