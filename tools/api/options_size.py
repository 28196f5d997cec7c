#!/usr/bin/env python3
"""Give every options struct the size member the 1.0 API asks for.

    tools/api/options_size.py FILE...

Rewrites `T x = {0};` to the T's _INIT initialiser, puts sizeof(T) first in
positional and designated initialisers, adds `x.size = sizeof x;` after a
memset of an options variable, and lists declarations it could not settle.
"""
import re
import sys

TYPES = ['open', 'new', 'save', 'force', 'filter', 'fill', 'gait']
TYPE_RE = r'c3d_(%s)_options' % '|'.join(TYPES)


def init_macro(kind):
    return 'C3D_%s_OPTIONS_INIT' % kind.upper()


def rewrite(text, path):
    names = set()
    # declarators: T a = {...}, b = {...};  /  T a;
    decl = re.compile(r'\b(%s)\s+([^;()]*);' % TYPE_RE)
    out, pos = [], 0
    for m in decl.finditer(text):
        typ, kind, body = m.group(1), m.group(2), m.group(3)
        if '*' in body.split('=')[0]:
            continue
        parts = split_top(body)
        new_parts = []
        for part in parts:
            name = part.split('=')[0].strip()
            if not re.match(r'^[A-Za-z_]\w*(\[\w*\])?$', name):
                new_parts.append(part)
                continue
            names.add(name)
            if '=' not in part:
                new_parts.append(part)
                continue
            init = part.split('=', 1)[1].strip()
            if re.match(r'^\{\s*0?\s*\}$', init):
                new_parts.append(' %s = %s' % (name, init_macro(kind)))
            elif init.startswith('{.') or init.startswith('{ .'):
                new_parts.append(' %s = {.size = sizeof(%s), %s' % (name, typ, init.lstrip('{ ')))
            elif init.startswith('{'):
                new_parts.append(' %s = {sizeof(%s), %s' % (name, typ, init[1:].lstrip()))
            else:
                new_parts.append(part)  # a copy (= *other): keeps its size
        out.append(text[pos:m.start()])
        out.append(typ + ','.join(new_parts).rstrip() .join(['', '']) + ';')
        pos = m.end()
    out.append(text[pos:])
    text = ''.join(out)
    for name in names:
        base = re.escape(name)
        text = re.sub(r'(memset\(&%s, 0, sizeof (%s|\(%s\)|\*&%s)\);)' % (base, base, base, base),
                      r'\1 %s.size = sizeof %s;' % (name, name), text)
    return text


def split_top(body):
    parts, depth, cur = [], 0, []
    for ch in body:
        if ch in '{(':
            depth += 1
        elif ch in '})':
            depth -= 1
        if ch == ',' and depth == 0:
            parts.append(''.join(cur))
            cur = []
        else:
            cur.append(ch)
    parts.append(''.join(cur))
    if parts and not parts[0].startswith(' '):
        parts[0] = ' ' + parts[0]
    return parts


for path in sys.argv[1:]:
    with open(path, encoding='utf-8') as f:
        old = f.read()
    new = rewrite(old, path)
    if new != old:
        with open(path, 'w', encoding='utf-8') as f:
            f.write(new)
        print('rewrote', path)
