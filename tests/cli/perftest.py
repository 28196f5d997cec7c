#!/usr/bin/env python3
"""Tests of c3dtool synth, bench and the many-file commands (info --jobs).

    perftest.py C3DTOOL WORK_DIR

Correctness only: bench's numbers are never checked, only its key set
(the output contract), in order, for every mode.

synth : every encoding gives a valid file (info: the counts asked for, no
        diagnostics; points: invalid markers present; audit runs); the
        same options and seed give the same bytes, another seed others.
bench : the exact keys of every mode and door, several files with --jobs
        in the files' order, usage errors.
info  : several files give each file's own output after a 'file:' line
        (text) or one JSON object per line with "file" first; --jobs N
        gives the same bytes as --jobs 1; a bad file among them gives its
        error line and status 1 while the others are still printed.
audit, params : the same rules as info for several files (JSON: audit's
        list under "findings", params' object with "file" first).
events : several files make one CSV table with a first column 'file'
        (quoted where the path needs it) whose rows are each file's own;
        editing (--add/--remove) with several files is a usage error.
"""

import csv
import io

import json
import os
import shutil
import subprocess
import sys

failures = []


def fail(msg):
    failures.append(msg)
    print('FAIL: ' + msg)


def run(tool, args, timeout=300):
    p = subprocess.run([tool] + args, stdout=subprocess.PIPE,
                       stderr=subprocess.PIPE, timeout=timeout)
    return p.returncode, p.stdout.decode('utf-8', 'replace'), \
        p.stderr.decode('utf-8', 'replace')


def expect_ok(tool, args):
    rc, out, err = run(tool, args)
    if rc != 0 or err:
        fail('c3dtool %s: status %d, stderr %r' % (' '.join(args), rc, err))
    return out


def info_dict(text):
    d = {}
    for line in text.splitlines():
        k, _, v = line.partition(': ')
        d.setdefault(k, v)
    return d


BENCH_KEYS = ['file', 'bytes', 'mode', 'from', 'threads', 'alloc', 'repeat',
              'decode_ms', 'decode_MBps', 'memcpy_ms', 'memcpy_MBps',
              'ratio_to_memcpy', 'peak_rss_MB', 'floor_ms', 'ratio_to_floor',
              'memset_speedup', 'store_floor_ms', 'ratio_to_store_floor']
WRITE_KEYS = [k.replace('decode_', 'write_') for k in BENCH_KEYS]


def bench_blocks(out):
    """Splits bench output into blocks of (key, value) lines."""
    blocks, cur = [], []
    for line in out.splitlines():
        k, sep, v = line.partition(' ')
        if not sep:
            fail('bench line without a value: %r' % line)
            continue
        if k == 'file' and cur:
            blocks.append(cur)
            cur = []
        cur.append((k, v))
    if cur:
        blocks.append(cur)
    return blocks


def check_block(block, keys, path, mode, what):
    got = [k for k, _ in block]
    if got != keys:
        fail('%s: keys %r, wanted %r' % (what, got, keys))
        return
    d = dict(block)
    if d['file'] != path:
        fail('%s: file %r, wanted %r' % (what, d['file'], path))
    if d['mode'] != mode:
        fail('%s: mode %r, wanted %r' % (what, d['mode'], mode))
    # the store floor is measured for full opens; other modes print floor_ms
    if mode != 'full' and d.get('store_floor_ms') != d.get('floor_ms'):
        fail('%s: store_floor_ms %r, wanted floor_ms %r' % (what, d.get('store_floor_ms'),
                                                            d.get('floor_ms')))
    for k in keys[1:]:
        if k in ('mode', 'from', 'alloc'):
            continue
        try:
            if float(d[k]) < 0:
                fail('%s: %s negative' % (what, k))
        except ValueError:
            fail('%s: %s = %r is not a number' % (what, k, d[k]))


def test_synth(tool, work):
    files = {}
    for proc in ('intel', 'dec', 'mips'):
        for storage in ('int', 'float'):
            path = os.path.join(work, 'synth-%s-%s.c3d' % (proc, storage))
            expect_ok(tool, ['synth', path, '--points', '12', '--frames', '400',
                             '--analog', '9', '--samples', '4', '--processor', proc,
                             '--storage', storage, '--seed', '5'])
            files[(proc, storage)] = path
            d = info_dict(expect_ok(tool, ['info', path]))
            want = {'processor': proc, 'storage': 'integer' if storage == 'int' else 'float',
                    'frames': '400', 'points': '12', 'analog_channels': '9',
                    'samples_per_frame': '4', 'diagnostics': '0', 'point_rate': '100'}
            for k, v in want.items():
                if d.get(k) != v:
                    fail('synth %s-%s: info %s = %r, wanted %r' % (proc, storage, k,
                                                                   d.get(k), v))
            rows = expect_ok(tool, ['points', path]).splitlines()
            if len(rows) != 401:
                fail('synth %s-%s: %d point rows' % (proc, storage, len(rows)))
            elif not any(',,' in r or r.endswith(',') for r in rows[1:]):
                fail('synth %s-%s: no invalid (empty) marker coordinates' % (proc, storage))
            expect_ok(tool, ['audit', path])
            expect_ok(tool, ['analog', path, '--channels', '1,2'])
    a = os.path.join(work, 'synth-again.c3d')
    expect_ok(tool, ['synth', a, '--points', '12', '--frames', '400', '--analog', '9',
                     '--samples', '4', '--processor', 'mips', '--storage', 'int',
                     '--seed', '5'])
    with open(a, 'rb') as f1, open(files[('mips', 'int')], 'rb') as f2:
        if f1.read() != f2.read():
            fail('synth: the same seed gave different bytes')
    b = os.path.join(work, 'synth-other.c3d')
    expect_ok(tool, ['synth', b, '--points', '12', '--frames', '400', '--analog', '9',
                     '--samples', '4', '--processor', 'mips', '--storage', 'int',
                     '--seed', '6'])
    with open(a, 'rb') as f1, open(b, 'rb') as f2:
        if f1.read() == f2.read():
            fail('synth: another seed gave the same bytes')
    # defaults, no analog
    c = os.path.join(work, 'synth-defaults.c3d')
    expect_ok(tool, ['synth', c])
    d = info_dict(expect_ok(tool, ['info', c]))
    if (d.get('points'), d.get('frames'), d.get('analog_channels')) != ('50', '1000', '16'):
        fail('synth defaults: %r' % d)
    n = os.path.join(work, 'synth-noanalog.c3d')
    expect_ok(tool, ['synth', n, '--analog', '0', '--frames', '10'])
    if info_dict(expect_ok(tool, ['info', n])).get('analog_channels') != '0':
        fail('synth --analog 0: channels present')
    for args in (['synth'], ['synth', c, '--points', 'x'], ['synth', c, '--storage', 'half'],
                 ['synth', c, '--processor', 'vax'], ['synth', c, '--samples', '0'],
                 ['synth', c, '--rate', '-1']):
        rc, _, err = run(tool, args)
        if rc != 2 or not err.startswith('c3dtool: '):
            fail('c3dtool %s: status %d (wanted 2), stderr %r' % (' '.join(args), rc, err))
    return files


def test_bench(tool, work, files):
    path = files[('intel', 'float')]
    ipath = files[('dec', 'int')]
    cases = [
        ([], BENCH_KEYS, 'full'),
        (['--params-only'], BENCH_KEYS, 'params-only'),
        (['--stream'], BENCH_KEYS, 'stream'),
        (['--points', 'M003'], BENCH_KEYS, 'points'),
        (['--points', '1,M002', '--channels', '2'], BENCH_KEYS, 'points+channels'),
        (['--channels', 'FZ1'], BENCH_KEYS, 'channels'),
        (['--write', 'intel-float'], WRITE_KEYS, 'write:intel-float'),
        (['--write', 'dec-int'], WRITE_KEYS, 'write:dec-int'),
        (['--threads', '2'], BENCH_KEYS, 'full'),
        (['--reuse'], BENCH_KEYS, 'full'),
        (['--reuse', '--stream'], BENCH_KEYS, 'stream'),
        (['--reuse', '--write', 'mips-float'], WRITE_KEYS, 'write:mips-float'),
    ]
    for door in ('path', 'memory', 'io'):
        for extra, keys, mode in cases:
            args = ['bench', path, '--repeat', '2', '--from', door] + extra
            blocks = bench_blocks(expect_ok(tool, args))
            if len(blocks) != 1:
                fail('c3dtool %s: %d blocks' % (' '.join(args), len(blocks)))
                continue
            check_block(blocks[0], keys, path, mode, 'c3dtool ' + ' '.join(args))
            d = dict(blocks[0])
            timed = d.get('write_ms', d.get('decode_ms'))
            try:
                want = float(d['floor_ms']) / float(timed) if float(timed) > 0 else 0.0
                if abs(float(d['ratio_to_floor']) - want) > 0.002 + 0.01 * want:  # (rounded figures)
                    fail('c3dtool %s: ratio_to_floor %s, floor_ms / time = %.4f'
                         % (' '.join(args), d['ratio_to_floor'], want))
                # memory: no read; reused arrays: no fresh memory; neither: no floor
                if door == 'memory' and '--reuse' in extra and float(d['floor_ms']) != 0:
                    fail('c3dtool %s: floor_ms %s' % (' '.join(args), d['floor_ms']))
            except (KeyError, TypeError, ValueError):
                pass  # check_block reported it
            if d.get('from') != door:
                fail('c3dtool %s: from %r' % (' '.join(args), d.get('from')))
            if d.get('alloc') != ('reuse' if '--reuse' in extra else 'default'):
                fail('c3dtool %s: alloc %r' % (' '.join(args), d.get('alloc')))
    # several files, --jobs: the files' order
    names = [path, ipath, files[('mips', 'float')]]
    for jobs in ('1', '2', '3'):
        args = ['bench'] + names + ['--repeat', '1', '--jobs', jobs]
        blocks = bench_blocks(expect_ok(tool, args))
        if [dict(b).get('file') for b in blocks] != names:
            fail('c3dtool %s: files %r' % (' '.join(args), [dict(b).get('file') for b in blocks]))
        for b in blocks:
            check_block(b, BENCH_KEYS, dict(b).get('file'), 'full', 'c3dtool ' + ' '.join(args))
    for args in (['bench'], ['bench', path, '--repeat', '0'], ['bench', path, '--threads', 'x'],
                 ['bench', path, '--from', 'tape'], ['bench', path, '--write', 'intel'],
                 ['bench', path, '--write', 'vax-float'], ['bench', path, '--stream',
                                                            '--params-only'],
                 ['bench', path, '--jobs', '0']):
        rc, _, err = run(tool, args)
        if rc != 2 or not err.startswith('c3dtool: '):
            fail('c3dtool %s: status %d (wanted 2), stderr %r' % (' '.join(args), rc, err))
    rc, out, err = run(tool, ['bench', path, '--points', 'NOSUCH', '--repeat', '1'])
    if rc != 1 or not err.startswith('c3dtool: %s: ' % path):
        fail('bench --points NOSUCH: status %d, stderr %r' % (rc, err))


def test_info_many(tool, work, files):
    names = [files[k] for k in sorted(files)]
    singles = [expect_ok(tool, ['info', p]) for p in names]
    want = ''.join('file: %s\n%s' % (p, s) for p, s in zip(names, singles))
    for jobs in ('1', '2', '4'):
        got = expect_ok(tool, ['info'] + names + ['--jobs', jobs])
        if got != want:
            fail('info %d files --jobs %s differs from the single runs' % (len(names), jobs))
    jsingles = [json.loads(expect_ok(tool, ['info', '--json', p])) for p in names]
    for jobs in ('1', '2'):
        lines = expect_ok(tool, ['info', '--json', '--jobs', jobs] + names).splitlines()
        if len(lines) != len(names):
            fail('info --json %d files: %d lines' % (len(names), len(lines)))
            continue
        for p, line, single in zip(names, lines, jsingles):
            obj = json.loads(line)
            if list(obj)[0] != 'file' or obj.pop('file') != p or obj != single:
                fail('info --json --jobs %s: the object for %s differs' % (jobs, p))
    # a bad file among good ones
    bad = os.path.join(work, 'not-a-c3d.c3d')
    with open(bad, 'wb') as f:
        f.write(b'\0' * 1024)
    rc, out, err = run(tool, ['info', names[0], bad, names[1], '--jobs', '2'])
    lines = err.splitlines()
    if rc != 1 or len(lines) != 1 or not lines[0].startswith('c3dtool: %s: ' % bad):
        fail('info with a bad file: status %d, stderr %r' % (rc, err))
    if out != 'file: %s\n%sfile: %s\n%s' % (names[0], singles[0], names[1], singles[1]):
        fail('info with a bad file: the good files\' output differs')
    rc, _, err = run(tool, ['info', names[0], '--jobs', 'many'])
    if rc != 2:
        fail('info --jobs many: status %d' % rc)


def json_lines(tool, args, n):
    out = expect_ok(tool, args)
    lines = out.splitlines()
    if len(lines) != n:
        fail('c3dtool %s: %d lines for %d files' % (' '.join(args), len(lines), n))
        return []
    return [json.loads(line) for line in lines]


def test_many_as_info(tool, cmd, names, key):
    """audit/params: several files as info gives them, text and JSON."""
    singles = [expect_ok(tool, [cmd, p]) for p in names]
    want = ''.join('file: %s\n%s' % (p, s) for p, s in zip(names, singles))
    for jobs in ('1', '2', '3'):
        if expect_ok(tool, [cmd] + names + ['--jobs', jobs]) != want:
            fail('%s %d files --jobs %s differs from the single runs' % (cmd, len(names), jobs))
    jsingles = [json.loads(expect_ok(tool, [cmd, '--json', p])) for p in names]
    for jobs in ('1', '2'):
        objs = json_lines(tool, [cmd, '--json', '--jobs', jobs] + names, len(names))
        for p, obj, single in zip(names, objs, jsingles):
            if list(obj)[0] != 'file' or obj.pop('file') != p:
                fail('%s --json: "file" is not first or not %s' % (cmd, p))
            got = obj.get(key) if key else obj
            if (key and list(obj) != [key]) or got != single:
                fail('%s --json --jobs %s: the object for %s differs' % (cmd, jobs, p))
    bad = names[-1] + '.missing.c3d'
    rc, out, err = run(tool, [cmd, names[0], bad, names[1], '--jobs', '2'])
    lines = err.splitlines()
    if rc != 1 or len(lines) != 1 or not lines[0].startswith('c3dtool: %s: ' % bad):
        fail('%s with a missing file: status %d, stderr %r' % (cmd, rc, err))
    if out != 'file: %s\n%sfile: %s\n%s' % (names[0], singles[0], names[1], singles[1]):
        fail('%s with a missing file: the good files\' output differs' % cmd)
    rc, _, _ = run(tool, [cmd, names[0], names[1], '--jobs', '0'])
    if rc != 2:
        fail('%s --jobs 0: status %d' % (cmd, rc))


def csv_rows(text):
    return list(csv.reader(io.StringIO(text)))


def test_events_many(tool, work, names):
    # events to list: one with a comma in a label, one file with a comma in
    # its name (the file column is quoted), one without events
    made = []
    for k, p in enumerate(names[:2]):
        out = os.path.join(work, 'ev,%d.c3d' % k if k else 'ev%d.c3d' % k)
        expect_ok(tool, ['events', p, '--add', 'Foot Strike@0.5:Left',
                         '--add', 'Toe, Off@%d.25:Right' % (k + 1), '-o', out])
        made.append(out)
    paths = made + [names[2]]
    singles = [csv_rows(expect_ok(tool, ['events', p])) for p in paths]
    head = ['source', 'label', 'context', 'time', 'frame', 'description']
    for p, rows in zip(paths, singles):
        if not rows or rows[0] != head:
            fail('events %s: header %r' % (p, rows[:1]))
    if len(singles[0]) < 3:
        fail('events: the added events are missing: %r' % singles[0])
    want = [['file'] + head] + [[p] + r for p, rows in zip(paths, singles) for r in rows[1:]]
    for jobs in ('1', '2', '3'):
        text = expect_ok(tool, ['events'] + paths + ['--jobs', jobs])
        if not text.startswith('file,source,label,context,time,frame,description\n'):
            fail('events several files: first line %r' % text.split('\n')[0])
        if csv_rows(text) != want:
            fail('events %d files --jobs %s: rows differ from the single runs' % (len(paths), jobs))
    if '"%s"' % made[1] not in expect_ok(tool, ['events'] + paths):
        fail('events: the path with a comma is not quoted')
    rc, out, err = run(tool, ['events', paths[0], paths[0] + '.missing', '--jobs', '2'])
    if rc != 1 or len(err.splitlines()) != 1 or csv_rows(out) != want[:len(singles[0])]:
        fail('events with a missing file: status %d, stderr %r' % (rc, err))
    rc, _, err = run(tool, ['events', paths[0], paths[1], '--add', 'X@1', '-o',
                            os.path.join(work, 'never.c3d')])
    if rc != 2 or os.path.exists(os.path.join(work, 'never.c3d')):
        fail('events --add with two files: status %d (wanted 2), stderr %r' % (rc, err))
    rc, out, _ = run(tool, ['events', paths[0], '--jobs', 'x'])
    if rc != 2 or out:
        fail('events --jobs x: status %d, stdout %r' % (rc, out))


def peak_rss_kb(tool, args):
    """Peak RSS of one run of c3dtool, measured in a fresh process (the
    children's maximum would otherwise carry earlier runs)."""
    probe = ('import resource, subprocess, sys\n'
             'subprocess.run(sys.argv[1:], stdout=subprocess.DEVNULL, check=True)\n'
             'print(resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss)\n')
    p = subprocess.run([sys.executable, '-c', probe, tool] + args,
                       stdout=subprocess.PIPE, timeout=300)
    return int(p.stdout) if p.returncode == 0 else None


def test_info_lists_data_repairs(tool, work):
    """info opens the data too (the warning line of a repaired file sends
    the user to it, so the repairs found in data values must be listed) but
    makes no derived array: on a 38 MB float file its peak stays within
    issue 16's bound for an open without them (1.25 x the file + 16 MB);
    a short data section is reported."""
    path = os.path.join(work, 'nodata.c3d')
    expect_ok(tool, ['synth', path, '--points', '200', '--frames', '6000',
                     '--analog', '200', '--samples', '4'])
    size = os.path.getsize(path)
    info_kb = peak_rss_kb(tool, ['info', path])
    audit_kb = peak_rss_kb(tool, ['audit', path])
    if info_kb is None or audit_kb is None:
        fail('info/audit on %s failed' % path)
        return
    if os.environ.get('C3D_SANITIZED'):
        # AddressSanitizer's shadow memory and quarantine double the peak
        print('SKIP (info memory bound): a sanitizer build (peak %d KB)' % info_kb)
    elif info_kb * 1024 > 1.25 * size + 16 * 2**20:
        fail('info on a %d-byte file: peak RSS %d KB' % (size, info_kb))
    if audit_kb * 1024 < size:
        fail('audit peak RSS %d KB below the file: the probe measures nothing'
             % audit_kb)
    d = info_dict(expect_ok(tool, ['info', path]))
    if d.get('frames') != '6000' or d.get('diagnostics') != '0':
        fail('info of the whole file: %r' % d)
    with open(path, 'rb') as fh:
        head = fh.read(size // 2)
    short = os.path.join(work, 'nodata-short.c3d')
    with open(short, 'wb') as fh:
        fh.write(head)
    rc, text, err = run(tool, ['info', short])
    if rc != 0 or 'warning: 1 repair: data section holds' not in err:
        fail('info of a short file: status %d, stderr %r' % (rc, err))
    d = info_dict(text)
    if d.get('frames_declared') != '6000' or not 0 < int(d.get('frames', '0')) < 6000:
        fail('info of a short file: frames %r of %r' % (d.get('frames'),
                                                       d.get('frames_declared')))
    if 'data section holds' not in text or d.get('diagnostics') != '1':
        fail('info of a short file: no truncation diagnostic:\n' + text)
    os.remove(path)
    os.remove(short)


def main():
    if len(sys.argv) != 3:
        print(__doc__)
        return 2
    tool, work = sys.argv[1], sys.argv[2]
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    files = test_synth(tool, work)
    test_bench(tool, work, files)
    test_info_many(tool, work, files)
    names = [files[k] for k in sorted(files)]
    test_many_as_info(tool, 'audit', names, 'findings')
    test_many_as_info(tool, 'params', names, None)
    test_events_many(tool, work, names)
    test_info_lists_data_repairs(tool, work)
    if failures:
        print('%d failure(s)' % len(failures))
        return 1
    print('ok')
    return 0


if __name__ == '__main__':
    sys.exit(main())
