"""c3dtool's saves never damage what is not ours, and in-place edits do not
lose each other's changes (SECURITY.md, docs/cli.md "Where files are
written"):
  - an OUT that is a device, a FIFO, /dev/stdout or '-' is written straight
    to (the device stays a device, the bytes are those of a file save);
  - an edit through a symlink replaces the file the link names, the link
    stays;
  - a file with other hard links is refused with an error naming
    --break-links, every name unchanged; --break-links replaces it and the
    other name keeps the old bytes;
  - a 255-byte file name is written, nothing else left in the folder;
  - concurrent `set FILE` edits all land (the advisory lock); a second
    editor waits for the lock, or fails at once with --no-wait.

usage: savetest.py C3DTOOL MKEXAMPLE WORKDIR
"""
import fcntl
import os
import shutil
import stat
import subprocess
import sys
import threading
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)),
                                '..', 'cli'))
from cliutil import fail, failures, run, run_bytes, expect_silent, expect_error  # noqa: E402


def make_example(mkexample, path):
    subprocess.run([mkexample, path, '--processor', 'intel', '--storage',
                    'int'], check=True)


def read(path):
    with open(path, 'rb') as f:
        return f.read()


def get(tool, path, name):
    rc, out, err = run(tool, ['get', path, name])
    return out.strip() if rc == 0 else None


def test_special_targets(tool, ex, work):
    want = os.path.join(work, 'copy.c3d')
    expect_silent(tool, ['convert', ex, want])
    rc, out, err = run_bytes(tool, ['convert', ex, '-'])
    if rc != 0 or out != read(want):
        fail("convert IN -: status %d, %d bytes on stdout (want %d)"
             % (rc, len(out), len(read(want))))
    rc, out, err = run_bytes(tool, ['convert', ex, '/dev/stdout'])
    if rc != 0 or out != read(want):
        fail("convert IN /dev/stdout: status %d, %d bytes on stdout (want %d)"
             % (rc, len(out), len(read(want))))
    csv = os.path.join(work, 'x.csv')
    expect_silent(tool, ['export', ex, csv])
    rc, out, err = run_bytes(tool, ['export', ex, '-', '--format', 'csv'])
    if rc != 0 or out != read(csv):
        fail("export IN - --format csv: status %d, stdout differs from the file" % rc)
    for args in (['export', ex, '/dev/null', '--format', 'csv'],
                 ['convert', ex, '/dev/null'],
                 ['plot', ex, '-o', '/dev/null', '--analog', '1']):
        expect_silent(tool, args)
        if not stat.S_ISCHR(os.stat('/dev/null').st_mode):
            fail('c3dtool %s: /dev/null is no device any more' % ' '.join(args))
    fifo = os.path.join(work, 'pipe')
    os.mkfifo(fifo)
    got = []
    reader = threading.Thread(target=lambda: got.append(read(fifo)))
    reader.start()
    expect_silent(tool, ['export', ex, fifo, '--format', 'csv'])
    reader.join(60)
    if not got or got[0] != read(csv):
        fail('export to a FIFO: the reader did not get the CSV')
    if not stat.S_ISFIFO(os.lstat(fifo).st_mode):
        fail('export to a FIFO: the FIFO was replaced')


def test_links(tool, ex, work):
    real = os.path.join(work, 'real.c3d')
    shutil.copy(ex, real)
    link = os.path.join(work, 'link.c3d')
    os.symlink('real.c3d', link)
    expect_silent(tool, ['set', link, 'HOSTILE:VIA_LINK=7'])
    if not os.path.islink(link):
        fail('set through a symlink replaced the link by a file')
    if get(tool, real, 'HOSTILE:VIA_LINK') != '7':
        fail('set through a symlink did not change the file it names')

    a = os.path.join(work, 'a.c3d')
    b = os.path.join(work, 'b.c3d')
    shutil.copy(ex, a)
    os.link(a, b)
    old = read(a)
    for args in (['set', a, 'HOSTILE:X=1'], ['convert', ex, a],
                 ['export', ex, a, '--format', 'csv'],
                 ['events', a, '--add', 'E@0.5', '-o', a]):
        expect_error(tool, args, 1, '--break-links')
        if read(a) != old or read(b) != old:
            fail('c3dtool %s: a refused save changed a name' % ' '.join(args))
    expect_silent(tool, ['set', a, 'HOSTILE:X=1', '--break-links'])
    if get(tool, a, 'HOSTILE:X') != '1' or read(b) != old:
        fail('set --break-links: the target not saved or the other name changed')
    if os.stat(a).st_nlink != 1:
        fail('set --break-links: the target still has %d links' % os.stat(a).st_nlink)

    folder = os.path.join(work, 'long')
    os.mkdir(folder)
    name = os.path.join(folder, 'n' * 251 + '.c3d')
    expect_silent(tool, ['convert', ex, name])
    expect_silent(tool, ['set', name, 'HOSTILE:LONG=1'])
    if os.listdir(folder) != [os.path.basename(name)] or get(tool, name, 'HOSTILE:LONG') != '1':
        fail('a 255-byte name: the folder holds %r' % os.listdir(folder))


def test_lock(tool, ex, work):
    path = os.path.join(work, 'shared.c3d')
    shutil.copy(ex, path)
    writers = 8
    procs = [subprocess.Popen([tool, 'set', path, 'HOSTILE:W%d=%d' % (k, k)],
                              stdout=subprocess.PIPE, stderr=subprocess.PIPE)
             for k in range(writers)]
    for p in procs:
        out, err = p.communicate(timeout=300)
        if p.returncode != 0:
            fail('concurrent set: status %d, %r' % (p.returncode, err))
    lost = [k for k in range(writers) if get(tool, path, 'HOSTILE:W%d' % k) != str(k)]
    if lost:
        fail('concurrent set: %d of %d updates lost (%r)' % (len(lost), writers, lost))

    # a held lock: --no-wait fails at once, without it the edit waits
    with open(path, 'rb') as held:
        fcntl.flock(held, fcntl.LOCK_EX)
        expect_error(tool, ['set', path, 'HOSTILE:NW=1', '--no-wait'], 1, '--no-wait')
        before = read(path)
        p = subprocess.Popen([tool, 'set', path, 'HOSTILE:WAITED=1'],
                             stdout=subprocess.PIPE, stderr=subprocess.PIPE)
        time.sleep(0.5)
        if read(path) != before:
            fail('set saved while another edit held the lock')
        fcntl.flock(held, fcntl.LOCK_UN)
    out, err = p.communicate(timeout=300)
    if p.returncode != 0 or get(tool, path, 'HOSTILE:WAITED') != '1':
        fail('the waiting set: status %d, %r' % (p.returncode, err))
    if get(tool, path, 'HOSTILE:NW') is not None:
        fail('set --no-wait saved although the lock was held')


def main():
    tool, mkexample, work = sys.argv[1:4]
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    ex = os.path.join(work, 'example.c3d')
    make_example(mkexample, ex)
    test_special_targets(tool, ex, work)
    test_links(tool, ex, work)
    test_lock(tool, ex, work)
    if failures:
        print('%d failure(s)' % len(failures))
        return 1
    print('ok: special targets, links, lock')
    return 0


if __name__ == '__main__':
    sys.exit(main())
