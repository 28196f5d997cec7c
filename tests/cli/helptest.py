#!/usr/bin/env python3
"""Tests of c3dtool help, the man pages, bash completion and progress bars
(run by ctest; see CMakeLists.txt).

    helptest.py help       C3DTOOL
    helptest.py man        C3DTOOL MAN_DIR BUILD_DIR CMAKE WORK_DIR
    helptest.py completion C3DTOOL COMPLETION_SCRIPT WORK_DIR
    helptest.py progress   C3DTOOL WORK_DIR

help      : `c3dtool help [COMMAND]` prints exactly what --help prints.
man       : every command `c3dtool --help` lists has man/c3dtool-COMMAND.1,
            which names the command, its summary and every option its help
            names, and passes `man --warnings -l` (or groff -ww; the lint is
            skipped when neither is installed); `cmake --install` puts every
            page, c3dtool.1 and the completion script in place.  A page whose
            text differs from what man/mkman.py writes now is reported.
completion: the script sourced in bash, _c3dtool called with COMP_WORDS as
            bash would: commands, each command's options, option values,
            file names.  Skipped without bash.
progress  : piped stderr holds no progress byte; with stderr on a
            pseudo-terminal (pty) info and bench over several files, plot and
            convert of a large file draw a bar that ends at 100% (convert's
            copy still byte for byte); --quiet draws none.  The pty
            part is skipped when the pty module cannot open one.
"""

import os
import re
import select
import shutil
import subprocess
import sys
import time

failures = []
HERE = os.path.dirname(os.path.abspath(__file__))


def fail(msg):
    failures.append(msg)
    print('FAIL: ' + msg)


def run(args, timeout=300, **kw):
    p = subprocess.run(args, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                       timeout=timeout, **kw)
    return p.returncode, p.stdout.decode('utf-8', 'replace'), p.stderr.decode('utf-8', 'replace')


def commands(tool):
    rc, out, _ = run([tool, '--help'])
    names, on = [], False
    for line in out.split('\n'):
        if line.startswith('Commands:'):
            on = True
        elif on and re.match(r'^  [a-z]', line):
            names.append(line.split()[0])
        elif on:
            break
    if not names:
        fail('c3dtool --help lists no commands')
    return names


def help_options(tool, command):
    """Every option the command's help names."""
    _, out, _ = run([tool, command, '--help'])
    return sorted(set(m.group(2) for m in
                      re.finditer(r'(^|[\[\] (|,])(-o|--[a-z][a-z0-9-]*)', out, re.M)))


# ---- help -------------------------------------------------------------------

def test_help(tool):
    rc, main_help, err = run([tool, '--help'])
    rc2, out, err2 = run([tool, 'help'])
    if rc != 0 or rc2 != 0 or out != main_help or err or err2:
        fail('c3dtool help differs from c3dtool --help')
    for name in commands(tool):
        a = run([tool, 'help', name])
        b = run([tool, name, '--help'])
        if a != b or a[0] != 0 or not a[1].startswith('Usage: c3dtool ' + name):
            fail('c3dtool help %s != c3dtool %s --help' % (name, name))
    rc, out, err = run([tool, 'help', 'no-such-command'])
    if rc != 2 or out or not err.startswith('c3dtool: '):
        fail('c3dtool help no-such-command: status %d, stderr %r' % (rc, err))


# ---- man pages ------------------------------------------------------------------

def lint_command():
    if shutil.which('man') and shutil.which('groff'):
        return 'man'
    if shutil.which('groff'):
        return 'groff'
    return None


def lint(page, how):
    env = dict(os.environ, MANWIDTH='80', LC_ALL='C.UTF-8', MANPAGER='cat', PAGER='cat')
    if how == 'man':
        rc, out, err = run(['man', '--warnings', '-l', page], env=env)
    else:
        rc, out, err = run(['groff', '-ww', '-z', '-man', page], env=env)
    return rc, out, err


def unescape(roff_text):
    return roff_text.replace('\\-', '-').replace('\\e', '\\').replace('\\&', '')


def test_man(tool, man_dir, build, cmake, work):
    how = lint_command()
    if how is None:
        print('SKIP (man lint): neither man nor groff installed (apt-get install man-db)')
    names = commands(tool)
    for name in names:
        page = os.path.join(man_dir, 'c3dtool-%s.1' % name)
        if not os.path.exists(page):
            fail('no man page %s for command %s' % (page, name))
            continue
        with open(page, encoding='utf-8') as fh:
            text = unescape(fh.read())
        if not re.search(r'^\.TH C3DTOOL-%s 1 ' % re.escape(name.upper()), text, re.M):
            fail('%s: no .TH C3DTOOL-%s 1' % (page, name.upper()))
        if 'c3dtool-%s - ' % name not in text or 'c3dtool %s' % name not in text:
            fail('%s: NAME or SYNOPSIS does not name the command' % page)
        missing = [o for o in help_options(tool, name) if o not in text]
        if missing:
            fail('%s: options of `c3dtool %s --help` missing: %s' % (page, name, ' '.join(missing)))
        if how:
            rc, out, err = lint(page, how)
            rendered = how == 'groff' or 'DESCRIPTION' in out
            if rc != 0 or err.strip() or not rendered:
                fail('%s: %s lint: status %d: %s' % (page, how, rc, err.strip()[:500]))
    pages = sorted(n for n in os.listdir(man_dir) if re.match(r'^c3dtool-.*\.1$', n))
    extra = [p for p in pages if p[len('c3dtool-'):-2] not in names]
    if extra:
        fail('pages for no command: %r' % extra)
    # pages as the help gives them now: a help text changed since the pages
    # were written (synopsis or options drifted) fails until mkman.py is run
    rc, out, _ = run([sys.executable, os.path.join(man_dir, 'mkman.py'), '--check', tool, man_dir])
    if rc != 0:
        fail('man pages differ from --help (run man/mkman.py build/c3dtool): ' + out.strip())
    # cmake --install puts them in place
    prefix = os.path.join(work, 'prefix')
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    rc, out, err = run([cmake, '--install', build, '--prefix', prefix])
    if rc != 0:
        fail('cmake --install: %s' % err[-500:])
        return
    man1 = [os.path.join(prefix, d, 'man1') for d in ('share/man', 'man')]
    man1 = next((d for d in man1 if os.path.isdir(d)), None)
    if man1 is None:
        fail('cmake --install: no man1 directory under %s' % prefix)
        return
    for name in ['c3dtool.1'] + ['c3dtool-%s.1' % n for n in names]:
        if not os.path.isfile(os.path.join(man1, name)):
            fail('cmake --install: %s not installed in %s' % (name, man1))
    comp = os.path.join(prefix, 'share', 'bash-completion', 'completions', 'c3dtool')
    if not os.path.isfile(comp):
        fail('cmake --install: no %s' % comp)
    print('%d commands, %d pages, lint: %s' % (len(names), len(pages), how))


# ---- bash completion ---------------------------------------------------------

def complete(tool, script, words, cwd):
    """COMPREPLY of _c3dtool for the command line `words` (the last word is
    the one being completed)."""
    quoted = ' '.join("'%s'" % w.replace("'", "'\\''") for w in words)
    prog = ('source "$1"; COMP_WORDS=(%s); COMP_CWORD=%d; COMP_LINE="${COMP_WORDS[*]}"; '
            'COMP_POINT=${#COMP_LINE}; _c3dtool; printf "%%s\\n" "${COMPREPLY[@]}"'
            % (quoted, len(words) - 1))
    env = dict(os.environ, PATH=os.path.dirname(os.path.abspath(tool)) + os.pathsep +
               os.environ.get('PATH', ''))
    rc, out, err = run(['bash', '-c', prog, 'bash', script], cwd=cwd, env=env)
    if rc != 0:
        fail('completion of %r: status %d %s' % (words, rc, err))
    return [w for w in out.split('\n') if w]


def test_completion(tool, script, work):
    if not shutil.which('bash'):
        print('SKIP: no bash')
        sys.exit(77)
    os.makedirs(os.path.join(work, 'trials'), exist_ok=True)
    for n in ('walk.c3d', 'run.c3d', 'notes.txt'):
        open(os.path.join(work, n), 'w').close()
    names = commands(tool)
    got = complete(tool, script, ['c3dtool', ''], work)
    if sorted(set(names) - set(got)):
        fail('commands not completed: %r (got %r)' % (sorted(set(names) - set(got)), got))
    if 'help' not in got:
        fail('help not completed')
    got = complete(tool, script, ['c3dtool', 'pl'], work)
    want = sorted(n for n in names + ['help'] if n.startswith('pl'))
    if sorted(got) != want:
        fail('c3dtool pl<TAB>: %r, expected %r' % (got, want))
    got = complete(tool, script, ['c3dtool', 'help', 'ex'], work)
    if sorted(got) != sorted(n for n in names if n.startswith('ex')):
        fail('c3dtool help ex<TAB>: %r' % got)
    # each command's options: every one its help names
    for name in names:
        want = help_options(tool, name)
        got = complete(tool, script, ['c3dtool', name, 'walk.c3d', '-'], work)
        if sorted(set(want) - set(got)) or '--help' not in got:
            fail('c3dtool %s -<TAB>: missing %r (got %r)' % (name, sorted(set(want) - set(got)), got))
    got = complete(tool, script, ['c3dtool', 'plot', 'walk.c3d', '--f'], work)
    if sorted(got) != ['--forces', '--frames']:
        fail('c3dtool plot walk.c3d --f<TAB>: %r' % got)
    # option values
    for words, want in ((['c3dtool', 'points', 'walk.c3d', '--layout', ''], ['long', 'wide']),
                        (['c3dtool', 'convert', 'a', 'b', '--processor', 'm'], ['mips']),
                        (['c3dtool', 'convert', 'a', 'b', '--storage=f'], ['--storage=float']),
                        (['c3dtool', 'plot', 'walk.c3d', '--frames', ''], []),
                        (['c3dtool', 'export', 'a', 'b', '--format', ''],
                         ['csv', 'json', 'mat', 'mot', 'sto', 'trc']),
                        (['c3dtool', 'export', 'a', 'b', '--format=m'], ['--format=mat', '--format=mot']),
                        (['c3dtool', 'export', 'a', 'b', '--mat-version', ''], ['5', '7.3']),
                        (['c3dtool', 'export', 'a', 'b', '--units', ''], ['m', 'mm']),
                        (['c3dtool', 'synth', 'a', '--storage', ''], ['float', 'int']),
                        (['c3dtool', 'forces', 'walk.c3d', '--layout', ''], ['long', 'wide'])):
        got = complete(tool, script, words, work)
        if sorted(got) != want:
            fail('%s<TAB>: %r, expected %r' % (' '.join(words), got, want))
    # file names (and directories)
    got = complete(tool, script, ['c3dtool', 'info', ''], work)
    if not {'walk.c3d', 'run.c3d', 'notes.txt', 'trials/'} <= set(got):
        fail('c3dtool info <TAB>: %r' % got)
    got = complete(tool, script, ['c3dtool', 'plot', 'walk.c3d', '-o', 'r'], work)
    if got != ['run.c3d']:
        fail('c3dtool plot walk.c3d -o r<TAB>: %r' % got)
    got = complete(tool, script, ['c3dtool', 'info', 'tr'], work)
    if got != ['trials/']:
        fail('c3dtool info tr<TAB>: %r' % got)


# ---- progress bars ------------------------------------------------------------

def read_pty(master, proc, timeout=300):
    data = b''
    end = time.time() + timeout
    while time.time() < end:
        r, _, _ = select.select([master], [], [], 0.2)
        if r:
            try:
                chunk = os.read(master, 65536)
            except OSError:
                chunk = b''
            if not chunk and proc.poll() is not None:
                break
            data += chunk
        elif proc.poll() is not None:
            # drain what is left
            try:
                while select.select([master], [], [], 0.1)[0]:
                    chunk = os.read(master, 65536)
                    if not chunk:
                        break
                    data += chunk
            except OSError:
                pass
            break
    return data


def on_pty(args, cwd):
    """(status, stdout bytes, bytes written to a pty standing for stderr)."""
    import pty
    master, slave = pty.openpty()
    proc = subprocess.Popen(args, stdout=subprocess.PIPE, stderr=slave, cwd=cwd)
    os.close(slave)
    # stdout is read in a thread-free way: it is small
    data = read_pty(master, proc)
    out = proc.stdout.read()
    proc.wait()
    os.close(master)
    return proc.returncode, out, data


BAR = re.compile(rb'\r(\S+) \[([#-]{30})\] +(\d+)% ([^\r]*)')


def bars(data):
    return [(m.group(1).decode(), m.group(3).decode(), m.group(4).decode().strip())
            for m in BAR.finditer(data)]


def test_progress(tool, work):
    tool, work = os.path.abspath(tool), os.path.abspath(work)
    os.makedirs(work, exist_ok=True)
    files = []
    for k in range(6):
        path = os.path.join(work, 'small%d.c3d' % k)
        if run([tool, 'synth', path, '--frames', '50', '--points', '5', '--analog', '2',
                '--seed', str(k + 1)])[0] != 0:
            fail('synth failed')
            return
        files.append(path)
    big = os.path.join(work, 'big.c3d')
    # about 17 MB: above plot's 16 MiB progress threshold
    if run([tool, 'synth', big, '--frames', '10000', '--points', '40', '--analog', '40',
            '--samples', '10'])[0] != 0:
        fail('synth of the large file failed')
        return
    svg = os.path.join(work, 'big.svg')
    copy = os.path.join(work, 'copy.c3d')
    cases = [(['info'] + files, 'info', '6/6 files'),
             (['info'] + files + ['--jobs', '3'], 'info', '6/6 files'),
             (['bench'] + files + ['--repeat', '1', '--params-only'], 'bench', '6/6 files'),
             (['plot', big, '-o', svg, '--analog', '1'], 'plot', None),
             (['convert', big, copy], 'convert', None)]
    # piped: not one progress byte, with and without --quiet
    for args, _, _ in cases:
        for extra in ([], ['--quiet']):
            rc, out, err = run([tool] + args + extra)
            if rc != 0 or err:
                fail('c3dtool %s (piped): status %d, stderr %r' % (' '.join(args + extra), rc, err[:300]))
    piped = run([tool, 'info'] + files)[1]
    try:
        import pty  # noqa: F401
        master, slave = pty.openpty()
        os.close(master)
        os.close(slave)
    except (ImportError, OSError) as e:
        print('SKIP (pty part): %s' % e)
        return
    size = os.path.getsize(big)
    for args, label, final in cases:
        rc, out, data = on_pty([tool] + args, work)
        what = 'c3dtool %s on a pty' % ' '.join(args)
        if rc != 0:
            fail('%s: status %d, %r' % (what, rc, data[-300:]))
            continue
        got = bars(data)
        if not got:
            fail('%s: no progress bar in %r' % (what, data[:300]))
            continue
        if any(l != label for l, _, _ in got):
            fail('%s: bar labels %r' % (what, sorted(set(l for l, _, _ in got))))
        percents = [int(p) for _, p, _ in got]
        if percents != sorted(percents) or percents[-1] != 100:
            fail('%s: percentages %r do not rise to 100' % (what, percents))
        want = final or '%.1f/%.1f MB' % (size / 1e6, size / 1e6)
        if got[-1][2] != want:
            fail('%s: last bar says %r, expected %r' % (what, got[-1][2], want))
        # the bar is wiped at the end: the last bytes are blanks and \r
        if not re.search(rb'\r {20,}\r$', data.replace(b'\n', b'')):
            fail('%s: the bar is not erased at the end: %r' % (what, data[-100:]))
        if args[0] == 'info' and out.decode() != piped:
            fail('%s: stdout differs from the piped run' % what)
        if args[0] == 'convert':
            # read through the bar's c3d_io door: still a byte-for-byte copy
            with open(big, 'rb') as a, open(copy, 'rb') as b:
                if a.read() != b.read():
                    fail('%s: the copy differs from the input' % what)
            os.unlink(copy)
        rc, out, data = on_pty([tool] + args + ['--quiet'], work)
        if rc != 0 or data:
            fail('%s --quiet: status %d, terminal got %r' % (what, rc, data[:200]))
    # one small file: no bar (nothing long to show)
    rc, out, data = on_pty([tool, 'info', files[0]], work)
    if data:
        fail('info of one file on a pty drew %r' % data[:200])


def main(argv):
    if len(argv) == 3 and argv[1] == 'help':
        test_help(argv[2])
    elif len(argv) == 7 and argv[1] == 'man':
        test_man(*argv[2:])
    elif len(argv) == 5 and argv[1] == 'completion':
        test_completion(*argv[2:])
    elif len(argv) == 4 and argv[1] == 'progress':
        test_progress(*argv[2:])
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
