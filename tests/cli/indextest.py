#!/usr/bin/env python3
"""Tests of c3dtool index and query (run by ctest; see CMakeLists.txt).

    indextest.py files   C3DTOOL MKEXAMPLE WORK_DIR
    indextest.py samples C3DTOOL SAMPLES_DIR WORK_DIR   (exit 77 = skipped)

files  : a folder of trials made here (the example with its events, a file
         starting at frame 705 with two force plates loaded on known frames,
         synth files, a copy under an upper-case name, a text file) is
         catalogued; every table is checked against c3dtool info, events and
         get of the same file and against the loads the file was made with;
         a second run changes nothing; touching, editing, corrupting and
         deleting files give the counts the contract names; a reader in a
         second process during an index run never sees half a trial; query
         --list, CSV quoting, read-only connection and the usage errors.
samples: the c3d.org sample folder catalogued; each trial's counts equal
         c3dtool info --json of the file.
"""
import csv
import hashlib
import io
import json
import os
import shutil
import sqlite3
import struct
import subprocess
import sys
import time

from cliutil import expect_error, fail, failures, run, samples_dir

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import forcestest  # noqa: E402  (its C3D writer with force plates)

SUMMARY = '%d added, %d updated, %d removed, %d unchanged\n'


def index(tool, dirs, catalogue, extra=()):
    rc, out, err = run(tool, ['index'] + list(dirs) + ['-o', catalogue] + list(extra))
    if rc != 0 or err:
        fail('c3dtool index %s: status %d, stderr %r' % (' '.join(dirs), rc, err))
    return out


def expect_summary(out, counts, what):
    first = out.split('\n')[0] + '\n'
    if first != SUMMARY % counts:
        fail('%s: summary %r, expected %r' % (what, first, SUMMARY % counts))


def db_rows(catalogue, sql, args=()):
    con = sqlite3.connect('file:%s?mode=ro' % catalogue, uri=True)
    try:
        return con.execute(sql, args).fetchall()
    finally:
        con.close()


def info_json(tool, path):
    rc, out, err = run(tool, ['info', path, '--json'])
    if rc != 0:
        fail('c3dtool info %s: %s' % (path, err))
        return None
    return json.loads(out)


def plate_load(frames_loaded):
    """A load model for forcestest.make_file: plate k carries 700 N on the
    frame indices of frames_loaded[k] (one analog sample per frame), none
    elsewhere."""
    def load(k, s):
        if s in frames_loaded[k]:
            return [20.0, -10.0, 700.0], 5.0, -3.0, 100.0
        return [0.0, 0.0, 0.0], 0.0, 0.0, 0.0
    return load


def make_lab(tool, mkexample, lab):
    shutil.rmtree(lab, ignore_errors=True)
    os.makedirs(os.path.join(lab, 'sub', 'deep'))
    files = {}
    files['example'] = os.path.join(lab, 'example.c3d')
    subprocess.run([mkexample, files['example']], check=True)
    files['upper'] = os.path.join(lab, 'sub', 'COPY.C3D')
    shutil.copy(files['example'], files['upper'])
    files['plates'] = os.path.join(lab, 'sub', 'plates.c3d')
    loaded = [set(range(4, 12)), set(range(14, 20))]  # indices: frames 709-716, 719-724
    forcestest.make_file(files['plates'], forcestest.plates_for_synth(), plate_load(loaded),
                         30, 1, first_frame=705)
    for n, (proc, seed) in enumerate((('intel', '3'), ('dec', '4')), 1):
        files['synth%d' % n] = os.path.join(lab, 'sub', 'deep', 'synth%d.c3d' % n)
        rc, _, err = run(tool, ['synth', files['synth%d' % n], '--points', '5', '--frames', '40',
                                '--analog', '3', '--samples', '2', '--processor', proc,
                                '--seed', seed])
        if rc != 0:
            fail('synth: %s' % err)
    with open(os.path.join(lab, 'notes.txt'), 'w') as fh:
        fh.write('not a trial\n')
    return {k: os.path.realpath(v) for k, v in files.items()}


def check_trial(tool, catalogue, path):
    """The trial's rows against c3dtool info / events / get of the file."""
    rows = db_rows(catalogue, 'SELECT id, size, sha256, processor, storage, frames, first_frame,'
                   ' point_rate, analog_rate, points, channels, plates, events, diagnostics, error,'
                   ' data_read FROM trials WHERE path = ?', (path,))
    if len(rows) != 1:
        fail('%s: %d trials rows' % (path, len(rows)))
        return
    (tid, size, sha, proc, storage, frames, first, prate, arate, points, channels, plates,
     events, diags, error, data_read) = rows[0]
    with open(path, 'rb') as fh:
        data = fh.read()
    if size != len(data) or sha != hashlib.sha256(data).hexdigest():
        fail('%s: size/sha256 %r %r' % (path, size, sha))
    info = info_json(tool, path)
    if info is None:
        return
    want = (info['processor'], info['storage'], info['frames'], info['first_frame'],
            info['point_rate'], info['analog_rate'], info['points'], info['analog_channels'],
            info['force_plates'], info['events'], len(info['diagnostics']), None)
    # c3dtool info reads the header and parameters only: the diagnostics
    # about data values (non-finite coordinates, odd fourth words) are in
    # the catalogue only when it read the data (plates, or index --full)
    if data_read and diags >= len(info['diagnostics']):
        want = want[:-2] + (diags, None)
    got = (proc, storage, frames, first, prate, arate, points, channels, plates, events, diags,
           error)
    # rates are float32 values: compare them as float32 (c3dtool prints the
    # shortest text that reads back to the same float32)
    def f32(v):
        return struct.unpack('<f', struct.pack('<f', v))[0] if isinstance(v, float) else v
    got = tuple(f32(v) for v in got)
    want = tuple(f32(float(v)) if isinstance(v, (int, float)) and not isinstance(v, bool)
                 and k in (4, 5) else v for k, v in enumerate(want))
    if got != want:
        fail('%s: trials row %r, c3dtool info says %r' % (path, got, want))
    msgs = set(r[0] for r in db_rows(catalogue, 'SELECT message FROM diagnostics WHERE trial = ?',
                                     (tid,)))
    missing = [d['message'] for d in info['diagnostics'] if d['message'] not in msgs]
    if missing:
        fail('%s: diagnostics of c3dtool info not in the catalogue: %r' % (path, missing[:3]))
    labels = [r[0] for r in db_rows(catalogue, 'SELECT label FROM points WHERE trial = ?'
                                    ' ORDER BY idx', (tid,))]
    if points:
        # the library's labels (unique: repeats are LABEL_2 ...), as c3dtool
        # points names its columns
        rc, out, _ = run(tool, ['points', path, '--frames', '%d:%d' % (first, first)])
        header = next(csv.reader(io.StringIO(out)), [])
        want_labels = [h[:-2] for h in header[2::3]]
        if labels != want_labels:
            fail('%s: point labels %r, c3dtool points %r' % (path, labels, want_labels))
    nch = db_rows(catalogue, 'SELECT count(*) FROM channels WHERE trial = ?', (tid,))[0][0]
    if nch != channels:
        fail('%s: %d channel rows for %d channels' % (path, nch, channels))
    rc, out, _ = run(tool, ['events', path])
    want_ev = [(r['label'], r['context'], int(r['frame'])) for r in csv.DictReader(io.StringIO(out))]
    got_ev = [tuple(r) for r in db_rows(catalogue, 'SELECT label, context, frame FROM events'
                                        ' WHERE trial = ? ORDER BY idx', (tid,))]
    if got_ev != want_ev:
        fail('%s: events %r, c3dtool events %r' % (path, got_ev, want_ev))
    rc, out, _ = run(tool, ['params', path])
    nparams = sum(1 for line in out.split('\n') if line and ' group ' not in line.split('"')[0])
    got_p = db_rows(catalogue, 'SELECT count(*) FROM parameters WHERE trial = ?', (tid,))[0][0]
    if got_p != nparams:
        fail('%s: %d parameter rows, c3dtool params lists %d' % (path, got_p, nparams))


def check_plates_file(catalogue, path):
    rows = db_rows(catalogue, 'SELECT p.number, p.type, p.loaded, p.loaded_frames, p.error'
                   ' FROM plates p JOIN trials t ON t.id = p.trial WHERE t.path = ?'
                   ' ORDER BY p.number', (path,))
    want = [(1, 2, '[[709,716]]', 8, None), (2, 3, '[[719,724]]', 6, None)]
    if rows != want:
        fail('plates of %s: %r, expected %r' % (path, rows, want))
    corners = db_rows(catalogue, 'SELECT corners FROM plates p JOIN trials t ON t.id = p.trial'
                      ' WHERE t.path = ? AND p.number = 1', (path,))
    c = json.loads(corners[0][0]) if corners else None
    if not c or len(c) != 4 or any(len(q) != 3 for q in c):
        fail('plate 1 corners %r' % (corners,))
    # parameters as JSON: FORCE_PLATFORM:TYPE is [2, 3]
    v = db_rows(catalogue, "SELECT value, dims FROM parameters p JOIN trials t ON t.id = p.trial"
                " WHERE t.path = ? AND grp = 'FORCE_PLATFORM' AND name = 'TYPE'", (path,))
    if v != [('[2,3]', '[2]')]:
        fail('FORCE_PLATFORM:TYPE row %r' % (v,))


def test_incremental(tool, files, lab, catalogue):
    out = index(tool, [lab], catalogue)
    expect_summary(out, (0, 0, 0, 5), 'second run')
    # touched: new mtime, same bytes: not read again, the new mtime kept
    st = os.stat(files['synth1'])
    os.utime(files['synth1'], ns=(st.st_atime_ns, st.st_mtime_ns + 5 * 10**9))
    out = index(tool, [lab], catalogue)
    expect_summary(out, (0, 0, 0, 5), 'after touch')
    got = db_rows(catalogue, 'SELECT mtime_ns FROM trials WHERE path = ?', (files['synth1'],))
    if got != [(st.st_mtime_ns + 5 * 10**9,)]:
        fail('touched file: mtime_ns %r' % (got,))
    # edited: a label renamed through c3dtool
    rc, _, err = run(tool, ['rename', files['example'], files['example'], 'LASI=LASIS'])
    if rc != 0:
        fail('rename: %s' % err)
    out = index(tool, [lab], catalogue)
    expect_summary(out, (0, 1, 0, 4), 'after edit')
    got = db_rows(catalogue, 'SELECT p.label FROM points p JOIN trials t ON t.id = p.trial'
                  ' WHERE t.path = ? AND p.idx = 1', (files['example'],))
    if got != [('LASIS',)]:
        fail('edited file: first label %r' % (got,))
    n_old = db_rows(catalogue, 'SELECT count(*) FROM points')[0][0]
    # corrupted: cut to 100 bytes, a row with its error and no children
    with open(files['synth2'], 'r+b') as fh:
        fh.truncate(100)
    out = index(tool, [lab], catalogue)
    expect_summary(out, (0, 1, 0, 4), 'after corruption')
    if '1 unreadable\n' not in out:
        fail('corrupted file not counted unreadable: %r' % out)
    got = db_rows(catalogue, 'SELECT error IS NOT NULL, frames FROM trials WHERE path = ?',
                  (files['synth2'],))
    if got != [(1, None)]:
        fail('corrupted file row %r' % (got,))
    n_new = db_rows(catalogue, 'SELECT count(*) FROM points')[0][0]
    if n_new != n_old - 5:
        fail('points of the corrupted file kept: %d -> %d' % (n_old, n_new))
    # deleted: its rows go, every table
    os.remove(files['upper'])
    out = index(tool, [lab], catalogue)
    expect_summary(out, (0, 0, 1, 4), 'after delete')
    left = db_rows(catalogue, 'SELECT count(*) FROM trials WHERE path = ?', (files['upper'],))
    orphans = db_rows(catalogue, 'SELECT count(*) FROM points WHERE trial NOT IN'
                      ' (SELECT id FROM trials)')
    if left != [(0,)] or orphans != [(0,)]:
        fail('deleted file: %r rows left, %r orphan points' % (left, orphans))
    # a file indexed alone, then the folder again: nothing outside is removed
    other = os.path.join(os.path.dirname(lab), 'elsewhere.c3d')
    shutil.copy(files['example'], other)
    expect_summary(index(tool, [other], catalogue), (1, 0, 0, 0), 'a single file')
    expect_summary(index(tool, [lab], catalogue), (0, 0, 0, 4), 'folder after a single file')
    if db_rows(catalogue, 'SELECT count(*) FROM trials WHERE path = ?',
               (os.path.realpath(other),)) != [(1,)]:
        fail('a file outside the folder was removed')


READER = r'''
import sqlite3, sys, time
con = sqlite3.connect('file:%s?mode=ro' % sys.argv[1], uri=True, timeout=30)
bad = seen = 0
end = time.time() + float(sys.argv[2])
while time.time() < end:
    rows = con.execute("SELECT t.points, (SELECT count(*) FROM points p WHERE p.trial = t.id),"
                       " t.channels, (SELECT count(*) FROM channels c WHERE c.trial = t.id)"
                       " FROM trials t WHERE t.error IS NULL").fetchall()
    seen = max(seen, len(rows))
    bad += sum(1 for r in rows if r[0] != r[1] or r[2] != r[3])
print(bad, seen)
'''


def test_concurrent_reader(tool, work):
    """A reader in another process while index writes 600 trials in batches:
    every trial it sees has all its points and channels."""
    many = os.path.join(work, 'many')
    shutil.rmtree(many, ignore_errors=True)
    os.makedirs(many)
    seed = os.path.join(many, 't0000.c3d')
    rc, _, err = run(tool, ['synth', seed, '--points', '20', '--frames', '20', '--analog', '4'])
    if rc != 0:
        fail('synth: %s' % err)
        return
    for i in range(1, 600):
        # distinct content: the seed's bytes and a different tail of padding
        with open(seed, 'rb') as fh:
            data = fh.read()
        with open(os.path.join(many, 't%04d.c3d' % i), 'wb') as fh:
            fh.write(data + i.to_bytes(2, 'little') * 256)
    catalogue = os.path.join(work, 'many.sqlite')
    for suffix in ('', '-wal', '-shm'):
        if os.path.exists(catalogue + suffix):
            os.remove(catalogue + suffix)
    # the tables exist before the reader starts
    index(tool, [seed], catalogue)
    writer = subprocess.Popen([tool, 'index', many, '-o', catalogue, '--jobs', '2'],
                              stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    reader = subprocess.run([sys.executable, '-c', READER, catalogue, '3'],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, timeout=600)
    out, err = writer.communicate(timeout=600)
    if writer.returncode != 0:
        fail('index during reads: %r' % err)
    words = reader.stdout.decode().split()
    if reader.returncode != 0 or len(words) != 2 or words[0] != '0':
        fail('concurrent reader: %r %r' % (reader.stdout, reader.stderr))
    if db_rows(catalogue, 'SELECT count(*) FROM trials')[0][0] != 600:
        fail('600 trials expected after the run')
    if not out.decode().startswith('599 added, 0 updated, 0 removed, 1 unchanged'):
        fail('many files: %r' % out)


def test_query(tool, files, catalogue):
    rc, out, err = run(tool, ['query', catalogue,
                              'SELECT path FROM trials WHERE error IS NULL ORDER BY path',
                              '--list'])
    want = sorted(p for p in db_rows(catalogue, 'SELECT path FROM trials WHERE error IS NULL'))
    if rc != 0 or out.split('\n')[:-1] != [p[0] for p in want]:
        fail('query --list: %r, %r' % (out, err))
    # --list picks the path column wherever it is
    rc, out2, _ = run(tool, ['query', catalogue,
                             'SELECT frames, path FROM trials WHERE error IS NULL ORDER BY path',
                             '--list'])
    if out2 != out:
        fail('query --list with path second: %r' % out2)
    rc, out, err = run(tool, ['query', catalogue, "SELECT 'a,b' AS x, NULL AS y, 1.5 AS z, 7"])
    if rc != 0 or out != 'x,y,z,7\n"a,b",,1.5,7\n':
        fail('query CSV: %r %r' % (out, err))
    before = db_rows(catalogue, 'SELECT count(*) FROM trials')
    expect_error(tool, ['query', catalogue, 'DELETE FROM trials'], 1, 'readonly', offset=False)
    if db_rows(catalogue, 'SELECT count(*) FROM trials') != before:
        fail('query changed the catalogue')
    expect_error(tool, ['query', catalogue, 'SELECT nope FROM trials'], 1, 'no such column',
                 offset=False)
    expect_error(tool, ['query', catalogue, 'SELECT 1; SELECT 2'], 2, 'one SQL statement')
    expect_error(tool, ['query', catalogue + '.missing', 'SELECT 1'], 1, 'cannot open',
                 offset=False)
    expect_error(tool, ['index', os.path.dirname(catalogue)], 2, '-o CATALOGUE')
    expect_error(tool, ['index', catalogue + '.nodir', '-o', catalogue], 1, 'cannot open',
                 offset=False)


def test_files(tool, mkexample, work):
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    lab = os.path.join(work, 'lab')
    files = make_lab(tool, mkexample, lab)
    catalogue = os.path.join(work, 'cat.sqlite')
    out = index(tool, [lab], catalogue, ['--jobs', '2'])
    expect_summary(out, (5, 0, 0, 0), 'first run')
    paths = sorted(r[0] for r in db_rows(catalogue, 'SELECT path FROM trials'))
    if paths != sorted(files.values()):
        fail('catalogued paths %r, expected %r' % (paths, sorted(files.values())))
    for path in files.values():
        check_trial(tool, catalogue, path)
    check_plates_file(catalogue, files['plates'])
    # the example's events at frames 2, 5, 9 (capture time (n - 1) / rate)
    ev = db_rows(catalogue, 'SELECT e.frame, e.time FROM events e JOIN trials t ON'
                 ' t.id = e.trial WHERE t.path = ? ORDER BY e.idx', (files['example'],))
    rate = db_rows(catalogue, 'SELECT point_rate FROM trials WHERE path = ?',
                   (files['example'],))[0][0]
    if not ev or any(abs(t - (fr - 1) / rate) > 0.5 / rate for fr, t in ev):
        fail('example events not in capture time: %r' % (ev,))
    test_query(tool, files, catalogue)
    test_incremental(tool, files, lab, catalogue)
    test_concurrent_reader(tool, work)


def test_samples(tool, samples, work):
    if not os.path.isdir(samples):
        print('SKIP: no sample files at %s (set C3D_SAMPLES)' % samples)
        return 77
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    catalogue = os.path.join(work, 'samples.sqlite')
    t0 = time.time()
    out = index(tool, [samples], catalogue, ['--jobs', '2', '--full'])
    n = db_rows(catalogue, 'SELECT count(*) FROM trials')[0][0]
    print('%d sample files catalogued (%.2f s): %s' % (n, time.time() - t0, out.strip()))
    if n < 40:
        fail('only %d sample files catalogued' % n)
    for (path,) in db_rows(catalogue, 'SELECT path FROM trials WHERE error IS NULL'):
        check_trial(tool, catalogue, path)
    expect_summary(index(tool, [samples], catalogue), (0, 0, 0, n), 'samples again')
    if db_rows(catalogue, 'SELECT count(*) FROM trials WHERE data_read = 1 AND error IS NULL') != \
            db_rows(catalogue, 'SELECT count(*) FROM trials WHERE error IS NULL'):
        fail('index --full: a readable trial without data_read')
    return 0


def main(argv):
    if len(argv) == 5 and argv[1] == 'files':
        test_files(argv[2], argv[3], argv[4])
        rc = 0
    elif len(argv) == 5 and argv[1] == 'samples':
        rc = test_samples(argv[2], samples_dir(argv[3]), argv[4])
    else:
        print(__doc__)
        return 2
    if failures:
        print('%d failure(s)' % len(failures))
        return 1
    return rc


if __name__ == '__main__':
    sys.exit(main(sys.argv))
