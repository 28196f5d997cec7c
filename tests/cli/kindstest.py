#!/usr/bin/env python3
"""Tests of c3dtool points --kind / --subject / --strip-prefix and of info's
point-kind and subject lines (run by ctest; see CMakeLists.txt).

    kindstest.py synth   C3DTOOL MKEXAMPLE WORK_DIR
    kindstest.py samples C3DTOOL SAMPLES_DIR        (exit 77 = skipped)

Expectations never come from the options under test: the selected output
must equal `points --points LIST` (pinned by cli_golden) for the list the
documented rule gives, with the list derived here from the parameters
(`get POINT:ANGLES` ...) or from what the test itself wrote with `set`.

synth   : the example (LASI, RASI, LHEE) renamed to Bob:LASI, Bob:RASI,
          LHEE, with POINT:ANGLES = RASI (written without the prefix),
          POINT:FORCES = LHEE and subject Bob (prefix "Bob:"); every kind,
          both subjects' selections, --points combined with --kind, long
          layout, --strip-prefix, empty selections, errors; info's lines;
          rename keeps POINT:ANGLES in step; no option = unchanged output.
samples : sample_09 PlugInC3D / PolygonC3D and sample_04 sub_labels.
"""

import json
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)

import clitest  # noqa: E402
from clitest import (describe, expect_file_error, expect_ok,  # noqa: E402
                     expect_usage_error, fail)

KINDS = ['marker', 'angle', 'force', 'moment', 'power', 'scalar', 'other']


def check_same(args, got, want):
    if got != want:
        fail('%s: output differs from the --points selection' % describe(args))
        clitest.show_diff(want, got)


def strip_header(csv_bytes, prefix):
    """The wide header with `prefix` removed from the labels that have it."""
    head, rest = csv_bytes.split(b'\n', 1)
    cols = head.decode().split(',')
    out = [c[len(prefix):] if c.startswith(prefix) and len(c) > len(prefix) + 2 else c
           for c in cols]
    return (','.join(out) + '\n').encode() + rest


def info_text(tool, path):
    out = expect_ok(tool, ['info', path]).decode()
    return dict(l.split(': ', 1) for l in out.split('\n') if ': ' in l and
                not l.startswith(('diagnostic:', 'plate:'))), out


def test_synth(tool, mkexample, work):
    os.makedirs(work, exist_ok=True)
    ex = os.path.join(work, 'example.c3d')
    ren = os.path.join(work, 'renamed.c3d')
    k = os.path.join(work, 'kinds.c3d')
    for p in (ren, k):
        if os.path.exists(p):
            os.remove(p)
    clitest.run(mkexample, [ex])
    if not os.path.exists(ex):
        fail('mkexample wrote nothing')
        return
    expect_ok(tool, ['rename', ex, ren, 'LASI=Bob:LASI', 'RASI=Bob:RASI'])
    expect_ok(tool, ['set', ren, '-o', k, 'POINT:ANGLES=RASI', 'POINT:FORCES=LHEE',
                     'POINT:ANGLE_UNITS=deg', 'POINT:FORCE_UNITS=N',
                     'SUBJECTS:NAMES=Bob', 'SUBJECTS:LABEL_PREFIXES=Bob:',
                     'SUBJECTS:USES_PREFIXES=1'])

    def pts(*args):
        return expect_ok(tool, ['points', k] + list(args))

    # the rule: RASI is an angle (bare entry), LHEE a force, Bob:LASI a marker;
    # Bob owns points 1 and 2, LHEE has no subject
    want = {'marker': pts('--points', '1'), 'angle': pts('--points', '2'),
            'force': pts('--points', '3')}
    for kind in KINDS:
        args = ['points', k, '--kind', kind]
        if kind not in want:  # a selection of no point: an error with its reason
            expect_file_error(tool, args, k, offset=False,
                              contains='no point selected: none is of kind %s' % kind)
            continue
        got = expect_ok(tool, args)
        check_same(args, got, want[kind])
    check_same(['--kind', 'ANGLE'], pts('--kind', 'ANGLE'), want['angle'])
    check_same(['--subject', 'bob'], pts('--subject', 'bob'), pts('--points', '1,2'))
    check_same(['--subject', ''], pts('--subject', ''), pts('--points', '3'))
    check_same(['--subject', 'Bob', '--kind', 'angle'], pts('--subject', 'Bob', '--kind', 'angle'),
               want['angle'])
    expect_file_error(tool, ['points', k, '--subject', 'Bob', '--kind', 'force'], k,
                      offset=False,
                      contains='no point selected: none is of kind force and of subject Bob')
    # --points keeps its order, the filters keep what matches
    check_same(['--points', '3,1,2', '--kind', 'marker'],
               pts('--points', '3,1,2', '--kind', 'marker'), pts('--points', '1'))
    check_same(['--points', 'lhee,bob:rasi', '--subject', 'Bob'],
               pts('--points', 'lhee,bob:rasi', '--subject', 'Bob'), pts('--points', '2'))
    # --strip-prefix: the labels lose "Bob:", the numbers stay
    check_same(['--strip-prefix'], pts('--strip-prefix'), strip_header(pts(), 'Bob:'))
    got = pts('--strip-prefix', '--layout', 'long', '--frames', '2:3')
    wantl = pts('--layout', 'long', '--frames', '2:3').replace(b',Bob:', b',')
    check_same(['--strip-prefix', '--layout', 'long'], got, wantl)
    check_same(['--kind', 'angle', '--layout', 'long'], pts('--kind', 'angle', '--layout', 'long'),
               pts('--points', '2', '--layout', 'long'))
    # no option: exactly what the example gives with the labels renamed
    base = expect_ok(tool, ['points', ex])
    check_same(['points', k], pts(), base.replace(b'LASI_', b'Bob:LASI_')
               .replace(b'RASI_', b'Bob:RASI_'))
    # errors
    expect_usage_error(tool, ['points', k, '--kind', 'bogus'])
    expect_usage_error(tool, ['points', k, '--kind'])
    expect_file_error(tool, ['points', k, '--subject', 'Eve'], k, contains="no subject 'Eve'",
                      offset=False)

    # info: counts by the same rule, subjects
    fields, text = info_text(tool, k)
    expect = {'point_kinds': 'marker 1, angle 1, force 1, moment 0, power 0, scalar 0, other 0',
              'point_kind_units': 'angle deg, force N', 'subjects': '1', 'subject': '1 Bob',
              'subject_prefix': '1 Bob:', 'subject_points': '1 2', 'points_without_subject': '1'}
    for key, value in expect.items():
        if fields.get(key) != value:
            fail('info %s: %s is %r, expected %r' % (k, key, fields.get(key), value))
    js = json.loads(expect_ok(tool, ['info', '--json', k]))
    if js.get('point_kinds') != dict(zip(KINDS, [1, 1, 1, 0, 0, 0, 0])) or \
       js.get('point_kind_units') != {'angle': 'deg', 'force': 'N'} or \
       js.get('subjects') != [{'name': 'Bob', 'prefix': 'Bob:', 'points': 2}] or \
       js.get('points_without_subject') != 1:
        fail('info --json %s: kinds/subjects members wrong: %r' % (k, js))
    # a file without lists or subjects has none of these lines
    _, text = info_text(tool, ex)
    for key in ('point_kinds', 'subjects'):
        if '\n%s:' % key in '\n' + text:
            fail('info %s: unexpected %s line' % (ex, key))

    # rename keeps the list in step (the bare entry stays bare)
    k2 = os.path.join(work, 'kinds-renamed.c3d')
    if os.path.exists(k2):
        os.remove(k2)
    expect_ok(tool, ['rename', k, k2, 'Bob:RASI=Bob:RHip'])
    got = expect_ok(tool, ['get', k2, 'POINT:ANGLES'])
    if got != b'RHip\n':
        fail('rename: POINT:ANGLES is %r, expected RHip' % got)
    check_same(['points', k2, '--kind', 'angle'], expect_ok(tool, ['points', k2, '--kind', 'angle']),
               expect_ok(tool, ['points', k2, '--points', 'Bob:RHip']))


def get_list(tool, path, name):
    rc, out, _ = clitest.run(tool, ['get', path, name])
    return out.decode().split('\n')[:-1] if rc == 0 else []


def check_sample(tool, path, prefix, pinned):
    labels = get_list(tool, path, 'POINT:LABELS')
    lists = {kind: get_list(tool, path, 'POINT:%sS' % kind.upper())
             for kind in ('angle', 'force', 'moment', 'power', 'scalar')}

    def bare(label):
        return label[len(prefix):] if prefix and label.startswith(prefix) else label

    # the documented rule, applied here to the parameter listing
    kind_of = []
    for label in labels:
        hits = [kd for kd, entries in lists.items() if label in entries or bare(label) in entries]
        kind_of.append('other' if len(hits) > 1 else hits[0] if hits else 'marker')
    counts = [kind_of.count(kd) for kd in KINDS]
    if counts != pinned:
        fail('%s: kinds derived from the parameters %r, pinned %r' % (path, counts, pinned))
    frames = ['--frames', '5:7']
    for kind in KINDS:
        idx = [str(i + 1) for i, kd in enumerate(kind_of) if kd == kind]
        args = ['points', path, '--kind', kind] + frames
        if not idx:  # a selection of no point: an error with its reason
            expect_file_error(tool, args, path, offset=False,
                              contains='no point selected: none is of kind %s' % kind)
            continue
        got = expect_ok(tool, args)
        want = expect_ok(tool, ['points', path, '--points', ','.join(idx)] + frames)
        check_same(args, got, want)
    fields, _ = info_text(tool, path)
    want = ', '.join('%s %d' % (kd, n) for kd, n in zip(KINDS, pinned))
    if fields.get('point_kinds') != want:
        fail('info %s: point_kinds %r, expected %r' % (path, fields.get('point_kinds'), want))
    return labels


def test_samples(tool, samples):
    plugin = os.path.join(samples, 'sample_09', 'PlugInC3D.c3d')
    sub = os.path.join(samples, 'sample_04', 'sub_labels.c3d')
    if not (os.path.exists(plugin) and os.path.exists(sub)):
        print('SKIP: sample_09 / sample_04 not found under %s (set C3D_SAMPLES)' % samples)
        sys.exit(77)
    # counts pinned from the listing (c3dtool params): 18 markers + 36
    # segment points, ANGLES 10, FORCES 8, MOMENTS 8, POWERS 6
    for name in ('PlugInC3D.c3d', 'PolygonC3D.c3d'):
        path = os.path.join(samples, 'sample_09', name)
        labels = check_sample(tool, path, '', [54, 10, 8, 8, 6, 0, 0])
        # one subject without prefixes: it owns every point
        check_same(['--subject', '42798'],
                   expect_ok(tool, ['points', path, '--subject', '42798', '--frames', '1:2']),
                   expect_ok(tool, ['points', path, '--frames', '1:2']))
        if len(labels) != 86:
            fail('%s: %d labels' % (path, len(labels)))
    # sub_labels: "Matt:" on 90 labels, 24 without; lists written with it
    labels = check_sample(tool, sub, 'Matt:', [86, 10, 6, 6, 6, 0, 0])
    matt = [str(i + 1) for i, l in enumerate(labels) if l.startswith('Matt:')]
    none = [str(i + 1) for i, l in enumerate(labels) if not l.startswith('Matt:')]
    if (len(matt), len(none)) != (90, 24):
        fail('%s: %d prefixed labels, %d without' % (sub, len(matt), len(none)))
    fr = ['--frames', '100:101']
    check_same(['--subject', 'Matt'], expect_ok(tool, ['points', sub, '--subject', 'Matt'] + fr),
               expect_ok(tool, ['points', sub, '--points', ','.join(matt)] + fr))
    check_same(['--subject', ''], expect_ok(tool, ['points', sub, '--subject', ''] + fr),
               expect_ok(tool, ['points', sub, '--points', ','.join(none)] + fr))
    got = expect_ok(tool, ['points', sub, '--subject', 'matt', '--strip-prefix'] + fr)
    want = strip_header(expect_ok(tool, ['points', sub, '--points', ','.join(matt)] + fr), 'Matt:')
    check_same(['--subject', 'matt', '--strip-prefix'], got, want)
    fields, _ = info_text(tool, sub)
    for key, value in {'subjects': '1', 'subject': '1 Matt', 'subject_prefix': '1 Matt:',
                       'subject_points': '1 90', 'points_without_subject': '24'}.items():
        if fields.get(key) != value:
            fail('info %s: %s is %r, expected %r' % (sub, key, fields.get(key), value))


def main(argv):
    if len(argv) == 5 and argv[1] == 'synth':
        test_synth(*argv[2:5])
    elif len(argv) == 4 and argv[1] == 'samples':
        test_samples(argv[2], os.environ.get('C3D_SAMPLES') or argv[3])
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
