"""Property-style sweep of the Python module's inputs (issue 21, "the Python module's inputs").

Seeded random hostile arguments: the formation's arrays disguised as numpy
arrays of many dtypes and shapes, tuples, numpy scalars and 0-d arrays
(the same values: the result must be the CLI's on the equivalent JSON file),
and broken ones — deep or self-referential nesting, NaN and infinities, huge
integers, wide or complex numpy floats, strings, bools, sets, wrong shapes,
option values of the wrong type — for which the call must raise
bearing_cert.InputError with a one-line message (the CLI's, when the JSON
file can say the same thing). Never another exception, never a crash.

A few seconds by default. BC_PY_SWEEP_SECONDS=600 sweeps for ten minutes;
BC_PY_SWEEP_SEED picks another sequence of cases (case k of seed s is the
same on every machine: a failure prints both to reproduce it).
"""

import json
import math
import os
import random
import subprocess
import time

import numpy as np
import pytest

import bearing_cert as bc

BIN = os.environ.get("BEARING_CERT_BIN", "")
SECONDS = float(os.environ.get("BC_PY_SWEEP_SECONDS", "3"))
SEED = int(os.environ.get("BC_PY_SWEEP_SEED", "1"))

needs_cli = pytest.mark.skipif(not BIN or not os.access(BIN, os.X_OK), reason="BEARING_CERT_BIN is not set")

# Formations whose coordinates are small dyadic numbers: exact in float16,
# float32 and float64, and integers where the disguise needs it.
BASES = [
    dict(name="square", dimension=2, target=[[0, 0], [2, 0], [2, 2], [0, 2]],
         edges=[[0, 1], [1, 2], [2, 3], [3, 0], [0, 2]],
         initial=[[0.125, -0.125], [2.0, 0.25], [1.875, 2.0], [0, 1.75]],
         gains={"a": 0.5, "b": 4, "h": 3, "T": 2}, gamma=0.25),
    dict(name="triangle-leaders", dimension=2, target=[[0, 0], [4, 0], [2, 3]], edges=[[0, 1], [1, 2], [2, 0]],
         leaders=[0, 1], initial=[[0, 0], [4, 0], [2.5, 2.75]], gains={"a": 1, "b": 2, "h": 2, "T": 4}, gamma=0.5),
    dict(name="tetrahedron", dimension=3, target=[[0, 0, 0], [4, 0, 0], [0, 4, 0], [0, 0, 4]],
         edges=[[0, 1], [0, 2], [0, 3], [1, 2], [1, 3], [2, 3]]),
]
ARRAYS = ("target", "initial", "edges", "leaders")


def is_int_array(v):
    return all(float(x).is_integer() for x in np.ravel(np.asarray(v, dtype=float)))


def disguise(rng, v, key):
    """The same JSON value in another Python or numpy form."""
    choice = rng.randrange(9)
    ints = is_int_array(v)
    if choice == 0:
        return tuple(tuple(row) if isinstance(row, list) else row for row in v)
    if choice == 1:
        return np.array(v, dtype=rng.choice([np.float64, np.float32, np.float16]))
    if choice == 2 and ints:
        unsigned = min(np.ravel(np.asarray(v, dtype=float))) >= 0
        dtype = rng.choice([np.int64, np.int32, np.int16] + ([np.uint64, np.uint8] if unsigned else [np.int8]))
        return np.array(v, dtype=dtype)
    if choice == 3:
        return np.array(v, dtype=object)
    if choice == 4:  # numpy scalars inside lists
        scalar = np.int64 if ints else np.float64
        return [[scalar(x) for x in row] if isinstance(row, list) else scalar(row) for row in v]
    if choice == 5:  # 0-d arrays inside lists
        return [[np.array(x) for x in row] if isinstance(row, list) else np.array(row) for row in v]
    if choice == 6 and key == "target" and len(v) > 1:  # a Fortran-ordered or strided view
        return np.asfortranarray(np.array(v, dtype=float))
    return v


def corrupt(rng, args, key):
    """Breaks args[key] (or makes it odd); returns (description, whether a JSON file can say it)."""
    v = args[key]
    kind = rng.randrange(16)
    if kind == 0:
        depth = rng.choice([33, 40, 1000, 100000])
        outer = inner = []
        for _ in range(depth - 1):
            inner.append([])
            inner = inner[0]
        args[key] = outer
        return "nested %d deep" % depth, False
    if kind == 1:
        a = [list(r) if isinstance(r, list) else r for r in v]
        a.append(a)
        args[key] = a
        return "contains itself", False
    if kind in (2, 3):
        bad = rng.choice([math.nan, math.inf, -math.inf, np.float32("nan"), np.float64("-inf")])
        a = np.array(v, dtype=float) if kind == 2 else [list(r) if isinstance(r, list) else r for r in v]
        if isinstance(a, np.ndarray):
            a.flat[rng.randrange(a.size)] = bad
        elif isinstance(a[0], list):
            a[rng.randrange(len(a))][0] = bad
        else:
            a[0] = bad
        args[key] = a
        return "non-finite %r" % (bad,), False
    if kind == 4:
        a = [list(r) if isinstance(r, list) else r for r in v]
        huge = rng.choice([10**400, -(10**400), 2**64, 2**64 + 1, 2**63, -(2**63) - 1])
        if isinstance(a[0], list):
            a[0][0] = huge
        else:
            a[0] = huge
        args[key] = a
        return "huge int %d digits" % len(str(huge)), True
    if kind == 5:
        wide = [t for t in (np.longdouble, np.complex128, np.complex64) if np.dtype(t).itemsize > 8]
        args[key] = np.array(v).astype(rng.choice(wide))
        return "dtype %s" % args[key].dtype, False
    if kind == 6:
        args[key] = rng.choice(["1", "", "x" * 1000, "\udcff", b"\x00\xff"])
        return "a string or bytes", isinstance(args[key], str) and "\udcff" not in args[key]
    if kind == 7:
        args[key] = rng.choice([True, False, None, 0, 1.5, -3])
        return "a scalar %r" % (args[key],), True
    if kind == 8:
        args[key] = rng.choice([{1, 2}, frozenset(), object(), (x for x in range(3)), 1j, Ellipsis, range(3)])
        return "a %s" % type(args[key]).__name__, False
    if kind == 9:  # a wrong shape
        a = np.array(v, dtype=float)
        args[key] = rng.choice([a.reshape(-1), a[..., None], np.array(1.0), a[:0], a[:, :1] if a.ndim == 2 else a])
        return "shape %s" % (np.shape(args[key]),), True
    if kind == 10:  # ragged rows
        a = [list(r) for r in v] if isinstance(v[0], list) else [[x] for x in v]
        a[-1] = a[-1] + [0]
        args[key] = a
        return "ragged", True
    if kind == 11:
        args[key] = {"rows": v}
        return "a dict", True
    if kind == 12:  # a string inside the rows
        a = [list(r) if isinstance(r, list) else r for r in v]
        if isinstance(a[0], list):
            a[0][-1] = "0"
        else:
            a[0] = "0"
        args[key] = a
        return "a string in a row", True
    if kind == 13:  # a numpy object array holding a bad object
        a = np.array(v, dtype=object)
        a.flat[0] = rng.choice([None, "x", [1, [2]], {"a": 1}, np.float64("nan")])
        args[key] = a
        return "object array holding %r" % (a.flat[0],), False
    if kind == 14:  # a dict key that is no string, inside gains
        args["gains"] = {rng.choice([1, None, (1,), 2.5]): 1}
        return "gains with a non-string key", False
    args[key] = np.array(v, dtype="U8")
    return "numpy strings", True


def json_file(tmp_path, doc, k):
    p = tmp_path / ("case%d.json" % k)
    p.write_text(json.dumps(doc, allow_nan=False))
    return str(p)


def cli(*args):
    p = subprocess.run([BIN, *args], capture_output=True, text=True, errors="replace", timeout=120)
    return p.stdout, p.stderr, p.returncode


def comparable(d):
    d = dict(d)
    for k in ("timing", "input_sha256"):
        d.pop(k, None)
    return d


def tail(msg):
    """A parser message without its source name ("Formation: ..." or "PATH: ...")."""
    return msg.split(": ", 1)[1] if ": " in msg else msg


OPTIONS = [  # (keyword, CLI flag, good values, bad values)
    ("a", "--a", [0.5, np.float32(0.5), np.array(0.5), np.float16(0.5), 1, np.int64(1)],
     ["0.5", True, np.array([0.5]), 10**400, 1j, None.__class__, [0.5]]),
    ("gamma", "--gamma", [0.25, np.float64(0.25), np.array(0.25, dtype=np.float32)],
     [b"0.25", np.bool_(True), np.array("0.25"), {"x": 1}]),
    ("spectrum_path", "--spectrum-path", ["dense", np.str_("sparse")], [3, None, b"dense", "\udcff", "a\0b"]),
]


BAD_VALUES = ["1", b"1", True, np.bool_(False), 2.5, math.nan, 10**400, -(2**70), 1j, [1], np.array([1, 2]),
              np.float64("inf"), np.longdouble(1) if np.dtype(np.longdouble).itemsize > 8 else "x", object(), "\udcff"]


def bad_call(rng, f):
    """A call of simulate, campaign or hardware with one option of the wrong type or out of range.

    Each is refused before any computation: the call must raise InputError with one line.
    """
    value = rng.choice(BAD_VALUES)
    calls = [
        lambda: bc.simulate(f, grid=value if not isinstance(value, float) else 2**40),
        lambda: bc.simulate(f, method=value),
        lambda: bc.simulate(f, project=value if not isinstance(value, (bool, np.bool_)) else "yes"),
        lambda: bc.campaign(f, samples=value if not isinstance(value, float) else 2**40),
        lambda: bc.campaign(f, seed=value if not isinstance(value, float) else -1),
        lambda: bc.campaign(f, sample_seed=value if not isinstance(value, float) else 2**64),
        lambda: bc.campaign(f, falsify=value if not isinstance(value, (bool, np.bool_)) else 1),
        lambda: bc.hardware(f, {"model": "unicycle", "T": value if not isinstance(value, str) else math.inf,
                                "max_wheel_speed": [value, {1: 2}]}),
        lambda: bc.hardware(f, "/nonexistent.profile.json", runs=value if not isinstance(value, float) else 0.5),
        lambda: bc.hardware(f, "/nonexistent.profile.json", node_name=value if not isinstance(value, str) else 7),
        lambda: bc.design(f, normalize=value if not isinstance(value, (bool, np.bool_)) else None),
    ]
    which = rng.randrange(len(calls))
    try:
        calls[which]()
    except bc.InputError as e:
        msg = str(e)
        assert msg and "\n" not in msg and "\r" not in msg, (which, value, msg)
        return
    except Exception as e:  # noqa: BLE001 - the property: nothing but InputError
        raise AssertionError("bad call %d with %r: %s: %s" % (which, value, type(e).__name__, e)) from e
    raise AssertionError("bad call %d with %r: accepted" % (which, value))


def plain(v):
    """The JSON value a disguised argument stands for."""
    return json.loads(json.dumps(v, allow_nan=False, default=lambda o: o.tolist()))


def run_case(k, tmp_path):
    rng = random.Random(SEED * 1_000_003 + k)
    base = json.loads(json.dumps(rng.choice(BASES)))
    args = {key: base[key] for key in ("target", "edges", "leaders", "initial", "gains", "gamma", "dimension", "name")
            if key in base}
    present = [key for key in ARRAYS if key in args]
    for key in present:
        if rng.random() < 0.6:
            args[key] = disguise(rng, args[key], key)
    if rng.random() < 0.3:
        args["dimension"] = rng.choice([np.int64(base["dimension"]), np.array(base["dimension"]), base["dimension"]])
    corrupted, sayable = None, True
    if rng.random() < 0.6:
        key = rng.choice(present)
        description, sayable = corrupt(rng, args, key)
        corrupted = (key, description)
    option = None
    if rng.random() < 0.4:
        name, flag, good, bad = rng.choice(OPTIONS)
        ok = rng.random() < 0.5
        option = (name, flag, rng.choice(good if ok else bad), ok)
    command = "certify" if "gains" in base or option and option[0] != "spectrum_path" else "check"
    what = "seed %d case %d: %s %s, corrupted %r, option %r" % (SEED, k, command, base["name"], corrupted, option)

    msg = result = None
    try:
        f = bc.Formation(**args)
        kwargs = {} if option is None else {option[0]: option[2]}
        result = (bc.check if command == "check" else bc.certify)(f, **kwargs)
        if rng.random() < 0.3:
            bad_call(rng, f)
    except bc.InputError as e:
        msg = str(e)
        assert msg and "\n" not in msg and "\r" not in msg, (what, msg)
    except Exception as e:  # noqa: BLE001 - the property: nothing but InputError
        raise AssertionError("%s: %s: %s" % (what, type(e).__name__, e)) from e

    if not sayable or (option is not None and not option[3]):
        assert msg is not None, "%s: accepted what no formation file or flag can say" % what
        return "refused"
    if not BIN:
        return "refused" if msg else "accepted"
    # The equivalent JSON file and flags: the CLI must agree.
    doc = {key: value for key, value in base.items() if key not in ARRAYS}
    for key in present:
        value = plain(args[key])
        if value is not None or key in ("target", "edges"):  # None: leaders, initial not given
            doc[key] = value
    flags = [] if option is None else [option[1], str(option[2].item() if hasattr(option[2], "item") else option[2])]
    out, err, rc = cli(command, json_file(tmp_path, doc, k), "--json", *flags)
    if rc == 2:
        prefix = "bearing-cert: error: "
        assert out == "" and err.startswith(prefix) and err.count("\n") == 1, (what, err)
        assert msg is not None, "%s: the CLI refuses (%s), the module accepts" % (what, err)
        assert tail(msg) == tail(err[len(prefix):-1]), (what, msg, err)
        return "refused as the CLI"
    assert msg is None, "%s: the CLI accepts (exit %d), the module refuses: %s" % (what, rc, msg)
    assert comparable(result.to_dict()) == comparable(json.loads(out)), what
    assert result.exit_code == rc, (what, result.exit_code, rc)
    return "same as the CLI"


def test_hostile_inputs_sweep(tmp_path):
    start = time.monotonic()
    seen = {}
    k = 0
    while k < 25 or time.monotonic() - start < SECONDS:
        outcome = run_case(k, tmp_path)
        seen[outcome] = seen.get(outcome, 0) + 1
        k += 1
    print("python hostile-input sweep: %d cases in %.1f s (seed %d): %s" % (k, time.monotonic() - start, SEED, seen))
    assert seen.get("refused", 0) > 0
    if BIN:
        assert seen.get("same as the CLI", 0) > 0 and seen.get("refused as the CLI", 0) > 0
