#!/usr/bin/env python3
"""Tests of c3dtool's analog scaling commands (run by ctest; see CMakeLists.txt).

    analogtest.py synth   C3DTOOL WORK_DIR
    analogtest.py samples C3DTOOL SAMPLES_DIR WORK_DIR   (exit 77 = skipped)

synth   : files written here (a small independent Intel C3D writer) from
          known ADC counts:
          analog --physical is the default spelled out, --raw/--physical
          exclude each other; scale --gen-scale / --channel N --scale /
          --offset in --keep-physical and --rescale mode: raw samples and
          parameters read back with `analog --raw` and `get`, physical
          values recomputed here ((raw - OFFSET) * SCALE) * GEN_SCALE in
          double, the reported count of values not bit-identical, refused
          edits write nothing; usage errors; audit (text grouping, --json
          keys, the findings each file was built to have); convert --storage
          int of float analog data (refused unless --accept-loss, the loss
          notes, the values read back).
samples : audit --json over sample_02, sample_07 and sample_25: valid JSON
          with the findings pinned by tests/test_analog.c that are certain;
          audit over every sample file (status 0 and valid output, or one
          error line); scale --rescale of one OFFSET of sample_07 (offset binary without
          ANALOG:FORMAT) changes that channel only.

No expectation is captured from the command under test.
"""

import csv
import io
import json
import math
import os
import re
import struct
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from cliutil import samples_dir, strip_repair_warnings  # noqa: E402

failures = []
FILE_ERROR = re.compile(r'^c3dtool: .+: .+ \(offset [0-9]+\)$')
USAGE_ERROR = re.compile(r'^c3dtool: [^\n]+$')


def fail(msg):
    failures.append(msg)
    print('FAIL: ' + msg)


def run(tool, args):
    p = subprocess.run([tool] + args, stdout=subprocess.PIPE,
                       stderr=subprocess.PIPE, timeout=120)
    return p.returncode, p.stdout.decode('utf-8', 'replace'), \
        strip_repair_warnings(tool, p.stderr.decode('utf-8', 'replace'))


def describe(args):
    return 'c3dtool ' + ' '.join(args)


def expect_ok(tool, args, stderr_ok=False):
    rc, out, err = run(tool, args)
    if rc != 0 or (err and not stderr_ok):
        fail('%s: status %d, stderr %r' % (describe(args), rc, err))
    return out, err


def expect_usage(tool, args):
    rc, out, err = run(tool, args)
    lines = err.split('\n')
    if rc != 2 or out or len(lines) != 2 or lines[1] != '' or \
            not USAGE_ERROR.match(lines[0]):
        fail('%s: wanted a usage error (status 2, one line); got %d, %r' % (
            describe(args), rc, err))


def expect_file_error(tool, args, path, contains=None, offset=True):
    rc, out, err = run(tool, args)
    lines = err.split('\n')
    ok = (rc == 1 and len(lines) == 2 and lines[1] == '' and
          (FILE_ERROR.match(lines[0]) is not None) == offset and
          lines[0].startswith('c3dtool: %s: ' % path) and
          (contains is None or contains in lines[0]))
    if not ok:
        fail('%s: wanted status 1 and one error line about %s%s; got %d, %r' % (
            describe(args), path, ' containing %r' % contains if contains else '',
            rc, err))
    return err


# ---------------------------------------------------------------------------
# A minimal C3D writer (Intel, integer or float storage, analog only)

def f32(x):
    return struct.unpack('<f', struct.pack('<f', x))[0]


class Param:
    def __init__(self, name, kind, values, dims=None):
        self.name, self.kind, self.values, self.dims = name, kind, values, dims


def encode_param(p, gid):
    name = p.name.encode()
    if p.kind == 'char':
        if isinstance(p.values, str):
            strs = [p.values]
            width = len(p.values)
            dims = [width]
            data = p.values.encode()
        else:
            width = max([len(s) for s in p.values] + [1])
            dims = [width, len(p.values)]
            data = b''.join(s.encode().ljust(width) for s in p.values)
        type_byte = -1
    elif p.kind == 'int16':
        vals = p.values if isinstance(p.values, list) else [p.values]
        dims = [] if not isinstance(p.values, list) else [len(vals)]
        data = b''.join(struct.pack('<H', int(v) & 0xffff) for v in vals)
        type_byte = 2
    else:
        vals = p.values if isinstance(p.values, list) else [p.values]
        dims = [] if not isinstance(p.values, list) else [len(vals)]
        data = b''.join(struct.pack('<f', v) for v in vals)
        type_byte = 4
    body = struct.pack('<bB', type_byte, len(dims)) + bytes(dims) + data + b'\x00'
    return name, gid, body


def build_c3d(storage, channels, samples, spf=10, frames=100, gen=1.0,
              bits=None, fmt=None, rate=100.0):
    """channels: list of (label, unit, offset, scale); samples: list of rows
    (frames*spf rows of len(channels) stored values)."""
    n = len(channels)
    scale = 0.1 if storage == 'int' else -0.1
    groups = [(1, 'POINT'), (2, 'ANALOG')]
    params = [
        (1, Param('USED', 'int16', 0)),
        (1, Param('SCALE', 'float', scale)),
        (1, Param('RATE', 'float', rate)),
        (1, Param('DATA_START', 'int16', 0)),   # patched below
        (1, Param('FRAMES', 'int16', frames)),
        (2, Param('USED', 'int16', n)),
        (2, Param('RATE', 'float', rate * spf)),
        (2, Param('GEN_SCALE', 'float', gen)),
        (2, Param('SCALE', 'float', [c[3] for c in channels])),
        (2, Param('OFFSET', 'int16', [c[2] for c in channels])),
        (2, Param('LABELS', 'char', [c[0] for c in channels])),
        (2, Param('UNITS', 'char', [c[1] for c in channels])),
    ]
    if bits is not None:
        params.append((2, Param('BITS', 'int16', bits)))
    if fmt is not None:
        params.append((2, Param('FORMAT', 'char', fmt)))

    def section(data_start):
        recs = []
        for gid, gname in groups:
            recs.append((gname.encode(), -gid, b'\x00'))
        for gid, p in params:
            if p.name == 'DATA_START' and gid == 1:
                p.values = data_start
            recs.append(encode_param(p, gid))
        out = bytearray()
        for i, (name, gid, body) in enumerate(recs):
            nxt = 0 if i == len(recs) - 1 else 2 + len(body)
            out += struct.pack('<bb', len(name), gid) + name + struct.pack('<H', nxt) + body
        return bytes(out)

    blocks = (4 + len(section(0)) + 511) // 512
    data_start = 2 + blocks
    sec = section(data_start)
    param_bytes = bytes([1, 0x50, blocks, 84]) + sec
    param_bytes += b'\x00' * (blocks * 512 - len(param_bytes))
    header = bytearray(512)
    header[0] = 2
    header[1] = 0x50
    struct.pack_into('<HHHHH', header, 2, 0, n * spf, 1, frames, 0)
    struct.pack_into('<f', header, 12, scale)
    struct.pack_into('<HH', header, 16, data_start, spf)
    struct.pack_into('<f', header, 20, rate)
    struct.pack_into('<H', header, 298, 12345)
    data = bytearray()
    for row in samples:
        for v in row:
            if storage == 'int':
                data += struct.pack('<H', int(v) & 0xffff)
            else:
                data += struct.pack('<f', v)
    data += b'\x00' * ((-len(data)) % 512)
    return bytes(header) + param_bytes + bytes(data)


def write(path, blob):
    with open(path, 'wb') as f:
        f.write(blob)


# ---------------------------------------------------------------------------
# Reading back through the reading commands

def analog_table(tool, path, raw):
    out, _ = expect_ok(tool, ['analog', path] + (['--raw'] if raw else []))
    rows = list(csv.reader(io.StringIO(out)))
    cols = [[] for _ in rows[0][2:]]
    for r in rows[1:]:
        for i, v in enumerate(r[2:]):
            cols[i].append(float(v) if v != '' else float('nan'))
    return rows[0][2:], cols


def get_values(tool, path, name):
    out, _ = expect_ok(tool, ['get', path, name])
    return [float(v) for v in out.split('\n') if v != '']


def physical(tool, path):
    """Physical values recomputed from the stored samples and parameters."""
    _, raw = analog_table(tool, path, True)
    # %.9g gives every float32 back exactly once rounded to float32
    raw = [[f32(v) for v in col] for col in raw]
    scale = [f32(v) for v in get_values(tool, path, 'ANALOG:SCALE')]
    offset = get_values(tool, path, 'ANALOG:OFFSET')
    gen = f32(get_values(tool, path, 'ANALOG:GEN_SCALE')[0])
    return [[((r - offset[c]) * scale[c]) * gen for r in raw[c]]
            for c in range(len(raw))], raw, scale, offset, gen


def sine(cycles, i, n):
    return math.sin(2 * math.pi * cycles * i / n)


N = 1000


def lcg(seed):
    s = seed
    while True:
        s = (s * 1664525 + 1013904223) & 0xffffffff
        yield s >> 8


def counts_file(work, name, storage='int', gen=0.5, bits=16, fmt='SIGNED'):
    """A: OFFSET 10, SCALE 0.5; B: OFFSET -20, SCALE 0.25; C: SCALE 0.3."""
    chans = [('A', 'V', 10, 0.5), ('B', 'N', -20, 0.25), ('C', 'N', 0, f32(0.3))]
    rows = []
    for i in range(N):
        rows.append([10 + (i % 200) - 100, -20 + 3 * (i % 50),
                     math.floor(8000 * sine(3, i, N) + 0.5)])
    path = os.path.join(work, name)
    write(path, build_c3d(storage, chans, rows, gen=gen, bits=bits, fmt=fmt))
    return path, rows


# ---------------------------------------------------------------------------

def test_analog_views(tool, work):
    for storage in ('int', 'float'):
        path, _ = counts_file(work, 'views-%s.c3d' % storage, storage)
        plain, _ = expect_ok(tool, ['analog', path])
        spelled, _ = expect_ok(tool, ['analog', path, '--physical'])
        if plain != spelled:
            fail('analog --physical differs from the default (%s)' % storage)
        for layout in ('long', 'wide'):
            a, _ = expect_ok(tool, ['analog', path, '--layout', layout])
            b, _ = expect_ok(tool, ['analog', '--physical', path, '--layout', layout])
            if a != b:
                fail('analog --physical --layout %s differs' % layout)
        expect_usage(tool, ['analog', path, '--raw', '--physical'])
        expect_usage(tool, ['analog', path, '--physical=yes'])


def test_scale_usage(tool, work):
    path, _ = counts_file(work, 'usage.c3d')
    out = os.path.join(work, 'usage-out.c3d')
    for args in (['--gen-scale', '1'],
                 ['--gen-scale', '1', '--keep-physical', '--rescale'],
                 ['--keep-physical'],
                 ['--rescale', '--scale', '2'],
                 ['--rescale', '--offset', '2'],
                 ['--rescale', '--channel', 'A'],
                 ['--rescale', '--channel', 'A', '--scale', '2', '--channel', 'B'],
                 ['--rescale', '--channel', 'A', '--scale', '2', '--scale', '3'],
                 ['--rescale', '--gen-scale', '0'],
                 ['--rescale', '--gen-scale', 'x'],
                 ['--rescale', '--gen-scale', '1', '--gen-scale', '2'],
                 ['--rescale', '--channel', 'A', '--scale', '0'],
                 ['--rescale', '--channel', 'A', '--scale', 'nan'],
                 ['--rescale', '--channel', 'A', '--offset', ''],
                 ['--keep-physical=1', '--gen-scale', '1']):
        expect_usage(tool, ['scale', path, out] + args)
    expect_usage(tool, ['scale', path, '--rescale', '--gen-scale', '1'])
    if os.path.exists(out):
        fail('a usage error wrote %s' % out)


REPORT = re.compile(r'^c3dtool: keep-physical: (GEN_SCALE|channel (\d+) "([^"]*)" (SCALE|OFFSET)) '
                    r'(\S+) -> (\S+): (\d+) of (\d+) (channels|samples) not bit-identical$')


def reports(err):
    lines = [l for l in err.split('\n') if l]
    got = []
    for l in lines:
        m = REPORT.match(l)
        if not m:
            fail('not a keep-physical report line: %r' % l)
            continue
        got.append(m)
    return got


def same(a, b):
    return (math.isnan(a) and math.isnan(b)) or a == b


def test_scale_gen(tool, work):
    path, rows = counts_file(work, 'gen.c3d')
    phys0, raw0, scale0, off0, gen0 = physical(tool, path)
    # a power of two: every value bit-identical, SCALE doubled
    out = os.path.join(work, 'gen-half.c3d')
    _, err = expect_ok(tool, ['scale', path, out, '--gen-scale', '0.25', '--keep-physical'],
                       stderr_ok=True)
    r = reports(err)
    if len(r) != 1 or r[0].group(1) != 'GEN_SCALE' or r[0].group(5) != '0.5' or \
            r[0].group(6) != '0.25' or r[0].group(7) != '0' or r[0].group(8) != '3' or \
            r[0].group(9) != 'channels':
        fail('GEN_SCALE 0.5 -> 0.25 report: %r' % err)
    phys1, raw1, scale1, off1, gen1 = physical(tool, out)
    if gen1 != 0.25 or scale1 != [2 * s for s in scale0] or raw1 != raw0 or off1 != off0:
        fail('GEN_SCALE / 2: GEN_SCALE %r SCALE %r (want %r)' % (gen1, scale1, [2 * s for s in scale0]))
    if any(not same(a, b) for c in range(3) for a, b in zip(phys0[c], phys1[c])):
        fail('GEN_SCALE / 2 changed physical values')

    # 0.5 -> 0.15 (stored as float32): SCALE * 0.5 / 0.15 rounded
    out = os.path.join(work, 'gen-odd.c3d')
    _, err = expect_ok(tool, ['scale', path, out, '--gen-scale', '0.15', '--keep-physical'],
                       stderr_ok=True)
    phys2, raw2, scale2, off2, gen2 = physical(tool, out)
    changed = sum(1 for c in range(3)
                  if any(not same(a, b) for a, b in zip(phys0[c], phys2[c])))
    r = reports(err)
    if len(r) != 1 or int(r[0].group(7)) != changed or r[0].group(6) != '%.9g' % f32(0.15):
        fail('GEN_SCALE 0.5 -> 0.15 report %r; %d channels changed' % (err, changed))
    if gen2 != f32(0.15) or raw2 != raw0:
        fail('GEN_SCALE 0.15: stored %r, raw changed %r' % (gen2, raw2 != raw0))
    worst = max(abs(b - a) / abs(a) for c in range(3) for a, b in zip(phys0[c], phys2[c]) if a != 0)
    if worst > 2.0 ** -22:
        fail('GEN_SCALE 0.15 keep-physical moved a value by %g relative' % worst)
    for c in range(3):
        want = scale0[c] * gen0 / gen2
        if abs(scale2[c] - want) > abs(want) * 2.0 ** -22:
            fail('channel %d: SCALE %r, want about %r' % (c + 1, scale2[c], want))

    # rescale: raw and SCALE kept, physical x new/old, nothing on stderr
    out = os.path.join(work, 'gen-rescale.c3d')
    expect_ok(tool, ['scale', path, out, '--rescale', '--gen-scale', '0.15'])
    phys3, raw3, scale3, off3, gen3 = physical(tool, out)
    if raw3 != raw0 or scale3 != scale0 or off3 != off0 or gen3 != f32(0.15):
        fail('rescale changed raw/SCALE/OFFSET or GEN_SCALE %r' % gen3)
    for c in range(3):
        for a, b, rr in zip(phys0[c], phys3[c], raw0[c]):
            if b != ((rr - off0[c]) * scale0[c]) * f32(0.15):
                fail('rescale channel %d: %r' % (c + 1, b))
                break


def test_scale_channels(tool, work):
    path, rows = counts_file(work, 'chan.c3d')
    phys0, raw0, scale0, off0, gen0 = physical(tool, path)
    # A: SCALE 0.5 -> 0.25 (by label), B: OFFSET -20 -> -10 (by index)
    out = os.path.join(work, 'chan-ok.c3d')
    _, err = expect_ok(tool, ['scale', path, out, '--keep-physical', '--channel', 'a',
                              '--scale', '0.25', '--channel', '2', '--offset', '-10'],
                       stderr_ok=True)
    r = reports(err)
    if len(r) != 2 or r[0].group(2) != '1' or r[0].group(3) != 'A' or r[0].group(4) != 'SCALE' or \
            r[0].group(7) != '0' or r[0].group(8) != str(N) or \
            r[1].group(2) != '2' or r[1].group(4) != 'OFFSET' or r[1].group(5) != '-20' or \
            r[1].group(6) != '-10' or r[1].group(7) != '0':
        fail('channel edit reports: %r' % err)
    phys1, raw1, scale1, off1, gen1 = physical(tool, out)
    if raw1[0] != [10 + (v - 10) * 2 for v in raw0[0]]:
        fail('SCALE ratio 2: raw not 10 + (raw - 10) * 2')
    if raw1[1] != [v + 10 for v in raw0[1]] or raw1[2] != raw0[2]:
        fail('OFFSET -20 -> -10: raw not raw + 10 (or C changed)')
    if scale1 != [0.25, 0.25, scale0[2]] or off1 != [10, -10, 0]:
        fail('channel edit parameters: SCALE %r OFFSET %r' % (scale1, off1))
    if any(not same(a, b) for c in range(3) for a, b in zip(phys0[c], phys1[c])):
        fail('channel keep-physical changed physical values')

    # integer storage cannot hold raw / 3 or counts beyond int16: refused
    for args, what in ((['--channel', 'A', '--scale', '1.5'], 'SCALE'),
                       (['--channel', 'C', '--scale', '0.1'], 'SCALE'),
                       (['--channel', '3', '--offset', '30000'], 'OFFSET')):
        bad = os.path.join(work, 'chan-refused.c3d')
        expect_file_error(tool, ['scale', path, bad, '--keep-physical'] + args, path,
                          contains=what)
        if os.path.exists(bad):
            fail('refused %s edit wrote %s' % (what, bad))
    expect_file_error(tool, ['scale', path, os.path.join(work, 'x.c3d'), '--rescale',
                             '--channel', 'NOPE', '--scale', '2'], path, contains="'NOPE'",
                      offset=False)
    expect_file_error(tool, ['scale', path, os.path.join(work, 'x.c3d'), '--rescale',
                             '--channel', '4', '--scale', '2'], path, offset=False)
    expect_file_error(tool, ['scale', path, os.path.join(work, 'x.c3d'), '--rescale',
                             '--channel', 'A', '--offset', '0.5'], path)
    if os.path.exists(os.path.join(work, 'x.c3d')):
        fail('a failed scale wrote x.c3d')

    # float storage: any ratio; the report counts moved samples
    fpath, _ = counts_file(work, 'chan-float.c3d', 'float')
    fphys0, fraw0, fscale0, _, fgen = physical(tool, fpath)
    out = os.path.join(work, 'chan-float-out.c3d')
    _, err = expect_ok(tool, ['scale', fpath, out, '--keep-physical', '--channel', 'A',
                              '--scale', '0.3'], stderr_ok=True)
    fphys1, fraw1, fscale1, foff1, _ = physical(tool, out)
    moved = sum(1 for a, b in zip(fphys0[0], fphys1[0]) if not same(a, b))
    r = reports(err)
    if len(r) != 1 or int(r[0].group(7)) != moved or int(r[0].group(8)) != N:
        fail('float channel report %r; %d samples moved' % (err, moved))
    ratio = 0.5 / f32(0.3)
    if any(b != f32(10 + (a - 10) * ratio) for a, b in zip(fraw0[0], fraw1[0])):
        fail('float SCALE edit: raw not the float nearest 10 + (raw - 10) * 0.5 / 0.3')

    # rescale: raw kept
    out = os.path.join(work, 'chan-rescale.c3d')
    expect_ok(tool, ['scale', path, out, '--rescale', '--channel', 'C', '--scale', '2',
                     '--channel', 'A', '--offset', '0'])
    phys2, raw2, scale2, off2, _ = physical(tool, out)
    if raw2 != raw0 or scale2 != [0.5, 0.25, 2] or off2 != [0, -20, 0]:
        fail('rescale channels: raw changed or SCALE %r OFFSET %r' % (scale2, off2))


def expected_audit(tool, path, want, what):
    out, _ = expect_ok(tool, ['audit', path, '--json'])
    try:
        items = json.loads(out)
    except ValueError as e:
        fail('%s: audit --json is not JSON: %s' % (what, e))
        return None
    if not isinstance(items, list):
        fail('%s: audit --json is not a list' % what)
        return None
    got = set()
    last = None
    for x in items:
        if not isinstance(x, dict) or set(['channel', 'code', 'message']) - set(x):
            fail('%s: finding without channel/code/message: %r' % (what, x))
            continue
        ch = x['channel']
        if ch is not None and (not isinstance(ch, int) or ch < 1):
            fail('%s: channel %r' % (what, ch))
        for k, v in x.items():
            if k not in ('channel', 'code', 'message') and \
                    not (v is None or isinstance(v, (int, float))):
                fail('%s: value %s is not a number: %r' % (what, k, v))
        key = 0 if ch is None else ch
        if last is not None and key < last:
            fail('%s: findings not grouped (file first, then by channel)' % what)
        last = key
        got.add((key, x['code']))
    if want is not None and got != want:
        fail('%s: findings %s, want %s' % (what, sorted(got), sorted(want)))
    return items


def test_audit(tool, work):
    # 14-bit +/-10 V: a ghost, a clipped, a constant and a noise channel
    chans = [(n, 'V', 0, 20.0 / 16384) for n in ('SIG1', 'GHOST', 'CLIP', 'CONST', 'NOISE', 'SIG2')]
    g = lcg(99)
    rows = []
    for i in range(N):
        s1 = math.floor(6000 * sine(3, i, N) + 0.5)
        rows.append([s1, math.floor(0.3 * s1 + 0.5) + next(g) % 3 - 1,
                     max(-8192, min(8191, math.floor(9500 * sine(5, i, N) + 0.5))),
                     123, next(g) % 5 - 2,
                     math.floor(4000 * math.cos(2 * math.pi * 13 * i / N) + 0.5)])
    path = os.path.join(work, 'audit14.c3d')
    write(path, build_c3d('int', chans, rows, gen=1.0, bits=14, fmt='SIGNED'))
    want = {(0, 'GEN_SCALE_KNOWN'), (2, 'DEAD_CHANNEL'), (3, 'CLIPPED'),
            (4, 'DEAD_CHANNEL'), (5, 'DEAD_CHANNEL')}
    items = expected_audit(tool, path, want, 'audit14')
    for x in items or []:
        if x['code'] == 'CLIPPED':
            n = sum(1 for r in rows if r[2] in (-8192, 8191))
            if x.get('samples') != n:
                fail('CLIPPED samples %r, want %d' % (x.get('samples'), n))
        if x['code'] == 'DEAD_CHANNEL' and x['channel'] == 4 and x.get('value') != 123:
            fail('constant channel value %r' % x.get('value'))
    text, _ = expect_ok(tool, ['audit', path])
    lines = text.split('\n')
    if lines[-1] != '':
        fail('audit text does not end with a newline')
    heads = [l for l in lines if l and not l.startswith('  ')]
    if heads != ['file:', 'channel 2 "GHOST":', 'channel 3 "CLIP":', 'channel 4 "CONST":',
                 'channel 5 "NOISE":']:
        fail('audit text groups: %r' % heads)
    body = [l for l in lines if l.startswith('  ')]
    if len(body) != 5 or not all(re.match(r'^  [A-Z_]+: \S', l) for l in body):
        fail('audit text findings: %r' % body)
    if not lines[1].startswith('  GEN_SCALE_KNOWN: ') or not lines[5].startswith('  CLIPPED: '):
        fail('audit text order: %r' % lines[:6])

    # a file with nothing to report
    chans = [('A', 'N', 0, 0.01), ('B', 'N', 0, 0.02)]
    rows = [[math.floor(8000 * sine(3, i, N) + 0.5), math.floor(5000 * sine(7, i, N) + 0.5)]
            for i in range(N)]
    path = os.path.join(work, 'audit-clean.c3d')
    write(path, build_c3d('int', chans, rows, gen=0.5, bits=16, fmt='SIGNED'))
    text, _ = expect_ok(tool, ['audit', path])
    if text != 'no findings\n':
        fail('clean audit: %r' % text)
    out, _ = expect_ok(tool, ['audit', path, '--json'])
    if json.loads(out) != []:
        fail('clean audit --json: %r' % out)

    # pre-scaled: file-level null channel, grid findings with numbers
    chans = [('V12', 'V', 0, 1.0), ('FREE', 'V', 0, 1.0)]
    g = lcg(4242)
    rows = []
    for i in range(N):
        k = max(-2048, min(2047, math.floor(1800 * sine(3, i, N) + 0.5) + next(g) % 5 - 2))
        rows.append([f32(k * 0.0048828125), f32(3.7 * sine(7, i, N) + 0.01 * (next(g) / 16777216.0))])
    path = os.path.join(work, 'audit-prescaled.c3d')
    write(path, build_c3d('float', chans, rows, gen=1.0))
    want = {(0, 'GEN_SCALE_KNOWN'), (0, 'PRESCALED'), (0, 'BITS_MISSING'),
            (1, 'ADC_GRID'), (1, 'RAW_RECOVERABLE')}
    items = expected_audit(tool, path, want, 'audit-prescaled')
    for x in items or []:
        if x['code'] == 'PRESCALED' and x['channel'] is not None:
            fail('PRESCALED has channel %r' % x['channel'])
        if x['code'] == 'RAW_RECOVERABLE' and (x.get('scale') != 0.0048828125 or x.get('offset') != 0):
            fail('RAW_RECOVERABLE values %r' % x)
    expect_usage(tool, ['audit', path, '--bogus'])
    expect_file_error(tool, ['audit', os.path.join(work, 'missing.c3d')],
                      os.path.join(work, 'missing.c3d'),
                      contains='cannot open: No such file or directory', offset=False)


def test_convert_int(tool, work):
    # pre-scaled float: a 12-bit grid channel (exact) and a free one (lossy)
    chans = [('V12', 'V', 0, 1.0), ('FREE', 'V', 0, 1.0)]
    g = lcg(5)
    rows = []
    for i in range(N):
        k = max(-2048, min(2047, math.floor(1800 * sine(3, i, N) + 0.5) + next(g) % 5 - 2))
        rows.append([f32(k * 0.0048828125), f32(3.7 * sine(7, i, N) + 0.01 * (next(g) / 16777216.0))])
    path = os.path.join(work, 'conv-in.c3d')
    write(path, build_c3d('float', chans, rows, gen=1.0))
    out = os.path.join(work, 'conv-out.c3d')
    if os.path.exists(out):
        os.remove(out)
    expect_file_error(tool, ['convert', path, out, '--storage', 'int'], out,
                      contains='--accept-loss')
    if os.path.exists(out):
        fail('refused integer conversion wrote OUT')
    _, err = expect_ok(tool, ['convert', path, out, '--storage', 'int', '--accept-loss'],
                       stderr_ok=True)
    notes = [l for l in err.split('\n') if l]
    note = re.compile(r'^c3dtool: accept-loss: channel (\d+) "([^"]*)": max error (\S+) (\S*) '
                      r'\(OFFSET (\S+), SCALE (\S+)\)$')
    parsed = [note.match(l) for l in notes]
    if any(m is None for m in parsed) or [m.group(1) for m in parsed if m] != ['2']:
        fail('accept-loss notes (want channel 2 only): %r' % err)
    info, _ = expect_ok(tool, ['info', out])
    if 'storage: integer' not in info:
        fail('convert --storage int: %r' % info)
    phys, raw, _, _, _ = physical(tool, out)
    if any(v != math.floor(v) for c in raw for v in c):
        fail('integer file with non-integer samples')
    if any(f32(p) != r[0] for p, r in zip(phys[0], rows)):
        fail('12-bit grid channel not exact after integer conversion')
    if parsed and parsed[0]:
        e = float(parsed[0].group(3))
        if any(abs(p - r[1]) > e * (1 + 1e-6) for p, r in zip(phys[1], rows)):
            fail('FREE channel beyond the stated max error %g' % e)
    # counts already: converted silently, samples kept
    cpath, crows = counts_file(work, 'conv-counts.c3d', 'float')
    out2 = os.path.join(work, 'conv-counts-int.c3d')
    expect_ok(tool, ['convert', cpath, out2, '--storage', 'int'])
    _, raw2 = analog_table(tool, out2, True)
    _, raw1 = analog_table(tool, cpath, True)
    if raw1 != raw2:
        fail('integer counts in float storage changed on conversion to int')


def main_synth(tool, work):
    os.makedirs(work, exist_ok=True)
    test_analog_views(tool, work)
    test_scale_usage(tool, work)
    test_scale_gen(tool, work)
    test_scale_channels(tool, work)
    test_audit(tool, work)
    test_convert_int(tool, work)


def main_samples(tool, samples, work):
    if not os.path.isdir(samples):
        print('SKIP: samples not found at %s' % samples)
        return 77
    jobs = []
    ghosts = {(0, 'BITS_MISSING'), (7, 'DEAD_CHANNEL'), (8, 'DEAD_CHANNEL'),
              (15, 'DEAD_CHANNEL'), (16, 'DEAD_CHANNEL')}
    for name in ('pc_int', 'pc_real', 'dec_int', 'dec_real', 'sgi_int', 'sgi_real'):
        jobs.append(('sample_02/%s.c3d' % name, ghosts, set()))
    s07 = {(0, 'GEN_SCALE_KNOWN'), (0, 'BITS_MISSING'), (0, 'UNSIGNED_OFFSETS')}
    s07 |= {(c, 'IMPLAUSIBLE_SCALE') for c in list(range(13, 17)) + list(range(33, 40))}
    s07 |= {(c, 'DEAD_CHANNEL') for c in list(range(13, 17)) + list(range(35, 40))}
    jobs.append(('sample_07/16bitanalog.c3d', s07, {(18, 'DEAD_CHANNEL')} |
                 {(c, 'IMPLAUSIBLE_SCALE') for c in (4, 5, 6, 10, 11, 12)}))
    # plate 2's Fx, Fy, Fz, Mz lie on a grid in both trials (checked outside the library)
    for name, extra in (('analogfpscale03', {7, 8, 9, 12}), ('analogfpscale04', {7, 8, 9, 12})):
        must = {(0, 'GEN_SCALE_KNOWN'), (0, 'PRESCALED'), (0, 'BITS_MISSING')}
        must |= {(c, 'ADC_GRID') for c in list(range(13, 17)) + [21, 22] + list(range(25, 29))}
        must |= {(c, 'ADC_GRID') for c in extra}
        may = {(13, 'RAW_RECOVERABLE')} | {(c, 'DEAD_CHANNEL') for c in range(7, 29)}
        jobs.append(('sample_25/%s.c3d' % name, must, may))
    for rel, must, may in jobs:
        path = os.path.join(samples, rel)
        items = expected_audit(tool, path, None, rel)
        got = set((0 if x['channel'] is None else x['channel'], x['code']) for x in items or [])
        if must - got:
            fail('%s: missing %s' % (rel, sorted(must - got)))
        if got - must - may:
            fail('%s: unexpected %s' % (rel, sorted(got - must - may)))
        text, _ = expect_ok(tool, ['audit', path])
        if not text.startswith('file:\n'):
            fail('%s: audit text does not start with the file group' % rel)
    # every sample file: audit is status 0 with valid output, or one error line
    for d in sorted(os.listdir(samples)):
        sub = os.path.join(samples, d)
        if not os.path.isdir(sub):
            continue
        for name in sorted(os.listdir(sub)):
            if not name.lower().endswith('.c3d'):
                continue
            path = os.path.join(sub, name)
            for args in (['audit', path], ['audit', path, '--json']):
                rc, out, err = run(tool, args)
                if rc == 0:
                    if err:
                        fail('%s: stderr %r' % (describe(args), err))
                    elif '--json' in args:
                        try:
                            if not isinstance(json.loads(out), list):
                                fail('%s: not a JSON list' % describe(args))
                        except ValueError as e:
                            fail('%s: invalid JSON: %s' % (describe(args), e))
                    elif not out.endswith('\n') or not (out == 'no findings\n' or
                                                          out.startswith(('file:\n', 'channel '))):
                        fail('%s: output %r' % (describe(args), out[:80]))
                else:
                    lines = err.split('\n')
                    if rc != 1 or len(lines) != 2 or not FILE_ERROR.match(lines[0]):
                        fail('%s: status %d, stderr %r' % (describe(args), rc, err))
    # sample_07 is offset binary without ANALOG:FORMAT: rescaling channel 1's
    # OFFSET changes channel 1 only (LFSW, channel 33, OFFSET 0x8000, stays)
    src = os.path.join(samples, 'sample_07/16bitanalog.c3d')
    out = os.path.join(work, 's07-offset.c3d')
    expect_ok(tool, ['scale', src, out, '--rescale', '--channel', '1', '--offset', '1000'])
    if os.path.exists(out):
        _, before = analog_table(tool, src, False)
        _, after = analog_table(tool, out, False)
        changed = [c + 1 for c in range(len(before)) if before[c] != after[c]]
        if changed != [1]:
            fail('sample_07 --rescale --channel 1 --offset 1000 changed channels %s' % changed)
    return 0


def main(argv):
    if len(argv) == 4 and argv[1] == 'synth':
        main_synth(argv[2], argv[3])
        rc = 0
    elif len(argv) == 5 and argv[1] == 'samples':
        os.makedirs(argv[4], exist_ok=True)
        rc = main_samples(argv[2], samples_dir(argv[3]), argv[4])
    else:
        print(__doc__)
        return 2
    if failures:
        print('%d failure(s)' % len(failures))
        return 1
    return rc


if __name__ == '__main__':
    sys.exit(main(sys.argv))
