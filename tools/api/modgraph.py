#!/usr/bin/env python3
"""The library's module graph: which src/*.c calls a function another defines.

    modgraph.py SRCDIR            the edges, then any cycle; exit 1 on a cycle
    modgraph.py --dot SRCDIR      the graph in Graphviz dot

A module is one source file.  An edge A -> B says A calls a function
(internal c3d__ or public c3d_) defined in B.  Data flows one way: the graph
must have no cycle (docs/ARCHITECTURE.md).
"""
import pathlib
import re
import sys

CALL = re.compile(r'\b(c3d_\w+)\s*\(')
COMMENT = re.compile(r'/\*.*?\*/|//[^\n]*', re.S)
STRING = re.compile(r'"(?:\\.|[^"\\])*"')


def strip(text):
    return STRING.sub('""', COMMENT.sub(' ', text))


def definitions(files):
    owner = {}
    for path, text in files.items():
        for m in re.finditer(r'^[A-Za-z_][^\n;(]*?\b(c3d_\w+)\s*\([^;{]*\)\s*\{', text, re.M):
            if not m.group(0).startswith('static'):
                owner.setdefault(m.group(1), path)
    return owner


def graph(srcdir):
    files = {p.stem: strip(p.read_text(encoding='utf-8')) for p in sorted(pathlib.Path(srcdir).glob('*.c'))}
    owner = definitions(files)
    edges = {m: {} for m in files}
    for mod, text in files.items():
        for name in CALL.findall(text):
            target = owner.get(name)
            if target and target != mod:
                edges[mod].setdefault(target, set()).add(name)
    return edges


def cycles(edges):
    """Strongly connected components of more than one module (Tarjan)."""
    index, low, stack, on, out = {}, {}, [], set(), []
    counter = [0]

    def visit(v):
        index[v] = low[v] = counter[0]
        counter[0] += 1
        stack.append(v)
        on.add(v)
        for w in edges[v]:
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                out.append(sorted(comp))

    sys.setrecursionlimit(10000)
    for v in edges:
        if v not in index:
            visit(v)
    return out


def main(argv):
    dot = len(argv) == 3 and argv[1] == '--dot'
    if len(argv) != 2 and not dot:
        print(__doc__, file=sys.stderr)
        return 2
    edges = graph(argv[-1])
    if dot:
        print('digraph libc3d {')
        for a in sorted(edges):
            for b in sorted(edges[a]):
                print('  "%s" -> "%s";' % (a, b))
        print('}')
        return 0
    comps = cycles(edges)
    for comp in comps:
        print('FAIL: modules in a cycle: ' + ', '.join(comp))
        for a in comp:
            for b in sorted(edges[a]):
                if b in comp:
                    print('  %s -> %s: %s' % (a, b, ', '.join(sorted(edges[a][b]))))
    if comps:
        return 1
    n = sum(len(v) for v in edges.values())
    print('ok: %d modules, %d edges, no cycle' % (len(edges), n))
    return 0


if __name__ == '__main__':
    sys.exit(main(sys.argv))
