#!/usr/bin/env python3
"""Tests of c3dtool's editing commands (run by ctest; see CMakeLists.txt).

    edittest.py convert C3DTOOL MKEXAMPLE WORK_DIR
    edittest.py set     C3DTOOL MKEXAMPLE WORK_DIR
    edittest.py cut     C3DTOOL MKEXAMPLE WORK_DIR
    edittest.py rename  C3DTOOL MKEXAMPLE WORK_DIR
    edittest.py events  C3DTOOL MKEXAMPLE WORK_DIR
    edittest.py samples C3DTOOL SAMPLES_DIR WORK_DIR   (exit 77 = skipped)

Every expectation is derived independently of the command under test: from
the example's formulas (tests/support/EXAMPLE.md, through the functions of
tests/golden/make_golden.py, which never runs c3dtool) or from the reading
commands' output on the original file (themselves pinned by cli_golden).
No expectation is ever captured from convert/set/cut/rename/events.

convert : no option = the same bytes (cmp); each of the six encodings reads
          back with the original's points (float -> int: within one
          POINT:SCALE unit), analog --raw, events and params (layout
          parameters aside); --scale; refused conversions leave no OUT.
set     : numbers, strings, arrays, dimensions kept, new parameters and
          their types, locked parameters and groups (--force), managed
          (layout) parameters refused, in place (no temporary file left,
          mode kept) and -o (input unchanged); failures write nothing.
cut     : frame numbers, row counts and values equal to the original rows.
rename  : header rows change, data identical; point + channel sharing a
          label; unknown labels and taken labels refused.
events  : --add / --remove rows, minutes and seconds, removal of every
          event with a label, the read-only listing unchanged.
samples : convert with no option is byte-identical for every sample file
          that opens; the six encodings, set, cut, rename and events on a
          few of them.
"""

import csv
import io
import os
import shutil
import stat
import struct
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
sys.path.insert(0, os.path.join(HERE, '..', 'golden'))

import clitest  # noqa: E402  (run, expect_*, fail, parallel)
import cliutil  # noqa: E402  (sample_files)
import make_golden as ex  # noqa: E402  (the example's formulas)

from clitest import (ENCODINGS, describe, expect_file_error, expect_ok,  # noqa: E402
                     expect_usage_error, fail, run)

# Layout parameters: the library writes them from the data's layout (see
# docs/API.md, "Edit"); a rebuilt file may hold other values or
# dimensions for them, or add them when the original lacked them.
LAYOUT = {'POINT:USED', 'POINT:FRAMES', 'POINT:DATA_START', 'POINT:SCALE',
          'POINT:RATE', 'POINT:LONG_FRAMES', 'ANALOG:USED', 'ANALOG:RATE',
          'TRIAL:ACTUAL_START_FIELD', 'TRIAL:ACTUAL_END_FIELD'}

# info keys that describe the content (not the encoding) of a file.
CONTENT_KEYS = ('analog_format', 'frames', 'first_frame', 'last_frame',
                'point_rate', 'analog_rate', 'points', 'analog_channels',
                'samples_per_frame', 'events', 'force_plates', 'gen_scale',
                'point_units')


EMPTY_TABLE = ('no analog channel to write: the file has none',
               'no point to write: the file has none')


def text(tool, args):
    """stdout of a reading command; '' for a table the file has nothing for
    (an error with its reason since issue 14: no channels, no points)."""
    rc, out, err = clitest.run(tool, args)
    if rc == 1 and err.count('\n') == 1 and any(e in err for e in EMPTY_TABLE):
        return ''
    return expect_ok(tool, args).decode('utf-8', 'replace')


def rows_of(data):
    return list(csv.reader(io.StringIO(data, newline='')))


def info_of(tool, path):
    out = {}
    for line in text(tool, ['info', path]).split('\n'):
        if ': ' in line and not line.startswith('diagnostic:'):
            k, v = line.split(': ', 1)
            out[k] = v
    return out


def param_lines(tool, path):
    return [l for l in text(tool, ['params', path]).split('\n') if l]


def param_name(line):
    return line.split(' ', 1)[0]


def read_bytes(path):
    with open(path, 'rb') as fh:
        return fh.read()


def listing(folder):
    return sorted(os.listdir(folder)) if os.path.isdir(folder) else []


def f32(v):
    return struct.unpack('<f', struct.pack('<f', v))[0]


def g9(v):
    """c3dtool's number text (the shortest that reads back as float32)."""
    return ex.g9(v)


def half_up(x):
    """Rounding half away from zero (C's llround) for x >= 0."""
    import math
    return int(math.floor(x + 0.5))


def fresh(work, name):
    d = os.path.join(work, name)
    shutil.rmtree(d, ignore_errors=True)
    os.makedirs(d)
    return d


def make_example(mkexample, path, proc='intel', storage='int'):
    import subprocess
    p = subprocess.run([mkexample, path, '--processor', proc, '--storage', storage])
    if p.returncode != 0 or not os.path.exists(path):
        print('cannot run %s (status %d)' % (mkexample, p.returncode))
        sys.exit(1)
    return path


def expect_refused(tool, args, report_path, out_path, contains=None,
                   status=1, before=None, offset=True):
    """One error line for report_path (or any of a tuple of paths); out_path
    absent (or, when `before` is given, unchanged) and no temporary file
    beside it."""
    folder = os.path.dirname(out_path) or '.'
    names = listing(folder)
    if isinstance(report_path, tuple):
        rc, _, err = run(tool, args)
        lines = err.split('\n')
        if not (rc == status and len(lines) == 2 and lines[1] == '' and
                clitest.FILE_ERROR.match(lines[0]) and
                any(lines[0].startswith('c3dtool: %s: ' % p) for p in report_path) and
                (contains is None or contains in lines[0])):
            fail('%s: wanted status %d and one line "c3dtool: FILE: message '
                 '(offset N)" for one of %s; got status %d, stderr %r' % (
                     describe(args), status, report_path, rc, err))
    else:
        expect_file_error(tool, args, report_path, status=status, contains=contains,
                          offset=offset)
    if before is None:
        if os.path.exists(out_path):
            fail('%s: refused but wrote %s' % (describe(args), out_path))
            os.unlink(out_path)
    elif read_bytes(out_path) != before:
        fail('%s: refused but changed %s' % (describe(args), out_path))
    if listing(folder) != names:
        fail('%s: files left behind: %s' % (
            describe(args), sorted(set(listing(folder)) - set(names))))


# ---------------------------------------------------------------------------
# Comparisons against the original file's own output

def compare_points(a, b, tol, what, res_tol=None):
    """points --layout long outputs; coordinates within tol and residuals
    within res_tol (default tol; 0: identical text), everything else
    identical."""
    ra, rb = rows_of(a), rows_of(b)
    if res_tol is None:
        res_tol = tol
    if len(ra) != len(rb):
        fail('%s: %d point rows, the original has %d' % (what, len(rb), len(ra)))
        return
    for i, (x, y) in enumerate(zip(ra, rb)):
        if len(x) != len(y) or x[:3] != y[:3] or x[7:] != y[7:]:
            fail('%s: row %d is %r, the original %r' % (what, i, y, x))
            return
        for k in range(3, 7):
            t = tol if k < 6 else res_tol
            if x[k] == y[k]:
                continue
            if t == 0 or x[k] == '' or y[k] == '':
                fail('%s: row %d column %d is %r, the original %r' % (
                    what, i, k, y[k], x[k]))
                return
            d = abs(float(x[k]) - float(y[k]))
            if d > t:
                fail('%s: row %d (%s) column %d differs by %g > %g (%r vs %r)' % (
                    what, i, ','.join(x[:3]), k, d, t, y[k], x[k]))
                return


def compare_params(a, b, what, allow=(), dec=False, analog_format=None):
    """params text outputs line by line; parameters named in `allow` may
    differ, be added or be missing.  DEC floats have no -0: '-0' reads 0.
    When the original has no ANALOG:FORMAT, a rebuilt file may state the
    format the reader used (analog_format, from info) explicitly."""
    if analog_format and not any(param_name(l) == 'ANALOG:FORMAT' for l in a):
        stated = '= "%s"' % analog_format.upper()
        b = [l for l in b if not (param_name(l) == 'ANALOG:FORMAT' and l.endswith(stated))]

    def norm(lines):
        out = []
        for l in lines:
            if param_name(l) in allow:
                continue
            if dec:
                l = l.replace(' -0,', ' 0,').replace(', -0,', ', 0,')
                if l.endswith(' -0') or l.endswith(', -0'):
                    l = l[:-2] + '0'
            out.append(l)
        return out
    na, nb = norm(a), norm(b)
    if na != nb:
        import difflib
        diff = [d for d in difflib.unified_diff(na, nb, 'original', 'converted',
                                                lineterm='', n=0)][:12]
        fail('%s: params differ:\n  %s' % (what, '\n  '.join(diff)))


# ---------------------------------------------------------------------------
# convert

def check_conversion(tool, src, dst, proc, storage, scale=None, what=None):
    """dst (made from src with --processor proc --storage storage) against
    src's own output."""
    what = what or 'convert %s --processor %s --storage %s' % (src, proc, storage)
    ia, ib = info_of(tool, src), info_of(tool, dst)
    if ib.get('processor') != proc or ib.get('storage') != clitest.STORAGE_NAME[storage]:
        fail('%s: reads back as %s/%s' % (what, ib.get('processor'), ib.get('storage')))
    for k in CONTENT_KEYS:
        if ia.get(k) != ib.get(k):
            fail('%s: info %s is %r, the original %r' % (what, k, ib.get(k), ia.get(k)))
    # info prints %.9g: the float32 POINT:SCALE exactly.
    s_in = ia['point_scale'].lstrip('-')
    s_out = ib['point_scale']
    if s_out.startswith('-') != (storage == 'float'):
        fail('%s: POINT:SCALE %s has the wrong sign for %s storage' % (what, s_out, storage))
    s_out = s_out.lstrip('-')
    if scale is not None and s_out != g9(f32(scale)):
        fail('%s: POINT:SCALE %s, wanted --scale %s' % (what, s_out, g9(f32(scale))))
    if scale is None and ia['storage'] == 'integer' and s_out != s_in:
        fail('%s: integer file changed POINT:SCALE %s -> %s' % (what, s_in, s_out))
    # Coordinates are exact unless integer storage holds them at a new
    # scale; residuals (bytes in units of |POINT:SCALE|) unless the scale
    # changes.  Otherwise: within one POINT:SCALE unit.
    unit = float(s_out) * (1 + 1e-6) + 1e-9
    same_scale = s_out == s_in
    exact = storage == 'float' or (ia['storage'] == 'integer' and same_scale)
    compare_points(text(tool, ['points', src, '--layout', 'long']),
                   text(tool, ['points', dst, '--layout', 'long']),
                   0 if exact else unit, what, res_tol=0 if same_scale else unit)
    for args in (['analog', '--raw'], ['events']):
        if text(tool, [args[0], src] + args[1:]) != text(tool, [args[0], dst] + args[1:]):
            fail('%s: %s differs from the original' % (what, ' '.join(args)))
    compare_params(param_lines(tool, src), param_lines(tool, dst), what,
                   allow=LAYOUT, dec=proc == 'dec', analog_format=ia['analog_format'])


def test_convert(tool, mkexample, work):
    work = fresh(work, 'convert')
    files = {}
    for proc, storage in clitest.ALL_ENCODINGS:  # the checks below name some of them
        files[(proc, storage)] = make_example(
            mkexample, os.path.join(work, 'ex-%s-%s.c3d' % (proc, storage)), proc, storage)
    # The example's coordinates: the scale chosen for float -> int.
    maxabs = max(abs(v) for p in range(ex.POINTS) for f in range(ex.FRAMES)
                 if ex.valid(p, f) for v in ex.xyz(p, f))
    jobs = []
    for (proc, storage), src in files.items():
        if (proc, storage) not in ENCODINGS:
            continue
        same = os.path.join(work, 'same-%s-%s.c3d' % (proc, storage))
        expect_ok(tool, ['convert', src, same])
        if read_bytes(same) != read_bytes(src):
            fail('convert %s with no option: bytes differ' % src)
        own = os.path.join(work, 'own-%s-%s.c3d' % (proc, storage))
        expect_ok(tool, ['convert', src, own, '--processor', proc, '--storage', storage])
        if read_bytes(own) != read_bytes(src):
            fail('convert %s to its own encoding: bytes differ' % src)
        for p2, s2 in ENCODINGS:
            dst = os.path.join(work, '%s-%s-to-%s-%s.c3d' % (proc, storage, p2, s2))
            jobs.append((src, dst, p2, s2, storage))

    def one(job):
        src, dst, p2, s2, storage = job
        expect_ok(tool, ['convert', src, dst, '--processor=' + p2, '--storage', s2])
        if not os.path.exists(dst):
            fail('convert %s -> %s: no file' % (src, dst))
            return
        check_conversion(tool, src, dst, p2, s2)
        # The example's own values (EXAMPLE.md), independently of the
        # original file's output.
        scale = abs(float(info_of(tool, dst)['point_scale']))
        if storage == 'float' and s2 == 'int':
            want = f32(maxabs / 32000.0)
            if g9(scale) != g9(want):
                fail('%s: POINT:SCALE %.9g, wanted max|coordinate|/32000 = %.9g'
                     % (dst, scale, want))
            scale = want
        check_example_points(tool, dst, scale if s2 == 'int' else 0)
        if text(tool, ['analog', dst, '--raw']) != ex.analog_wide(raw=True):
            fail('%s: analog --raw differs from the example formulas' % dst)
        if text(tool, ['events', dst]) != ex.events():
            fail('%s: events differ from the example' % dst)
    clitest.parallel(one, jobs)

    # --scale fixes the magnitude; coordinates within one unit.
    src = files[('intel', 'float')]
    for s2, scale in (('int', 0.05), ('int', 0.25), ('float', 0.5)):
        dst = os.path.join(work, 'scale-%s-%g.c3d' % (s2, scale))
        expect_ok(tool, ['convert', src, dst, '--storage', s2, '--scale', str(scale)])
        check_conversion(tool, src, dst, 'intel', s2, scale=scale,
                         what='convert --storage %s --scale %g' % (s2, scale))
        check_example_points(tool, dst, f32(scale) if s2 == 'int' else 0,
                             residual_unit=f32(scale))
    dst = os.path.join(work, 'scale-int-keep.c3d')
    expect_ok(tool, ['convert', files[('mips', 'int')], dst, '--scale', '0.05'])
    check_conversion(tool, files[('mips', 'int')], dst, 'mips', 'int', scale=0.05)

    # Refused: coordinates beyond int16 at this scale (1022.5 / 0.01).
    for key in (('intel', 'float'), ('dec', 'int')):
        out = os.path.join(work, 'refused.c3d')
        expect_refused(tool, ['convert', files[key], out, '--storage', 'int',
                              '--scale', '0.01'], out, out, contains='POINT:SCALE')
        # An existing OUT is left as it was.
        with open(out, 'wb') as fh:
            fh.write(b'keep me')
        expect_refused(tool, ['convert', files[key], out, '--storage', 'int',
                              '--scale', '0.01'], out, out, before=b'keep me')
        os.unlink(out)
    # A file that cannot be read: the error names IN, no OUT.
    missing = os.path.join(work, 'missing.c3d')
    out = os.path.join(work, 'never.c3d')
    expect_refused(tool, ['convert', missing, out], missing, out, offset=False,
                   contains='cannot open: No such file or directory')
    junk = os.path.join(work, 'junk.c3d')
    with open(junk, 'wb') as fh:
        fh.write(bytes(100))
    expect_refused(tool, ['convert', junk, out], junk, out)
    # A folder that does not exist for OUT.
    nowhere = os.path.join(work, 'no-such-dir', 'x.c3d')
    expect_refused(tool, ['convert', src, nowhere], nowhere, nowhere)
    # Usage errors.
    for args in (['convert', src], ['convert', src, out, 'extra'],
                 ['convert', src, out, '--processor', 'vax'],
                 ['convert', src, out, '--processor'],
                 ['convert', src, out, '--storage', 'double'],
                 ['convert', src, out, '--storage', 'Integer'],
                 ['convert', src, out, '--scale', '0'],
                 ['convert', src, out, '--scale', '-0.1'],
                 ['convert', src, out, '--scale', 'abc'],
                 ['convert', src, out, '--scale', 'inf'],
                 ['convert', src, out, '--bogus']):
        expect_usage_error(tool, args)
        if os.path.exists(out):
            fail('%s: usage error but wrote OUT' % describe(args))
            os.unlink(out)


def check_example_points(tool, path, tol, residual_unit=None):
    """points --layout long of an example-derived file against EXAMPLE.md:
    x, y, z within tol (0: exactly the golden text); residuals are the
    residual byte 10 + p times the residual unit (|POINT:SCALE|)."""
    got = rows_of(text(tool, ['points', path, '--layout', 'long']))
    want = rows_of(ex.points_long())
    if len(got) != len(want) or got[0] != want[0]:
        fail('%s: points --layout long has %d rows / header %r' % (path, len(got), got[:1]))
        return
    unit = residual_unit if residual_unit is not None else (tol or ex.SCALE)
    for g, w in zip(got[1:], want[1:]):
        if g[:3] != w[:3] or g[7] != w[7] or (w[3] == '') != (g[3] == ''):
            fail('%s: row %r, wanted %r' % (path, g, w))
            return
        if w[3] == '':
            if g[3:] != w[3:]:
                fail('%s: invalid point row %r, wanted %r' % (path, g, w))
                return
            continue
        p = int(w[1]) - 1
        for k in range(3, 6):
            if tol == 0 and g[k] != w[k]:
                fail('%s: row %r, wanted %r' % (path, g, w))
                return
            if abs(float(g[k]) - float(w[k])) > tol * (1 + 1e-6):
                fail('%s: row %r is more than %g from %r' % (path, g, tol, w))
                return
        # residual byte: the original residual in units of |POINT:SCALE|
        byte = half_up(ex.residual(p) / unit)
        if abs(float(g[6]) - byte * unit) > 1e-6 * max(1.0, byte * unit):
            fail('%s: residual %s, wanted %d x %.9g' % (path, g[6], byte, unit))
            return


# ---------------------------------------------------------------------------
# set

def locked_copy(src, dst, group_too=False):
    """src with MANUFACTURER:COMPANY locked (negative name length), and the
    MANUFACTURER group as well when group_too: patched bytes, not c3dtool."""
    data = bytearray(read_bytes(src))
    rec = bytes([7, 5]) + b'COMPANY'       # name length 7, group id 5
    assert data.count(rec) == 1
    data[data.index(rec)] = 256 - 7
    if group_too:
        grp = bytes([12, 256 - 5]) + b'MANUFACTURER'   # group id -5
        assert data.count(grp) == 1
        data[data.index(grp)] = 256 - 12
    with open(dst, 'wb') as fh:
        fh.write(bytes(data))
    return dst


def expected_params(storage, changes=(), added=()):
    """make_golden's params text with `changes` (name -> new line) applied
    and `added` lines appended."""
    lines = ex.params_text(storage).rstrip('\n').split('\n')
    changes = dict(changes)
    out = [changes.get(param_name(l), l) for l in lines]
    return out + list(added)


def test_set(tool, mkexample, work):
    work = fresh(work, 'set')
    for storage in ('int', 'float'):
        base = make_example(mkexample, os.path.join(work, 'base-%s.c3d' % storage),
                            'mips' if storage == 'float' else 'intel', storage)
        set_case(tool, work, base, storage)
    set_errors(tool, work, mkexample)


def set_case(tool, work, base, storage):
    orig_points = text(tool, ['points', base, '--layout', 'long'])
    orig_raw = text(tool, ['analog', base, '--raw'])
    # One run, many kinds of value, written to -o: the input stays as it was.
    before = read_bytes(base)
    out = os.path.join(work, 'set-%s.c3d' % storage)
    names = listing(work)
    expect_ok(tool, [
        'set', base,
        'ANALOG:GEN_SCALE=0.25',              # float scalar
        'ANALOG:BITS=12',                     # int16 scalar
        'ANALOG:SCALE=1.5,0.002',             # float array
        'ANALOG:OFFSET= 5 ,-6',               # int16 array, blanks around numbers
        'MANUFACTURER:COMPANY=ACME Labs',     # string
        'MANUFACTURER:SOFTWARE=123',          # char stays char
        'POINT:DESCRIPTIONS=a,bb,c\\,d',       # string array, escaped comma
        'EVENT:TIMES=0,0.5,1,2.25',           # (2,2) keeps its dimensions
        'newgrp:ints=1,-2,32767',             # new: int16 array, new group
        'NEWGRP:ONE=7',                       # new: int16 scalar
        'NEWGRP:F=1.5',                       # new: float
        'NEWGRP:MIX=1,2.5e1',                 # new: float array
        'NEWGRP:BIG=40000',                   # new: beyond int16 -> float
        'NEWGRP:S=hello world',               # new: char
        'NEWGRP:SA=x,y1,2',                   # new: string array
        'NEWGRP:ONE=8',                       # later assignment wins
        '-o', out])
    if read_bytes(base) != before:
        fail('set -o %s changed the input %s' % (out, base))
    if listing(work) != sorted(names + [os.path.basename(out)]):
        fail('set -o: the folder holds %s' % listing(work))
    want = expected_params(storage, changes={
        'ANALOG:GEN_SCALE': 'ANALOG:GEN_SCALE float () unlocked "" = 0.25',
        'ANALOG:BITS': 'ANALOG:BITS int16 () unlocked "" = 12',
        'ANALOG:SCALE': 'ANALOG:SCALE float (2) unlocked "" = 1.5, %s' % g9(f32(0.002)),
        'ANALOG:OFFSET': 'ANALOG:OFFSET int16 (2) unlocked "" = 5, -6',
        'MANUFACTURER:COMPANY': 'MANUFACTURER:COMPANY char (9) unlocked "" = "ACME Labs"',
        'MANUFACTURER:SOFTWARE': 'MANUFACTURER:SOFTWARE char (3) unlocked "" = "123"',
        'POINT:DESCRIPTIONS': 'POINT:DESCRIPTIONS char (3,3) unlocked "" = "a", "bb", "c,d"',
        'EVENT:TIMES': 'EVENT:TIMES float (2,2) unlocked "" = 0, 0.5, 1, 2.25',
    }, added=[
        'NEWGRP group unlocked ""',
        'NEWGRP:INTS int16 (3) unlocked "" = 1, -2, 32767',
        'NEWGRP:ONE int16 () unlocked "" = 8',
        'NEWGRP:F float () unlocked "" = 1.5',
        'NEWGRP:MIX float (2) unlocked "" = 1, 25',
        'NEWGRP:BIG float () unlocked "" = 40000',
        'NEWGRP:S char (11) unlocked "" = "hello world"',
        'NEWGRP:SA char (2,3) unlocked "" = "x", "y1", "2"',
    ])
    got = param_lines(tool, out)
    if got != want:
        import difflib
        fail('set (%s): params differ from the expected edit:\n  %s' % (
            storage, '\n  '.join(list(difflib.unified_diff(
                want, got, 'expected', 'c3dtool', lineterm='', n=0))[:30])))
    # The data are untouched; physical values follow the new scaling.
    if text(tool, ['points', out, '--layout', 'long']) != orig_points:
        fail('set (%s): points changed' % storage)
    if text(tool, ['analog', out, '--raw']) != orig_raw:
        fail('set (%s): analog --raw changed' % storage)
    scale, offset, gen = [f32(1.5), f32(0.002)], [5, -6], f32(0.25)
    phys = rows_of(text(tool, ['analog', out]))
    for r in phys[1:]:
        s = int(r[0])
        for c in range(2):
            v = (ex.analog_raw(c, s) - offset[c]) * scale[c] * gen
            if r[2 + c] != g9(v):
                fail('set (%s): analog sample %d channel %d is %s, wanted %s' % (
                    storage, s, c + 1, r[2 + c], g9(v)))
                break
    # The events follow EVENT:TIMES (minutes, seconds).
    ev = rows_of(text(tool, ['events', out]))
    if [r[3:5] for r in ev[2:]] != [['0.5', '51'], ['62.25', '6226']]:
        fail('set EVENT:TIMES: events read %r' % ev[2:])

    # In place: the file changes, no temporary file is left, the mode stays.
    inplace = os.path.join(work, 'inplace-%s.c3d' % storage)
    shutil.copyfile(base, inplace)
    os.chmod(inplace, 0o640)
    names = listing(work)
    expect_ok(tool, ['set', inplace, 'MANUFACTURER:COMPANY=in place',
                     'POINT:UNITS=m'])
    if read_bytes(inplace) == before:
        fail('set in place: %s unchanged' % inplace)
    if listing(work) != names:
        fail('set in place: the folder changed: %s' % (
            sorted(set(listing(work)) ^ set(names))))
    if stat.S_IMODE(os.stat(inplace).st_mode) != 0o640:
        fail('set in place: mode %o, was 640' % stat.S_IMODE(os.stat(inplace).st_mode))
    want = expected_params(storage, changes={
        'MANUFACTURER:COMPANY': 'MANUFACTURER:COMPANY char (8) unlocked "" = "in place"',
        'POINT:UNITS': 'POINT:UNITS char (1) unlocked "" = "m"'})
    if param_lines(tool, inplace) != want:
        fail('set in place: params differ from the expected edit')
    if text(tool, ['points', inplace, '--layout', 'long']) != orig_points:
        fail('set in place: points changed')


def set_errors(tool, work, mkexample):
    base = make_example(mkexample, os.path.join(work, 'err.c3d'))
    before = read_bytes(base)
    out = os.path.join(work, 'err-out.c3d')

    def refused(args, contains=None, target=None):
        expect_refused(tool, ['set', base] + args, base, target or out,
                       contains=contains, before=None if target is None else before)
        if read_bytes(base) != before:
            fail('set %s: refused but changed the input' % ' '.join(args))

    # Managed (layout) parameters, alone or after a good assignment.
    for name, value in (('POINT:USED', '4'), ('POINT:FRAMES', '5'),
                        ('POINT:SCALE', '0.2'), ('POINT:RATE', '50'),
                        ('POINT:DATA_START', '9'), ('ANALOG:USED', '1'),
                        ('ANALOG:RATE', '800'), ('point:used', '3')):
        refused(['%s=%s' % (name, value), '-o', out], contains=name)
    refused(['MANUFACTURER:COMPANY=X', 'POINT:USED=4'], contains='POINT:USED',
            target=base)
    # Values the type cannot hold; nothing written, in place or not.
    refused(['ANALOG:OFFSET=1.5,2', '-o', out], contains='ANALOG:OFFSET')
    refused(['ANALOG:BITS=70000', '-o', out], contains='ANALOG:BITS')
    refused(['ANALOG:BITS=abc', '-o', out], contains='abc')
    refused(['ANALOG:SCALE=1,x'], contains='ANALOG:SCALE', target=base)
    refused(['ANALOG:GEN_SCALE=1e39', '-o', out], contains='ANALOG:GEN_SCALE')
    refused(['ANALOG:GEN_SCALE=inf', '-o', out], contains='ANALOG:GEN_SCALE')

    # Locked parameter: refused without --force, kept locked with it.
    locked = locked_copy(base, os.path.join(work, 'locked.c3d'))
    lines = param_lines(tool, locked)
    if 'MANUFACTURER:COMPANY char (6) locked "" = "libc3d"' not in lines:
        fail('locked_copy: the patched parameter does not read as locked')
    lbefore = read_bytes(locked)
    expect_refused(tool, ['set', locked, 'MANUFACTURER:COMPANY=X'], locked, locked,
                   contains='locked', before=lbefore)
    expect_refused(tool, ['set', locked, 'MANUFACTURER:COMPANY=X', '-o', out],
                   locked, out, contains='--force')
    expect_ok(tool, ['set', locked, 'MANUFACTURER:SOFTWARE=unlocked one', '-o', out])
    expect_ok(tool, ['set', locked, 'MANUFACTURER:COMPANY=X', '--force'])
    want = [l for l in lines]
    want[want.index('MANUFACTURER:COMPANY char (6) locked "" = "libc3d"')] = \
        'MANUFACTURER:COMPANY char (1) locked "" = "X"'
    if param_lines(tool, locked) != want:
        fail('set --force on a locked parameter: params %r' % param_lines(tool, locked)[-3:])
    # Locked group: its parameters, old and new, need --force.
    glocked = locked_copy(base, os.path.join(work, 'glocked.c3d'), group_too=True)
    if 'MANUFACTURER group locked "file creator"' not in param_lines(tool, glocked):
        fail('locked_copy: the patched group does not read as locked')
    gbefore = read_bytes(glocked)
    for a in ('MANUFACTURER:SOFTWARE=x', 'MANUFACTURER:NEW=1'):
        expect_refused(tool, ['set', glocked, a], glocked, glocked,
                       contains='locked', before=gbefore)
    expect_ok(tool, ['set', glocked, 'MANUFACTURER:NEW=1', '--force', '-o', out])
    if 'MANUFACTURER:NEW int16 () unlocked "" = 1' not in param_lines(tool, out):
        fail('set --force MANUFACTURER:NEW=1: not in params')

    # The file cannot be read.
    os.unlink(out)
    missing = os.path.join(work, 'missing.c3d')
    expect_refused(tool, ['set', missing, 'A:B=1', '-o', out], missing, out, offset=False,
                   contains='cannot open: No such file or directory')
    # Usage errors (nothing opened, nothing written).
    for args in (['set'], ['set', base], ['set', base, 'NOEQUALS'],
                 ['set', base, 'NOCOLON=1'], ['set', base, ':PARAM=1'],
                 ['set', base, 'GROUP:=1'], ['set', base, 'G=P:1'],
                 ['set', base, 'A:B=1', '-o'], ['set', base, 'A:B=1', '-o', ''],
                 ['set', base, 'A:B=1', '--force=yes'],
                 ['set', base, 'A:B=1', '--bogus']):
        expect_usage_error(tool, args)
    if read_bytes(base) != before or os.path.exists(out):
        fail('set usage errors changed the input or wrote OUT')


# ---------------------------------------------------------------------------
# cut

def check_cut(tool, src, dst, lo, hi, what):
    """dst = src cut to frames lo..hi: compared with src's own rows."""
    info = info_of(tool, dst)
    if (info.get('first_frame'), info.get('last_frame'), info.get('frames')) != (
            str(lo), str(hi), str(hi - lo + 1)):
        fail('%s: frames %s..%s (%s), wanted %d..%d (%d)' % (
            what, info.get('first_frame'), info.get('last_frame'),
            info.get('frames'), lo, hi, hi - lo + 1))
    rate = float(info_of(tool, src)['point_rate'])   # %.9g of the rate
    for layout in ('wide', 'long'):
        a = rows_of(text(tool, ['points', src, '--layout', layout]))
        b = rows_of(text(tool, ['points', dst, '--layout', layout]))
        if not a or not b:
            fail('%s: no points output' % what)
            return
        keep = [r for r in a[1:] if lo <= int(r[0]) <= hi]
        if b[0] != a[0] or len(b) - 1 != len(keep):
            fail('%s: points %s: %d rows, wanted %d' % (what, layout, len(b) - 1, len(keep)))
            continue
        for x, y in zip(keep, b[1:]):
            if layout == 'wide':
                # capture time: a frame keeps its time, (frame - 1) / rate
                t = (int(x[0]) - 1) / rate
                if abs(float(y[1]) - t) > 1e-7 * max(1.0, t):
                    fail('%s: frame %s at time %s, wanted %.9g' % (what, y[0], y[1], t))
                    break
                x, y = x[:1] + x[2:], y[:1] + y[2:]
            if x != y:
                fail('%s: points %s row %r, wanted %r' % (what, layout, y, x))
                break
    # Analog: the samples of those frames, numbered from 0.
    if int(info_of(tool, src)['analog_channels']) == 0:
        return
    spf = int(info_of(tool, src)['samples_per_frame'])
    first = int(info_of(tool, src)['first_frame'])
    a = rows_of(text(tool, ['analog', src, '--raw']))
    b = rows_of(text(tool, ['analog', dst, '--raw']))
    keep = a[1 + (lo - first) * spf: 1 + (hi - first + 1) * spf]
    if not a or not b or b[0] != a[0] or [r[2:] for r in b[1:]] != [r[2:] for r in keep]:
        fail('%s: analog --raw rows differ from the original\'s samples' % what)
    if [r[0] for r in b[1:]] != [str(i) for i in range(len(keep))]:
        fail('%s: analog sample numbers do not count from 0' % what)
    if text(tool, ['get', dst, 'POINT:FRAMES']) != '%d\n' % (hi - lo + 1):
        fail('%s: POINT:FRAMES is not %d' % (what, hi - lo + 1))


def test_cut(tool, mkexample, work):
    work = fresh(work, 'cut')
    for proc, storage in (('intel', 'int'), ('dec', 'float'), ('mips', 'int')):
        src = make_example(mkexample, os.path.join(work, 'ex-%s-%s.c3d' % (proc, storage)),
                           proc, storage)
        for spec, lo, hi in (('3:7', 3, 7), ('1:10', 1, 10), ('5', 5, 5),
                             ('8:', 8, 10), (':2', 1, 2), ('4:5', 4, 5)):
            dst = os.path.join(work, 'cut-%s-%s-%s.c3d' % (proc, storage, spec.replace(':', '_')))
            expect_ok(tool, ['cut', src, dst, '--frames', spec])
            check_cut(tool, src, dst, lo, hi, 'cut --frames %s (%s %s)' % (spec, proc, storage))
        # The example's own values for 3:7 (EXAMPLE.md, f = 2..6).
        dst = os.path.join(work, 'cut-%s-%s-3_7.c3d' % (proc, storage))
        want = ex.points_long(range(2, 7)).split('\n')
        if text(tool, ['points', dst, '--layout', 'long']).split('\n') != want:
            fail('cut --frames 3:7: points differ from the example formulas')
        # Header event RHS1 (frame 4) stays on frame 4, so at its capture
        # time 0.03 s (stored 0.01 s after the new first frame: --time trial);
        # EVENT group events (capture-absolute times) keep times and frames.
        ev = rows_of(text(tool, ['events', dst]))
        orig = rows_of(ex.events())
        trial = rows_of(text(tool, ['events', dst, '--time', 'trial']))
        if len(ev) != 4 or ev[2:] != orig[2:] or ev[1][:3] != orig[1][:3] or ev[1][4] != '4' \
                or abs(float(ev[1][3]) - 0.03) > 1e-6 or abs(float(trial[1][3]) - 0.01) > 1e-6:
            fail('cut --frames 3:7: events %r (--time trial %r)' % (ev, trial))
        # Frames the file does not hold, and usage errors.
        out = os.path.join(work, 'cut-refused.c3d')
        for spec in ('0:12', '11:12', '9:11', '11', '11:'):
            expect_refused(tool, ['cut', src, out, '--frames', spec], src, out,
                           contains=spec)
        for args in (['cut', src, out], ['cut', src, '--frames', '1:2'],
                     ['cut', src, out, '--frames', '5:3'],
                     ['cut', src, out, '--frames', 'x'],
                     ['cut', src, out, '--frames', ':'],
                     ['cut', src, out, '--frames', '-1:3'],
                     ['cut', src, out, 'extra', '--frames', '1:2']):
            expect_usage_error(tool, args)
            if os.path.exists(out):
                fail('%s: wrote OUT' % describe(args))
                os.unlink(out)


# ---------------------------------------------------------------------------
# rename

def renamed(labels, mapping):
    """labels with the first one equal to each key of mapping renamed (the
    point or channel the label lookup finds), all keys at once."""
    out = list(labels)
    for old, new in mapping.items():
        for i, l in enumerate(labels):
            if l.upper() == old.upper():
                out[i] = new
                break
    return out


def check_rename(tool, src, dst, point_map, channel_map, what):
    """Header rows renamed as the maps say; every data row identical."""
    a = rows_of(text(tool, ['points', src]))
    b = rows_of(text(tool, ['points', dst]))
    if not a or not b:
        fail('%s: no points output' % what)
        return
    labels = [h[:-2] for h in a[0][2::3]]
    new = renamed(labels, point_map)
    want = a[0][:2] + [l + c for l in new for c in ('_X', '_Y', '_Z')]
    if b[0] != want:
        fail('%s: points header %r, wanted %r' % (what, b[0], want))
    if a[1:] != b[1:]:
        fail('%s: points data rows differ from the original' % what)
    a = rows_of(text(tool, ['points', src, '--layout', 'long']))
    b = rows_of(text(tool, ['points', dst, '--layout', 'long']))
    want = [a[0]] + [r[:2] + [new[int(r[1]) - 1]] + r[3:] for r in a[1:]]
    if b != want:
        fail('%s: points --layout long rows differ from the original' % what)
    for args in (['analog'], ['analog', '--raw']):
        a = rows_of(text(tool, [args[0], src] + args[1:]))
        b = rows_of(text(tool, [args[0], dst] + args[1:]))
        if not a and not b:  # no channels in either: an error in both
            continue
        if not a or not b:
            fail('%s: no %s output' % (what, ' '.join(args)))
            return
        want = a[0][:2] + renamed(a[0][2:], channel_map)
        if b[0] != want:
            fail('%s: %s header %r, wanted %r' % (what, ' '.join(args), b[0], want))
        if a[1:] != b[1:]:
            fail('%s: %s data rows differ from the original' % (what, ' '.join(args)))


def test_rename(tool, mkexample, work):
    work = fresh(work, 'rename')
    for proc, storage in (('intel', 'int'), ('mips', 'float')):
        src = make_example(mkexample, os.path.join(work, 'ex-%s.c3d' % storage), proc, storage)
        dst = os.path.join(work, 'renamed-%s.c3d' % storage)
        expect_ok(tool, ['rename', src, dst, 'lasi=L.ASIS', 'FZ1=Force', 'Emg1=EMG 1'])
        check_rename(tool, src, dst, {'LASI': 'L.ASIS'}, {'FZ1': 'Force', 'EMG1': 'EMG 1'},
                     'rename (%s)' % storage)
        if text(tool, ['get', dst, 'POINT:LABELS']) != 'L.ASIS\nRASI\nLHEE\n':
            fail('rename: POINT:LABELS reads %r' % text(tool, ['get', dst, 'POINT:LABELS']))
        # Applied in order: a swap through a temporary name.
        dst = os.path.join(work, 'swapped-%s.c3d' % storage)
        expect_ok(tool, ['rename', src, dst, 'LASI=TMP', 'RASI=LASI', 'TMP=RASI'])
        check_rename(tool, src, dst, {'LASI': 'RASI', 'RASI': 'LASI'}, {}, 'rename swap')
        # Refused: unknown label, a label another point has, empty NEW.
        out = os.path.join(work, 'refused.c3d')
        expect_refused(tool, ['rename', src, out, 'NOPE=X'], src, out, contains='NOPE',
                       offset=False)
        expect_refused(tool, ['rename', src, out, 'LASI=A', 'NOPE=X'], src, out,
                       contains='NOPE', offset=False)
        expect_refused(tool, ['rename', src, out, 'LASI=rasi'], src, out, contains='rasi')
        expect_refused(tool, ['rename', src, out, 'FZ1=emg1'], src, out, contains='emg1')
        for args in (['rename', src, out], ['rename', src, out, 'LASI'],
                     ['rename', src, out, '=X'], ['rename', src, out, 'LASI='],
                     ['rename', src], ['rename', src, out, 'LASI=X', '--bogus']):
            expect_usage_error(tool, args)
            if os.path.exists(out):
                fail('%s: wrote OUT' % describe(args))
                os.unlink(out)
    # A label that is both a point and a channel: both are renamed.
    # ANALOG:LABELS is stored as "FZ1 EMG1" (4, 2): patch FZ1 to LASI.
    both = clitest.patched_copy(src, os.path.join(work, 'both.c3d'),
                                b'FZ1 EMG1', b'LASIEMG1')
    if text(tool, ['analog', both]).split('\n')[0] != 'sample,time,LASI,EMG1':
        fail('patched copy: channel 1 is not LASI')
    dst = os.path.join(work, 'both-renamed.c3d')
    expect_ok(tool, ['rename', both, dst, 'LASI=BOTH'])
    check_rename(tool, both, dst, {'LASI': 'BOTH'}, {'LASI': 'BOTH'}, 'rename point+channel')


# ---------------------------------------------------------------------------
# events

def event_row(label, context, t, description=''):
    """An EVENT group event as `events` lists it: the time is stored as
    float32 minutes and seconds; frame = round(t * rate) + 1."""
    minutes = float(int(t // 60))
    seconds = f32(t - 60 * minutes)
    time = 60.0 * f32(minutes) + seconds
    return ['event', label, context, g9(time),
            str(half_up(time * ex.POINT_RATE) + 1), description]


def test_events(tool, mkexample, work):
    work = fresh(work, 'events')
    orig = rows_of(ex.events())
    header, rhs1, strike, off = orig
    for proc, storage in (('intel', 'int'), ('dec', 'float')):
        src = make_example(mkexample, os.path.join(work, 'ex-%s.c3d' % storage), proc, storage)
        before = read_bytes(src)
        points = text(tool, ['points', src, '--layout', 'long'])
        raw = text(tool, ['analog', src, '--raw'])
        # The read-only listing is unchanged (the golden rows).
        if text(tool, ['events', src]) != ex.events():
            fail('events %s: listing differs from the example' % src)

        def edit(args, want, what):
            dst = os.path.join(work, 'edited.c3d')
            names = listing(work)
            expect_ok(tool, ['events', src] + args + ['-o', dst])
            if read_bytes(src) != before:
                fail('%s: changed the input' % what)
            if listing(work) != sorted(set(names) | {'edited.c3d'}):
                fail('%s: files left behind: %s' % (what, listing(work)))
            got = rows_of(text(tool, ['events', dst]))
            if got != [header] + want:
                fail('%s: events\n    %r\n  wanted\n    %r' % (what, got[1:], want))
            if text(tool, ['points', dst, '--layout', 'long']) != points or \
                    text(tool, ['analog', dst, '--raw']) != raw:
                fail('%s: the data changed' % what)
            return dst

        edit(['--add', 'Heel Strike@0.05:Left'],
             [rhs1, strike, off, event_row('Heel Strike', 'Left', 0.05)], 'add')
        edit(['--add', 'General@0', '--add', 'Long@61.5:General', '--add', 'a@b@2:x:y'],
             [rhs1, strike, off, event_row('General', '', 0.0),
              event_row('Long', 'General', 61.5), event_row('a@b', 'x:y', 2.0)],
             'add several (minutes, @ in the label, : in the context)')
        edit(['--remove', 'foot strike'], [rhs1, off], 'remove an EVENT group event')
        edit(['--remove', 'RHS1'], [strike, off], 'remove the header event')
        edit(['--remove', 'RHS1', '--remove', 'Foot Strike', '--remove', 'FOOT OFF'], [],
             'remove every event')
        # Removals come first, whatever the order on the command line.
        edit(['--add', 'Foot Off@0.3:Left', '--remove', 'Foot Off'],
             [rhs1, strike, event_row('Foot Off', 'Left', 0.3)], 'replace')
        # Every event with the label goes, header or EVENT group.
        twice = os.path.join(work, 'twice.c3d')
        expect_ok(tool, ['events', src, '--add', 'RHS1@0.09:Right', '--add',
                         'Foot Off@0.5', '-o', twice])
        got = rows_of(text(tool, ['events', twice]))
        if got != [header, rhs1, strike, off, event_row('RHS1', 'Right', 0.09),
                   event_row('Foot Off', '', 0.5)]:
            fail('events --add twice: %r' % got)
        expect_ok(tool, ['events', twice, '--remove', 'foot off', '--remove', 'rhs1',
                         '-o', twice])
        if rows_of(text(tool, ['events', twice])) != [header, strike]:
            fail('events --remove of repeated labels: %r' % rows_of(text(tool, ['events', twice])))
        # Refused and usage errors: nothing written.
        out = os.path.join(work, 'refused.c3d')
        expect_refused(tool, ['events', src, '--remove', 'Nope', '-o', out], src, out,
                       contains="no event 'Nope'", offset=False)
        expect_refused(tool, ['events', src, '--add', 'X@1', '--remove', 'Nope', '-o', out],
                       src, out, offset=False)
        expect_refused(tool, ['events', src, '--add', 'L' * 300 + '@1', '-o', out], src, out)
        for args in (['events', src, '--add', 'X@1'], ['events', src, '-o', out],
                     ['events', src, '--add', 'X', '-o', out],
                     ['events', src, '--add', '@1', '-o', out],
                     ['events', src, '--add', 'X@', '-o', out],
                     ['events', src, '--add', 'X@-1', '-o', out],
                     ['events', src, '--add', 'X@abc:Left', '-o', out],
                     ['events', src, '--add', 'X@nan', '-o', out],
                     ['events', src, '--remove', '', '-o', out],
                     ['events', src, '--remove'], ['events', src, '--json']):
            expect_usage_error(tool, args)
            if os.path.exists(out):
                fail('%s: wrote OUT' % describe(args))
                os.unlink(out)
        missing = os.path.join(work, 'missing.c3d')
        expect_refused(tool, ['events', missing, '--remove', 'X', '-o', out], missing, out,
                       offset=False, contains='cannot open: No such file or directory')


# ---------------------------------------------------------------------------
# samples

# A few sample files for the detailed checks: DEC/Intel/MIPS, integer and
# float, unsigned analog, a truncated data section, header/parameter
# mismatches, no analog.
FEW = ['sample_02/dec_int.c3d', 'sample_02/sgi_real.c3d', 'sample_01/Eb015pi.c3d',
       'sample_07/16bitanalog.c3d', 'sample_27/kyowadengyo.c3d',
       'sample_13/golfswing.c3d', 'sample_16/basketball.c3d', 'sample_10/TYPE-3.c3d']


def sample_paths(samples):
    return cliutil.sample_files(samples)


def test_samples(tool, samples, work):
    if not os.path.isdir(samples):
        print('SKIP: no sample directory %s (set C3D_SAMPLES)' % samples)
        sys.exit(77)
    paths = sample_paths(samples)
    if not paths:
        print('SKIP: no .c3d files under %s' % samples)
        sys.exit(77)
    work = fresh(work, 'samples')
    counter = iter(range(10 ** 9))

    def out_path(tag):
        # A folder per output: jobs run in parallel, and the checks for
        # files left behind look at the whole folder.
        d = os.path.join(work, '%s-%d' % (tag, next(counter)))
        os.makedirs(d)
        return os.path.join(d, 'out.c3d')

    # convert with no option: the same bytes for every file that opens.
    def identical(path):
        dst = out_path('same')
        rc, _, _ = run(tool, ['info', path])
        if rc == 0:
            expect_ok(tool, ['convert', path, dst])
            if not os.path.exists(dst) or read_bytes(dst) != read_bytes(path):
                fail('convert %s with no option: bytes differ' % path)
        else:
            expect_refused(tool, ['convert', path, dst], path, dst)
        if os.path.exists(dst):
            os.unlink(dst)
        return rc == 0
    opened = clitest.parallel(identical, paths)
    print('%d sample files, %d open, convert with no option checked' % (
        len(paths), sum(opened)))

    few = [os.path.join(samples, f) for f in FEW if os.path.exists(os.path.join(samples, f))]
    if len(few) < 3:   # another sample set: its first files that open
        few = [p for p, ok in zip(paths, opened) if ok][:5]
    refused = []

    def encode(job):
        path, proc, storage = job
        dst = out_path('enc')
        rc, _, err = run(tool, ['convert', path, dst, '--processor', proc,
                                '--storage', storage], timeout=600)
        if rc != 0:
            # Refused: one error line (about IN or OUT), and no OUT.
            expect_refused(tool, ['convert', path, dst, '--processor', proc,
                                  '--storage', storage], (path, dst), dst)
            refused.append('%s -> %s/%s: %s' % (os.path.basename(path), proc, storage,
                                                err.strip()))
            return
        check_conversion(tool, path, dst, proc, storage)
        os.unlink(dst)
    clitest.parallel(encode, [(p, pr, s) for p in few for pr, s in ENCODINGS])
    for r in refused:
        print('refused: ' + r)
    # A refusal is legitimate only for float -> integer storage.
    for r in refused:
        if not r.split(': ', 1)[0].endswith('/int'):
            fail('conversion refused outside float -> int: %s' % r)

    def edits(path):
        info = info_of(tool, path)
        lo, hi = int(info['first_frame']), int(info['last_frame'])
        # set: a new parameter and a changed string; data untouched.
        dst = out_path('set')
        expect_ok(tool, ['set', path, 'ZZTEST:VALUE=1,2,3', 'ZZTEST:NAME=x,y', '-o', dst])
        want = param_lines(tool, path) + ['ZZTEST group unlocked ""',
                                          'ZZTEST:VALUE int16 (3) unlocked "" = 1, 2, 3',
                                          'ZZTEST:NAME char (1,2) unlocked "" = "x", "y"']
        got = param_lines(tool, dst)
        compare_params(want, got, 'set on %s' % path, allow=LAYOUT,
                       analog_format=info['analog_format'])
        for args in (['points', '--layout', 'long'], ['analog', '--raw'], ['events']):
            if text(tool, [args[0], path] + args[1:]) != text(tool, [args[0], dst] + args[1:]):
                fail('set on %s: %s changed' % (path, ' '.join(args)))
        os.unlink(dst)
        # cut: the middle third.
        if hi - lo >= 2:
            a, b = lo + (hi - lo) // 3, hi - (hi - lo) // 3
            dst = out_path('cut')
            expect_ok(tool, ['cut', path, dst, '--frames', '%d:%d' % (a, b)])
            check_cut(tool, path, dst, a, b, 'cut %d:%d on %s' % (a, b, path))
            os.unlink(dst)
        # rename the first point and the first channel.
        pmap, cmap, pairs = {}, {}, []
        if int(info['points']) > 0:
            label = text(tool, ['get', path, 'POINT:LABELS']).split('\n')[0].strip()
            if label and rows_of(text(tool, ['points', path]))[0][2] == label + '_X':
                pmap[label] = 'ZZ_RENAMED_P'
                pairs.append(label + '=ZZ_RENAMED_P')
        if int(info['analog_channels']) > 0:
            label = rows_of(text(tool, ['analog', path]))[0][2]
            if label and label not in pmap:
                cmap[label] = 'ZZ_RENAMED_C'
                pairs.append(label + '=ZZ_RENAMED_C')
        if pairs:
            dst = out_path('rename')
            expect_ok(tool, ['rename', path, dst] + pairs)
            check_rename(tool, path, dst, pmap, cmap, 'rename on %s' % path)
            os.unlink(dst)
        # events: one added, then all of them removed again.
        dst = out_path('events')
        expect_ok(tool, ['events', path, '--add', 'ZZ Added@1.25:General', '-o', dst])
        rate = float(info['point_rate'])
        row = ['event', 'ZZ Added', 'General', '1.25', str(half_up(1.25 * rate) + 1), '']
        orig = rows_of(text(tool, ['events', path]))
        got = rows_of(text(tool, ['events', dst]))
        if got != orig + [row]:
            fail('events --add on %s: %r, wanted the original + %r' % (path, got[-2:], row))
        labels = sorted(set(r[1] for r in got[1:] if r[1]))
        args = ['events', dst]
        for l in labels:
            args += ['--remove', l]
        expect_ok(tool, args + ['-o', dst])
        left = [r for r in rows_of(text(tool, ['events', dst]))[1:] if r[1]]
        if left:
            fail('events --remove of every label on %s left %r' % (path, left))
        os.unlink(dst)
    clitest.parallel(edits, few)
    print('%d files converted to six encodings and edited' % len(few))


def main(argv):
    if len(argv) < 2:
        print(__doc__)
        return 2
    mode = argv[1]
    tests = {'convert': test_convert, 'set': test_set, 'cut': test_cut,
             'rename': test_rename, 'events': test_events}
    if mode in tests and len(argv) == 5:
        tests[mode](*argv[2:5])
    elif mode == 'samples' and len(argv) == 5:
        samples = os.environ.get('C3D_SAMPLES') or argv[3]
        test_samples(argv[2], samples, argv[4])
    else:
        print(__doc__)
        return 2
    if clitest.failures:
        print('%d failure(s)' % len(clitest.failures))
        return 1
    print('all passed')
    return 0


if __name__ == '__main__':
    sys.exit(main(sys.argv))
