"""The module's arguments converted into what the CLI reads: JSON data and option values.

Every conversion is depth-bounded (at most MAX_DEPTH levels of lists and
dicts, so no RecursionError) and refuses with :class:`InputError`, naming the
argument and the place in it, what a formation file cannot say exactly:
NaN and infinities, numpy floats wider than a double, complex numbers,
containers that contain themselves, objects of any other type. What JSON can
say is passed on unchanged (numpy integers of any width become exact Python
integers, as the digits in a file would be), so the C++ parser applies the
CLI's rules and messages to it.
"""

import math
import os

try:
    import numpy as _np
except ImportError:  # pragma: no cover - an interpreter without numpy
    _np = None

from . import _core

InputError = _core.InputError

#: Nesting deeper than this is no formation or profile (the C++ parser refuses
#: files nested deeper than 32 levels with the same limit).
MAX_DEPTH = 32


def _where(name, path):
    where = name + "".join("[%d]" % k if isinstance(k, int) else ".%s" % k for k in path)
    return where[1:] if where.startswith(".") else where


def _numpy_kind(x):
    """The dtype kind of a numpy array or scalar, or None for anything else."""
    if _np is not None and isinstance(x, (_np.ndarray, _np.generic)):
        return x.dtype.kind
    return None


def to_json_data(x, name, source):
    """x as plain JSON data (dict with str keys, list, str, int, float, bool, None).

    ``name`` names the argument in messages (e.g. "target"), ``source`` what
    it is part of, as the parser's messages name it ("Formation", "profile").
    """
    path = []
    on_path = set()  # ids of the containers being converted (a container inside itself)

    def bad(what):
        where = _where(name, path)
        raise InputError("%s: %s%s" % (source, where + ": " if where else "", what))

    def too_deep():
        where = _where(name, path[:1] if not name else []) + ": " if name or path else ""
        raise InputError("%s: %snested deeper than %d levels: not a formation or profile" % (source, where, MAX_DEPTH))

    def enter(container):
        if len(path) >= MAX_DEPTH:
            too_deep()
        if id(container) in on_path:
            bad("contains itself")
        on_path.add(id(container))

    def items(pairs, container):
        enter(container)
        out = []
        for key, v in pairs:
            path.append(key)
            out.append(convert(v))
            path.pop()
        on_path.discard(id(container))
        return out

    def numpy_value(x):
        a = _np.asarray(x)
        kind = a.dtype.kind
        if kind == "O":  # objects: each converted as a Python value
            return convert(a.tolist()) if a.ndim else convert(a[()])
        if len(path) + a.ndim > MAX_DEPTH:
            too_deep()
        if kind == "f":
            if a.dtype.itemsize > 8:
                bad("numpy %s: wider than a double (convert it yourself: its values would be rounded)" % a.dtype)
            finite = _np.isfinite(a)
            if not finite.all():
                where = [int(k) for k in _np.argwhere(~finite)[0]] if a.ndim else []
                path.extend(where)
                bad("%r: must be a finite number (a formation file has no NaN or infinity)" % float(a[tuple(where)]))
            return a.tolist()
        if kind in "biuU":  # bool, integers (exact Python ints), str: as JSON says them
            return a.tolist()
        bad("a numpy array of %s: must hold numbers" % a.dtype)

    def convert(x):
        if x is None or type(x) in (bool, str):
            return x
        if isinstance(x, str):  # numpy.str_ and other subclasses
            return str(x)
        if _numpy_kind(x) is not None:
            return numpy_value(x)
        if isinstance(x, int):
            return int(x)
        if isinstance(x, float):
            if not math.isfinite(x):
                bad("%r: must be a finite number (a formation file has no NaN or infinity)" % x)
            return float(x)
        if isinstance(x, dict):
            for k in x:
                if not isinstance(k, str):
                    bad("key %r: must be a string" % (k,))
            return dict(zip(x.keys(), items(x.items(), x)))
        if isinstance(x, (list, tuple)):
            return items(enumerate(x), x)
        bad("a %s: must be a number, a string, a list or a dict" % type(x).__name__)

    return convert(x)


def real(name, x):
    """An option that is a number (None: the CLI's default), as a float."""
    if x is None:
        return None
    kind = _numpy_kind(x)
    if kind is not None:
        if getattr(x, "ndim", 0) != 0:
            raise InputError("%s: a numpy array of shape %s: must be a number" % (name, x.shape))
        if kind == "f" and x.dtype.itemsize > 8:
            raise InputError("%s: numpy %s: wider than a double (convert it yourself)" % (name, x.dtype))
        if kind not in "iuf":
            raise InputError("%s: numpy %s: must be a number" % (name, x.dtype))
        x = x.item()
    if isinstance(x, bool) or not isinstance(x, (int, float)):
        raise InputError("%s: %s: must be a number" % (name, _show(x)))
    try:
        return float(x)
    except OverflowError:
        raise InputError("%s: %d: out of the range of a double" % (name, x)) from None


def integer(name, x, lo, hi):
    """An option that is an integer in [lo, hi] (None: the CLI's default)."""
    if x is None:
        return None
    kind = _numpy_kind(x)
    if kind is not None:
        if getattr(x, "ndim", 0) != 0 or kind not in "iu":
            raise InputError("%s: %s: must be an integer" % (name, _show(x)))
        x = x.item()
    if isinstance(x, bool) or not isinstance(x, int):
        raise InputError("%s: %s: must be an integer" % (name, _show(x)))
    if not lo <= x <= hi:
        raise InputError("%s: %d: must be an integer in [%d, %d]" % (name, x, lo, hi))
    return int(x)


INT_RANGE = (-(2**31), 2**31 - 1)
UINT64_RANGE = (0, 2**64 - 1)


def text(name, x):
    """An option that is a string (a choice or a name)."""
    if not isinstance(x, str):
        raise InputError("%s: %s: must be a string" % (name, _show(x)))
    try:
        x.encode("utf-8")
    except UnicodeEncodeError:
        raise InputError("%s: not valid Unicode text" % name) from None
    if "\0" in x:
        raise InputError("%s: contains a NUL character" % name)
    return str(x)


def document(name, x):
    """The text of a file (str or bytes) as UTF-8 bytes, for the C++ parser."""
    if isinstance(x, (bytes, bytearray)):
        return bytes(x)
    if not isinstance(x, str):
        raise InputError("%s: %s: must be str or bytes" % (name, _show(x)))
    try:
        return x.encode("utf-8")
    except UnicodeEncodeError:
        raise InputError("%s: not valid Unicode text" % name) from None


def flag(name, x):
    """An option that is True or False."""
    if isinstance(x, bool) or (_np is not None and isinstance(x, _np.bool_)):
        return bool(x)
    raise InputError("%s: %s: must be True or False" % (name, _show(x)))


def path(name, x):
    """A file name (str, bytes or os.PathLike) as bytes, as the operating system spells it."""
    try:
        b = os.fsencode(x)
    except TypeError:
        raise InputError("%s: %s: must be a path (str, bytes or os.PathLike)" % (name, _show(x))) from None
    if b"\0" in b:
        raise InputError("%s: contains a NUL byte" % name)
    return b


def _show(x):
    """A short description of a bad argument, on one line."""
    if isinstance(x, (bool, int, float, str)) and len(repr(x)) <= 40:
        return repr(x)
    return "a " + type(x).__name__
