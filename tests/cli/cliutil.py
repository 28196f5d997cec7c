"""What the c3dtool test scripts share: running the tool, the failure list
and the checks of the error-line contract (docs/cli.md: one line on stderr,
"c3dtool: FILE: message (offset N)" with status 1, a usage line with 2).
Imported by the scripts beside it (their own folder is on sys.path)."""
import json
import re
import os as _os
import subprocess
import sys as _sys

_sys.path.insert(0, _os.path.join(_os.path.dirname(_os.path.abspath(__file__)), '..', 'golden'))
import make_golden as _golden  # noqa: E402  (cli_number_text in Python)

FILE_ERROR = re.compile(r'^c3dtool: .+: .+ \(offset [0-9]+\)$')
# An error no byte of the file locates (a path the system cannot open, a
# name that is not there, an empty selection): no offset.
PLAIN_ERROR = re.compile(r'^c3dtool: .+: .+$')
NO_SUCH_FILE = 'cannot open: No such file or directory'
USAGE_ERROR = re.compile(r'^c3dtool: [^\n]+$')
# The warning line of a file the library repaired (docs/cli.md).
WARNING = re.compile(r'^c3dtool: (.+): warning: ([0-9]+) repairs?: (.+) '
                     r'\(c3dtool info (.+) lists them\)$')

failures = []
_diagnostics = {}


def diagnostic_count(tool, path):
    """How many diagnostics `info --json` lists for path (None: unreadable)."""
    key = (tool, path)
    if key not in _diagnostics:
        p = subprocess.run([tool, 'info', '--json', '--no-warnings', path],
                           stdout=subprocess.PIPE, stderr=subprocess.PIPE, timeout=900)
        try:
            _diagnostics[key] = (len(json.loads(p.stdout)['diagnostics'])
                                 if p.returncode == 0 else None)
        except ValueError:
            _diagnostics[key] = None
    return _diagnostics[key]


def is_repair_warning(tool, line):
    """line is the warning line of a file that has diagnostics, with a count
    no larger than info's (a params-only open sees no data diagnostic); a
    warning about a clean file is not."""
    m = WARNING.match(line)
    if m is None or m.group(1) != m.group(4):
        return False
    n = diagnostic_count(tool, m.group(1))
    return n is not None and 1 <= int(m.group(2)) <= n


def strip_repair_warnings(tool, err):
    """stderr without the warning lines of repaired files (the tests of
    other things run on sample files, many of which have diagnostics)."""
    if 'warning: ' not in err:
        return err
    lines = err.split('\n')
    return '\n'.join(l for l in lines if not is_repair_warning(tool, l))


def fail(msg):
    failures.append(msg)
    print('FAIL: ' + msg)


def run_bytes(tool, args, timeout=900):
    """(status, stdout bytes, stderr text)."""
    p = subprocess.run([tool] + args, stdout=subprocess.PIPE,
                       stderr=subprocess.PIPE, timeout=timeout)
    return p.returncode, p.stdout, strip_repair_warnings(
        tool, p.stderr.decode('utf-8', 'replace'))


def run(tool, args, timeout=900):
    """(status, stdout text, stderr text)."""
    rc, out, err = run_bytes(tool, args, timeout)
    return rc, out.decode('utf-8', 'replace'), err


def expect_ok(tool, args):
    """stdout of a run that must succeed with nothing on stderr."""
    rc, out, err = run(tool, args)
    if rc != 0 or err:
        fail('c3dtool %s: status %d, stderr %r' % (' '.join(args), rc, err))
    return out


def expect_silent(tool, args):
    """True when the run succeeded printing nothing at all."""
    rc, out, err = run(tool, args)
    if rc != 0 or err or out:
        fail('c3dtool %s: status %d, stdout %r, stderr %r' % (
            ' '.join(args), rc, out[:200], err))
        return False
    return True


def expect_error(tool, args, status, contains=None, offset=True):
    """A failure with `status`, nothing on stdout and exactly one error line
    of the contract's form (a file error for 1, with an offset unless
    `offset` is False, a usage error for 2), holding `contains` when
    given.  Returns stderr."""
    rc, out, err = run(tool, args)
    lines = err.split('\n')
    usage = status == 2
    form = USAGE_ERROR if usage else FILE_ERROR if offset else PLAIN_ERROR
    ok = (rc == status and len(lines) == 2 and lines[1] == '' and out == '' and
          form.match(lines[0]) is not None and
          (usage or offset or not FILE_ERROR.match(lines[0])) and
          not (usage and FILE_ERROR.match(lines[0])) and
          (contains is None or contains in lines[0]))
    if not ok:
        fail('c3dtool %s: wanted status %d and one error line%s; got status %d, '
             'stdout %r, stderr %r' % (' '.join(args), status,
                                       ' with %r' % contains if contains else '',
                                       rc, out[:200], err))
    return err


def number(v):
    """c3dtool's number text (tools/format.c, cli_number_text): the one
    Python copy of the rule is make_golden.g9, which the golden files are
    written with."""
    return _golden.g9(v)


def sample_files(folder):
    """Every .c3d file under folder, sorted: the one walk of the sample
    folder the CLI tests share.  C3D_SAMPLE_STRIDE=n (set for sanitizer
    builds, where the library's own tests already walk every sample) keeps
    every n-th file, always the first."""
    import os
    paths = sorted(os.path.join(r, n) for r, _, names in os.walk(folder)
                   for n in names if n.lower().endswith('.c3d'))
    stride = int(os.environ.get('C3D_SAMPLE_STRIDE') or 1)
    return paths[::max(stride, 1)]


def samples_dir(configured):
    """The sample folder a test reads: C3D_SAMPLES from the environment when
    set (it overrides the configured one, as for every test), else the
    folder CMake configured."""
    import os
    return os.environ.get('C3D_SAMPLES') or configured
