"""Values the file cannot hold are refused, not stored as something else:
`c3dtool events FILE --add X@1e300` would store +inf in the 32-bit float
EVENT:TIMES (it did); it is an error naming the event, and OUT is not
written.  A time a float holds (3e38) is stored and read back.

usage: valuestest.py C3DTOOL MKEXAMPLE WORKDIR
"""
import csv
import io
import os
import shutil
import subprocess
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)),
                                '..', 'cli'))
from cliutil import fail, failures, run, expect_silent, expect_error  # noqa: E402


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
    if failures:
        print('%d failure(s)' % len(failures))
        return 1
    print('ok: event times beyond a float refused')
    return 0


if __name__ == '__main__':
    sys.exit(main())
