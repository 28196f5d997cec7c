#!/usr/bin/env python3
"""Write the c3dtool golden files from the example file's specification.

The expected output is derived here from the definition of the example
(tests/support/EXAMPLE.md, tests/support/example.c) and from the rules of
the C3D format and of the CLI contract (docs/cli.md) -- never by running
c3dtool.  Run it after a deliberate change to the example or the contract:

    python3 tests/golden/make_golden.py

and review the diff of tests/golden by hand.

What the example holds (EXAMPLE.md):
  points  LASI, RASI, LHEE; 10 frames at 100 Hz, first frame 1
          x = 100 (p+1) + f, y = 200 + 10 p - 0.5 f, z = 1000 + 2.5 f
          (p, f 0-based); LHEE invalid in frames f = 3, 4 (file frames 4, 5)
          residual byte 10 + p, camera mask 0x05 << p
          POINT:SCALE 0.1 (integer files) or -0.1 (float files)
  analog  FZ1, EMG1 at 400 Hz (4 samples per frame, 40 samples)
          raw FZ1 = 10 s - 50, raw EMG1 = 2048 + 3 (s mod 7)
          SCALE 2.0, 0.001; OFFSET 0, 2048; GEN_SCALE 0.5
  events  header: RHS1 at 0.03 s; EVENT group: "Foot Strike" (Right) at
          0 min 0.02 s, "Foot Off" (Left) at 0 min 0.07 s
"""

import os
import struct

HERE = os.path.dirname(os.path.abspath(__file__))


def f32(v):
    """The float32 nearest to v (what a float parameter or sample holds)."""
    return struct.unpack('<f', struct.pack('<f', v))[0]


def g9(v):
    """The CLI's number format (tools/format.c, cli_number_text): the
    shortest decimal that reads back to the same float32, in %g form with
    the integer digits written out below 1e9 (the name is older than it)."""
    v = float(v)
    if v != v or v in (float('inf'), float('-inf')):
        return '%.9g' % v
    if abs(v) > 3.4028234663852886e38:
        return '%.17g' % v
    f = f32(v)

    def ok(d):
        return f32(float('%.*e' % (d - 1, f))) == f
    d = 6
    if ok(d):
        while d > 1 and ok(d - 1):
            d -= 1
    else:
        while d < 9:
            d += 1
            if ok(d):
                break
    exponent = int(('%.*e' % (d - 1, f)).split('e')[1])
    precision = exponent + 1 if d <= exponent < 9 else d
    return '%.*g' % (precision, f)


FRAMES, POINTS, CHANNELS, SPF = 10, 3, 2, 4
POINT_RATE, ANALOG_RATE, FIRST_FRAME = 100.0, 400.0, 1
LABELS = ['LASI', 'RASI', 'LHEE']
ANALOG_LABELS = ['FZ1', 'EMG1']
SCALE = f32(0.1)              # |POINT:SCALE| as stored (float parameter)
ASCALE = [f32(2.0), f32(0.001)]
AOFFSET = [0, 2048]
GEN_SCALE = f32(0.5)


def xyz(p, f):
    return (100.0 * (p + 1) + f, 200.0 + 10.0 * p - 0.5 * f, 1000.0 + 2.5 * f)


def valid(p, f):
    return not (p == 2 and f in (3, 4))


def point_value(v):
    """Decoded coordinate: the float32 of the physical value.  The integer
    file stores round(v / 0.1) and decodes stored * SCALE; for the example
    both encodings land on the same float32 (checked here)."""
    stored = round(v / 0.1)
    assert f32(stored * SCALE) == f32(v), v
    return f32(v)


def residual(p):
    # residual = (word4 & 0xFF) * |SCALE|, in POINT:UNITS, as float32
    return f32((10 + p) * SCALE)


def cameras(p):
    return 0x05 << p


def analog_raw(c, s):
    return 10 * s - 50 if c == 0 else 2048 + 3 * (s % 7)


def analog_physical(c, s):
    # (raw - OFFSET[c]) * SCALE[c] * GEN_SCALE, in double
    return (analog_raw(c, s) - AOFFSET[c]) * ASCALE[c] * GEN_SCALE


def write(name, text):
    with open(os.path.join(HERE, name), 'w', newline='\n') as fh:
        fh.write(text)


# ---- points -----------------------------------------------------------------

def points_wide(frames=range(FRAMES), sel=range(POINTS)):
    head = ['frame', 'time']
    for p in sel:
        head += [LABELS[p] + '_X', LABELS[p] + '_Y', LABELS[p] + '_Z']
    rows = [','.join(head)]
    for f in frames:
        row = [str(FIRST_FRAME + f), g9(f / POINT_RATE)]
        for p in sel:
            if valid(p, f):
                row += [g9(point_value(v)) for v in xyz(p, f)]
            else:
                row += ['', '', '']
        rows.append(','.join(row))
    return '\n'.join(rows) + '\n'


def points_long(frames=range(FRAMES), sel=range(POINTS)):
    rows = ['frame,point,label,x,y,z,residual,cameras']
    for f in frames:
        for p in sel:
            row = [str(FIRST_FRAME + f), str(p + 1), LABELS[p]]
            if valid(p, f):
                row += [g9(point_value(v)) for v in xyz(p, f)]
                row += [g9(residual(p)), str(cameras(p))]
            else:
                row += ['', '', '', '-1', '0']
            rows.append(','.join(row))
    return '\n'.join(rows) + '\n'


# ---- analog -----------------------------------------------------------------

def analog_wide(raw=False, sel=range(CHANNELS)):
    rows = [','.join(['sample', 'time'] + [ANALOG_LABELS[c] for c in sel])]
    for s in range(FRAMES * SPF):
        row = [str(s), g9(s / ANALOG_RATE)]
        for c in sel:
            row.append(g9(analog_raw(c, s) if raw else analog_physical(c, s)))
        rows.append(','.join(row))
    return '\n'.join(rows) + '\n'


def analog_long(raw=False, sel=range(CHANNELS)):
    rows = ['sample,channel,label,value']
    for s in range(FRAMES * SPF):
        for c in sel:
            v = analog_raw(c, s) if raw else analog_physical(c, s)
            rows.append('%d,%d,%s,%s' % (s, c + 1, ANALOG_LABELS[c], g9(v)))
    return '\n'.join(rows) + '\n'


# ---- events -----------------------------------------------------------------

def events():
    rows = ['source,label,context,time,frame,description']
    # Header event: time as the stored float32; frame counts from the
    # first stored frame: first_frame + round(t * rate).
    t = f32(0.03)
    rows.append('header,RHS1,,%s,%d,' % (g9(t), FIRST_FRAME + round(t * POINT_RATE)))
    # EVENT group: time = 60 * TIMES[0,i] + TIMES[1,i]; frame is
    # capture-absolute: round(t * rate) + 1.
    for label, ctx, minutes, sec, desc in (
            ('Foot Strike', 'Right', 0.0, 0.02, 'heel contact'),
            ('Foot Off', 'Left', 0.0, 0.07, 'toe off')):
        t = 60.0 * f32(minutes) + f32(sec)
        rows.append('event,%s,%s,%s,%d,%s' % (label, ctx, g9(t),
                                               round(t * POINT_RATE) + 1, desc))
    return '\n'.join(rows) + '\n'


# ---- info ---------------------------------------------------------------------

def info_fields(storage):
    scale = SCALE if storage == 'int' else -SCALE
    return [
        ('processor', '@PROCESSOR@'), ('storage', '@STORAGE@'),
        ('analog_format', 'signed'),
        ('frames', FRAMES), ('frames_declared', FRAMES),
        ('first_frame', FIRST_FRAME), ('last_frame', FIRST_FRAME + FRAMES - 1),
        ('point_rate', POINT_RATE), ('analog_rate', ANALOG_RATE),
        ('points', POINTS), ('analog_channels', CHANNELS),
        ('samples_per_frame', SPF),
        ('events', 3),                  # 1 header event + 2 EVENT group events
        ('force_plates', 0),
        ('point_scale', scale), ('gen_scale', GEN_SCALE),
        ('point_units', 'mm'),
    ]


def fmt(v):
    return g9(v) if isinstance(v, float) else str(v)


def info_text(storage):
    lines = ['%s: %s' % (k, fmt(v)) for k, v in info_fields(storage)]
    lines.append('diagnostics: 0')
    return '\n'.join(lines) + '\n'


def info_json(storage):
    parts = []
    for k, v in info_fields(storage):
        parts.append('"%s":%s' % (k, ('"%s"' % v) if isinstance(v, str) else fmt(v)))
    parts.append('"diagnostics":[]')
    parts.append('"plates":[]')  # FORCE_PLATFORM:USED is 0
    return '{' + ','.join(parts) + '}\n'


# ---- parameters ----------------------------------------------------------------
# The parameter section exactly as example.c builds it, in file order.
# (kind, name, type, dims, values, description); strings are (width, n).

def strings(items):
    w = max(len(s) for s in items)
    return ('char', [w, len(items)], items)


def string(s):
    return ('char', [len(s)], [s])


def params(storage):
    scale = 0.1 if storage == 'int' else -0.1
    return [
        ('group', 'POINT', 1, '3D point data'),
        ('param', 'POINT', 'USED', 'int16', [], [POINTS]),
        ('param', 'POINT', 'SCALE', 'float', [], [f32(scale)]),
        ('param', 'POINT', 'RATE', 'float', [], [POINT_RATE]),
        # two parameter blocks (records end past byte 1024) => data at block 4
        ('param', 'POINT', 'DATA_START', 'int16', [], [4]),
        ('param', 'POINT', 'FRAMES', 'int16', [], [FRAMES]),
        ('param', 'POINT', 'LABELS') + strings(LABELS),
        ('param', 'POINT', 'DESCRIPTIONS') + strings(['left asis', 'right asis', 'left heel']),
        ('param', 'POINT', 'UNITS') + string('mm'),
        ('group', 'ANALOG', 2, 'analog data'),
        ('param', 'ANALOG', 'USED', 'int16', [], [CHANNELS]),
        ('param', 'ANALOG', 'LABELS') + strings(ANALOG_LABELS),
        ('param', 'ANALOG', 'DESCRIPTIONS') + strings(['vertical force', 'emg']),
        ('param', 'ANALOG', 'GEN_SCALE', 'float', [], [GEN_SCALE]),
        ('param', 'ANALOG', 'SCALE', 'float', [2], ASCALE),
        ('param', 'ANALOG', 'OFFSET', 'int16', [2], AOFFSET),
        ('param', 'ANALOG', 'UNITS') + strings(['N', 'V']),
        ('param', 'ANALOG', 'RATE', 'float', [], [ANALOG_RATE]),
        ('param', 'ANALOG', 'FORMAT') + string('SIGNED'),
        ('param', 'ANALOG', 'BITS', 'int16', [], [16]),
        ('group', 'FORCE_PLATFORM', 3, 'force platforms'),
        ('param', 'FORCE_PLATFORM', 'USED', 'int16', [], [0]),
        ('group', 'EVENT', 4, 'events'),
        ('param', 'EVENT', 'USED', 'int16', [], [2]),
        ('param', 'EVENT', 'CONTEXTS') + strings(['Right', 'Left']),
        ('param', 'EVENT', 'LABELS') + strings(['Foot Strike', 'Foot Off']),
        ('param', 'EVENT', 'DESCRIPTIONS') + strings(['heel contact', 'toe off']),
        ('param', 'EVENT', 'TIMES', 'float', [2, 2],
         [f32(0.0), f32(0.02), f32(0.0), f32(0.07)]),
        ('param', 'EVENT', 'SUBJECTS') + strings(['Ex', 'Ex']),
        ('param', 'EVENT', 'ICON_IDS', 'int16', [2], [1, 2]),
        ('group', 'MANUFACTURER', 5, 'file creator'),
        ('param', 'MANUFACTURER', 'COMPANY') + string('libc3d'),
        ('param', 'MANUFACTURER', 'SOFTWARE') + string('mkexample'),
    ]


TYPE_SIZE = {'char': 1, 'byte': 1, 'int16': 2, 'float': 4}
GROUP_IDS = {'POINT': 1, 'ANALOG': 2, 'FORCE_PLATFORM': 3, 'EVENT': 4,
             'MANUFACTURER': 5}


def with_offsets(records):
    """Adds each record's file offset: the parameter section starts at block
    2 (byte 512); its first record follows the 4-byte section header.  A
    group record is 2 + N + 2 + 1 + M bytes, a parameter record
    2 + N + 2 + 1 + 1 + D + T + 1 + M (no descriptions: M = 0)."""
    pos = 512 + 4
    out = []
    for r in records:
        out.append((pos, r))
        if r[0] == 'group':
            pos += 2 + len(r[1]) + 2 + 1 + len(r[3])
        else:
            _, _, name, typ, dims, _ = r
            t = TYPE_SIZE[typ]
            for d in dims:
                t *= d
            pos += 2 + len(name) + 2 + 1 + 1 + len(dims) + t + 1
    # two blocks hold the section, as POINT:DATA_START = 4 says
    assert 1024 < pos <= 1536, pos
    return out


def value_text(typ, v):
    return '"%s"' % v if typ == 'char' else fmt(float(v))


def params_text(storage):
    lines = []
    for _, r in with_offsets(params(storage)):
        if r[0] == 'group':
            lines.append('%s group unlocked "%s"' % (r[1], r[3]))
        else:
            _, g, name, typ, dims, vals = r
            lines.append('%s:%s %s (%s) unlocked "" = %s' % (
                g, name, typ, ','.join(str(d) for d in dims),
                ', '.join(value_text(typ, v) for v in vals)))
    return '\n'.join(lines) + '\n'


def params_json(storage):
    groups, prms = [], []
    for off, r in with_offsets(params(storage)):
        if r[0] == 'group':
            groups.append('{"name":"%s","id":%d,"locked":false,'
                          '"description":"%s","offset":%d}' % (r[1], r[2], r[3], off))
        else:
            _, g, name, typ, dims, vals = r
            prms.append(
                '{"name":"%s:%s","group":"%s","parameter":"%s","group_id":%d,'
                '"type":"%s","dimensions":[%s],"locked":false,"description":"",'
                '"offset":%d,"values":[%s]}' % (
                    g, name, g, name, GROUP_IDS[g], typ,
                    ','.join(str(d) for d in dims), off,
                    ','.join(value_text(typ, v) for v in vals)))
    return ('{"groups":[\n' + ',\n'.join(groups) + '],\n"parameters":[\n' +
            ',\n'.join(prms) + ']}\n')


def get_values(storage, group, name):
    for r in params(storage):
        if r[0] == 'param' and r[1] == group and r[2] == name:
            typ, vals = r[3], r[5]
            return ''.join((v if typ == 'char' else fmt(float(v))) + '\n' for v in vals)
    raise KeyError(name)


def main():
    write('points-wide.csv', points_wide())
    write('points-long.csv', points_long())
    # --frames 3:5 --points LHEE,1  (file frames 3..5 = f 2..4)
    write('points-wide-select.csv', points_wide(range(2, 5), [2, 0]))
    write('points-long-select.csv', points_long(range(2, 5), [2, 0]))
    # --frames 9:  (open end) and --frames :2
    write('points-long-from9.csv', points_long(range(8, 10)))
    write('points-wide-to2.csv', points_wide(range(0, 2)))
    write('analog-wide.csv', analog_wide())
    write('analog-long.csv', analog_long())
    write('analog-raw-wide.csv', analog_wide(raw=True))
    write('analog-raw-long.csv', analog_long(raw=True))
    # --channels emg1,1
    write('analog-wide-select.csv', analog_wide(sel=[1, 0]))
    write('events.csv', events())
    for storage in ('int', 'float'):
        write('info-%s.txt' % storage, info_text(storage))
        write('info-%s.json' % storage, info_json(storage))
        write('params-%s.txt' % storage, params_text(storage))
        write('params-%s.json' % storage, params_json(storage))
    write('get-point-labels.txt', get_values('int', 'POINT', 'LABELS'))
    write('get-analog-scale.txt', get_values('int', 'ANALOG', 'SCALE'))
    write('get-event-times.txt', get_values('int', 'EVENT', 'TIMES'))
    write('get-point-rate.txt', get_values('int', 'POINT', 'RATE'))


if __name__ == '__main__':
    main()
