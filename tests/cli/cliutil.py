"""What the c3dtool test scripts share: running the tool, the failure list
and the checks of the error-line contract (docs/cli.md: one line on stderr,
"c3dtool: FILE: message (offset N)" with status 1, a usage line with 2).
Imported by the scripts beside it (their own folder is on sys.path)."""
import re
import subprocess

FILE_ERROR = re.compile(r'^c3dtool: .+: .+ \(offset [0-9]+\)$')
USAGE_ERROR = re.compile(r'^c3dtool: [^\n]+$')

failures = []


def fail(msg):
    failures.append(msg)
    print('FAIL: ' + msg)


def run_bytes(tool, args, timeout=900):
    """(status, stdout bytes, stderr text)."""
    p = subprocess.run([tool] + args, stdout=subprocess.PIPE,
                       stderr=subprocess.PIPE, timeout=timeout)
    return p.returncode, p.stdout, p.stderr.decode('utf-8', 'replace')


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


def expect_error(tool, args, status, contains=None):
    """A failure with `status`, nothing on stdout and exactly one error line
    of the contract's form (a file error for 1, a usage error for 2),
    holding `contains` when given.  Returns stderr."""
    rc, out, err = run(tool, args)
    lines = err.split('\n')
    usage = status == 2
    ok = (rc == status and len(lines) == 2 and lines[1] == '' and out == '' and
          (USAGE_ERROR if usage else FILE_ERROR).match(lines[0]) is not None and
          not (usage and FILE_ERROR.match(lines[0])) and
          (contains is None or contains in lines[0]))
    if not ok:
        fail('c3dtool %s: wanted status %d and one error line%s; got status %d, '
             'stdout %r, stderr %r' % (' '.join(args), status,
                                       ' with %r' % contains if contains else '',
                                       rc, out[:200], err))
    return err


def samples_dir(configured):
    """The sample folder a test reads: C3D_SAMPLES from the environment when
    set (it overrides the configured one, as for every test), else the
    folder CMake configured."""
    import os
    return os.environ.get('C3D_SAMPLES') or configured
