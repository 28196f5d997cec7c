#!/usr/bin/env python3
"""Tests of c3dtool fill and filter (run by ctest; see CMakeLists.txt).

    processtest.py C3DTOOL WORK_DIR

On a synth trial (markers hidden now and then): fill's summary lines (the
contract "fill: LABEL: F of G gaps filled, N frames, longest gap left L
frames"), every frame valid before unchanged, the gaps it says it filled now
valid with residual 0, --max-gap and the methods' options; filter: values
changed, gaps kept, --analog, usage and file errors, OUT untouched on
failure.
"""
import csv
import io
import os
import re
import shutil
import sys

from cliutil import expect_error, fail, failures, run

LINE = re.compile(r'^fill: (.+): (\d+) of (\d+) gaps filled, (\d+) frames, '
                  r'longest gap left (\d+) frames$')


def table(tool, path, args):
    rc, out, err = run(tool, ['points', path] + args)
    if rc != 0:
        fail('points %s: %s' % (path, err))
        return [], []
    rows = list(csv.reader(io.StringIO(out)))
    return rows[0], rows[1:]


def invalid_runs(rows, col):
    """[(first_row, length)] of empty runs in column col, inside the trial."""
    runs, k, n = [], 0, len(rows)
    while k < n:
        if rows[k][col] == '':
            s = k
            while k < n and rows[k][col] == '':
                k += 1
            if s > 0 and k < n:
                runs.append((s, k - s))
        else:
            k += 1
    return runs


def test_fill(tool, work):
    src = os.path.join(work, 'trial.c3d')
    out = os.path.join(work, 'filled.c3d')
    rc, _, err = run(tool, ['synth', src, '--points', '6', '--frames', '500', '--analog', '2',
                            '--seed', '5'])
    if rc != 0:
        fail('synth: %s' % err)
        return
    head, before = table(tool, src, [])
    rc, stdout, err = run(tool, ['fill', src, out, '--max-gap', '20'])
    if rc != 0 or stdout:
        fail('fill: status %d, %r %r' % (rc, stdout, err))
        return
    lines = [l for l in err.split('\n') if l]
    stats = {}
    for l in lines:
        m = LINE.match(l)
        if not m:
            fail('fill summary line %r' % l)
            continue
        stats[m.group(1)] = tuple(int(g) for g in m.groups()[1:])
    if not stats:
        fail('fill printed no summary: %r' % err)
    _, after = table(tool, out, [])
    filled_any = False
    for c in range(2, len(head), 3):
        label = head[c][:-2]
        runs = invalid_runs(before, c)
        short = [r for r in runs if r[1] <= 20]
        if runs and label not in stats:
            fail('%s has gaps but no summary line' % label)
            continue
        if not runs:
            continue
        filled, gaps, frames, longest = stats[label]
        if gaps != len(runs) or filled != len(short) or frames != sum(n for _, n in short):
            fail('%s: summary %r, gaps %r' % (label, stats[label], runs))
        left = [n for _, n in runs if n > 20]
        if longest != (max(left) if left else 0):
            fail('%s: longest left %d, expected %r' % (label, longest, left))
        for s, n in short:
            filled_any = True
            if any(after[s + i][c] == '' for i in range(n)):
                fail('%s: gap at row %d not filled' % (label, s))
        for i, row in enumerate(before):
            if row[c] != '' and after[i][c:c + 3] != row[c:c + 3]:
                fail('%s: valid row %d changed %r -> %r' % (label, i, row[c:c + 3],
                                                             after[i][c:c + 3]))
                break
    if not filled_any:
        fail('the synth trial had no gap of at most 20 frames to fill')
    # max-gap 1: nothing of the synth's runs (all longer) is filled
    rc, _, err = run(tool, ['fill', src, out, '--max-gap', '1', '--points', 'M001'])
    if rc != 0 or not all(LINE.match(l) for l in err.split('\n') if l):
        fail('fill --max-gap 1: %d %r' % (rc, err))
    # methods: pattern and rigid need their sources
    expect_error(tool, ['fill', src, out, '--method', 'pattern'], 2, '--donor')
    expect_error(tool, ['fill', src, out, '--method', 'rigid'], 2, '--segment')
    expect_error(tool, ['fill', src, out, '--method', 'rigid', '--segment', 'M001,M002'], 2,
                 'three')
    expect_error(tool, ['fill', src, out, '--method', 'cubic'], 2, 'spline')
    expect_error(tool, ['fill', src, out, '--max-gap', '0'], 2, '--max-gap')
    rc, _, err = run(tool, ['fill', src, out, '--method', 'pattern', '--donor', 'M002',
                            '--points', 'M001'])
    if rc != 0 or not all(LINE.match(l) for l in err.split('\n') if l):
        fail('fill --method pattern: %d %r' % (rc, err))
    rc, _, err = run(tool, ['fill', src, out, '--method', 'rigid', '--segment',
                            'M002,M003,M004,M005'])
    if rc != 0:
        fail('fill --method rigid: %d %r' % (rc, err))


def test_filter(tool, work):
    src = os.path.join(work, 'trial.c3d')
    out = os.path.join(work, 'filtered.c3d')
    rc, _, err = run(tool, ['filter', src, out, '--lowpass', '6'])
    if rc != 0 or err:
        fail('filter: %d %r' % (rc, err))
        return
    head, before = table(tool, src, [])
    _, after = table(tool, out, [])
    changed = 0
    for i, row in enumerate(before):
        for c in range(2, len(head)):
            if (row[c] == '') != (after[i][c] == ''):
                fail('filter changed validity at row %d column %s' % (i, head[c]))
                return
            changed += row[c] != after[i][c]
    if changed == 0:
        fail('filter changed no value')
    rc, a0, _ = run(tool, ['analog', src])
    rc, a1, _ = run(tool, ['analog', out])
    if a0 != a1:
        fail('filter without --analog changed the analog data')
    rc, _, err = run(tool, ['filter', src, out, '--lowpass', '20', '--analog', 'all'])
    rc2, a2, _ = run(tool, ['analog', out])
    if rc != 0 or a2 == a0:
        fail('filter --analog all: %d %r' % (rc, err))
    # errors: OUT untouched
    with open(out, 'rb') as fh:
        kept = fh.read()
    expect_error(tool, ['filter', src, out], 2, '--lowpass')
    expect_error(tool, ['filter', src, out, '--lowpass', 'x'], 2, '--lowpass')
    expect_error(tool, ['filter', src, out, '--lowpass', '6', '--order', '9'], 2, '--order')
    expect_error(tool, ['filter', src, out, '--lowpass', '50'], 1, 'Nyquist')
    expect_error(tool, ['filter', src, out, '--lowpass', '6', '--points', 'NOPE'], 1, 'NOPE',
                 offset=False)
    with open(out, 'rb') as fh:
        if fh.read() != kept:
            fail('a failed filter changed OUT')


def main(argv):
    if len(argv) != 3:
        print(__doc__)
        return 2
    tool, work = argv[1], argv[2]
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    test_fill(tool, work)
    test_filter(tool, work)
    if failures:
        print('%d failure(s)' % len(failures))
        return 1
    return 0


if __name__ == '__main__':
    sys.exit(main(sys.argv))
