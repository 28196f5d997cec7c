#!/usr/bin/env python3
"""Tests of c3dtool plot (run by ctest; see CMakeLists.txt).

    plottest.py example  C3DTOOL MKEXAMPLE WORK_DIR
    plottest.py decimate C3DTOOL WORK_DIR
    plottest.py samples  C3DTOOL SAMPLES_DIR WORK_DIR   (exit 77 = skipped)

Every SVG is read with xml.etree.ElementTree (a real XML parser).  Each
panel carries its data-to-pixel mapping (data-t0/t1, data-y0/y1 and the
plot area); a series is a <path class="series"> whose <title> is its label.

example : the example file (tests/support/EXAMPLE.md): the series, panels
          and axis labels expected, every vertex at the pixel of the value
          the EXAMPLE.md formulas give, the invalid frames of LHEE as a break
          in the line, 1-2-5 ticks at their pixels, --frames, XML escaping of
          labels (rename to markup characters and a Latin-1 byte), usage
          and file errors, and that a failed plot leaves OUT as it was.
decimate: a long file written here byte by byte (not by the library) with
          one one-sample spike and one dip among 100000 analog samples and a
          point invalid for 100 frames: the path has at most a few vertices
          per pixel column, every vertex is a real sample, every column's
          highest and lowest sample is drawn, the spike is the top of its
          panel, and the invalid frames are a gap.
samples : --forces on sample files with force plates: Fx, Fy, Fz of every
          plate follow `c3dtool forces` (vertex by vertex when every sample
          is drawn; the extremes otherwise); then every sample file with the
          default selection, --forces and two points: valid XML or one
          error line.
"""

import csv
import io
import math
import os
import re
import struct
import subprocess
import sys
import xml.etree.ElementTree as ET
import cliutil  # noqa: E402
from cliutil import fail, failures, run_bytes as run  # noqa: F401

NS = '{http://www.w3.org/2000/svg}'
def plot(tool, args, what):
    rc, out, err = run(tool, ['plot'] + args)
    if rc != 0 or err or out:
        fail('%s: c3dtool plot %s: status %d, stdout %r, stderr %r' % (
            what, ' '.join(args), rc, out[:200], err))
        return None
    return ET.parse(args[args.index('-o') + 1]).getroot()


# ---- reading the SVG back -------------------------------------------------

class Panel:
    def __init__(self, g):
        self.g = g
        self.t0 = float(g.get('data-t0'))
        self.t1 = float(g.get('data-t1'))
        self.y0 = float(g.get('data-y0'))
        self.y1 = float(g.get('data-y1'))
        self.left = float(g.get('data-left'))
        self.top = float(g.get('data-top'))
        self.width = float(g.get('data-width'))
        self.height = float(g.get('data-height'))
        self.ylabel = text_of(g, 'ylabel')
        self.series = {}
        for p in g.iter(NS + 'path'):
            if 'series' in p.get('class', '').split():
                title = p.find(NS + 'title')
                self.series[title.text if title is not None else ''] = p

    def x(self, t):
        return self.left + (t - self.t0) / (self.t1 - self.t0) * self.width

    def y(self, v):
        return self.top + (self.y1 - v) / (self.y1 - self.y0) * self.height

    def value(self, py):
        return self.y1 - (py - self.top) / self.height * (self.y1 - self.y0)


def text_of(g, cls):
    for t in g.iter(NS + 'text'):
        if t.get('class') == cls:
            return t.text or ''
    return None


def panels_of(root):
    return [Panel(g) for g in root.iter(NS + 'g') if g.get('class') == 'panel']


def subpaths(path):
    """[[(x, y), ...], ...] from a d of M/L commands (and 'h0' dots)."""
    out = []
    for cmd, x, y in re.findall(r'([ML])(-?[0-9.]+) (-?[0-9.]+)', path.get('d')):
        if cmd == 'M':
            out.append([])
        if not out:
            fail('%s: path data does not start with M' % path.get('id'))
            out.append([])
        out[-1].append((float(x), float(y)))
    return out


def vertices(path):
    return [v for sp in subpaths(path) for v in sp]


def find_panel(panels, ylabel, what):
    for p in panels:
        if p.ylabel == ylabel:
            return p
    fail('%s: no panel with y axis label %r (have %r)' % (
        what, ylabel, [p.ylabel for p in panels]))
    return None


def check_axis(panel, values, what):
    """The y axis spans the data and its ticks are 1-2-5 steps at their
    pixels; the largest value is the topmost pixel of the panel's curves."""
    finite = [v for v in values if not math.isnan(v)]
    lo, hi = min(finite), max(finite)
    if not (panel.y0 <= lo + 1e-9 and panel.y1 >= hi - 1e-9):
        fail('%s: axis %g..%g does not span the data %g..%g' % (
            what, panel.y0, panel.y1, lo, hi))
    ticks = []
    for t in panel.g.iter(NS + 'text'):
        if t.get('class') == 'ytick':
            ticks.append((float(t.text), float(t.get('y')) - 4.0))
    if len(ticks) < 2:
        fail('%s: %d y ticks' % (what, len(ticks)))
        return
    step = ticks[1][0] - ticks[0][0]
    mantissa = step / 10 ** math.floor(math.log10(step))
    if min(abs(mantissa - m) for m in (1, 2, 5)) > 1e-6:
        fail('%s: tick step %g is not 1, 2 or 5 x 10^k' % (what, step))
    # one step of room at most on either side of the data
    if panel.y1 - hi > step * (1 + 1e-9) or lo - panel.y0 > step * (1 + 1e-9):
        fail('%s: axis %g..%g wider than a tick step (%g) around %g..%g' % (
            what, panel.y0, panel.y1, step, lo, hi))
    for k, (v, py) in enumerate(ticks):
        if abs(v - (ticks[0][0] + k * step)) > step * 1e-6:
            fail('%s: ticks not evenly spaced: %r' % (what, [t[0] for t in ticks]))
            break
        if abs(py - panel.y(v)) > 0.011:
            fail('%s: tick %g at y %.2f, expected %.2f' % (what, v, py, panel.y(v)))
    top = min(y for p in panel.series.values() for _, y in vertices(p))
    if abs(top - panel.y(hi)) > 0.011:
        fail('%s: topmost vertex at y %.2f, the maximum %g belongs at %.2f' % (
            what, top, hi, panel.y(hi)))


def check_vertices(panel, path, samples, what):
    """Every sample (t, v) drawn, in order, at its pixel; NaN breaks the
    line: the subpaths are the runs of valid samples."""
    runs, cur = [], []
    for t, v in samples:
        if math.isnan(v):
            if cur:
                runs.append(cur)
            cur = []
        else:
            cur.append((t, v))
    if cur:
        runs.append(cur)
    got = subpaths(path)
    if [len(r) for r in runs] != [len(s) for s in got]:
        fail('%s: subpaths of %r vertices, expected runs of %r' % (
            what, [len(s) for s in got], [len(r) for r in runs]))
        return
    for run_, sp in zip(runs, got):
        for (t, v), (x, y) in zip(run_, sp):
            if abs(x - panel.x(t)) > 0.011 or abs(y - panel.y(v)) > 0.011:
                fail('%s: sample t=%g v=%g at (%.2f, %.2f), expected (%.2f, %.2f)' % (
                    what, t, v, x, y, panel.x(t), panel.y(v)))
                return


# ---- the example file (tests/support/EXAMPLE.md) ----------------------------

def example_points(frames):
    """{label: [(x, y, z) or None]} by the EXAMPLE.md formulas."""
    out = {}
    for p, label in enumerate(('LASI', 'RASI', 'LHEE')):
        rows = []
        for f in range(frames):
            if p == 2 and f in (3, 4):
                rows.append(None)
            else:
                rows.append((100.0 * (p + 1) + f, 200 + 10 * p - 0.5 * f, 1000 + 2.5 * f))
        out[label] = rows
    return out


def example_analog(samples):
    fz = [(10.0 * s - 50) * 2.0 * 0.5 for s in range(samples)]
    emg = [3.0 * (s % 7) * 0.001 * 0.5 for s in range(samples)]
    return {'FZ1': fz, 'EMG1': emg}


def test_example(tool, mkexample, work):
    os.makedirs(work, exist_ok=True)
    files = []
    for proc, storage in (('intel', 'int'), ('mips', 'float'), ('dec', 'int')):
        path = os.path.join(work, 'example-%s-%s.c3d' % (proc, storage))
        subprocess.run([mkexample, path, '--processor', proc, '--storage', storage],
                       check=True)
        files.append(path)
    analog = example_analog(40)
    points = example_points(10)
    for path in files:
        what = os.path.basename(path)
        out = os.path.join(work, 'default.svg')
        # default: the first four channels (the file has two), one panel per unit
        root = plot(tool, [path, '-o', out], what + ' default')
        if root is None:
            continue
        panels = panels_of(root)
        if [p.ylabel for p in panels] != ['Analog (N)', 'Analog (V)']:
            fail('%s: default panels %r' % (what, [p.ylabel for p in panels]))
            continue
        for panel, label in zip(panels, ('FZ1', 'EMG1')):
            if list(panel.series) != [label]:
                fail('%s: panel %s series %r' % (what, panel.ylabel, list(panel.series)))
                continue
            if panel.series[label].get('id') != 'analog-' + label:
                fail('%s: id %r' % (what, panel.series[label].get('id')))
            samples = [(s / 400.0, v) for s, v in enumerate(analog[label])]
            if abs(panel.t0) > 1e-12 or abs(panel.t1 - 39 / 400.0) > 1e-12:
                fail('%s: time axis %g..%g, expected 0..%g' % (what, panel.t0, panel.t1, 39 / 400))
            check_vertices(panel, panel.series[label], samples, what + ' ' + label)
            check_axis(panel, analog[label], what + ' ' + label)
            if text_of(panel.g, 'xlabel') != 'Time (s)':
                fail('%s: x axis label %r' % (what, text_of(panel.g, 'xlabel')))
            check_time_ticks(panel, what)
        # points, with the invalid frames of LHEE, and a frame range
        for frames, lo, hi in ((None, 0, 9), ('3:8', 2, 7)):
            args = [path, '-o', out, '--points', 'LASI', '--points', '3']
            if frames:
                args += ['--frames', frames]
            root = plot(tool, args, what + ' points')
            if root is None:
                continue
            panels = panels_of(root)
            if [p.ylabel for p in panels] != ['LASI (mm)', 'LHEE (mm)']:
                fail('%s: point panels %r' % (what, [p.ylabel for p in panels]))
                continue
            if abs(panels[0].t0 - lo / 100.0) > 1e-12 or abs(panels[0].t1 - hi / 100.0) > 1e-12:
                fail('%s --frames %s: time axis %g..%g' % (what, frames, panels[0].t0, panels[0].t1))
            for panel, label in zip(panels, ('LASI', 'LHEE')):
                if list(panel.series) != [label + ' X', label + ' Y', label + ' Z']:
                    fail('%s: series %r' % (what, list(panel.series)))
                    continue
                values = []
                for c, axis in enumerate('XYZ'):
                    samples = [(f / 100.0, math.nan if points[label][f] is None
                                else points[label][f][c]) for f in range(lo, hi + 1)]
                    values += [v for _, v in samples]
                    check_vertices(panel, panel.series['%s %s' % (label, axis)], samples,
                                   '%s %s %s frames %s' % (what, label, axis, frames))
                check_axis(panel, values, '%s %s' % (what, label))
            lhee = subpaths(panels[1].series['LHEE X'])
            if len(lhee) != 2:
                fail('%s: LHEE X has %d subpaths, the invalid frames 4-5 should '
                     'make 2' % (what, len(lhee)))
    check_escaping(tool, files[0], work)
    check_errors(tool, files[0], work)


def check_time_ticks(panel, what):
    ticks = [(float(t.text), float(t.get('x'))) for t in panel.g.iter(NS + 'text')
             if t.get('class') == 'xtick']
    if len(ticks) < 3:
        fail('%s: %d time ticks' % (what, len(ticks)))
        return
    for v, px in ticks:
        if abs(px - panel.x(v)) > 0.011 or not panel.t0 - 1e-12 <= v <= panel.t1 + 1e-12:
            fail('%s: time tick %g at x %.2f (expected %.2f, axis %g..%g)' % (
                what, v, px, panel.x(v), panel.t0, panel.t1))


def check_escaping(tool, path, work):
    markup = os.path.join(work, 'markup.c3d')
    # FZ1 -> F<&>"'Z, EMG1 -> E\xe9G (a Latin-1 byte, not UTF-8)
    args = [tool.encode(), b'rename', path.encode(), markup.encode(),
            b'FZ1=F<&>"\'Z', b'EMG1=E\xe9G']
    if subprocess.run(args).returncode != 0:
        fail('rename for the escaping test failed')
        return
    out = os.path.join(work, 'markup.svg')
    root = plot(tool, [markup, '-o', out], 'escaping')
    if root is None:
        return
    titles = [t for p in panels_of(root) for t in p.series]
    if titles != ['F<&>"\'Z', 'E\u00e9G']:
        fail('escaping: titles read back as %r' % titles)
    legends = [t.text for t in root.iter(NS + 'text') if t.get('class') == 'legend']
    if legends != ['F<&>"\'Z', 'E\u00e9G']:
        fail('escaping: legends read back as %r' % legends)


def check_errors(tool, path, work):
    out = os.path.join(work, 'kept.svg')
    with open(out, 'w') as fh:
        fh.write('previous')
    for args, status in (([path, '-o', out, '--analog', 'NOPE'], 1),
                         ([path, '-o', out, '--points', '9'], 1),
                         ([path, '-o', out, '--forces'], 1),   # no plates
                         ([path, '-o', out, '--frames', '50:60'], 1),
                         ([path, '-o', out, '--frames', '5:2'], 2),
                         ([path], 2),
                         ([os.path.join(work, 'missing.c3d'), '-o', out], 1)):
        rc, stdout, err = run(tool, ['plot'] + args)
        lines = err.split('\n')
        if rc != status or len(lines) != 2 or not lines[0].startswith('c3dtool: '):
            fail('plot %s: status %d (wanted %d), stderr %r' % (' '.join(args), rc, status, err))
    with open(out) as fh:
        if fh.read() != 'previous':
            fail('a failed plot changed OUT')
    left = [n for n in os.listdir(work) if '.tmp-' in n]
    if left:
        fail('temporary files left behind: %r' % left)


# ---- a long file written here (Intel, float storage) -----------------------

def c3d_param_records(groups):
    """Parameter section bytes for [(gid, name, [(pname, type, dims, data)])]:
    records of (name length, group id, name, offset to the next record,
    rest); a group's id is negative, the last record's offset is 0."""
    recs = []
    for gid, gname, params in groups:
        recs.append((struct.pack('<bb', len(gname), -gid) + gname.encode(), b'\x00'))
        for pname, typ, dims, data in params:
            body = struct.pack('<bB', typ, len(dims)) + bytes(dims) + data + b'\x00'
            recs.append((struct.pack('<bb', len(pname), gid) + pname.encode(), body))
    out = b''
    for k, (head, body) in enumerate(recs):
        offset = 0 if k == len(recs) - 1 else len(body) + 2
        out += head + struct.pack('<h', offset) + body
    return out


def write_long_file(path, frames, spf, channels, point):
    """channels: [(label, [values...])] analog at frames*spf; point:
    (label, [(x, y, z) or None] per frame)."""
    rate = 100.0
    nch = len(channels)
    label_width = max(len(l) for l, _ in channels)

    def chars(strings, width):
        return b''.join(s.ljust(width).encode('latin-1') for s in strings)

    def params(data_start):
        return [
            (1, 'POINT', [
                ('USED', 2, [], struct.pack('<h', 1)),
                ('SCALE', 4, [], struct.pack('<f', -1.0)),
                ('RATE', 4, [], struct.pack('<f', rate)),
                ('DATA_START', 2, [], struct.pack('<h', data_start)),
                ('FRAMES', 2, [], struct.pack('<H', frames)),
                ('LABELS', -1, [len(point[0]), 1], chars([point[0]], len(point[0]))),
                ('UNITS', -1, [2], b'mm')]),
            (2, 'ANALOG', [
                ('USED', 2, [], struct.pack('<h', nch)),
                ('LABELS', -1, [label_width, nch], chars([l for l, _ in channels], label_width)),
                ('SCALE', 4, [nch], struct.pack('<%df' % nch, *([1.0] * nch))),
                ('OFFSET', 2, [nch], struct.pack('<%dh' % nch, *([0] * nch))),
                ('GEN_SCALE', 4, [], struct.pack('<f', 1.0)),
                ('UNITS', -1, [1, nch], b'V' * nch),
                ('RATE', 4, [], struct.pack('<f', rate * spf))]),
        ]
    recs = c3d_param_records(params(1))
    blocks = (4 + len(recs) + 511) // 512
    data_start = 2 + blocks
    recs = c3d_param_records(params(data_start))
    section = bytes([1, 0x50, blocks, 84]) + recs
    section = section.ljust(blocks * 512, b'\x00')
    header = bytearray(512)
    header[0], header[1] = 2, 0x50
    struct.pack_into('<HHHHH', header, 2, 1, nch * spf, 1, frames, 0)
    struct.pack_into('<f', header, 12, -1.0)
    struct.pack_into('<HH', header, 16, data_start, spf)
    struct.pack_into('<f', header, 20, rate)
    data = bytearray()
    for f in range(frames):
        xyz = point[1][f]
        if xyz is None:
            data += struct.pack('<4f', 0, 0, 0, -1.0)   # invalid: fourth word -1
        else:
            data += struct.pack('<4f', xyz[0], xyz[1], xyz[2], 0.0)
        for j in range(spf):
            data += struct.pack('<%df' % nch, *[v[f * spf + j] for _, v in channels])
    data += b'\x00' * (-len(data) % 512)
    with open(path, 'wb') as fh:
        fh.write(bytes(header) + section + bytes(data))


def test_decimate(tool, work):
    os.makedirs(work, exist_ok=True)
    frames, spf = 20000, 5
    n = frames * spf
    spike_at, dip_at = 61234, 17777
    wave = [float(struct.unpack('<f', struct.pack('<f', 10.0 * math.sin(s / 300.0)))[0])
            for s in range(n)]
    spike = list(wave)
    spike[spike_at] = 500.0
    dip = list(wave)
    dip[dip_at] = -300.0
    gap = range(7000, 7100)
    track = [None if f in gap else (float(f % 1000), 5.0, 1.0) for f in range(frames)]
    path = os.path.join(work, 'long.c3d')
    write_long_file(path, frames, spf, [('SPIKE', spike), ('DIP', dip)], ('M1', track))
    out = os.path.join(work, 'long.svg')
    root = plot(tool, [path, '-o', out, '--analog', 'SPIKE,DIP', '--points', 'M1'], 'long')
    if root is None:
        return
    panels = panels_of(root)
    if [p.ylabel for p in panels] != ['Analog (V)', 'M1 (mm)']:
        fail('long: panels %r' % [p.ylabel for p in panels])
        return
    panel = panels[0]
    for label, values, extreme_at in (('SPIKE', spike, spike_at), ('DIP', dip, dip_at)):
        what = 'long ' + label
        path_el = panel.series.get(label)
        if path_el is None:
            fail('%s: no series (have %r)' % (what, list(panel.series)))
            continue
        vx = vertices(path_el)
        if len(vx) > 2 * panel.width + 4:
            fail('%s: %d vertices for %g pixel columns: not decimated' % (
                what, len(vx), panel.width))
        check_decimated(panel, vx, values, 1.0 / (spf * 100.0), what)
        # the one-sample extreme is drawn, at its own time
        want = (panel.x(extreme_at / 500.0), panel.y(values[extreme_at]))
        if not any(abs(x - want[0]) < 0.011 and abs(y - want[1]) < 0.011 for x, y in vx):
            fail('%s: the sample %g at t=%g is not drawn at (%.2f, %.2f)' % (
                what, values[extreme_at], extreme_at / 500.0, want[0], want[1]))
    # the spike is the top of the panel's curves, the dip their bottom
    check_axis(panel, spike + dip, 'long analog panel')
    bottom = max(y for p in panel.series.values() for _, y in vertices(p))
    if abs(bottom - panel.y(-300.0)) > 0.011:
        fail('long: lowest vertex at y %.2f, the dip belongs at %.2f' % (bottom, panel.y(-300.0)))
    # the point: decimated too (20000 frames), the gap frames 7000-7099 empty
    m1 = panels[1].series.get('M1 X')
    if m1 is None:
        fail('long: no M1 X series')
        return
    sps = subpaths(m1)
    t_lo, t_hi = panels[1].x(7000 / 100.0), panels[1].x(7099 / 100.0)
    inside = [x for sp in sps for x, _ in sp if t_lo + 1.0 < x < t_hi - 1.0]
    if inside or len(sps) < 2:
        fail('long M1 X: %d subpaths, %d vertices inside the invalid frames' % (
            len(sps), len(inside)))
    ends = [sp[-1][0] for sp in sps[:-1]]
    if not any(t_lo - 2.0 <= e <= t_lo + 1.0 for e in ends):
        fail('long M1 X: no subpath ends where the invalid frames start '
             '(x %.2f; ends %r)' % (t_lo, ends[:10]))


def check_decimated(panel, vx, values, dt, what):
    """Every vertex is one of the samples under it; every pixel column's
    highest and lowest sample is drawn (within a column either side)."""
    xs = [panel.x(s * dt) for s in range(len(values))]
    by_col = {}
    for s, x in enumerate(xs):
        by_col.setdefault(int(x - panel.left), []).append(s)
    drawn = {}
    for x, y in vx:
        col = int(x - panel.left)
        near = [s for c in (col - 1, col, col + 1) for s in by_col.get(c, [])
                if abs(xs[s] - x) < 0.011]
        if not any(abs(panel.y(values[s]) - y) < 0.011 for s in near):
            fail('%s: vertex (%.2f, %.2f) is no sample of its column' % (what, x, y))
            return
        drawn.setdefault(col, []).append(y)
    for col, ss in sorted(by_col.items()):
        ys = [y for c in (col - 1, col, col + 1) for y in drawn.get(c, [])]
        top = panel.y(max(values[s] for s in ss))
        bottom = panel.y(min(values[s] for s in ss))
        if not ys or min(ys) > top + 0.011 or max(ys) < bottom - 0.011:
            fail('%s: column %d: samples span y %.2f..%.2f, drawn %r' % (
                what, col, top, bottom, sorted(ys)[:4]))
            return


# ---- sample files with force plates ----------------------------------------

def test_samples(tool, samples, work):
    if not os.path.isdir(samples):
        print('SKIP: no sample directory %s (set C3D_SAMPLES)' % samples)
        sys.exit(77)
    os.makedirs(work, exist_ok=True)
    chosen = [os.path.join(samples, p) for p in
              ('sample_02/pc_int.c3d', 'sample_08/EB015PI.c3d', 'sample_10/TYPE-3.c3d')]
    chosen = [p for p in chosen if os.path.exists(p)]
    if not chosen:
        print('SKIP: none of the force-plate samples in %s' % samples)
        sys.exit(77)
    for path in chosen:
        what = os.path.relpath(path, samples)
        rc, out, err = run(tool, ['forces', path])
        if rc != 0:
            fail('%s: c3dtool forces: %s' % (what, err))
            continue
        rows = list(csv.reader(io.StringIO(out.decode())))
        header, rows = rows[0], rows[1:]
        svg = os.path.join(work, os.path.basename(path) + '.svg')
        root = plot(tool, [path, '-o', svg, '--forces'], what)
        if root is None:
            continue
        panels = panels_of(root)
        nplates = sum(1 for h in header if h.endswith('_fx'))
        if [p.ylabel for p in panels] != ['Plate %d force (N)' % (k + 1) for k in range(nplates)]:
            fail('%s: panels %r for %d plates' % (what, [p.ylabel for p in panels], nplates))
            continue
        for k, panel in enumerate(panels):
            values = []
            for axis in ('x', 'y', 'z'):
                col = header.index('FP%d_f%s' % (k + 1, axis))
                series = [(float(r[1]), float(r[col]) if r[col] else math.nan) for r in rows]
                values += [v for _, v in series]
                name = 'F' + axis
                p = panel.series.get(name)
                if p is None:
                    fail('%s plate %d: no %s series (have %r)' % (what, k + 1, name,
                                                                 list(panel.series)))
                    continue
                if p.get('id') != 'plate%d-%s' % (k + 1, name):
                    fail('%s: id %r' % (what, p.get('id')))
                if len(series) <= 2 * panel.width:
                    check_vertices(panel, p, series, '%s plate %d %s' % (what, k + 1, name))
                else:
                    check_decimated(panel, vertices(p), [v for _, v in series],
                                    series[1][0] - series[0][0],
                                    '%s plate %d %s' % (what, k + 1, name))
            check_axis(panel, values, '%s plate %d' % (what, k + 1))
        print('%s: %d plates, %d samples' % (what, nplates, len(rows)))
    sweep(tool, samples, work)


def sweep(tool, samples, work):
    """Every sample file, three selections: an SVG the XML parser reads,
    or exactly one error line (status 1); never a crash."""
    paths = cliutil.sample_files(samples)
    out = os.path.join(work, 'sweep.svg')
    drawn = 0
    for path in paths:
        for extra in ([], ['--forces'], ['--points', '1,2', '--frames', '2:']):
            args = [path, '-o', out] + extra
            rc, stdout, err = run(tool, ['plot'] + args)
            lines = err.split('\n')
            if rc == 1 and len(lines) == 2 and lines[0].startswith('c3dtool: %s: ' % path):
                continue
            # warning lines (a plate skipped or without a baseline) are fine
            warned = all(l.startswith('c3dtool: %s: warning: ' % path) for l in lines[:-1])
            if rc != 0 or not warned or stdout:
                fail('plot %s: status %d, stderr %r' % (' '.join(args), rc, err[:300]))
                continue
            try:
                if not panels_of(ET.parse(out).getroot()):
                    fail('plot %s: no panel' % ' '.join(args))
                drawn += 1
            except ET.ParseError as e:
                fail('plot %s: not XML: %s' % (' '.join(args), e))
    print('%d sample files, %d plots drawn' % (len(paths), drawn))


def main(argv):
    if len(argv) == 5 and argv[1] == 'example':
        test_example(argv[2], argv[3], argv[4])
    elif len(argv) == 4 and argv[1] == 'decimate':
        test_decimate(argv[2], argv[3])
    elif len(argv) == 5 and argv[1] == 'samples':
        test_samples(argv[2], os.environ.get('C3D_SAMPLES') or argv[3], argv[4])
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
