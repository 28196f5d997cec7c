"""Values the file cannot hold are refused, not stored as something else:
`c3dtool events FILE --add X@1e300` would store +inf in the 32-bit float
EVENT:TIMES (it did); it is an error naming the event, and OUT is not
written.  A time a float holds (3e38) is stored and read back.  info on a
file with 28 orphan groups shows 10 of those diagnostics and counts the
rest on one diagnostics_not_shown line (--json lists them all).  diff A A
--forces is equal when both have the same unusable plates.

Outputs sized by what the file holds, not by what it declares: a 2 KB
file declaring FORCE_PLATFORM:USED 65535 gave 5.3 MB of info lines (now 10
plate lines and a plates_not_shown count) and a MAT file with an element
per plate (v5 253 KB in 1.4 s, v7.3 still running after 9 minutes; now
the same size as for 11 declared plates, forces_not_shown counting the
rest).  A 1 KB file declaring 32767 channels and no frames took 44 s (26 MB) for
MAT v7.3 (a label cell each); a file without frames now has no channel or
point columns, analog_channels_not_shown / points_not_shown count them.
8000 parameter names that become one MATLAB name (A-+*, A.,! ...) took
minutes (4000: 30 s): the suffixes are found through a hash now.

usage: valuestest.py C3DTOOL MKEXAMPLE WORKDIR
"""
import csv
import io
import json
import os
import shutil
import subprocess
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)),
                                '..', 'cli'))
from cliutil import fail, failures, run, expect_silent, expect_error  # noqa: E402
from forcestest import Param, write_c3d  # noqa: E402

NO_MATIO = 'MAT export needs libmatio'


def orphan_every_parameter(src, dst):
    """A copy of the (Intel) file whose parameter records all name group ids
    that have no group record: one PARAM_ORPHAN diagnostic per id."""
    data = bytearray(open(src, 'rb').read())
    pos = (data[0] - 1) * 512 + 4
    k = 0
    while pos + 4 <= len(data):
        nlen = abs(int.from_bytes(data[pos:pos + 1], 'little', signed=True))
        if nlen == 0:
            break
        gid = int.from_bytes(data[pos + 1:pos + 2], 'little', signed=True)
        if gid > 0:
            data[pos + 1] = 60 + k  # ids 60.. have no group
            k += 1
        at = pos + 2 + nlen
        nxt = int.from_bytes(data[at:at + 2], 'little')
        if nxt == 0:
            break
        pos = at + nxt
    open(dst, 'wb').write(bytes(data))
    return k


def check_info_summary(tool, ex, work):
    """info shows at most 10 diagnostics of one code, then counts the rest."""
    path = os.path.join(work, 'orphans.c3d')
    n = orphan_every_parameter(ex, path)
    rc, text, err = run(tool, ['info', path])
    lines = text.splitlines()
    shown = [x for x in lines if x.startswith('diagnostic: 4 ')]
    rest = [x for x in lines if x.startswith('diagnostics_not_shown: 4 ')]
    total = [x for x in lines if x.startswith('diagnostics: ')]
    if n <= 10 or len(shown) != 10 or rest != ['diagnostics_not_shown: 4 param_orphan %d' % (n - 10)]:
        fail('info on %d orphan groups: %d diagnostic lines, summary %r' % (n, len(shown), rest))
    if not total or int(total[0].split()[1]) < n:
        fail('info: diagnostics count %r for %d orphan groups' % (total, n))
    rc, text, err = run(tool, ['info', path, '--json'])
    try:
        listed = [d for d in json.loads(text)['diagnostics'] if d['code'] == 4]
        if len(listed) != n:
            fail('info --json lists %d of %d orphan diagnostics' % (len(listed), n))
    except ValueError as e:
        fail('info --json: %s' % e)


def check_diff_unusable_plates(tool, ex, work):
    """diff A A --forces is equal when A's plates cannot be modelled (they
    were reported as differences, in A and in B)."""
    fp = os.path.join(work, 'plates.c3d')
    expect_silent(tool, ['set', ex, 'FORCE_PLATFORM:USED=2', '-o', fp])
    rc, text, err = run(tool, ['diff', fp, fp, '--forces'])
    if rc != 0 or 'unusable' in text:
        fail('diff A A --forces with unusable plates: status %d, %r' % (rc, text))
    rc, text, err = run(tool, ['diff', fp, fp, '--forces', '--json'])
    try:
        d = json.loads(text)
        if rc != 0 or not d['equal'] or d['forces']['unusable_a'] or d['forces']['unusable_b']:
            fail('diff --json A A --forces: status %d, %r' % (rc, text[:300]))
    except (ValueError, KeyError) as e:
        fail('diff --json A A --forces: %s' % e)


def declared_plates(tool, ex, work, n):
    path = os.path.join(work, 'plates%d.c3d' % n)
    expect_silent(tool, ['set', ex, 'FORCE_PLATFORM:USED=%d' % n, '-o', path])
    return path


def check_info_plates(tool, ex, work):
    """info shows 10 unusable plates and counts the rest."""
    path = declared_plates(tool, ex, work, 65535)
    rc, text, err = run(tool, ['info', path])
    lines = text.splitlines()
    plates = [x for x in lines if x.startswith('plate: ')]
    rest = [x for x in lines if x.startswith('plates_not_shown: ')]
    if rc != 0 or len(plates) != 10 or rest != ['plates_not_shown: 65525 unusable'] \
            or len(text) > 4096:
        fail('info on 65535 unusable plates: %d bytes, %d plate lines, %r'
             % (len(text), len(plates), rest))
    rc, text, err = run(tool, ['info', path, '--json'])
    try:
        if len(json.loads(text)['plates']) != 65535:
            fail('info --json does not list the 65535 plates')
    except (ValueError, KeyError) as e:
        fail('info --json: %s' % e)


def mat_export(tool, path, out, version):
    """(status, size of OUT, stderr); status None when it took over 60 s."""
    try:
        rc, text, err = run(tool, ['export', path, out, '--mat-version', version],
                            timeout=60)
    except subprocess.TimeoutExpired:
        return None, 0, 'timed out'
    return rc, os.path.getsize(out) if os.path.exists(out) else 0, err


def read_mat(path, version):
    """The c3d struct's forces (list of plate numbers) and
    forces_not_shown, or None when no reader is installed."""
    try:
        if version == '5':
            import scipy.io
            c3d = scipy.io.loadmat(path)['c3d'][0, 0]
            forces = c3d['forces']
            plates = [int(forces[0, k]['plate'][0, 0]) for k in range(forces.shape[1])]
            return plates, int(c3d['forces_not_shown'][0, 0])
        import h5py
        with h5py.File(path, 'r') as f:
            c3d = f['c3d']
            refs = c3d['forces']['plate'][()].ravel()
            plates = [int(f[r][()].ravel()[0]) for r in refs]
            return plates, int(c3d['forces_not_shown'][()].ravel()[0])
    except ImportError:
        return None


def check_mat_plates(tool, ex, work):
    """MAT files as large for 65535 declared unusable plates as for 11."""
    many, few = declared_plates(tool, ex, work, 65535), declared_plates(tool, ex, work, 11)
    for version in ('5', '7.3'):
        tag = version.replace('.', '')
        rc, big, err = mat_export(tool, many, os.path.join(work, 'many%s.mat' % tag), version)
        if rc != 0 and NO_MATIO in err:
            print('SKIP: MAT export (c3dtool built without libmatio)')
            return
        rc2, small, err2 = mat_export(tool, few, os.path.join(work, 'few%s.mat' % tag), version)
        if rc != 0 or rc2 != 0 or big > small * 1.1 + 4096:
            fail('mat v%s: 65535 declared plates: status %r, %d bytes (11 plates: %d bytes); %s'
                 % (version, rc, big, small, err))
            continue
        got = read_mat(os.path.join(work, 'many%s.mat' % tag), version)
        if got is not None and got != (list(range(1, 11)), 65525):
            fail('mat v%s: forces %r, want plates 1..10 and 65525 not shown' % (version, got))
        print('mat v%s: %d bytes for 65535 declared plates, %d for 11' % (version, big, small))


def no_frames_file(path, channels, points):
    """A file declaring channels and points but holding no frame."""
    ds = Param('DATA_START', 'int16', [], [0])
    point = [Param('USED', 'int16', [], [points]), Param('SCALE', 'float', [], [-1.0]),
             Param('RATE', 'float', [], [100.0]), ds, Param('FRAMES', 'int16', [], [0])]
    analog = [Param('USED', 'int16', [], [channels]), Param('RATE', 'float', [], [100.0]),
              Param('GEN_SCALE', 'float', [], [1.0])]
    write_c3d(path, [('POINT', point), ('ANALOG', analog)], ds, 0, 1, 100.0, 1, [[]])


def check_mat_no_frames(tool, work):
    """No label cell per declared channel or point of a file without frames."""
    path = os.path.join(work, 'noframes.c3d')
    no_frames_file(path, 32767, 32767)
    for version in ('5', '7.3'):
        out = os.path.join(work, 'noframes%s.mat' % version.replace('.', ''))
        rc, size, err = mat_export(tool, path, out, version)
        if rc != 0 and NO_MATIO in err:
            return
        if rc != 0 or size > 256 * 1024:
            fail('mat v%s of 32767 declared channels and points, no frames: status %r, '
                 '%d bytes; %s' % (version, rc, size, err))
            continue
        try:
            if version == '5':
                import scipy.io
                c3d = scipy.io.loadmat(out)['c3d'][0, 0]
                counts = (int(c3d['analog_channels_not_shown'][0, 0]),
                          int(c3d['points_not_shown'][0, 0]), c3d['analog_labels'].size)
                if counts != (32767, 32767, 0):
                    fail('mat v5 without frames: not shown / labels %r' % (counts,))
        except ImportError:
            pass
        print('mat v%s: %d bytes for 32767 declared channels and points, no frames'
              % (version, size))


def colliding_names_file(path, n):
    """n parameters TEST:A<three punctuation characters>: all become the
    MATLAB name A___ and take suffixes _2, _3, ..."""
    punct = [chr(c) for c in range(33, 127) if not chr(c).isalnum() and chr(c) not in ':_']
    names = ['A' + a + b + c for a in punct for b in punct for c in punct][:n]
    ds = Param('DATA_START', 'int16', [], [0])
    point = [Param('USED', 'int16', [], [0]), Param('SCALE', 'float', [], [-1.0]),
             Param('RATE', 'float', [], [100.0]), ds, Param('FRAMES', 'int16', [], [1])]
    analog = [Param('USED', 'int16', [], [0]), Param('RATE', 'float', [], [100.0])]
    test = [Param(nm, 'int16', [], [i]) for i, nm in enumerate(names)]
    write_c3d(path, [('POINT', point), ('ANALOG', analog), ('TEST', test)], ds, 1, 1, 100.0, 1,
              [[]])


def check_mat_colliding_names(tool, work):
    """8000 parameter names that become one MATLAB name: each probed the
    suffixes through a pass over the fields (4000: 30 s, 8000: minutes);
    a hash of the names taken now.  The names are as before: A___,
    A____2, A____3, ... in file order (the time bound is 60 s, a 100-fold
    margin over the 0.2 s it takes)."""
    path = os.path.join(work, 'colliding.c3d')
    colliding_names_file(path, 8000)
    out = os.path.join(work, 'colliding.mat')
    rc, size, err = mat_export(tool, path, out, '5')
    if rc != 0 and NO_MATIO in err:
        return
    if rc != 0:
        fail('mat of 8000 colliding parameter names: status %r; %s' % (rc, err))
        return
    try:
        import scipy.io
        test = scipy.io.loadmat(out)['c3d'][0, 0]['parameters'][0, 0]['TEST'][0, 0]
        names = test.dtype.names
        want = ['A___'] + ['A____%d' % k for k in range(2, 8001)]
        if list(names) != want or int(test['A____8000'][0, 0]) != 7999:
            fail('mat colliding names: %r ... (%d)' % (names[:4], len(names)))
    except ImportError:
        pass


def main():
    tool, mkexample, work = sys.argv[1:4]
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    ex = os.path.join(work, 'example.c3d')
    subprocess.run([mkexample, ex], check=True)
    out = os.path.join(work, 'out.c3d')
    for t in ('1e300', '3.5e38', '1e39'):
        expect_error(tool, ['events', ex, '--add', 'Huge@' + t, '-o', out], 1,
                     "add event 'Huge'")
        if os.path.exists(out):
            fail('events --add Huge@%s wrote OUT' % t)
    expect_silent(tool, ['events', ex, '--add', 'Big@3e38', '-o', out])
    rc, text, err = run(tool, ['events', out])
    rows = [r for r in csv.DictReader(io.StringIO(text)) if r['label'] == 'Big']
    if rc != 0 or len(rows) != 1 or not (2.9e38 < float(rows[0]['time']) < 3.1e38):
        fail('events --add Big@3e38: read back %r (status %d, %r)' % (rows, rc, err))
    check_info_summary(tool, ex, work)
    check_diff_unusable_plates(tool, ex, work)
    check_info_plates(tool, ex, work)
    check_mat_plates(tool, ex, work)
    check_mat_no_frames(tool, work)
    check_mat_colliding_names(tool, work)
    if failures:
        print('%d failure(s)' % len(failures))
        return 1
    print('ok: event times beyond a float refused')
    return 0


if __name__ == '__main__':
    sys.exit(main())
