"""Values the file cannot hold are refused, not stored as something else:
`c3dtool events FILE --add X@1e300` would store +inf in the 32-bit float
EVENT:TIMES (it did); it is an error naming the event, and OUT is not
written.  A time a float holds (3e38) is stored and read back.  info on a
file with 28 orphan groups shows 10 of those diagnostics and counts the
rest on one diagnostics_not_shown line (--json lists them all).  diff A A
--forces is equal when both have the same unusable plates.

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
    if failures:
        print('%d failure(s)' % len(failures))
        return 1
    print('ok: event times beyond a float refused')
    return 0


if __name__ == '__main__':
    sys.exit(main())
