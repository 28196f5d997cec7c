#!/usr/bin/env python3
"""Call rewrites of the 1.0 API that a sed line cannot do (argument lists).

    tools/api/rewrite_calls.py FILE...

c3d_stream_read(s, first, n, points, np, channels, nc, xyz, residual, phys)
(the 0.x shorthand, ten arguments) becomes the one read call with its
output struct.  Run before rename-1.0.sed (which renames
c3d_stream_read_frames).  c3d_point_kind_name has no one-line
replacement: the compiler names each use (c3d_point_kind, then
c3d_kind_name).
"""
import re
import sys


def split_args(text, start):
    """Arguments of the call whose '(' is at text[start]; (args, end)."""
    depth, args, cur, i = 0, [], [], start
    while i < len(text):
        ch = text[i]
        if ch in '([{':
            depth += 1
            if depth > 1:
                cur.append(ch)
        elif ch in ')]}':
            depth -= 1
            if depth == 0:
                args.append(''.join(cur).strip())
                return args, i + 1
            cur.append(ch)
        elif ch == ',' and depth == 1:
            args.append(''.join(cur).strip())
            cur = []
        else:
            cur.append(ch)
        i += 1
    raise ValueError('unbalanced call')


def stream_out(xyz, residual, phys):
    fields = [(n, v) for n, v in (('xyz', xyz), ('residual', residual), ('analog_phys', phys))
              if v != 'NULL']
    if not fields:
        return '&(c3d_stream_out){0}'
    return '&(c3d_stream_out){' + ', '.join('.%s = %s' % f for f in fields) + '}'


def rewrite(text):
    out, pos = [], 0
    for m in re.finditer(r'\bc3d_stream_read\s*\(', text):
        if m.start() < pos:
            continue
        args, end = split_args(text, m.end() - 1)
        if len(args) != 10:
            continue
        out.append(text[pos:m.start()])
        out.append('c3d_stream_read_frames(' + ', '.join(args[:7]) + ', ' +
                   stream_out(*args[7:]) + ')')
        pos = end
    out.append(text[pos:])
    return ''.join(out)


for path in sys.argv[1:]:
    with open(path, encoding='utf-8') as f:
        old = f.read()
    new = rewrite(old)
    if new != old:
        with open(path, 'w', encoding='utf-8') as f:
            f.write(new)
        print('rewrote', path)
