#!/usr/bin/env python3
"""c3dtool on files the library had to repair (issue 14): nothing partial
is ever silent.

    trusttest.py warnings C3DTOOL MKEXAMPLE WORK
    trusttest.py errors C3DTOOL MKEXAMPLE WORK
    trusttest.py time C3DTOOL MKEXAMPLE WORK

On files made here from the example (mkexample): a copy cut after 3 of its
10 frames and a float copy with a NaN and an infinity patched into point
coordinates whose fourth word says valid.  Checks, for every command that
reads a file: the one warning line per file (its exact text), --no-warnings
(no line, the same stdout), --quiet (the line stays), --strict (status 1,
one error line, nothing on stdout, OUT left as it was); a clean file gives
nothing on stderr with or without --strict; the NaN points read invalid in
every output.

errors: empty selections and names that are not there, on a synth trial
cut to frames 705-1044 with an event, the example and copies of it: each
an error with its reason (status 1, one line without offset, nothing on
stdout, OUT not written), unknown names with the closest valid ones.

time: one time base in every output, on that trial: by default capture
time (frame n at (n - 1) / POINT:RATE, the base of EVENT:TIMES), so the
event at 7.18 s is the time of frame 719's row in points, analog, TRC,
MOT, CSV, JSON and plot; --time trial moves all of them, events included,
to seconds from the first frame (0.14 s).
"""
import csv
import io
import json
import os
import re
import struct
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from cliutil import FILE_ERROR, fail, failures  # noqa: E402


def run(tool, args):
    """(status, stdout bytes, stderr text), stderr as it is."""
    p = subprocess.run([tool] + args, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                       timeout=600)
    return p.returncode, p.stdout, p.stderr.decode('utf-8', 'replace')


def describe(args):
    return 'c3dtool ' + ' '.join(args)


def make_example(mkexample, path, proc='intel', storage='int'):
    subprocess.run([mkexample, path, '--processor', proc, '--storage', storage], check=True)
    with open(path, 'rb') as fh:
        return fh.read()


def data_offset(data):
    """Byte offset of the data section (header word 9)."""
    return (struct.unpack_from('<H', data, 16)[0] - 1) * 512


def info_json(tool, path):
    rc, out, _ = run(tool, ['info', '--json', '--no-warnings', path])
    if rc != 0:
        fail('info --json %s: status %d' % (path, rc))
        return {}
    return json.loads(out)


def fake_viewer(work):
    """A stand-in for the built viewer page (make viewer) that c3dtool view
    copies the trial into: only its trial marker matters here."""
    folder = os.path.join(work, 'viewer-page')
    os.makedirs(folder, exist_ok=True)
    with open(os.path.join(folder, 'index.html'), 'w') as fh:
        fh.write('<!DOCTYPE html><script id="c3d-trial" type="application/x-c3d-base64" '
                 'data-name=""></script>\n')
    os.environ['C3D_VIEWER_DIR'] = folder


def reading_commands(path, work):
    """Every command that reads a C3D file, as (args, output file or None)."""
    out = lambda name: os.path.join(work, name)  # noqa: E731
    fake_viewer(work)
    return [
        (['info', path], None), (['info', path, '--json'], None), (['params', path], None),
        (['get', path, 'POINT:RATE'], None), (['points', path], None),
        (['analog', path], None), (['events', path], None), (['audit', path], None),
        (['bench', path, '--repeat', '1'], None),
        (['export', path, out('x.trc')], out('x.trc')),
        (['export', path, out('x.csv'), '--analog'], out('x.csv')),
        (['plot', path, '-o', out('x.svg')], out('x.svg')),
        (['view', path, '-o', out('x.html')], out('x.html')),
        (['convert', path, out('x.c3d')], out('x.c3d')),
        (['set', path, 'SUBJECTS:NAMES=Ann', '-o', out('set.c3d')], out('set.c3d')),
        (['cut', path, out('cut.c3d'), '--frames', '1:2'], out('cut.c3d')),
        (['rename', path, out('ren.c3d'), 'LASI=L_ASIS'], out('ren.c3d')),
        (['scale', path, out('sc.c3d'), '--rescale', '--gen-scale', '2'], out('sc.c3d')),
        (['events', path, '--add', 'X@0.01', '-o', out('ev.c3d')], out('ev.c3d')),
    ]


def check_warning_line(args, err, path, count, principal):
    """err is exactly the warning line of path."""
    want = ('c3dtool: %s: warning: %d repair%s: %s (c3dtool info %s lists them)\n' %
            (path, count, '' if count == 1 else 's', principal, path))
    if err != want:
        fail('%s: stderr %r, wanted %r' % (describe(args), err, want))


def check_repaired(tool, path, work, principal):
    """Every reading command on a repaired file: the warning (diff: one per
    file), --no-warnings, --quiet, --strict."""
    count = len(info_json(tool, path)['diagnostics'])
    if count == 0:
        fail('%s: the test file has no diagnostic' % path)
        return
    for args, target in reading_commands(path, work):
        rc, out, err = run(tool, args)
        if rc != 0:
            fail('%s: status %d, stderr %r' % (describe(args), rc, err))
            continue
        check_warning_line(args, err, path, count, principal)
        # --no-warnings: no line, the same output
        rc2, out2, err2 = run(tool, args + ['--no-warnings'])
        if rc2 != 0 or err2 != '':
            fail('%s --no-warnings: status %d, stderr %r' % (describe(args), rc2, err2))
        if target is None and args[0] != 'bench' and out2 != out:
            fail('%s --no-warnings: another output' % describe(args))
        # --strict: an error, nothing written, OUT as it was
        if target is not None:
            with open(target, 'wb') as fh:
                fh.write(b'previous')
        rc3, out3, err3 = run(tool, args + ['--strict'])
        lines = err3.split('\n')
        if not (rc3 == 1 and out3 == b'' and len(lines) == 2 and lines[1] == '' and
                FILE_ERROR.match(lines[0]) and
                lines[0].startswith('c3dtool: %s: refused (--strict): %d repair' % (path, count))
                and principal in lines[0]):
            fail('%s --strict: status %d, stdout %r, stderr %r' % (describe(args), rc3,
                                                                   out3[:100], err3))
        if target is not None:
            with open(target, 'rb') as fh:
                if fh.read() != b'previous':
                    fail('%s --strict: OUT was changed' % describe(args))
            os.unlink(target)
        if any('.tmp-' in n for n in os.listdir(work)):
            fail('%s --strict: a temporary file was left' % describe(args))
    # diff: one line per file; --quiet (info) hides the progress bar only
    rc, _, err = run(tool, ['diff', path, path])
    line = ('c3dtool: %s: warning: %d repair%s: %s (c3dtool info %s lists them)\n' %
            (path, count, '' if count == 1 else 's', principal, path))
    if rc != 0 or err != line * 2:
        fail('diff %s %s: status %d, stderr %r' % (path, path, rc, err))
    rc, _, err = run(tool, ['info', path, '--quiet'])
    check_warning_line(['info', path, '--quiet'], err, path, count, principal)
    # several files: one line for each repaired one
    rc, _, err = run(tool, ['info', path, path, '--jobs', '2'])
    if rc != 0 or err != line * 2:
        fail('info FILE FILE --jobs 2: status %d, stderr %r' % (rc, err))


def check_clean(tool, path, work):
    """A file without diagnostics: nothing on stderr, also with --strict."""
    for args, target in reading_commands(path, work):
        for extra in ([], ['--strict']):
            rc, _, err = run(tool, args + extra)
            if rc != 0 or err != '':
                fail('%s: status %d, stderr %r' % (describe(args + extra), rc, err))
            if target is not None and os.path.exists(target):
                os.unlink(target)


def check_usage(tool, path):
    for args in (['points', path, '--strict=1'], ['points', path, '--no-warnings=yes'],
                 ['synth', os.devnull + '.c3d', '--strict']):
        rc, out, err = run(tool, args)
        if rc != 2 or out or len(err.split('\n')) != 2:
            fail('%s: status %d (wanted 2), stderr %r' % (describe(args), rc, err))


def check_nonfinite(tool, mkexample, work):
    """A valid fourth word over NaN / infinite coordinates: the point reads
    invalid in points, export and info; the save keeps the stored bytes."""
    path = os.path.join(work, 'nan.c3d')
    data = bytearray(make_example(mkexample, path, 'intel', 'float'))
    base = data_offset(data)
    info = info_json(tool, path)
    frame_bytes = (info['points'] * 4 + info['analog_channels'] * info['samples_per_frame']) * 4
    struct.pack_into('<f', data, base + 4, float('nan'))                     # LASI y, frame 1
    struct.pack_into('<f', data, base + frame_bytes + 16, float('inf'))      # RASI x, frame 2
    with open(path, 'wb') as fh:
        fh.write(data)
    rc, out, err = run(tool, ['points', path, '--layout', 'long', '--frames', '1:2'])
    rows = list(csv.reader(io.StringIO(out.decode())))
    byname = {(r[0], r[2]): r for r in rows[1:]}
    for key in (('1', 'LASI'), ('2', 'RASI')):
        r = byname.get(key)
        if r is None or r[3:] != ['', '', '', '-1', '0']:
            fail('points --layout long: %s %s reads %r, wanted invalid' % (key[1], key[0], r))
    r = byname.get(('1', 'RASI'))
    if r is None or r[3] == '' or r[6] == '-1':
        fail('points --layout long: RASI 1 should stay valid: %r' % r)
    want = '2 point records stored valid with NaN or infinite coordinates; read as invalid, ' \
        'stored words kept'
    check_warning_line(['points', path], err, path, 1, want)
    codes = [d['name'] for d in info_json(tool, path)['diagnostics']]
    if codes != ['data_value']:
        fail('info: diagnostics %r, wanted one data_value' % codes)
    copy = os.path.join(work, 'nan-copy.c3d')
    rc, _, _ = run(tool, ['convert', path, copy, '--no-warnings'])
    with open(copy, 'rb') as fh:
        if rc != 0 or fh.read() != bytes(data):
            fail('convert without options: the NaN file does not come back byte for byte')


def expect_plain_error(tool, args, want, target=None):
    """Status 1, nothing on stdout, exactly the line 'c3dtool: FILE: want'
    (no offset), and target (when given) not written."""
    if target is not None and os.path.exists(target):
        os.unlink(target)
    rc, out, err = run(tool, args)
    lines = err.split('\n')
    path = args[1]
    if not (rc == 1 and out == b'' and len(lines) == 2 and lines[1] == '' and
            lines[0] == 'c3dtool: %s: %s' % (path, want) and not FILE_ERROR.match(lines[0])):
        fail('%s: status %d, stdout %r, stderr %r; wanted %r' % (
            describe(args), rc, out[:100], err, 'c3dtool: %s: %s' % (path, want)))
    if target is not None and os.path.exists(target):
        fail('%s: failed but wrote %s' % (describe(args), target))
        os.unlink(target)


def late_trial(tool, work):
    """A synth trial (3 markers, 2 channels) cut to frames 705-1044, with an
    EVENT group event LHS at 7.18 s (capture time: frame 719)."""
    full = os.path.join(work, 'synth.c3d')
    cut = os.path.join(work, 'late-noevent.c3d')
    late = os.path.join(work, 'late.c3d')
    for args in (['synth', full, '--frames', '1044', '--points', '3', '--analog', '2'],
                 ['cut', full, cut, '--frames', '705:1044'],
                 ['events', cut, '--add', 'LHS@7.18:Left', '-o', late]):
        rc, _, err = run(tool, args)
        if rc != 0:
            fail('%s: status %d, %r' % (describe(args), rc, err))
    return late


def png_chunks(data):
    """[(type, payload)] of a PNG file, or None when it is not one."""
    if data[:8] != b'\x89PNG\r\n\x1a\n':
        return None
    out, at = [], 8
    while at + 8 <= len(data):
        n, kind = struct.unpack_from('>I4s', data, at)
        out.append((kind, data[at + 8:at + 8 + n]))
        at += 12 + n
    return out


def check_png(tool, path, work):
    """plot -o OUT.png writes PNG (librsvg and cairo at build time:
    C3D_HAVE_RSVG=ON from CMake), the SVG's size, not blank; without them a
    clear refusal and no file.  Never SVG bytes in a .png."""
    png = os.path.join(work, 'plot.PNG')
    svg = os.path.join(work, 'plot.svg')
    for p in (png, svg):
        if os.path.exists(p):
            os.unlink(p)
    args = ['--points', 'M001', '--analog', 'FX1', '--frames', '705:800']
    rc, _, err = run(tool, ['plot', path, '-o', png] + args)
    if os.environ.get('C3D_HAVE_RSVG', 'OFF') != 'ON':
        if rc != 1 or os.path.exists(png) or 'PNG output needs librsvg' not in err:
            fail('plot -o .png without librsvg: status %d, %r' % (rc, err))
        return
    ok_output(tool, ['plot', path, '-o', svg] + args)
    with open(svg) as fh:
        head = fh.read(400)
    size = [int(float(v)) for v in re.findall(r'<svg[^>]* width="([0-9.]+)" height="([0-9.]+)"',
                                               head)[0]]
    with open(png, 'rb') if os.path.exists(png) else open(os.devnull, 'rb') as fh:
        data = fh.read()
    chunks = png_chunks(data)
    if rc != 0 or err or chunks is None or chunks[0][0] != b'IHDR':
        fail('plot -o .png: status %d, %r, not a PNG file (starts %r)' % (rc, err, data[:16]))
        return
    w, h = struct.unpack_from('>II', chunks[0][1])
    if [w, h] != size:
        fail('plot -o .png: %dx%d pixels, the SVG is %r' % (w, h, size))
    import zlib
    pixels = zlib.decompress(b''.join(p for k, p in chunks if k == b'IDAT'))
    if len(set(pixels)) < 3:
        fail('plot -o .png: a blank image')


def check_view_errors(tool, late, out):
    """c3dtool view without a viewer page: the folder of C3D_VIEWER_DIR
    named, or how to build the viewer when there is none anywhere."""
    missing = os.path.join(os.path.dirname(out), 'no-viewer')
    os.environ['C3D_VIEWER_DIR'] = missing
    expect_plain_error(tool, ['view', late, '-o', out + '.html'],
                       'no viewer page %s/index.html (C3D_VIEWER_DIR): `make viewer` builds it '
                       'in BUILD/viewer' % missing, out + '.html')
    del os.environ['C3D_VIEWER_DIR']
    built = os.path.join(os.path.dirname(os.path.abspath(tool)), 'viewer', 'index.html')
    if not os.path.exists(built) and not os.path.exists('/usr/local/share/libc3d/viewer/index.html'):
        expect_plain_error(tool, ['view', late, '-o', out + '.html'],
                           'the viewer is not built: run `make viewer` in the libc3d source tree '
                           '(needs emscripten, nodejs and npm; docs/viewer.md), or set '
                           'C3D_VIEWER_DIR to a folder holding its index.html', out + '.html')


def check_errors(tool, mkexample, work):
    late = late_trial(tool, work)
    out = os.path.join(work, 'never.out')
    check_view_errors(tool, late, out)
    held = 'the file holds frames 705 to 1044'
    expect_plain_error(tool, ['points', late, '--frames', '1:3'], 'no frame in 1:3: ' + held)
    expect_plain_error(tool, ['points', late, '--frames', '2000:'],
                       'no frame in 2000:: ' + held)
    expect_plain_error(tool, ['export', late, out + '.trc', '--frames', '1:3'],
                       'no frame in 1:3: ' + held, out + '.trc')
    expect_plain_error(tool, ['export', late, out + '.json', '--frames', '1:3'],
                       'no frame in 1:3: ' + held, out + '.json')
    expect_plain_error(tool, ['export', late, out + '.mot', '--analog', '--frames', '9'],
                       'no frame in 9: ' + held, out + '.mot')
    expect_plain_error(tool, ['points', late, '--points', 'NOPE'], "no point 'NOPE'")
    expect_plain_error(tool, ['points', late, '--points', 'M01'],
                       "no point 'M01'; did you mean M001?")
    expect_plain_error(tool, ['points', late, '--points', 'M00'],
                       "no point 'M00'; did you mean M001, M002 or M003?")
    expect_plain_error(tool, ['points', late, '--kind', 'angle'],
                       'no point selected: none is of kind angle')
    expect_plain_error(tool, ['forces', late], 'no force plates (FORCE_PLATFORM:USED is 0)')
    expect_plain_error(tool, ['export', late, out + '.csv', '--forces'],
                       'no force plates (FORCE_PLATFORM:USED is 0)', out + '.csv')
    expect_plain_error(tool, ['rotations', late],
                       'no rotations: the file has no ROTATION group with poses')
    expect_plain_error(tool, ['get', late, 'POINT:RATES'],
                       'no parameter POINT:RATES; did you mean POINT:RATE?')
    expect_plain_error(tool, ['get', late, 'NOGROUP:X'], 'no parameter NOGROUP:X')
    expect_plain_error(tool, ['events', late, '--remove', 'LHX', '-o', out],
                       "no event 'LHX'; did you mean LHS?", out)
    expect_plain_error(tool, ['rename', late, out, 'M0001=X'],
                       "no point or channel 'M0001'; did you mean M001?", out)
    expect_plain_error(tool, ['analog', late, '--channels', 'FX'],
                       "no channel 'FX'; did you mean FX1?")
    expect_plain_error(tool, ['scale', late, out, '--rescale', '--channel', 'FY', '--scale',
                              '2'], "no channel 'FY'; did you mean FY1?", out)
    # no channels; a TRC of a file whose points are all model outputs
    bare = os.path.join(work, 'bare.c3d')
    run(tool, ['synth', bare, '--frames', '5', '--points', '2', '--analog', '0'])
    expect_plain_error(tool, ['analog', bare],
                       'no analog channel to write: the file has none (ANALOG:USED is 0)')
    expect_plain_error(tool, ['export', bare, out + '.mot', '--analog'],
                       'no analog channel to write: the file has none (ANALOG:USED is 0)',
                       out + '.mot')
    angles = os.path.join(work, 'angles.c3d')
    rc, _, err = run(tool, ['set', bare, 'POINT:ANGLES=M001,M002', '-o', angles])
    if rc != 0:
        fail('set POINT:ANGLES: %d %r' % (rc, err))
    expect_plain_error(tool, ['export', angles, out + '.trc'],
                       'no marker to write: the file\'s 2 points are model outputs '
                       '(POINT:ANGLES, FORCES, ...; --all-points or --points takes them)',
                       out + '.trc')
    rc, _, err = run(tool, ['export', angles, out + '.trc', '--all-points'])
    if rc != 0 or err:
        fail('export --all-points of the angles file: %d %r' % (rc, err))
    # one spelling accepted everywhere: info says 'integer', --storage takes it
    ex = os.path.join(work, 'example.c3d')
    make_example(mkexample, ex, 'intel', 'float')
    outs = {}
    for word in ('int', 'integer'):
        outs[word] = os.path.join(work, 'conv-%s.c3d' % word)
        rc, _, err = run(tool, ['convert', ex, outs[word], '--storage', word])
        if rc != 0 or err:
            fail('convert --storage %s: %d %r' % (word, rc, err))
        syn = os.path.join(work, 'synth-%s.c3d' % word)
        rc, _, err = run(tool, ['synth', syn, '--frames', '3', '--storage', word])
        if rc != 0 or info_json(tool, syn).get('storage') != 'integer':
            fail('synth --storage %s: %d %r, storage %r' % (
                word, rc, err, info_json(tool, syn).get('storage')))
    with open(outs['int'], 'rb') as a, open(outs['integer'], 'rb') as b:
        if a.read() != b.read():
            fail('convert --storage integer and int differ')
    if info_json(tool, outs['integer']).get('storage') != 'integer':
        fail('convert --storage integer: not an integer file')
    rc, out_b, _ = run(tool, ['bench', ex, '--repeat', '1', '--write', 'intel-integer'])
    if rc != 0 or b'mode write:intel-integer' not in out_b:
        fail('bench --write intel-integer: status %d' % rc)

    check_png(tool, late, work)

    # a partial range is no error: the frames the file holds
    rc, data, err = run(tool, ['points', late, '--frames', '1000:2000'])
    if rc != 0 or err or len(data.decode().splitlines()) != 1 + 45:
        fail('points --frames 1000:2000: status %d, %d lines, %r' % (
            rc, len(data.decode().splitlines()), err))


def csv_rows(data, sep=','):
    return list(csv.reader(io.StringIO(data.decode()), delimiter=sep))


def near(a, b, tol=1e-6):
    try:
        return abs(float(a) - float(b)) <= tol
    except (TypeError, ValueError):
        return False


def ok_output(tool, args):
    rc, out, err = run(tool, args)
    if rc != 0 or err:
        fail('%s: status %d, stderr %r' % (describe(args), rc, err))
    return out


def check_time(tool, mkexample, work):
    late = late_trial(tool, work)
    for extra, t0, t719 in (([], 7.04, 7.18), (['--time', 'trial'], 0.0, 0.14),
                            (['--time=capture'], 7.04, 7.18)):
        what = ' '.join(extra) or 'default'
        ev = csv_rows(ok_output(tool, ['events', late] + extra))
        if len(ev) != 2 or ev[1][1] != 'LHS' or ev[1][4] != '719' or not near(ev[1][3], t719):
            fail('events (%s): %r, wanted LHS at %g s, frame 719' % (what, ev, t719))
        pts = csv_rows(ok_output(tool, ['points', late, '--frames', '719:720'] + extra))
        if pts[1][0] != '719' or not near(pts[1][1], t719) or not near(pts[2][1], t719 + 0.01):
            fail('points (%s): rows %r, wanted frame 719 at %g s' % (what, pts[1:], t719))
        if ev[1:] and not near(pts[1][1], ev[1][3], 0.005):
            fail('points (%s): the event time %s finds no row' % (what, ev[1][3]))
        an = csv_rows(ok_output(tool, ['analog', late] + extra))
        if not near(an[1][1], t0) or not near(an[141][1], t719):
            fail('analog (%s): sample 0 at %s, 140 at %s; wanted %g, %g' % (
                what, an[1][1], an[141][1], t0, t719))
        trc = os.path.join(work, 'time.trc')
        ok_output(tool, ['export', late, trc, '--frames', '719:'] + extra)
        with open(trc, 'rb') as fh:
            rows = csv_rows(fh.read(), '	')
        if rows[6][0] != '719' or not near(rows[6][1], t719):
            fail('TRC (%s): first row %r, wanted Frame# 719 at %g' % (what, rows[6][:2], t719))
        mot = os.path.join(work, 'time.mot')
        ok_output(tool, ['export', late, mot, '--analog'] + extra)
        with open(mot, 'rb') as fh:
            rows = csv_rows(fh.read(), '	')
        if not near(rows[7][0], t0) or not near(rows[7 + 140][0], t719):
            fail('MOT (%s): times %s, %s; wanted %g, %g' % (what, rows[7][0], rows[147][0],
                                                            t0, t719))
        csvp = os.path.join(work, 'time.csv')
        ok_output(tool, ['export', late, csvp, '--frames', '719:720'] + extra)
        with open(csvp, 'rb') as fh:
            if fh.read() != ok_output(tool, ['points', late, '--frames', '719:720'] + extra):
                fail('CSV (%s): not the points output' % what)
        js = os.path.join(work, 'time.json')
        ok_output(tool, ['export', late, js] + extra)
        with open(js) as fh:
            events = json.load(fh)['events']
        if len(events) != 1 or not near(events[0]['time'], t719):
            fail('JSON (%s): events %r, wanted LHS at %g' % (what, events, t719))
        svg = os.path.join(work, 'time.svg')
        ok_output(tool, ['plot', late, '-o', svg, '--points', 'M001', '--frames', '719:730']
                  + extra)
        with open(svg) as fh:
            text = fh.read()
        starts = re.findall(r'data-t0="([^"]+)"', text)
        if not starts or not all(near(v, t719, 1e-9) for v in starts):
            fail('plot (%s): the time axis starts at %r, wanted %g' % (what, starts, t719))
    rc, _, err = run(tool, ['points', late, '--time', 'absolute'])
    if rc != 2 or 'capture or trial' not in err:
        fail('--time absolute: status %d, %r' % (rc, err))


def main(argv):
    if len(argv) != 5 or argv[1] not in ('warnings', 'errors', 'time'):
        print(__doc__)
        return 2
    tool, mkexample, work = argv[2:5]
    os.makedirs(work, exist_ok=True)
    if argv[1] in ('errors', 'time'):
        (check_errors if argv[1] == 'errors' else check_time)(tool, mkexample, work)
        print('%d failure(s)' % len(failures) if failures else 'ok')
        return 1 if failures else 0
    clean = os.path.join(work, 'clean.c3d')
    data = make_example(mkexample, clean)
    info = info_json(tool, clean)
    frame_bytes = (info['points'] * 4 + info['analog_channels'] * info['samples_per_frame']) * 2
    cut = os.path.join(work, 'short.c3d')
    with open(cut, 'wb') as fh:
        fh.write(data[:data_offset(data) + 3 * frame_bytes + 7])
    check_repaired(tool, cut, work,
                   'data section holds 3 of 10 frames; the rest is missing')
    check_clean(tool, clean, work)
    check_usage(tool, clean)
    check_nonfinite(tool, mkexample, work)
    if failures:
        print('%d failure(s)' % len(failures))
        return 1
    print('ok')
    return 0


if __name__ == '__main__':
    sys.exit(main(sys.argv))
