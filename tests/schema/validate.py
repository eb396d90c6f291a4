#!/usr/bin/env python3
"""Checks the output contract bearing-cert/1 (docs/schema/README.md).

Runs every subcommand with --json on the bundled examples and on hostile
inputs that still produce JSON, and checks each object:
  * it parses as strict JSON (no NaN, no Infinity);
  * it validates against docs/schema/<command>.json (JSON Schema 2020-12);
  * input_sha256 is the SHA-256 of the file's bytes, version is --version's;
  * no duration outside `timing` (no key naming seconds, elapsed, ms, clock);
  * seeds are exact decimal strings equal to their `_number` twins;
  * for `hardware` (run with the bundled robot profiles, examples/*.profile.json):
    profile.sha256, exit_status and certificate_sha256 match the profile file,
    the exit status and the printed object, and --out's ROS 2 file names them.
It also checks that the schemas reject objects that break the contract (so
this test can fail), the files `report` and `reproduce` write, that two
`report` runs on the same input write byte-identical certificate.json and
simulation.json, and that the README's JSON samples are what the commands
print now (README.md beside docs/).

usage: validate.py BEARING_CERT SCHEMA_DIR EXAMPLES_DIR HOSTILE_DIR [--quick]
"""
import copy
import glob
import hashlib
import json
import os
import re
import subprocess
import sys
import tempfile

import jsonschema

BIN, SCHEMA_DIR, EXAMPLES, HOSTILE = sys.argv[1:5]
QUICK = "--quick" in sys.argv[5:]
FAILURES = []
CHECKED = {"objects": 0}


def fail(what):
    FAILURES.append(what)
    print("FAIL: " + what, file=sys.stderr)


def load_schemas():
    schemas = {}
    for path in sorted(glob.glob(os.path.join(SCHEMA_DIR, "*.json"))):
        with open(path) as f:
            s = json.load(f)
        schemas[os.path.basename(path)[:-5]] = s
    return schemas


SCHEMAS = load_schemas()


def make_validator(name):
    """A Draft 2020-12 validator for SCHEMAS[name] resolving the sibling files."""
    schema = SCHEMAS[name]
    cls = jsonschema.Draft202012Validator
    cls.check_schema(schema)
    try:  # jsonschema >= 4.18
        from referencing import Registry, Resource

        registry = Registry().with_resources(
            [(s["$id"], Resource.from_contents(s)) for s in SCHEMAS.values()])
        return cls(schema, registry=registry)
    except ImportError:  # Debian 12's python3-jsonschema 4.10
        store = {s["$id"]: s for s in SCHEMAS.values()}
        resolver = jsonschema.RefResolver.from_schema(schema, store=store)
        return cls(schema, resolver=resolver)


VALIDATORS = {name: make_validator(name) for name in SCHEMAS if name != "common"}


def strict_parse(text, what):
    def reject(constant):
        raise ValueError("non-JSON constant " + constant)

    return json.loads(text, parse_constant=reject)


def sha256_of(path):
    with open(path, "rb") as f:
        return hashlib.sha256(f.read()).hexdigest()


VERSION = subprocess.run([BIN, "--version"], capture_output=True, text=True).stdout.split()[-1]

DURATION = re.compile(r"(seconds|elapsed|_ms$|_s$|per_s|clock|wall)")


def walk(x, path, visit):
    visit(path, x)
    if isinstance(x, dict):
        for k, v in x.items():
            walk(v, path + [k], visit)
    elif isinstance(x, list):
        for i, v in enumerate(x):
            walk(v, path + [i], visit)


def contract_errors(obj, schema_name):
    """Every way obj breaks the contract, as strings (empty: it keeps it)."""
    errors = []
    for e in sorted(VALIDATORS[schema_name].iter_errors(obj), key=lambda e: list(e.absolute_path)):
        errors.append("/".join(map(str, e.absolute_path)) + ": " + e.message[:300])

    def visit(path, x):
        if not isinstance(x, dict):
            return
        in_timing = "timing" in path
        for k, v in x.items():
            if not in_timing and k != "timing" and DURATION.search(k):
                errors.append("/".join(map(str, path + [k])) + ": a duration outside timing")
            if isinstance(k, str) and k.endswith("seed") and k + "_number" in x:
                if not isinstance(v, str) or int(v) != x[k + "_number"]:
                    errors.append("/".join(map(str, path + [k])) + ": seed string and number differ")

    walk(obj, [], visit)
    return errors


# The CLI objects that report wall-clock durations (under timing). Not
# `campaign`: its object is the same bytes for any threads and MPI processes
# (`campaign --sample-seed` is a simulate object, timed like it). `hardware`
# is timed when its trajectory route ran (its search, tubes and fixes).
TIMED = {"check", "design", "certify", "prove", "simulate", "reproduce"}


def check_object(obj, schema_name, what, input_path=None, timing=None):
    CHECKED["objects"] += 1
    for e in contract_errors(obj, schema_name):
        fail(what + ": " + e)
    if input_path is not None and obj.get("input_sha256") != sha256_of(input_path):
        fail(what + ": input_sha256 is not the SHA-256 of " + input_path)
    if obj.get("version") != VERSION:
        fail(what + ": version %r is not --version's %r" % (obj.get("version"), VERSION))
    if timing is None:
        timing = (obj.get("command") in TIMED or (obj.get("command") == "campaign" and "sample_seed" in obj)
                  or (obj.get("command") == "hardware" and obj.get("trajectory") is not None))
    if timing != ("timing" in obj):
        fail(what + (": no timing" if timing else ": has timing (must not)"))


def run(args, ok_codes=(0,), raw=None):
    """(object, what) of `bearing-cert ARGS`; raw (a dict), if given, gets the
    printed text under "stdout" and the exit status under "returncode"."""
    p = subprocess.run([BIN] + args, capture_output=True, text=True, timeout=900)
    what = "bearing-cert " + " ".join(args)
    if p.returncode not in ok_codes:
        fail("%s: exit %d (%s)" % (what, p.returncode, p.stderr.strip()[:300]))
        return None, what
    if raw is not None:
        raw.update(stdout=p.stdout, returncode=p.returncode)
    try:
        return strict_parse(p.stdout, what), what
    except ValueError as e:
        fail("%s: stdout is not one strict JSON object: %s" % (what, e))
        return None, what


def cli(command, path, extra=(), ok_codes=(0,), schema=None, raw=None):
    obj, what = run([command, path, "--json"] + list(extra), ok_codes, raw)
    if obj is not None:
        check_object(obj, schema or command, what, input_path=path)
        if obj.get("command") != command:
            fail(what + ": command is %r" % obj.get("command"))
    return obj


def self_test():
    """The schemas reject objects that break the contract."""
    cube = os.path.join(EXAMPLES, "cube.json")
    good, what = run(["certify", cube, "--json"])
    if good is None:
        return
    if contract_errors(good, "certify"):
        return  # reported by the main run

    def mutant(change):
        m = copy.deepcopy(good)
        change(m)
        return m

    def set_key(k, v):
        return lambda m: m.__setitem__(k, v)

    bad = {
        "the old key formation": set_key("formation", "x"),
        "a tri-state spelled yes": lambda m: m["claims"]["distance_above_gamma"].__setitem__("verdict", "yes"),
        "a bare number as a quantity": set_key("scale", 1.7),
        "a null value without a note": lambda m: m["b_min"].__setitem__("value", None),
        "a certified quantity without bounds": lambda m: m["scale"].pop("lower"),
        "no schema version": lambda m: m.pop("schema"),
        "another schema version": set_key("schema", "bearing-cert/2"),
        "no input_sha256": lambda m: m.pop("input_sha256"),
        "a short input_sha256": set_key("input_sha256", "abc"),
        "a duration outside timing": lambda m: m["rigidity"].__setitem__("seconds", 0.1),
        "a string in timing": lambda m: m["timing"].__setitem__("rigidity_s", "fast"),
        "an unknown top-level key": set_key("rigid", "verified"),
        "the wrong command": set_key("command", "design"),
    }
    for name, change in bad.items():
        if not contract_errors(mutant(change), "certify"):
            fail("self-test: the certify schema accepts " + name)
    sim, _ = run(["simulate", cube, "--json"])
    if sim is not None and not contract_errors(sim, "simulate"):
        for name, change in {
            "a judgement spelled undecided": lambda m: m["judgements"]["input_c1"].__setitem__("holds", "undecided"),
            "min_distance for a trajectory": lambda m: m.__setitem__("min_distance", m.pop("min_distance_measured")),
            "a measured quantity claiming certified": lambda m: m["delta0"].__setitem__("certified", True),
        }.items():
            if not contract_errors(mutant_of(sim, change), "simulate"):
                fail("self-test: the simulate schema accepts " + name)
    hw, _ = run(["hardware", os.path.join(EXAMPLES, "cube_leaders_near.json"), "--profile",
                 os.path.join(EXAMPLES, "quadrotor.profile.json"), "--no-validate", "--json"], ok_codes=(0, 1, 3))
    if hw is not None and not contract_errors(hw, "hardware"):
        for name, change in {
            "a requirement verdict spelled maybe": lambda m: m["requirements"][0].__setitem__("verdict", "maybe"),
            "an overall verdict spelled true": lambda m: m.__setitem__("certified", True),
            "a requirement side without its enclosure": lambda m: m["requirements"][-1]["lhs"].pop("upper"),
            "a wheel-speed bound for a single integrator":
                lambda m: m.__setitem__("peak_wheel_speed_bound", m.pop("peak_speed_bound")),
            "a short certificate_sha256": lambda m: m.__setitem__("certificate_sha256", "abc"),
            "an exit status of 2": lambda m: m.__setitem__("exit_status", 2),
            "a route spelled tube": lambda m: m["requirements"][-1].__setitem__("route", "tube"),
            "a requirement without its trajectory decision": lambda m: m["requirements"][-1].pop("trajectory"),
        }.items():
            if not contract_errors(mutant_of(hw, change), "hardware"):
                fail("self-test: the hardware schema accepts " + name)
    pr, _ = run(["prove", cube, "--json"], ok_codes=(0, 1, 3))
    if pr is not None and not contract_errors(pr, "prove"):
        other = "23" if pr["schedule"] == "3" else "3"
        for name, change in {
            "claims as an object": lambda m: m.__setitem__("claims", {c["name"]: c for c in m["claims"]}),
            "a claim of another name": lambda m: m["claims"][0].__setitem__("name", "distance_above_gamma"),
            "a claim verdict spelled true": lambda m: m["claims"][0].__setitem__("verdict", True),
            "three claims": lambda m: m["claims"].pop(),
            "the other schedule with the same basin and delta_at_T": lambda m: m.__setitem__("schedule", other),
            "p*' without retargeting": lambda m: m.__setitem__("target", "p*'"),
            "an uncertified enclosure with bounds":
                lambda m: m["min_distance"].update(certified=False, lower=0, upper=1, note="x"),
            "a tube row with three bounds": lambda m: m["tube"].append(
                {"s_lo": 0, "s_hi": 1, "t_lo": 0, "t_hi": 1, "delta_norm": [0, 1, 2], "min_distance": [0, 1],
                 "input_norm": [0, 1], "radius": 0, "delta_norm_centre": 0, "min_distance_centre": 1}),
            "a negative radius": lambda m: m.__setitem__("radius", -1),
            "a duration outside timing": lambda m: m.__setitem__("tube_seconds", 0.1),
            "no tube_s in timing": lambda m: m["timing"].pop("tube_s"),
            "the wrong command": lambda m: m.__setitem__("command", "certify"),
        }.items():
            if not contract_errors(mutant_of(pr, change), "prove"):
                fail("self-test: the prove schema accepts " + name)
    try:
        strict_parse('{"value": NaN}', "self-test")
        fail("self-test: NaN parsed")
    except ValueError:
        pass


def prove_exit_matches(obj, raw, path):
    """prove's exit status is its conclusion's: 0 verified, 1 refuted, 3 inconclusive."""
    if obj is None:
        return
    want = {"verified": 0, "refuted": 1, "inconclusive": 3}.get(obj.get("conclusion"))
    code = raw["returncode"]
    if code != want:
        fail("bearing-cert prove %s: exit %d, conclusion %r" % (path, code, obj.get("conclusion")))


def mutant_of(obj, change):
    m = copy.deepcopy(obj)
    change(m)
    return m


def check_seeds():
    """Seeds survive as exact strings, including 2^64 - 1."""
    cube = os.path.join(EXAMPLES, "cube.json")
    big = "18446744073709551615"
    obj = cli("campaign", cube, ["--samples", "2", "--seed", big, "--no-falsify", "--threads", "1"])
    if obj is None:
        return
    if obj.get("seed") != big:
        fail("campaign --seed %s: seed is %r" % (big, obj.get("seed")))
    worst = obj.get("worst_cases") or []
    if not worst:
        fail("campaign: no worst cases to reproduce")
        return
    seed = worst[0]["seed"]
    one = cli("campaign", cube, ["--sample-seed", seed])
    if one is not None and one.get("sample_seed") != seed:
        fail("campaign --sample-seed %s: sample_seed is %r" % (seed, one.get("sample_seed")))


def check_report(path, tmp):
    """report --json, the files it writes, and two runs giving the same certificate.json."""
    outs = []
    for k in (1, 2):
        out = os.path.join(tmp, "report-%s-%d" % (os.path.basename(path)[:-5], k))
        obj, what = run(["report", path, "--out", out, "--json"], ok_codes=(0, 1, 3))
        if obj is None:
            return
        check_object(obj, "report", what, input_path=path, timing=False)
        outs.append(out)
    cert = [open(os.path.join(o, "certificate.json"), "rb").read() for o in outs]
    if cert[0] != cert[1]:
        fail("report %s: two runs wrote different certificate.json" % path)
    sims = [open(os.path.join(o, "simulation.json"), "rb").read() for o in outs]
    if sims[0] != sims[1]:
        fail("report %s: two runs wrote different simulation.json" % path)
    c = strict_parse(cert[0].decode(), "certificate.json")
    check_object(c, "certify", "report %s: certificate.json" % path, input_path=path, timing=False)
    sim = strict_parse(open(os.path.join(outs[0], "simulation.json")).read(), "simulation.json")
    check_object(sim, "simulate", "report %s: simulation.json" % path, input_path=path, timing=False)
    # certificate.json is certify --json without timing, key for key.
    direct, _ = run(["certify", path, "--json"], ok_codes=(0, 1, 3))
    if direct is not None:
        direct.pop("timing", None)
        if direct != c:
            fail("report %s: certificate.json is not certify --json without timing" % path)


class _Token(str):
    """A JSON number exactly as it was printed."""


def compact_dump(x):
    """x, parsed with numbers kept as printed (_Token), dumped compactly with
    keys sorted as the C++ side (nlohmann::json::dump()) dumps it."""
    if isinstance(x, dict):
        return "{" + ",".join(json.dumps(k, ensure_ascii=False) + ":" + compact_dump(x[k]) for k in sorted(x)) + "}"
    if isinstance(x, list):
        return "[" + ",".join(compact_dump(v) for v in x) + "]"
    if isinstance(x, _Token):
        return str(x)
    return json.dumps(x, ensure_ascii=False)


ENVELOPE_KEYS = ("schema", "command", "version", "input_sha256", "timing", "notes")


def check_hardware(tmp):
    """hardware --json on formation/profile pairs, with the options that change
    the object's shape: each object against hardware.json, the profile's
    SHA-256, exit_status against the exit status, certificate_sha256 against
    the printed object, and the ROS 2 parameters file --out writes."""
    quad = os.path.join(EXAMPLES, "quadrotor.profile.json")
    mona = os.path.join(EXAMPLES, "mona.profile.json")
    near = os.path.join(EXAMPLES, "cube_leaders_near.json")
    six = os.path.join(EXAMPLES, "six_robots.json")
    cube = os.path.join(EXAMPLES, "cube.json")
    params = os.path.join(tmp, "hardware-params.yaml")
    no_validate = ["--no-validate"]
    validate = ["--runs", "4"] if QUICK else []  # --quick: four validation runs, once
    given = ["--a", "0.2", "--b", "600", "--h", "2", "--T-bar", "100"]
    cases = [
        (near, quad, validate),  # certified, single integrator, validated
        (six, mona, no_validate if QUICK else []),  # unicycle, infeasible: shortfalls and fixes
        (near, quad, no_validate + ["--no-trajectory"]),  # validation null (the tube is covered above)
        (near, quad, given + (no_validate if QUICK else []) + ["--no-trajectory"]),  # given gains: no search
        (cube, quad, no_validate),  # leaderless: theorem 2
        (near, quad, no_validate + ["--out", params, "--no-trajectory"]),  # ros2_params
        (six, mona, no_validate + ["--no-trajectory"]),  # trajectory null, condition route alone
    ]
    for path, profile, extra in cases:
        raw = {}
        obj = cli("hardware", path, ["--profile", profile] + extra, ok_codes=(0, 1, 3), raw=raw)
        if obj is None:
            continue
        what = "bearing-cert hardware %s --profile %s %s" % (path, profile, " ".join(extra))
        if (obj.get("profile") or {}).get("sha256") != sha256_of(profile):
            fail(what + ": profile.sha256 is not the SHA-256 of " + profile)
        if obj.get("exit_status") != raw["returncode"]:
            fail(what + ": exit_status %r, exit status %d" % (obj.get("exit_status"), raw["returncode"]))
        printed = json.loads(raw["stdout"], parse_float=_Token, parse_int=_Token)
        body = {k: v for k, v in printed.items() if k not in ENVELOPE_KEYS + ("certificate_sha256", "ros2_params")}
        if hashlib.sha256(compact_dump(body).encode()).hexdigest() != obj.get("certificate_sha256"):
            fail(what + ": certificate_sha256 is not the SHA-256 of the object's compact dump")
        if "--out" not in extra:
            if "ros2_params" in obj:
                fail(what + ": ros2_params without --out")
            continue
        if obj.get("ros2_params") != params or not os.path.isfile(params):
            fail(what + ": ros2_params is %r, not the file written" % obj.get("ros2_params"))
            continue
        with open(params) as f:
            yaml = f.read()
        for key, want in (("certificate_sha256", obj.get("certificate_sha256")),
                          ("formation_sha256", sha256_of(path)), ("profile_sha256", sha256_of(profile))):
            got = re.search(r"^\s*%s:\s*['\"]?([0-9a-f]{64})" % key, yaml, re.M)
            if not got or got.group(1) != want:
                fail("%s: %s: %s is not %s" % (what, params, key, want))


def readme_samples():
    """The README's ```json blocks, "..." abridgements removed; a string that
    ends in "..." is a prefix of the real one (marked with a trailing NUL)."""
    with open(os.path.join(SCHEMA_DIR, "..", "..", "README.md")) as f:
        text = f.read()
    out = []
    for block in re.findall(r"```json\n(.*?)```", text, re.S):
        block = re.sub(r",\s*\.\.\.\s*(?=[}\]])", "", block)
        block = re.sub(r'\.\.\."', lambda m: '\\u0000"', block)
        out.append(strict_parse(block, "README.md"))
    return out


def same_as_run(expected, actual, path, errors):
    """expected (a README sample) is a part of actual: same keys and strings,
    numbers within 1e-6 relative (rounding noise below 1e-9 only as small)."""
    where = "/".join(path)
    if isinstance(expected, dict):
        if not isinstance(actual, dict):
            errors.append(where + ": not an object")
            return
        for k, v in expected.items():
            if k not in actual:
                errors.append(where + "/" + k + ": no such key")
            elif "timing" not in path + [k]:
                same_as_run(v, actual[k], path + [k], errors)
    elif isinstance(expected, str) and expected.endswith("\0"):
        if not (isinstance(actual, str) and actual.startswith(expected[:-1])):
            errors.append("%s: %r does not start with %r" % (where, actual, expected[:-1]))
    elif isinstance(expected, bool) or expected is None or isinstance(expected, str):
        if expected != actual:
            errors.append("%s: README %r, run %r" % (where, expected, actual))
    elif isinstance(expected, (int, float)):
        if not isinstance(actual, (int, float)) or isinstance(actual, bool):
            errors.append("%s: README %r, run %r" % (where, expected, actual))
        elif abs(expected) < 1e-9:
            if abs(actual) >= 1e-9:
                errors.append("%s: README %r, run %r" % (where, expected, actual))
        elif abs(actual - expected) > 1e-6 * abs(expected):
            errors.append("%s: README %r, run %r" % (where, expected, actual))


def check_readme():
    """Every JSON sample in the README is (part of) what the command prints
    now: its `command` on the example its `input_sha256` names."""
    by_sha = {sha256_of(p): p for p in glob.glob(os.path.join(EXAMPLES, "*.json"))}
    samples = readme_samples()
    if not samples:
        fail("README.md: no JSON samples")
    for sample in samples:
        path = by_sha.get(sample.get("input_sha256"))
        if "command" not in sample or path is None:
            fail("README.md: a JSON sample without `command` and the `input_sha256` of a bundled example")
            continue
        obj = cli(sample["command"], path, ok_codes=(0, 1, 3))
        if obj is not None:
            errors = []
            same_as_run(sample, obj, [], errors)
            for e in errors:
                fail("README.md sample of %s %s: %s" % (sample["command"], path, e))


def check_reproduce(tmp):
    out = os.path.join(tmp, "reproduce")
    obj, what = run(["reproduce", "--out", out, "--examples", EXAMPLES, "--json"])
    if obj is None:
        return
    check_object(obj, "reproduce", what, timing=True)
    for inp in obj.get("inputs", []):
        if inp["sha256"] != sha256_of(inp["path"]):
            fail(what + ": inputs: wrong SHA-256 for " + inp["path"])
    written = strict_parse(open(os.path.join(out, "reproduce.json")).read(), "reproduce.json")
    check_object(written, "reproduce", "reproduce.json", timing=False)


def main():
    self_test()
    check_readme()
    # Formations; the robot profiles beside them are inputs of `hardware` only.
    examples = sorted(p for p in glob.glob(os.path.join(EXAMPLES, "*.json")) if not p.endswith(".profile.json"))
    if not examples:
        fail("no examples in " + EXAMPLES)
    with tempfile.TemporaryDirectory(prefix="bc-schema-") as tmp:
        for path in examples:
            cli("check", path)
            cli("design", path)
            cli("certify", path, ok_codes=(0, 1, 3))
            raw = {}
            prove_exit_matches(cli("prove", path, ok_codes=(0, 1, 3), raw=raw), raw, path)
            cli("simulate", path, ok_codes=(0, 1))
            cli("campaign", path, ["--samples", "3", "--falsify-evals", "10", "--threads", "1"], ok_codes=(0, 1))
            if not QUICK:
                cli("compare", path, ["--fractions", "0.5"])
        cube = os.path.join(EXAMPLES, "cube.json")
        six = os.path.join(EXAMPLES, "six_robots.json")
        # Options that change the shape of the objects.
        cli("certify", cube, ["--normalize"], ok_codes=(0, 1, 3))
        cli("certify", cube, ["--retarget"], ok_codes=(0, 1, 3))  # the "retarget" object
        cli("certify", cube, ["--spectrum-path", "sparse"], ok_codes=(0, 1, 3))
        cli("design", cube, ["--T-bar", "5", "--b", "0.01"])
        cli("certify", six, ["--h", "0.1"], ok_codes=(0, 1, 3))  # no finite peak bound
        # The trajectory certificate: a box of starts, both schedules, and as a section of certify.
        cli("prove", cube, ["--radius", "0.001"], ok_codes=(0, 1, 3))
        cli("prove", cube, ["--T-bar", "5"], ok_codes=(0, 1, 3))  # schedule (23)
        cli("prove", six, ["--radius", "0.001"], ok_codes=(0, 1, 3))
        cli("certify", cube, ["--trajectory"], ok_codes=(0, 1, 3))
        cli("certify", six, ["--trajectory", "--radius", "0.001"], ok_codes=(0, 1, 3))
        cli("simulate", cube, ["--out", os.path.join(tmp, "simulate-out")], ok_codes=(0, 1))  # a new directory
        cli("simulate", cube, ["--no-project", "--coordinates", "deviation", "--method", "dopri5"], ok_codes=(0, 1))
        cli("simulate", six, ["--b", "0.01"], ok_codes=(0, 1))
        # Hostile formations: each either fails as an input error with nothing
        # on stdout, or prints one object that keeps the contract.
        for path in sorted(glob.glob(os.path.join(HOSTILE, "*.json"))):
            for command in ("check", "certify", "prove"):
                p = subprocess.run([BIN, command, path, "--json"], capture_output=True, text=True, timeout=600)
                what = "bearing-cert %s %s --json" % (command, path)
                if p.returncode == 2:
                    if p.stdout:
                        fail(what + ": an input error printed on stdout")
                    continue
                if p.returncode not in (0, 1, 3):
                    fail("%s: exit %d (%s)" % (what, p.returncode, p.stderr.strip()[:300]))
                    continue
                try:
                    check_object(strict_parse(p.stdout, what), command, what, input_path=path)
                except ValueError as e:
                    fail("%s: not strict JSON: %s" % (what, e))
        check_seeds()
        check_hardware(tmp)
        check_report(cube, tmp)
        if not QUICK:
            check_report(os.path.join(EXAMPLES, "box_not_rigid.json"), tmp)
            check_reproduce(tmp)
    print("schema: %d objects checked, %d failures" % (CHECKED["objects"], len(FAILURES)))
    return 1 if FAILURES else 0


if __name__ == "__main__":
    sys.exit(main())
