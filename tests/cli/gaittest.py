#!/usr/bin/env python3
"""Tests of c3dtool events detect (run by ctest; see CMakeLists.txt).

    gaittest.py files   C3DTOOL WORK_DIR
    gaittest.py samples C3DTOOL SAMPLES_DIR        (exit 77 = skipped)

files  : two plates loaded on known analog samples of a file starting at
         frame 705 (forcestest.py's writer): each strike and off at the
         frame of the threshold crossing, within one analog-to-frame
         rounding, its time (frame - 1) / rate; OUT holds them as EVENT
         events, --replace keeps one set; usage and file errors.
samples: on walking trials with plates and foot markers, every event from
         the forces has one from the markers (same label and foot) within 3
         frames.
"""
import csv
import io
import os
import shutil
import sys

from cliutil import expect_error, fail, failures, run, samples_dir

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import forcestest  # noqa: E402  (its C3D writer with force plates)

HEADER = 'source,label,context,time,frame,description'
SPF, FIRST, RATE, THRESHOLD = 4, 705, 100.0, 20.0
LOADED = [(40, 120), (150, 200)]   # analog samples [on, off) of plates 1 and 2


def load(k, s):
    on, off = LOADED[k]
    if on <= s < off:
        return [0.0, 0.0, 700.0], 0.0, 0.0, 0.0
    return [0.0, 0.0, 0.0], 0.0, 0.0, 0.0


def rows(text):
    r = list(csv.reader(io.StringIO(text)))
    if not r or ','.join(r[0]) != HEADER:
        fail('events CSV header %r' % (r[:1],))
        return []
    return r[1:]


def expected():
    """(label, frame as a float) of every event, by the linear crossing of
    the threshold between the last sample below and the first above."""
    out = []
    for on, off in LOADED:
        out.append(('Foot Strike', FIRST + (on - 1 + THRESHOLD / 700.0) / SPF))
        out.append(('Foot Off', FIRST + (off - 1 + (700.0 - THRESHOLD) / 700.0) / SPF))
    return sorted(out, key=lambda e: e[1])


def test_files(tool, work):
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    path = os.path.join(work, 'plates.c3d')
    forcestest.make_file(path, forcestest.plates_for_synth(), load, 60, SPF, first_frame=FIRST,
                         point_rate=RATE)
    rc, out, err = run(tool, ['events', 'detect', path, '--from', 'forces'])
    if rc != 0:
        fail('events detect: %d %r' % (rc, err))
        return
    got = rows(out)
    want = expected()
    if len(got) != len(want):
        fail('detected %r, expected %r' % (got, want))
        return
    for r, (label, frame) in zip(got, want):
        source, lab, context, time, fr, desc = r
        if source != 'event' or lab != label or context != 'General' or \
                not desc.startswith('detected from force plate '):
            fail('event row %r, expected %s' % (r, label))
        if abs(int(fr) - frame) > 0.5 + 1.0 / SPF:
            fail('%s at frame %s, threshold crossed at %.3f' % (label, fr, frame))
        if abs(float(time) - (frame - 1) / RATE) > 1e-6:
            fail('%s time %s, expected %.9f' % (label, time, (frame - 1) / RATE))
    # stored: EVENT group events at those times; --replace keeps one set
    outp = os.path.join(work, 'with-events.c3d')
    for args, count in ((['events', 'detect', path, outp], 4),
                        (['events', 'detect', outp, outp], 8),
                        (['events', 'detect', outp, outp, '--replace'], 4)):
        rc, o, err = run(tool, args)
        if rc != 0 or o:
            fail('%s: %d %r %r' % (' '.join(args), rc, o, err))
            continue
        rc, listing, _ = run(tool, ['events', outp])
        stored = [r for r in rows(listing) if r[1] in ('Foot Strike', 'Foot Off')]
        if len(stored) != count:
            fail('%s: %d gait events stored, expected %d' % (' '.join(args[:2]), len(stored),
                                                             count))
        for r in stored:
            if r[0] != 'event' or not any(abs(int(r[4]) - round(f)) <= 1 for _, f in want):
                fail('stored event %r' % (r,))
    expect_error(tool, ['events', 'detect', path, '--from', 'plates'], 2, 'forces or markers')
    expect_error(tool, ['events', 'detect', path, '--replace'], 2, '--replace')
    expect_error(tool, ['events', path, '--from', 'forces'], 2, 'events detect')
    expect_error(tool, ['events', 'detect', path, '--from', 'markers'], 1, 'point data')
    expect_error(tool, ['events', 'detect', path, '--threshold', '-3'], 2, '--threshold')
    # no plates and no markers
    bare = os.path.join(work, 'bare.c3d')
    rc, _, err = run(tool, ['synth', bare, '--points', '3', '--frames', '50'])
    expect_error(tool, ['events', 'detect', bare], 1, 'sacrum')
    expect_error(tool, ['events', 'detect', bare, '--from', 'forces'], 1, 'no force plate')


# Walking trials over plates with heel, toe and sacrum markers.  (In
# sample_25's analogfpscale03 the heel is forward-most 15 frames before the
# plate is loaded: the two methods disagree there; sample_03 gait-raw has no
# heel data; sample_21 has one foot on two plates at once.)
WALKS = [('sample_06', 'newwalk.c3d'), ('sample_10', 'TYPE-2a.c3d'),
         ('sample_09', 'PlugInC3D.c3d'), ('sample_10', 'TYPE-3.c3d')]


def test_samples(tool, samples):
    if not os.path.isdir(samples):
        print('SKIP: no sample files at %s (set C3D_SAMPLES)' % samples)
        return 77
    checked = 0
    for folder, name in WALKS:
        path = os.path.join(samples, folder, name)
        if not os.path.isfile(path):
            fail('%s missing from the samples' % path)
            continue
        rc, fo, err = run(tool, ['events', 'detect', path, '--from', 'forces'])
        rc2, mo, err2 = run(tool, ['events', 'detect', path, '--from', 'markers'])
        if rc != 0 or rc2 != 0:
            fail('%s: %r %r' % (name, err, err2))
            continue
        marks = rows(mo)
        for label, context, frame in ((r[1], r[2], int(r[4])) for r in rows(fo)):
            near = [int(m[4]) for m in marks if m[1] == label and m[2] == context]
            best = min((abs(f - frame) for f in near), default=None)
            if context == 'General' or best is None or best > 3:
                fail('%s: %s %s at %d from forces, from markers %r' % (name, label, context,
                                                                       frame, near))
            checked += 1
    print('%d force events matched by marker events within 3 frames' % checked)
    if checked < 8:
        fail('only %d events compared' % checked)
    return 0


def main(argv):
    if len(argv) == 4 and argv[1] == 'files':
        test_files(argv[2], argv[3])
        rc = 0
    elif len(argv) == 4 and argv[1] == 'samples':
        rc = test_samples(argv[2], samples_dir(argv[3]))
    else:
        print(__doc__)
        return 2
    if failures:
        print('%d failure(s)' % len(failures))
        return 1
    return rc


if __name__ == '__main__':
    sys.exit(main(sys.argv))
