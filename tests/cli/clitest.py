#!/usr/bin/env python3
"""Tests of the c3dtool command line (run by ctest; see CMakeLists.txt).

    clitest.py golden  C3DTOOL MKEXAMPLE GOLDEN_DIR WORK_DIR
    clitest.py errors  C3DTOOL MKEXAMPLE WORK_DIR
    clitest.py usage   C3DTOOL
    clitest.py samples C3DTOOL SAMPLES_DIR      (exit 77 = skipped)

golden  : every command on the six encodings of the example file written
          by build/mkexample, compared byte for byte with tests/golden/
          (written from the example's specification by make_golden.py);
          all encodings must give the same output except info's
          processor/storage lines (and POINT:SCALE's sign in int/float).
errors  : the one-line error contract on missing, empty, zero-filled and
          truncated files, unknown parameters, points and channels.
usage   : --help, --version and usage errors (status 2).
samples : every command over every real sample file: exit 0 with valid
          output, or exactly one well-formed error line; never a crash.
"""

import concurrent.futures
import csv
import io
import json
import os
import re
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import cliutil  # noqa: E402
from cliutil import strip_repair_warnings  # noqa: E402

ALL_ENCODINGS = [(p, s) for p in ('intel', 'dec', 'mips') for s in ('int', 'float')]
ENCODINGS = ALL_ENCODINGS
if os.environ.get('C3D_QUICK') == '1':
    # sanitizer builds: every processor and both storages, in three encodings
    ENCODINGS = [('intel', 'int'), ('dec', 'float'), ('mips', 'int')]
STORAGE_NAME = {'int': 'integer', 'float': 'float'}

FILE_ERROR = re.compile(r'^c3dtool: .+: .+ \(offset [0-9]+\)$')
# An error that no byte of the file locates (an open the system refused, a
# name that is not there, an empty selection): no offset.
PLAIN_ERROR = re.compile(r'^c3dtool: .+: .+$')
USAGE_ERROR = re.compile(r'^c3dtool: [^\n]+$')
# The warning line of a file the library repaired (docs/cli.md).
WARNING = re.compile(r'^c3dtool: (.+): warning: ([0-9]+) repairs?: (.+) '
                     r'\(c3dtool info (.+) lists them\)$')
TOOL = []  # the c3dtool under test, for diagnostic_count

# The exact header rows of every CSV layout (the contract).
POINTS_WIDE_HEADER = ('frame,time,LASI_X,LASI_Y,LASI_Z,RASI_X,RASI_Y,RASI_Z,'
                      'LHEE_X,LHEE_Y,LHEE_Z')
POINTS_LONG_HEADER = 'frame,point,label,x,y,z,residual,cameras'
ANALOG_WIDE_HEADER = 'sample,time,FZ1,EMG1'
ANALOG_LONG_HEADER = 'sample,channel,label,value'
EVENTS_HEADER = 'source,label,context,time,frame,description'

failures = []


def fail(msg):
    failures.append(msg)
    print('FAIL: ' + msg)


def run(tool, args, timeout=120, keep_warnings=False):
    """Runs c3dtool; returns (status, stdout bytes, stderr text), stderr
    without the warning lines of repaired files unless keep_warnings."""
    p = subprocess.run([tool] + args, stdout=subprocess.PIPE,
                       stderr=subprocess.PIPE, timeout=timeout)
    err = p.stderr.decode('utf-8', 'replace')
    return p.returncode, p.stdout, err if keep_warnings else strip_repair_warnings(tool, err)


def describe(args):
    return 'c3dtool ' + ' '.join(args)


def expect_ok(tool, args):
    rc, out, err = run(tool, args)
    if rc != 0 or err:
        fail('%s: status %d, stderr %r' % (describe(args), rc, err))
    return out


def expect_file_error(tool, args, path, status=1, contains=None, offset=True):
    """One error line for path: with its offset, or (offset False) the
    form without one."""
    rc, out, err = run(tool, args)
    lines = err.split('\n')
    form = FILE_ERROR if offset else PLAIN_ERROR
    ok = (rc == status and len(lines) == 2 and lines[1] == '' and
          form.match(lines[0]) is not None and
          (offset or not FILE_ERROR.match(lines[0])) and
          lines[0].startswith('c3dtool: %s: ' % path))
    if ok and contains is not None and contains not in lines[0]:
        ok = False
    if not ok:
        fail('%s: wanted status %d and one line "c3dtool: %s: message '
             '(offset N)"%s; got status %d, stderr %r' % (
                 describe(args), status, path,
                 ' containing %r' % contains if contains else '', rc, err))
    return out


def expect_usage_error(tool, args):
    rc, out, err = run(tool, args)
    lines = err.split('\n')
    if not (rc == 2 and len(lines) == 2 and lines[1] == '' and
            USAGE_ERROR.match(lines[0]) and not FILE_ERROR.match(lines[0])):
        fail('%s: wanted status 2 and one line "c3dtool: message"; got '
             'status %d, stderr %r' % (describe(args), rc, err))
    if out:
        fail('%s: usage error wrote to stdout: %r' % (describe(args), out[:200]))


def make_examples(mkexample, work):
    os.makedirs(work, exist_ok=True)
    files = {}
    for proc, storage in ENCODINGS:
        path = os.path.join(work, 'example-%s-%s.c3d' % (proc, storage))
        p = subprocess.run([mkexample, path, '--processor', proc,
                            '--storage', storage])
        if p.returncode != 0 or not os.path.exists(path):
            print('cannot run %s (status %d)' % (mkexample, p.returncode))
            sys.exit(1)
        files[(proc, storage)] = path
    return files


def read_golden(golden, name):
    with open(os.path.join(golden, name), 'rb') as fh:
        return fh.read()


def first_line(data):
    return data.split(b'\n', 1)[0].decode('utf-8', 'replace')


# ---------------------------------------------------------------------------

# (golden file, arguments after FILE); identical for every encoding.
SAME_FOR_ALL = [
    ('points-wide.csv', ['points']),
    ('points-wide.csv', ['points', '--layout', 'wide']),
    ('points-long.csv', ['points', '--layout', 'long']),
    ('points-long.csv', ['points', '--layout=long', '--frames', '1:10']),
    ('points-wide-select.csv', ['points', '--frames', '3:5', '--points', 'LHEE,1']),
    ('points-wide-select.csv', ['points', '--frames=3:5', '--points=lhee,LASI']),
    ('points-long-select.csv', ['points', '--layout', 'long', '--frames', '3:5',
                                '--points', '3,lasi']),
    ('points-long-from9.csv', ['points', '--layout', 'long', '--frames', '9:']),
    ('points-long-from9.csv', ['points', '--layout', 'long', '--frames', '9:99']),
    ('points-wide-to2.csv', ['points', '--frames', ':2']),
    ('points-wide-to2.csv', ['points', '--frames', '0:2']),
    ('analog-wide.csv', ['analog']),
    ('analog-long.csv', ['analog', '--layout', 'long']),
    ('analog-raw-wide.csv', ['analog', '--raw']),
    ('analog-raw-long.csv', ['analog', '--raw', '--layout', 'long']),
    ('analog-wide-select.csv', ['analog', '--channels', 'emg1,1']),
    ('analog-wide-select.csv', ['analog', '--channels', '2,FZ1']),
    ('events.csv', ['events']),
    ('get-point-labels.txt', ['get', '@', 'POINT:LABELS']),
    ('get-point-rate.txt', ['get', '@', 'point:rate']),
    ('get-analog-scale.txt', ['get', '@', 'ANALOG:SCALE']),
    ('get-event-times.txt', ['get', '@', 'EVENT:TIMES']),
]

# Golden files that depend on the storage (POINT:SCALE is negative in
# float files) and, for info, on the encoding (@PROCESSOR@, @STORAGE@).
PER_STORAGE = [
    ('info-%s.txt', ['info']),
    ('info-%s.json', ['info', '--json']),
    ('params-%s.txt', ['params']),
    ('params-%s.json', ['params', '--json']),
]


def with_file(args, path):
    """Puts FILE after the command (or at '@')."""
    if '@' in args:
        return [path if a == '@' else a for a in args]
    return [args[0], path] + args[1:]


def parallel(fn, items):
    """fn over items on a thread pool (each call runs one c3dtool)."""
    workers = max(2, min(16, os.cpu_count() or 2))
    with concurrent.futures.ThreadPoolExecutor(workers) as pool:
        return list(pool.map(fn, items))


def test_golden(tool, mkexample, golden, work):
    files = make_examples(mkexample, work)
    cases = []   # (golden name, group key, arguments, wanted output, encoding)
    for (proc, storage), path in files.items():
        for name, args in SAME_FOR_ALL:
            cases.append((name, name + ' '.join(args), with_file(args, path),
                          read_golden(golden, name), (proc, storage)))
        for pattern, args in PER_STORAGE:
            name = pattern % storage
            want = read_golden(golden, name)
            want = want.replace(b'@PROCESSOR@', proc.encode())
            want = want.replace(b'@STORAGE@', STORAGE_NAME[storage].encode())
            cases.append((name, None, with_file(args, path), want,
                          (proc, storage)))
    results = parallel(lambda c: expect_ok(tool, c[2]), cases)
    outputs = {}
    for (name, key, full, want, enc), out in zip(cases, results):
        if out != want:
            fail('%s (%s %s): output differs from tests/golden/%s' % (
                describe(full), enc[0], enc[1], name))
            show_diff(want, out)
        if key is not None:
            outputs.setdefault(key, set()).add(out)
        if '--json' in full:
            try:
                json.loads(out.decode('utf-8'))
            except ValueError as e:
                fail('%s: invalid JSON: %s' % (describe(full), e))
    for key, outs in outputs.items():
        if len(outs) != 1:
            fail('the six encodings disagree on %s' % key)

    # The exact header rows, pinned here as well as in the golden files.
    path = files[('intel', 'int')]
    for args, header in (
            (['points', path], POINTS_WIDE_HEADER),
            (['points', path, '--layout', 'long'], POINTS_LONG_HEADER),
            (['points', path, '--layout', 'long', '--points', '2'],
             POINTS_LONG_HEADER),
            (['analog', path], ANALOG_WIDE_HEADER),
            (['analog', path, '--raw'], ANALOG_WIDE_HEADER),
            (['analog', path, '--layout', 'long'], ANALOG_LONG_HEADER),
            (['events', path], EVENTS_HEADER)):
        got = first_line(expect_ok(tool, args))
        if got != header:
            fail('%s: header row %r, wanted %r' % (describe(args), got, header))
    # A frame range outside the file is an error with its reason.
    expect_file_error(tool, ['points', path, '--frames', '20:30'], path, offset=False,
                      contains='no frame in 20:30: the file holds frames 1 to 10')

    test_quoting(tool, path, work)
    test_non_utf8(tool, path, work)


def show_diff(want, got):
    import difflib
    diff = difflib.unified_diff(
        want.decode('utf-8', 'replace').splitlines(),
        got.decode('utf-8', 'replace').splitlines(),
        'golden', 'c3dtool', lineterm='', n=1)
    for i, line in enumerate(diff):
        if i >= 30:
            print('  ...')
            break
        print('  ' + line)


def patched_copy(src, dst, old, new):
    with open(src, 'rb') as fh:
        data = fh.read()
    assert len(old) == len(new) and data.count(old) == 1, old
    with open(dst, 'wb') as fh:
        fh.write(data.replace(old, new))
    return dst


def test_quoting(tool, path, work):
    """RFC 4180: a field is quoted only when it holds , " CR or LF."""
    # POINT:LABELS is stored as the 12 bytes "LASIRASILHEE".
    odd = patched_copy(path, os.path.join(work, 'quoting.c3d'),
                       b'LASIRASILHEE', b'L,SIR"SILHEE')
    out = expect_ok(tool, ['points', odd])
    want = ('frame,time,"L,SI_X","L,SI_Y","L,SI_Z","R""SI_X","R""SI_Y",'
            '"R""SI_Z",LHEE_X,LHEE_Y,LHEE_Z')
    if first_line(out) != want:
        fail('points on labels L,SI and R"SI: header %r, wanted %r' % (
            first_line(out), want))
    rows = list(csv.reader(io.StringIO(out.decode())))
    if rows[0][2] != 'L,SI_X' or rows[0][5] != 'R"SI_X':
        fail('points header does not parse back as CSV: %r' % rows[0])
    out = expect_ok(tool, ['points', odd, '--layout', 'long', '--frames', '1'])
    want = ('frame,point,label,x,y,z,residual,cameras\n'
            '1,1,"L,SI",100,200,1000,1,5\n'
            '1,2,"R""SI",200,210,1000,1.1,10\n'
            '1,3,LHEE,300,220,1000,1.2,20\n')
    if out.decode() != want:
        fail('points --layout long on odd labels: got %r' % out.decode())
    # Selection by a label holding a comma is impossible; by index it works.
    out = expect_ok(tool, ['points', odd, '--points', '2', '--frames', '1'])
    if out.decode() != '"R""SI_X","R""SI_Y","R""SI_Z"'.join(
            ['frame,time,', '\n1,0,200,210,1000\n']):
        fail('points --points 2 on odd labels: got %r' % out.decode())


def test_non_utf8(tool, path, work):
    """params --json stays valid JSON for bytes that are not UTF-8."""
    # POINT's group description "3D point data": put a valid UTF-8 e-acute
    # (C3 A9) in place of "3D" and two stray bytes (FF, 80) in place of " p".
    odd = patched_copy(path, os.path.join(work, 'latin1.c3d'),
                       b'3D point data', b'\xc3\xa9\xff\x80oint data')
    out = expect_ok(tool, ['params', odd, '--json'])
    try:
        doc = json.loads(out.decode('utf-8'))
    except ValueError as e:
        fail('params --json with non-UTF-8 bytes: invalid JSON: %s' % e)
        return
    if b'"description":"\xc3\xa9\\u00ff\\u0080oint data"' not in out:
        fail('params --json: wanted "\\u00XX" escapes for the invalid bytes '
             'and the UTF-8 sequence passed through; got %r' % out[:200])
    if doc['groups'][0]['description'] != '\u00e9\u00ff\u0080oint data':
        fail('params --json: description decodes to %r' %
             doc['groups'][0]['description'])


# ---------------------------------------------------------------------------

COMMANDS_ON_FILE = [['info'], ['info', '--json'], ['params'],
                    ['params', '--json'], ['points'], ['points', '--layout', 'long'],
                    ['analog'], ['analog', '--raw'], ['events'],
                    ['get', '@', 'POINT:RATE']]


def test_errors(tool, mkexample, work):
    os.makedirs(work, exist_ok=True)
    files = make_examples(mkexample, work)
    good = files[('intel', 'int')]
    with open(good, 'rb') as fh:
        data = fh.read()

    missing = os.path.join(work, 'no-such-file.c3d')
    empty = os.path.join(work, 'empty.c3d')
    zeros = os.path.join(work, 'zeros.c3d')
    with open(empty, 'wb'):
        pass
    with open(zeros, 'wb') as fh:
        fh.write(bytes(100))
    for path in (missing, empty, zeros):
        for args in COMMANDS_ON_FILE:
            # the system's reason, no offset, for a path that cannot be read
            out = expect_file_error(tool, with_file(args, path), path,
                                    offset=path != missing,
                                    contains=(': cannot open: No such file or directory'
                                              if path == missing else None))
            if out:
                fail('%s: error but stdout %r' % (describe(with_file(args, path)),
                                                  out[:100]))

    for args in COMMANDS_ON_FILE:
        expect_file_error(tool, with_file(args, work), work, offset=False,
                          contains=': cannot open: Is a directory')

    # Truncated copies: each either reads (status 0, no stderr) or fails
    # with exactly one well-formed line; cuts that leave no parameter
    # section (512 bytes or fewer) must fail.
    runs = []
    for size in (1, 2, 511, 512, 513, 600, 1000, 1024, 1100, 1536, 1600, 2000):
        cut = os.path.join(work, 'cut-%d.c3d' % size)
        with open(cut, 'wb') as fh:
            fh.write(data[:size])
        runs += [(size, cut, with_file(args, cut)) for args in COMMANDS_ON_FILE]

    def one(run_):
        size, cut, full = run_
        rc, _, err = run(tool, full, keep_warnings=True)
        if size <= 512 and rc == 0:
            fail('%s: a %d-byte cut of the example was accepted' % (
                describe(full), size))
        check_outcome(full, cut, rc, err)
    parallel(one, runs)

    # Lookups that fail on a good file: status 1, one line.
    # (lookups: no offset, a name is no place in the file)
    expect_file_error(tool, ['get', good, 'POINT:NOPE'], good, offset=False,
                      contains='POINT:NOPE')
    expect_file_error(tool, ['get', good, 'NOGROUP:RATE'], good, offset=False)
    expect_file_error(tool, ['points', good, '--points', 'LASI,XYZ'], good,
                      contains="no point 'XYZ'", offset=False)
    expect_file_error(tool, ['points', good, '--points', 'LASIS'], good,
                      contains="no point 'LASIS'; did you mean LASI?", offset=False)
    expect_file_error(tool, ['points', good, '--points', '4'], good, offset=False)
    expect_file_error(tool, ['points', good, '--points', '0'], good, offset=False)
    expect_file_error(tool, ['analog', good, '--channels', 'FZ2'], good,
                      contains="no channel 'FZ2'; did you mean FZ1?", offset=False)
    expect_file_error(tool, ['analog', good, '--channels', '3'], good, offset=False)

    # A write error on stdout is reported, not ignored.
    if os.path.exists('/dev/full'):
        with open('/dev/full', 'wb') as full:
            p = subprocess.run([tool, 'points', good], stdout=full,
                               stderr=subprocess.PIPE, timeout=60)
        err = p.stderr.decode('utf-8', 'replace')
        lines = err.split('\n')
        if p.returncode != 1 or len(lines) != 2 or not FILE_ERROR.match(lines[0]):
            fail('points > /dev/full: wanted status 1 and one error line; got '
                 'status %d, stderr %r' % (p.returncode, err))


def diagnostic_count(path):
    """How many diagnostics `info --json` lists for path (None: unreadable)."""
    return cliutil.diagnostic_count(TOOL[0], path)


def warning_ok(path, err):
    """err is the one warning line of path, its count the diagnostics'."""
    lines = err.split('\n')
    m = WARNING.match(lines[0]) if len(lines) == 2 and lines[1] == '' else None
    # (a params-only open, e.g. get or events, sees no data diagnostic)
    return (m is not None and m.group(1) == path and m.group(4) == path and
            1 <= int(m.group(2)) <= diagnostic_count(path))


PARAMS_ONLY = ('params', 'get', 'events')  # they open header and parameters only


def check_outcome(args, path, rc, err):
    """Status 0 with empty stderr (the warning line when the file has
    diagnostics; a params-only open may see none of them), or status 1 with
    one error line (after the warning line)."""
    if rc == 0 and err == '' and (not diagnostic_count(path) or args[0] in PARAMS_ONLY):
        return True
    if rc == 0 and diagnostic_count(path) and warning_ok(path, err):
        return True
    first = err.split('\n', 1)[0] + '\n'
    if rc == 1 and diagnostic_count(path) and warning_ok(path, first):
        err = err[len(first):]
    lines = err.split('\n')
    if (rc == 1 and len(lines) == 2 and lines[1] == '' and
            (FILE_ERROR.match(lines[0]) or PLAIN_ERROR.match(lines[0])) and
            not WARNING.match(lines[0]) and
            lines[0].startswith('c3dtool: %s: ' % path)):
        return True
    fail('%s: status %d, stderr %r' % (describe(args), rc, err[:2000]))
    return False


# ---------------------------------------------------------------------------

def test_usage(tool):
    rc, out, err = run(tool, ['--help'])
    if rc != 0 or err or not out.startswith(b'Usage: c3dtool'):
        fail('--help: status %d, stdout %r, stderr %r' % (rc, out[:80], err))
    for cmd in ('info', 'params', 'get', 'points', 'analog', 'events',
                'convert', 'set', 'cut', 'rename'):
        if cmd.encode() not in out:
            fail('--help does not list %s' % cmd)
        for args in ([cmd, '--help'], [cmd, 'x.c3d', '--help'], ['help', cmd]):
            rc, cout, err = run(tool, args)
            if (rc != 0 or err or
                    not cout.startswith(('Usage: c3dtool %s' % cmd).encode())):
                fail('%s: status %d, stdout %r, stderr %r' % (
                    describe(args), rc, cout[:80], err))
    rc, out, err = run(tool, ['--version'])
    if rc != 0 or err or re.match(rb'^c3dtool [0-9]+\.[0-9]+\.[0-9]+\n$', out) is None:
        fail('--version: status %d, stdout %r, stderr %r' % (rc, out, err))

    for args in ([], ['nosuchcommand'], ['--nosuchoption'],
                 ['info'], ['info', 'a.c3d', 'b.c3d', '--jobs', '0'], ['info', 'a.c3d', '--bogus'],
                 ['info', 'a.c3d', '--json=yes'],
                 ['get', 'a.c3d'], ['get', 'a.c3d', 'NOCOLON'],
                 ['points', 'a.c3d', '--layout'], ['points', 'a.c3d', '--layout', 'tall'],
                 ['points', 'a.c3d', '--frames', '5:3'],
                 ['points', 'a.c3d', '--frames', 'x'],
                 ['points', 'a.c3d', '--frames', ':'],
                 ['points', 'a.c3d', '--frames', '-1:3'],
                 ['analog', 'a.c3d', '--layout', 'diagonal'],
                 ['analog', 'a.c3d', '--frames', '1:2'],
                 ['events', 'a.c3d', '--json']):
        expect_usage_error(tool, args)


# ---------------------------------------------------------------------------

SAMPLE_COMMANDS = [['info'], ['info', '--json'], ['params'], ['params', '--json'],
                   ['get', '@', 'POINT:RATE'], ['get', '@', 'ANALOG:LABELS'],
                   ['points'], ['points', '--layout', 'long'],
                   ['analog'], ['analog', '--raw', '--layout', 'long'],
                   ['events']]


def check_sample(tool, path, args):
    full = with_file(args, path)
    try:
        rc, out, err = run(tool, full, timeout=600, keep_warnings=True)
    except subprocess.TimeoutExpired:
        fail('%s: timed out' % describe(full))
        return
    if not check_outcome(full, path, rc, err) or rc != 0:
        return
    if '--json' in args:
        try:
            json.loads(out.decode('utf-8'))
        except ValueError as e:
            fail('%s: invalid JSON: %s' % (describe(full), e))
    elif args[0] in ('points', 'analog', 'events'):
        try:
            rows = list(csv.reader(io.StringIO(out.decode('utf-8', 'replace'),
                                               newline='')))
        except csv.Error as e:
            fail('%s: invalid CSV: %s' % (describe(full), e))
            return
        if not rows:
            fail('%s: no header row' % describe(full))
            return
        width = len(rows[0])
        bad = [i for i, r in enumerate(rows) if len(r) != width]
        if bad:
            fail('%s: row %d has %d fields, the header %d' % (
                describe(full), bad[0] + 1, len(rows[bad[0]]), width))
        if b'\r' in out:
            fail('%s: CR in output' % describe(full))


def test_samples(tool, samples):
    if not os.path.isdir(samples):
        print('SKIP: no sample directory %s (set C3D_SAMPLES)' % samples)
        sys.exit(77)
    paths = cliutil.sample_files(samples)
    if not paths:
        print('SKIP: no .c3d files under %s' % samples)
        sys.exit(77)
    jobs = [(p, a) for p in paths for a in SAMPLE_COMMANDS]
    parallel(lambda j: check_sample(tool, *j), jobs)
    parallel(lambda p: check_point_rows(tool, p), paths)
    print('%d sample files, %d runs' % (len(paths), len(jobs)))


def check_point_rows(tool, path):
    """`points` prints one row per frame the file holds, whatever its first
    frame number (sample_30/emgwl.c3d starts at frame 0)."""
    rc, out, _ = run(tool, ['info', '--json', path])
    if rc != 0 or json.loads(out)['points'] == 0:  # no point: an error, checked above
        return
    frames = json.loads(out)['frames']
    rc, out, _ = run(tool, ['points', path])
    rows = out.count(b'\n') - 1 if rc == 0 else -1
    if rows != frames:
        fail('points %s: %d rows for %d frames' % (path, rows, frames))


def main(argv):
    if len(argv) < 2:
        print(__doc__)
        return 2
    mode = argv[1]
    if len(argv) > 2:
        TOOL.append(argv[2])
    if mode == 'golden' and len(argv) == 6:
        test_golden(*argv[2:6])
    elif mode == 'errors' and len(argv) == 5:
        test_errors(*argv[2:5])
    elif mode == 'usage' and len(argv) == 3:
        test_usage(argv[2])
    elif mode == 'samples' and len(argv) == 4:
        samples = os.environ.get('C3D_SAMPLES') or argv[3]
        test_samples(argv[2], samples)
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
