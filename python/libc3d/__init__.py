"""libc3d — C3D motion-capture files in Python, straight from the C library.

A thin binding of libc3d (``include/c3d.h``): every value comes from a
library call and every edit is one; this module only presents them
(numpy arrays, lists, named tuples).

>>> import libc3d
>>> with libc3d.open("trial.c3d") as f:
...     xyz = f.points            # float32 [frames, points, 3], no copy
...     fz = f.analog[:, f.analog_index("FZ1")]
...     scale = f.params["ANALOG:SCALE"]

Data arrays (``points``, ``residuals``, ``cameras``, ``point_word4``,
``analog``, ``analog_raw``) are read-only views of the handle's memory;
each keeps the file alive.  While any of them lives, edits raise
BufferError (an edit may move the data) and ``close()`` is deferred until
the last one goes.  Take ``.copy()`` to keep data past an edit.

Errors from the library raise :class:`C3DError` (``code``, ``name``,
``message``, ``offset``, ``param``).  The GIL is released while files are
read, decoded, saved and while forces are computed, so distinct files can
be processed from distinct threads.
"""

import collections
import errno as _errno
import os
import warnings as _warnings

import numpy as _np

from . import _libc3d

__all__ = [
    "open", "new", "File", "C3DError", "Event", "Diagnostic", "Finding", "Parameter",
    "Group", "Params", "Plate", "PlateBaseline", "IntAnalogPlan", "ChannelScaling",
    "C3D_VERSION", "strerror", "status_name", "diagnostic_name", "audit_name", "Pool", "catalogue",
    "filter", "fill_gaps", "FillReport", "detect_events", "GaitEvent", "C3DWarning",
    "C3DFileNotFoundError", "C3DIsADirectoryError", "C3DPermissionError", "C3DOSError",
]

C3D_VERSION = _libc3d.C3D_VERSION
__version__ = C3D_VERSION
strerror = _libc3d.strerror
status_name = _libc3d.status_name
diagnostic_name = _libc3d.diagnostic_name
audit_name = _libc3d.audit_name
# Pool(max_bytes=0): for many files opened in turn, open(..., pool=p) decodes
# into the arrays of files already freed (c3d_pool); p.stats() says how many
# blocks were reused.
Pool = _libc3d.Pool

# Status codes (c3d_status): OK, ERR_INVALID_ARG, ERR_IO, ... ERR_LINKED
for _name in dir(_libc3d):
    if _name == "OK" or _name.startswith("ERR_"):
        globals()[_name] = getattr(_libc3d, _name)
        __all__.append(_name)
del _name


class C3DError(_libc3d.C3DError):
    """A libc3d call failed.

    code       the c3d_status number (libc3d.ERR_TRUNCATED, ...)
    name       its name ("TRUNCATED", ...)
    message    the library's message
    offset     byte offset in the file the problem concerns, or None
    param      "GROUP:PARAMETER" involved, or ""
    call       what was being done (the path for an open, the method name...)
    sys_errno  the errno of a failed system call (c3d_error.sys_errno), or 0

    A file that cannot be opened (sys_errno set) raises a subclass that is
    also the matching OSError: C3DFileNotFoundError (FileNotFoundError),
    C3DIsADirectoryError (IsADirectoryError), C3DPermissionError
    (PermissionError) or C3DOSError (OSError), with errno, strerror and
    filename set.
    """

    def __new__(cls, code, message, offset=None, param="", call="", sys_errno=0):
        if cls is C3DError and sys_errno:
            cls = _SYSTEM_ERRORS.get(sys_errno, C3DOSError)
        return super().__new__(cls, code, message, offset, param, call)

    def __init__(self, code, message, offset=None, param="", call="", sys_errno=0):
        super().__init__(code, message, offset, param, call)
        self.code = code
        self.message = message
        self.offset = offset
        self.param = param
        self.call = call
        self.sys_errno = sys_errno
        if isinstance(self, OSError):
            self.errno = sys_errno
            self.strerror = os.strerror(sys_errno)
            self.filename = call

    @property
    def name(self):
        return _libc3d.status_name(self.code)

    def __str__(self):
        s = f"{self.call}: " if self.call else ""
        s += self.message
        if self.param:
            s += f" [{self.param}]"
        if self.offset is not None:
            s += f" (offset {self.offset})"
        return s

    def __reduce__(self):
        return (C3DError, (self.code, self.message, self.offset, self.param, self.call,
                           self.sys_errno))


class C3DOSError(C3DError, OSError):
    """A file that cannot be opened, for a reason of the system's."""


class C3DFileNotFoundError(C3DOSError, FileNotFoundError):
    """No such file (ENOENT)."""


class C3DIsADirectoryError(C3DOSError, IsADirectoryError):
    """The path is a folder (EISDIR)."""


class C3DPermissionError(C3DOSError, PermissionError):
    """Not allowed to read the file (EACCES, EPERM)."""


_SYSTEM_ERRORS = {
    _errno.ENOENT: C3DFileNotFoundError,
    _errno.EISDIR: C3DIsADirectoryError,
    _errno.EACCES: C3DPermissionError,
    _errno.EPERM: C3DPermissionError,
}


class C3DWarning(UserWarning):
    """A file the library had to repair: issued once per open, with the
    text of c3dtool's warning line: "FILE: N repairs: <the principal
    diagnostic> (c3dtool info FILE lists them)".  File.diagnostics lists
    them all; open(..., strict=True) refuses such a file."""


_libc3d._set_error_class(C3DError)

# ---------------------------------------------------------------------------
# Records
# ---------------------------------------------------------------------------

Event = collections.namedtuple(
    "Event", "source label context description subject time frame icon_id status")
Event.__doc__ = """An event (c3d_event).  source is 'header' (header block) or 'event'
(EVENT group); time in seconds; frame in the file's own numbering."""

Diagnostic = collections.namedtuple("Diagnostic", "code name offset message")
Diagnostic.__doc__ = "Something the reader tolerated (c3d_diagnostic)."

Finding = collections.namedtuple("Finding", "code name channel message values")
Finding.__doc__ = """An audit finding (c3d_finding): channel is 0-based or -1 for the
whole file; values maps value names to numbers."""

IntAnalogPlan = collections.namedtuple("IntAnalogPlan", "offset scale max_error exact")
IntAnalogPlan.__doc__ = "Per channel OFFSET/SCALE for integer analog (c3d_int_analog)."

ChannelScaling = collections.namedtuple(
    "ChannelScaling", "offset scale gen_scale factor label unit bits format format_declared")
ChannelScaling.__doc__ = "A channel's scaling (c3d_channel_scaling)."

PlateBaseline = collections.namedtuple("PlateBaseline", "frames force normal_force")
PlateBaseline.__doc__ = """A plate's baseline window (c3d_plate_baseline): frames (A, B) in the
file's numbering, force (3) in the lab in N and normal_force (N, along the
outward normal): what the plate reads there before any baseline."""

Plate = collections.namedtuple(
    "Plate", "type channels corners origin origin_repaired cal_matrix zero centre axes")
Plate.__doc__ = """A force plate model (c3d_plate): channels 0-based; corners (4, 3) in
the lab; axes (3, 3), axes[k] = plate axis k in the lab; cal_matrix (n, n)
or None."""

FillReport = collections.namedtuple("FillReport", "gaps gaps_filled frames_filled longest_left")
FillReport.__doc__ = """What File.fill_gaps did (c3d_fill_report): gaps found, gaps filled,
frames filled, frames of the longest gap left invalid (0: none)."""

_FILL_METHODS = {"spline": 0, "pattern": 1, "rigid": 2}

GaitEvent = collections.namedtuple("GaitEvent", "label context frame time plate")
GaitEvent.__doc__ = """A detected gait event (c3d_gait_event): label 'Foot Strike' or
'Foot Off', context 'Left', 'Right' or 'General', frame in the file's
numbering (fractional from forces), time in capture seconds ((frame - 1) /
point_rate), plate 1-based (0 from markers)."""

_ParamBase = collections.namedtuple(
    "Parameter", "group name type dimensions description locked offset group_id value")


class Parameter(_ParamBase):
    """A parameter: type 'char'|'byte'|'int16'|'float', dimensions as stored,
    value a numpy array of shape `dimensions` (Fortran order, as in the
    file) or, for char parameters, a list of str."""

    __slots__ = ()

    @property
    def full_name(self):
        """"GROUP:NAME"; "#ID:NAME" for a parameter whose group record is
        missing (as c3dtool names it)."""
        return f"{self.group}:{self.name}" if self.group else f"#{self.group_id}:{self.name}"


# ---------------------------------------------------------------------------
# Parameters
# ---------------------------------------------------------------------------

_TYPES = ("char", "byte", "int16", "float")


def _coerce_numbers(name, values, type_):
    """Numbers to the stored type with the rule of c3d_set_param_numbers:
    int16 takes -32768..65535 (above 32767: unsigned patterns), byte
    -128..255, both integers only; float any finite number."""
    v = _np.asarray(values, dtype=_np.float64)
    bad = None
    if type_ == "float":
        ok = _np.isfinite(v) & (_np.abs(v) <= float(_np.finfo(_np.float32).max))
        if not ok.all():
            bad = v[~ok][0]
        out = v.astype(_np.float32)
    else:
        lo, hi = (-32768.0, 65535.0) if type_ == "int16" else (-128.0, 255.0)
        ok = _np.isfinite(v) & (v == _np.floor(v)) & (v >= lo) & (v <= hi)
        if not ok.all():
            bad = v[~ok][0]
        iv = _np.where(ok, v, 0).astype(_np.int64)
        out = iv.astype(_np.uint16).view(_np.int16) if type_ == "int16" else iv.astype(_np.uint8)
    if bad is not None:
        raise C3DError(_libc3d.ERR_ENCODE, f"{bad!r} cannot be stored as {type_}", None, name,
                       "set_param")
    return out


def _infer_type(arr):
    k = arr.dtype.kind
    if k == "f":
        return "float"
    if k == "b" or arr.dtype == _np.uint8:
        return "byte"
    if k in "iu":
        return "int16"
    raise TypeError(f"cannot store a {arr.dtype} array as a parameter "
                    "(give numbers, a str or a list of str)")


class Group(collections.abc.Mapping):
    """A parameter group: ``g["SCALE"]`` is the value of GROUP:SCALE,
    ``g.parameter("SCALE")`` the whole Parameter."""

    def __init__(self, file, record):
        self._file = file
        self.name, self.id, self.description, self.locked, self.offset = record

    def _params(self):
        return [Parameter(*t) for t in self._file._group_params(self.name)]

    def parameter(self, name):
        t = self._file._param(f"{self.name}:{name}")
        if t is None:
            raise KeyError(f"{self.name}:{name}")
        return Parameter(*t)

    def __getitem__(self, name):
        return self.parameter(name).value

    def __setitem__(self, name, value):
        self._file.set_param(f"{self.name}:{name}", value)

    def __delitem__(self, name):
        self._file.remove_param(f"{self.name}:{name}")

    def __iter__(self):
        return iter([p.name for p in self._params()])

    def __len__(self):
        return len(self._params())

    def __contains__(self, name):
        return isinstance(name, str) and self._file._param(f"{self.name}:{name}") is not None

    def __repr__(self):
        return (f"<libc3d.Group {self.name} id={self.id} {'locked ' if self.locked else ''}"
                f"{self.description!r}: {', '.join(self)}>")


class Params(collections.abc.MutableMapping):
    """The parameter section.

    ``params["ANALOG:SCALE"]`` is a value (numpy array or list of str),
    ``params["ANALOG"]`` a Group, ``params.parameter("ANALOG:SCALE")`` a
    Parameter with type, dimensions, description and lock flag.
    Iteration gives "GROUP:NAME" for every parameter in file order
    ("#ID:NAME" for one whose group record is missing; such keys index
    and test membership like the others).
    Assigning sets a parameter (File.set_param), del removes a parameter
    or a group.  Lookups are case-insensitive; with duplicates the first
    match wins (see records() for all of them).
    """

    def __init__(self, file):
        self._file = file

    def _orphan(self, name):
        """The parameter a "#ID:NAME" key names: its group record is missing,
        so the library's GROUP:NAME lookup cannot find it."""
        gid, _, pname = name[1:].partition(":")
        try:
            gid = int(gid)
        except ValueError:
            return None
        for p in self._all():
            if not p.group and p.group_id == gid and p.name.upper() == pname.upper():
                return p
        return None

    def parameter(self, name):
        if isinstance(name, str) and name.startswith("#") and ":" in name:
            p = self._orphan(name)
            if p is None:
                raise KeyError(name)
            return p
        t = self._file._param(name) if isinstance(name, str) and ":" in name else None
        if t is None:
            raise KeyError(name)
        return Parameter(*t)

    def group(self, name):
        t = self._file._group(name) if isinstance(name, str) and ":" not in name else None
        if t is None:
            raise KeyError(name)
        return Group(self._file, t)

    def __getitem__(self, key):
        if isinstance(key, str) and ":" in key:
            return self.parameter(key).value
        return self.group(key)

    def __setitem__(self, key, value):
        self._file.set_param(key, value)

    def __delitem__(self, key):
        if ":" in key:
            self._file.remove_param(key)
        else:
            self._file.remove_group(key)

    def __contains__(self, key):
        if not isinstance(key, str):
            return False
        if key.startswith("#") and ":" in key:
            return self._orphan(key) is not None
        if ":" in key:
            return self._file._param(key) is not None
        return self._file._group(key) is not None

    def _all(self):
        f = self._file
        return [Parameter(*f._param_at(i)) for i in range(f._param_count())]

    def __iter__(self):
        return iter([p.full_name for p in self._all()])

    def __len__(self):
        return self._file._param_count()

    def groups(self):
        """Every group, in file order."""
        f = self._file
        return [Group(f, f._group_at(i)) for i in range(f._group_count())]

    def parameters(self):
        """Every parameter (duplicates and orphans included), in file order."""
        return self._all()

    def records(self):
        """Groups and parameters interleaved as stored in the file."""
        f = self._file
        return [Group(f, f._group_at(i)) if kind == "group" else Parameter(*f._param_at(i))
                for kind, i in f._records()]

    def __repr__(self):
        return f"<libc3d.Params: {len(self)} parameters in {self._file._group_count()} groups>"


# ---------------------------------------------------------------------------
# The file
# ---------------------------------------------------------------------------


class File(_libc3d.File):
    """An open C3D file (one c3d_file handle).  See the module docstring."""

    __slots__ = ()

    def __repr__(self):
        if self.closed:
            return "<libc3d.File (closed)>"
        return (f"<libc3d.File {self.processor} {self.storage}: {self.point_count} points, "
                f"{self.analog_count} channels, {self.frames} frames at {self.point_rate:g} Hz>")

    # ---- reading -----------------------------------------------------------

    @property
    def events(self):
        """Header events then EVENT group events (list of Event)."""
        return [Event(*t) for t in self._events()]

    def frame_times(self, base="capture"):
        """Seconds of each frame (float64, one per frame) in the time base of
        every c3dtool output: 'capture' (default; frame n at (n - 1) /
        point_rate, the base of EVENT:TIMES, so an event time finds its
        frame) or 'trial' (from the first frame).  c3d_time_origin."""
        origin = self._time_origin(base)
        with _np.errstate(divide="ignore", invalid="ignore"):  # rate 0: NaN
            return origin + _np.arange(self.frames) / self.point_rate

    def sample_times(self, base="capture"):
        """Seconds of each analog sample (float64, one per row of analog) in
        that base: the first frame's time + sample / analog_rate."""
        origin = self._time_origin(base)
        with _np.errstate(divide="ignore", invalid="ignore"):  # rate 0: NaN
            return origin + _np.arange(self.frames * self.samples_per_frame) / self.analog_rate

    def event_times(self, base="capture"):
        """Each event's time in that base (float64, in events order):
        EVENT:TIMES are capture times, header event times count from the
        first frame (c3d_event_time)."""
        return _np.array(self._event_times(base), dtype=_np.float64)

    @property
    def diagnostics(self):
        """What the reader tolerated (list of Diagnostic)."""
        return [Diagnostic(*t) for t in self._diagnostics()]

    @property
    def params(self):
        """The parameters (a Params mapping)."""
        return Params(self)

    def channel_scaling(self, channel):
        """c3d_analog_scaling of a channel (index or label)."""
        return ChannelScaling(**super().channel_scaling(channel))

    def audit(self):
        """Audit of the analog scaling (list of Finding)."""
        return [Finding(code, name, ch, msg, dict(vals))
                for code, name, ch, msg, vals in self._audit()]

    def plan_int_analog(self):
        """Per channel the OFFSET/SCALE for integer storage (list of IntAnalogPlan)."""
        return [IntAnalogPlan(*t) for t in self._plan_int_analog()]

    def plate(self, index):
        """Model of force plate `index` (0-based) as a Plate."""
        return Plate(**self._plate(index))

    @property
    def plates(self):
        """Every force plate model (C3DError if one cannot be modelled)."""
        return [self.plate(i) for i in range(self._plate_count())]

    def _zero_args(self, zero):
        """zero= as (c3d_zero_source, first index, last index)."""
        if zero is None:
            return _libc3d.ZERO_FILE, 0, 0
        if isinstance(zero, str):
            if zero != "auto":
                raise ValueError(f"zero must be None, 'auto' or (first, last), not {zero!r}")
            return _libc3d.ZERO_AUTO, 0, 0
        try:
            a, b = (int(v) for v in zero)
        except (TypeError, ValueError):
            raise ValueError(f"zero must be None, 'auto' or (first, last), not {zero!r}") from None
        first, last = self.first_frame, self.first_frame + self.frames - 1
        if not first <= a <= b <= last:
            raise ValueError(f"zero frames {a}:{b} are not within the file's frames "
                             f"{first}:{last}")
        return _libc3d.ZERO_FRAMES, a - first, b - first

    def plate_baseline(self, plate, *, zero=None, per_frame=False, cop_threshold=0.0):
        """The baseline window of a plate (c3d_plate_baseline): None when no
        baseline is removed, else PlateBaseline(frames=(A, B) in the file's
        numbering, force (3) lab N and normal_force: what the plate reads
        there before any baseline).  zero as in forces(); with 'auto' the
        window chosen."""
        flags = _libc3d.FORCES_POINT_RATE if per_frame else 0
        z = self._plate_baseline(plate, flags, float(cop_threshold), *self._zero_args(zero))
        if z is None:
            return None
        first, last, force, normal = z
        return PlateBaseline((self.first_frame + first, self.first_frame + last),
                             _np.array(force), normal)

    def forces(self, plate, *, si=False, baseline=True, per_frame=False, cop_threshold=0.0,
               first=0, count=None, zero=None):
        """Force, moments, centre of pressure and free moment of one plate in
        the lab frame (c3d_plate_forces), as a structured array with fields
        force (3), moment (3), moment_lab (3), cop (3), free_moment: one row
        per analog sample, or per frame with per_frame=True.  si: metres and
        N m; baseline=False ignores FORCE_PLATFORM:ZERO; cop_threshold in N
        (0: the library's 10 N).  zero: None (FORCE_PLATFORM:ZERO), 'auto'
        (the quietest unloaded window of >= 0.1 s) or (A, B), frames in the
        file's numbering; the file is not changed.  Without a baseline (ZERO
        absent or 0,0) a plate that reads more than the threshold while
        unloaded gives a warning."""
        flags = ((_libc3d.FORCES_SI if si else 0) |
                 (0 if baseline else _libc3d.FORCES_NO_BASELINE) |
                 (_libc3d.FORCES_POINT_RATE if per_frame else 0))
        source, zf, zl = self._zero_args(zero)
        if baseline and zero is None:
            self._warn_unbaselined(plate, float(cop_threshold))
        return self._forces(plate, flags, float(cop_threshold), first, count, source, zf, zl)

    def _warn_unbaselined(self, plate, threshold):
        """The warning of a file without a baseline whose unloaded plate
        reads more than the threshold (as c3dtool's)."""
        import warnings
        try:
            if self._plate_baseline(plate, 0, threshold) is not None:
                return
            z = self._plate_baseline(plate, 0, threshold, _libc3d.ZERO_AUTO)
        except C3DError:
            return
        if z is None or not abs(z[3]) > (threshold or 10.0):
            return
        a, b = self.first_frame + z[0], self.first_frame + z[1]
        warnings.warn(f"plate {plate + 1} reads {z[3]:.3g} N unloaded (frames {a}:{b}) and "
                      f"FORCE_PLATFORM:ZERO gives no baseline (see zero=)",
                      globals().get("C3DWarning", UserWarning), stacklevel=3)

    # ---- pandas ------------------------------------------------------------

    def points_frame(self, layout="wide"):
        """Points as a pandas DataFrame (copied).  wide: index frame, columns
        (label, x|y|z); long: frame, point (0-based), label, x, y, z,
        residual, cameras."""
        from . import _frames
        return _frames.points_frame(self, layout)

    def analog_frame(self, raw=False, layout="wide"):
        """Analog samples as a pandas DataFrame (copied).  wide: index sample,
        one column per channel label; long: sample, channel (0-based),
        label, value.  raw=True: the samples as stored."""
        from . import _frames
        return _frames.analog_frame(self, raw, layout)

    # ---- editing -----------------------------------------------------------

    def set_param(self, name, value, type=None, description=None):
        """Create or replace GROUP:NAME (the group is created when missing).

        value: a str (char, one string), a list of str (char array), or
        numbers (a scalar, a sequence or a numpy array of any shape: the
        array's shape becomes the dimensions, Fortran order).  type:
        'char', 'byte', 'int16' or 'float'; by default from the value
        (floats: float, uint8/bool: byte, other integers: int16).  Numbers
        that do not fit the type raise C3DError(ERR_ENCODE).  Layout
        parameters (POINT:USED, ...) raise C3DError(ERR_MANAGED)."""
        if type is not None and type not in _TYPES:
            raise ValueError(f"type must be one of {_TYPES}, not {type!r}")
        strings = isinstance(value, str) or (
            isinstance(value, (list, tuple)) and (
                (value and all(isinstance(v, str) for v in value)) or
                (not value and type == "char")))
        if strings or type == "char":
            if not strings:
                raise TypeError("a char parameter takes a str or a list of str")
            if isinstance(value, str):
                self._set_param_string(name, value)
            else:
                self._set_param_strings(name, list(value))
            if description is not None:
                self.set_description(name, description)
            return
        arr = _np.asarray(value)
        type_ = type or _infer_type(arr)
        if arr.ndim == 0 or (arr.ndim == 1 and arr.size != 1):
            self._set_param_numbers(name, type_, arr.astype(_np.float64).ravel().tolist())
            if description is not None:
                self.set_description(name, description)
        else:
            data = _coerce_numbers(name, arr, type_)
            self._set_param_raw(name, type_, list(arr.shape), data.tobytes(order="F"),
                                description)

    def rename_point(self, point, label):
        """The label of a point (index or label): c3d_set_point_label."""
        self.set_point_label(point, label)

    def rename_analog(self, channel, label):
        """The label of a channel (index or label): c3d_set_analog_label."""
        self.set_analog_label(channel, label)

    def rename(self, old, new):
        """Rename by label, as `c3dtool rename`: a label that names a point
        and a channel renames both; C3DError(ERR_NOT_FOUND) when it names
        neither."""
        found = False
        for lookup, setter in ((self.point_index, self.set_point_label),
                               (self.analog_index, self.set_analog_label)):
            try:
                i = lookup(old)
            except C3DError as e:
                if e.code != _libc3d.ERR_NOT_FOUND:
                    raise
                continue
            setter(i, new)
            found = True
        if not found:
            raise C3DError(_libc3d.ERR_NOT_FOUND, f"no point or channel labelled {old!r}",
                           None, "", "rename")

    def _indices(self, items, lookup, what):
        if items is None or (isinstance(items, str) and items == "all"):
            return None
        if isinstance(items, (str, int)):
            items = [items]
        out = []
        for it in items:
            if isinstance(it, str):
                i = lookup(it)
                if i < 0:
                    raise KeyError(f"no {what} {it!r}")
                out.append(i)
            else:
                out.append(int(it))
        return out

    def filter(self, cutoff, order=2, points=None, analog=None):
        """Zero-lag low-pass Butterworth in place (c3d_filter_points /
        c3d_filter_analog; docs/processing.md): cutoff in Hz of each pass of
        a design of `order` run forward and backward.  points / analog:
        labels or 0-based indices, or "all"; with neither given, every
        point.  Each valid run of a point is filtered on its own and gets
        residual 0; channels are filtered as physical values and written back
        as raw samples through their scaling."""
        if points is None and analog is None:
            points = "all"
        if points is not None:
            self._filter(False, self._indices(points, self.point_index, "point"), cutoff, order)
        if analog is not None:
            self._filter(True, self._indices(analog, self.analog_index, "channel"), cutoff, order)

    def fill_gaps(self, point, method="spline", max_gap=10, donor=None, segment=None):
        """Fill the gaps of one point in place (c3d_fill_gaps): method
        'spline', 'pattern' (donor: the marker whose motion it follows) or
        'rigid' (segment: at least three other markers of its segment);
        gaps longer than max_gap frames stay invalid.  Returns a
        FillReport."""
        if method not in _FILL_METHODS:
            raise ValueError("method must be 'spline', 'pattern' or 'rigid'")
        p = self._indices(point, self.point_index, "point")[0]
        d = 0 if donor is None else self._indices(donor, self.point_index, "point")[0]
        if method == "pattern" and donor is None:
            raise ValueError("method 'pattern' needs donor=")
        seg = None if segment is None else self._indices(segment, self.point_index, "point")
        if method == "rigid" and not seg:
            raise ValueError("method 'rigid' needs segment=")
        return FillReport(*self._fill_gaps(p, _FILL_METHODS[method], max_gap, d, seg))

    def detect_events(self, source=None, threshold=0.0, min_duration=0.0):
        """Foot strikes and foot offs found in the data (c3d_detect_gait_events;
        docs/processing.md): source 'forces' (default when the file has force
        plates) or 'markers' (Zeni et al. 2008).  A list of GaitEvent in
        time order; the file is not changed (add_event stores them)."""
        if source is None:
            source = "forces" if self.plate_count else "markers"
        if source not in ("forces", "markers"):
            raise ValueError("source must be 'forces' or 'markers'")
        sides = {"L": "Left", "R": "Right"}
        return [GaitEvent("Foot Strike" if strike else "Foot Off", sides.get(side, "General"),
                          frame, time, plate)
                for strike, side, frame, time, plate in
                self._detect_gait_events(source == "markers", float(threshold),
                                         float(min_duration))]

    def cut(self, first_frame, last_frame):
        """Keep frames first_frame..last_frame inclusive, in the file's own
        numbering (as `c3dtool cut --frames A:B`); c3d_cut_frames."""
        if last_frame < first_frame:
            raise ValueError("last_frame < first_frame")
        self.cut_frames(first_frame - self.first_frame, last_frame - first_frame + 1)


def open(source, *, params_only=False, strict=False, pool=None):
    """Open a C3D file: a path (str or os.PathLike), bytes-like data, or a
    binary file object (read whole).  params_only: header and parameters
    only (no data arrays); strict: refuse any deviation from the spec;
    pool: a Pool whose kept arrays the file decodes into (for many files
    opened in turn; the file's arrays go back to it when it is freed).
    Raises C3DError (FileNotFoundError, IsADirectoryError, PermissionError
    too when the path cannot be read); a file the library repaired issues
    one C3DWarning."""
    if isinstance(source, (bytes, bytearray, memoryview)):
        f, name = File._open_memory(source, params_only, strict, pool), "<memory>"
    elif hasattr(source, "read"):
        f = File._open_memory(source.read(), params_only, strict, pool)
        name = str(getattr(source, "name", "<memory>"))
    else:
        name = os.fspath(source)
        f = File._open_path(name, params_only, strict, pool)
        name = os.fsdecode(name)
    _warn_repairs(f, name)
    return f


def _warn_repairs(f, name):
    """The C3DWarning of a file with diagnostics (c3dtool's warning line)."""
    principal = f._diagnostic_principal()
    if principal is None:
        return
    diagnostics = f.diagnostics
    n = len(diagnostics)
    text = (f"{name}: {n} repair{'' if n == 1 else 's'}: {diagnostics[principal].message} "
            f"(c3dtool info {name} lists them)")
    _warnings.warn(text, C3DWarning, stacklevel=3)


def new(point_rate, samples_per_frame=0, *, processor=None, storage=None, gen_scale=0.0,
        point_units=None):
    """A new file with no points, channels or frames (c3d_new): processor
    'intel' (default), 'dec' or 'mips'; storage 'float' (default) or 'integer' ('int' is accepted);
    analog rate = point_rate x samples_per_frame; gen_scale 0: 1.0;
    point_units None: 'mm'."""
    return File._new(point_rate, samples_per_frame, processor, storage, gen_scale, point_units)


def catalogue(path, tables=None):
    """The catalogue made by ``c3dtool index`` (docs/catalogue.md) as a dict
    {table: pandas.DataFrame}; tables: a subset of its table names (default
    all: trials, points, channels, events, plates, diagnostics,
    parameters).  Needs pandas."""
    from . import _catalogue
    return _catalogue.catalogue(path, _catalogue.TABLES if tables is None else tuple(tables))


def filter(x, rate, cutoff, order=2):
    """x (1-D, or 2-D: each column) low-pass filtered by the library's
    zero-lag Butterworth (c3d_filtfilt): a new float64 array.  The numbers
    of SciPy's filtfilt(*butter(order, cutoff / (rate / 2)), x) (odd padding
    of 3 (order + 1) samples); x must be finite.  ValueError for a cut-off
    at or above Nyquist."""
    a = _np.asarray(x, dtype=_np.float64)
    if a.ndim == 1:
        return _libc3d.filtfilt(a, float(rate), float(cutoff), int(order))
    if a.ndim == 2:
        return _np.column_stack([_libc3d.filtfilt(_np.ascontiguousarray(a[:, k]), float(rate),
                                                  float(cutoff), int(order))
                                 for k in range(a.shape[1])]) if a.shape[1] else a.copy()
    raise ValueError("filter wants a 1-D or 2-D array")


def fill_gaps(file, point, method="spline", max_gap=10, donor=None, segment=None):
    """File.fill_gaps(point, ...) of an open file (edits it; returns a
    FillReport)."""
    return file.fill_gaps(point, method=method, max_gap=max_gap, donor=donor, segment=segment)


def detect_events(file, source=None, threshold=0.0, min_duration=0.0):
    """File.detect_events(...) of an open file: a list of GaitEvent."""
    return file.detect_events(source=source, threshold=threshold, min_duration=min_duration)
