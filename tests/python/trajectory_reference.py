#!/usr/bin/env python3
"""The trajectory certificate against a 60-digit reference integration (issue 19 §4).

For each formation, `bearing-cert prove FILE --json` gives a tube: rows
{s_lo, s_hi, delta_norm, min_distance, input_norm} that must hold for the
exact closed loop over each step [s_lo, s_hi] of s = ln mu, and the certified
values min_distance and delta_at_T. This script integrates the closed loop

    dp/ds = c(s) F(p),  c(s) = a H e^{-s/h}/h + b,  H = T (3) or T_bar (23),

from the file's p0 (the doubles the CLI reads, converted exactly) with the
TEXTBOOK feedback F_i = -sum_j (g*_ij - g_ij (g_ij^T g*_ij)) computed from the
positions: independent of the kernel of lib/control_law.h. The arithmetic is
binary fixed point on Python integers (2^-200, about 60 digits; sqrt by isqrt,
e^x by mpmath at 70 digits), the integrator Gragg-Bulirsch-Stoer extrapolation
(order up to 2*COLUMNS) with its error estimate held below 1e-30 ||delta0||,
so the reference is exact to far more digits than any band is wide.

Checks, at every tube row's s_hi (rows up to --s-check when given):
||delta(s_hi)|| (against p*), the minimum distance and ||u(s_hi)|| = k(s) ||F|| lie in the
row's bands; the certified min_distance's lower end is below every reference
minimum; delta_at_T (under (23)) contains ||delta(t0+T)||; a verified
collision_avoided has the reference minimum >= gamma.

Usage: trajectory_reference.py BEARING_CERT_BIN EXAMPLES_DIR
Exit 0 when every check passes, 1 with one line per violation otherwise.
"""

import json
import math
import os
import random
import subprocess
import sys
import tempfile
import time

import mpmath

mpmath.mp.dps = 70
P = 200  # fixed point: an integer x stands for x / 2^P
ONE = 1 << P
REF_TOL = mpmath.mpf("1e-30")
COLUMNS = 12  # GBS columns: step numbers 2, 4, ..., 2*COLUMNS


def fx(x):
    """The exact fixed-point value of a double or an mpf (rounded at 2^-200)."""
    return int(mpmath.nint(mpmath.mpf(x) * ONE))


def to_mpf(x):
    return mpmath.mpf(x) / ONE


def mul(a, b):
    return (a * b) >> P


def div(a, b):
    return (a << P) // b


def sqrt_fx(a):
    return math.isqrt(a << P)


class ClosedLoop:
    """The closed loop of one formation in fixed point, state = positions of the movers."""

    def __init__(self, f):
        self.d = f["dimension"]
        self.n = len(f["target"])
        self.target = [fx(float(x)) for row in f["target"] for x in row]
        self.p0 = [fx(float(x)) for row in f["initial"] for x in row]
        self.edges = [tuple(e) for e in f["edges"]]
        leaders = set(f.get("leaders", []))
        self.moves = [i not in leaders for i in range(self.n)]
        self.leaderless = not leaders
        g = f["gains"]
        self.a, self.b, self.h, self.T = (mpmath.mpf(float(g[k])) for k in ("a", "b", "h", "T"))
        self.T_bar = mpmath.mpf(float(g["T_bar"])) if "T_bar" in g else None
        self.H = self.T_bar if self.T_bar is not None else self.T
        self.gamma = float(f["gamma"])
        d = self.d
        self.gstar = []
        for i, j in self.edges:
            e = [self.target[j * d + c] - self.target[i * d + c] for c in range(d)]
            nrm = sqrt_fx(sum(mul(x, x) for x in e))
            self.gstar.append([div(x, nrm) for x in e])
        self._c_cache = {}

    def c_of_s(self, s):
        """c(s) = a H e^{-s/h}/h + b in fixed point (s in fixed point)."""
        v = self._c_cache.get(s)
        if v is None:
            v = fx(self.a * self.H * mpmath.exp(-to_mpf(s) / self.h) / self.h + self.b)
            if len(self._c_cache) > 100000:
                self._c_cache.clear()
            self._c_cache[s] = v
        return v

    def feedback(self, p):
        """F_i = -sum_j (g*_ij - g_ij (g_ij^T g*_ij)) at positions p; leaders 0."""
        d = self.d
        F = [0] * (self.n * d)
        moves = self.moves
        for (i, j), gs in zip(self.edges, self.gstar):
            e = [p[j * d + c] - p[i * d + c] for c in range(d)]
            nrm = math.isqrt(sum(x * x for x in e))  # = ||e|| in fixed point (the 2^P of x*x cancels the root's)
            g = [(x << P) // nrm for x in e]
            dot = sum(x * y for x, y in zip(g, gs)) >> P
            for c in range(d):
                term = gs[c] - ((g[c] * dot) >> P)
                if moves[i]:
                    F[i * d + c] -= term
                if moves[j]:
                    F[j * d + c] += term
        return F

    def rhs(self, s, p):
        c = self.c_of_s(s)
        return [mul(c, v) for v in self.feedback(p)]


def midpoint(sys_, s0, y0, H, n):
    """Gragg's modified midpoint rule with n (even) substeps and the smoothing step."""
    h = H // n  # exact: H is a multiple of every step number
    z0 = list(y0)
    f0 = sys_.rhs(s0, z0)
    z1 = [a + mul(h, b) for a, b in zip(z0, f0)]
    for m in range(1, n):
        fm = sys_.rhs(s0 + m * h, z1)
        z0, z1 = z1, [a + 2 * mul(h, b) for a, b in zip(z0, fm)]
    fn = sys_.rhs(s0 + n * h, z1)
    return [(a + b + mul(h, c)) // 2 for a, b, c in zip(z1, z0, fn)], n * h


def gbs_step(sys_, s0, y0, H, tol):
    """One extrapolated step over [s0, s0+H'] with H' = H rounded to a multiple of
    every step number's lcm; returns (y, H', error estimate) or None when the
    tableau does not converge to tol."""
    ns = [2 * (k + 1) for k in range(COLUMNS)]
    lcm = 1
    for n in ns:
        lcm = lcm * n // math.gcd(lcm, n)
    H = (H // lcm) * lcm
    if H <= 0:
        raise RuntimeError("step underflow")
    rows = []
    for k, n in enumerate(ns):
        y, _ = midpoint(sys_, s0, y0, H, n)
        row = [y]
        for j in range(1, k + 1):
            num, den = ns[k] ** 2, ns[k - j] ** 2
            prev, prevrow = row[j - 1], rows[k - 1][j - 1]
            row.append([a + (a - b) * den // (num - den) for a, b in zip(prev, prevrow)])
        rows.append(row)
        if k >= 3:
            err = max(abs(a - b) for a, b in zip(row[k], row[k - 1]))
            if err <= tol:
                return row[k], H, k
    return None


def integrate(sys_, s0, y0, s1, tol, h_guess):
    """y(s1) from y(s0) (fixed point), by GBS steps with halving; returns (y, next step guess)."""
    s, y = s0, list(y0)
    H = h_guess
    while s < s1:
        step = min(H, s1 - s)
        out = gbs_step(sys_, s, y, step, tol)
        if out is None:
            H = step // 2
            continue
        y, used, k = out
        s += used
        H = 2 * step if k < 7 else (step if k < 10 else step * 2 // 3)
        if s1 - s < ONE >> 60:  # the remainder of the rounding to the lcm: an Euler step of 2^-60 at most
            f = sys_.rhs(s, y)
            y = [a + mul(s1 - s, b) for a, b in zip(y, f)]
            s = s1
    return y, H


def norm(v):
    return math.sqrt(sum(float(to_mpf(x)) ** 2 for x in v)) if v else 0.0


def norm_mp(v):
    return mpmath.sqrt(sum(to_mpf(x) ** 2 for x in v))


def min_distance(sys_, p):
    d = sys_.d
    best = None
    for i in range(sys_.n):
        for j in range(i + 1, sys_.n):
            v = mpmath.sqrt(sum(to_mpf(p[j * d + c] - p[i * d + c]) ** 2 for c in range(d)))
            best = v if best is None or v < best else best
    return best


def retargeted_target(sys_):
    """p*' = pbar0 + (s0/s*)(p* - pbar*), the target at p0's centroid and scale."""
    d, n = sys_.d, sys_.n
    t = [to_mpf(x) for x in sys_.target]
    p = [to_mpf(x) for x in sys_.p0]
    ct = [sum(t[i * d + c] for i in range(n)) / n for c in range(d)]
    cp = [sum(p[i * d + c] for i in range(n)) / n for c in range(d)]
    st = mpmath.sqrt(sum((t[i * d + c] - ct[c]) ** 2 for i in range(n) for c in range(d)) / n)
    sp = mpmath.sqrt(sum((p[i * d + c] - cp[c]) ** 2 for i in range(n) for c in range(d)) / n)
    return [fx(cp[q % d] + sp / st * (t[q] - ct[q % d])) for q in range(d * n)]


def contains(band, x, rel=1e-30):
    lo, hi = float(band[0]), float(band[1])
    slack = rel * abs(float(x)) + 1e-300
    return lo - slack <= float(x) <= hi + slack


def check(binary, path, label, s_check=None, extra=()):
    """Runs prove on `path`, integrates the reference along its rows; returns the violations."""
    bad = []
    with open(path) as fh:
        f = json.load(fh)
    out = subprocess.run([binary, "prove", path, "--json", *extra], capture_output=True, text=True, timeout=300)
    if out.returncode not in (0, 1, 3):
        return [f"{label}: prove exited {out.returncode}: {out.stderr.strip()}"]
    cert = json.loads(out.stdout)
    sys_ = ClosedLoop(f)
    # The rows' delta_norm is against p*; delta_at_T against the convergence
    # target (p*' when retargeted).
    target = retargeted_target(sys_) if cert.get("retargeted") else sys_.target
    y = list(sys_.p0)
    delta0 = norm_mp([a - b for a, b in zip(y, sys_.target)])
    tol = max(1, fx(REF_TOL * delta0))
    s = 0
    H = ONE // 4
    rows = cert.get("tube", [])
    ref_min = min_distance(sys_, y)
    checked = 0
    sT = fx(-sys_.h * mpmath.log(1 - sys_.T / sys_.T_bar)) if sys_.T_bar is not None else None
    delta_T = None  # ||delta'(t0+T)||, taken on the way (the last row's s_hi may round above s_T)
    for row in rows:
        s_hi = float(row["s_hi"])
        if s_check is not None and s_hi > s_check:
            break
        if fx(s_hi) < s:
            bad.append(f"{label}: rows not ordered in s at s_hi = {s_hi}")
            break
        if sT is not None and delta_T is None and s <= sT <= fx(s_hi):
            y, H = integrate(sys_, s, y, sT, tol, H)
            s = sT
            delta_T = norm_mp([a - b for a, b in zip(y, target)])
        y, H = integrate(sys_, s, y, fx(s_hi), tol, H)
        s = fx(s_hi)
        dn = norm_mp([a - b for a, b in zip(y, sys_.target)])
        md = min_distance(sys_, y)
        ref_min = min(ref_min, md)
        F = sys_.feedback(y)
        k = sys_.a + sys_.b * sys_.h / sys_.H * mpmath.exp(to_mpf(s) / sys_.h)
        un = k * norm_mp(F)
        for key, val in (("delta_norm", dn), ("min_distance", md), ("input_norm", un)):
            if key in row and not contains(row[key], val):
                bad.append(f"{label}: {key} at s_hi = {s_hi!r}: reference {mpmath.nstr(val, 20)}, "
                           f"certified {row[key]}")
        checked += 1
    done = s_check is None or (rows and float(rows[-1]["s_hi"]) <= s_check)
    md_cert = cert.get("min_distance") or {}
    if md_cert.get("certified") and not float(md_cert["lower"]) <= ref_min * (1 + 1e-30):
        bad.append(f"{label}: certified min_distance lower end {md_cert['lower']} above the reference "
                   f"{mpmath.nstr(ref_min, 20)}")
    claims = {c["name"]: c["verdict"] for c in cert.get("claims", [])}
    if claims.get("collision_avoided") == "verified" and ref_min < sys_.gamma:
        bad.append(f"{label}: collision_avoided verified, reference min distance {mpmath.nstr(ref_min, 20)} "
                   f"< gamma {sys_.gamma}")
    dT = cert.get("delta_at_T") or {}
    if sT is not None and dT.get("certified") and done:
        if delta_T is None and sT >= s:
            y, H = integrate(sys_, s, y, sT, tol, H)
            delta_T = norm_mp([a - b for a, b in zip(y, target)])
        if delta_T is None:
            bad.append(f"{label}: the rows end before t0+T, delta_at_T not checked")
        elif not contains([dT["lower"], dT["upper"]], delta_T):
            bad.append(f"{label}: delta_at_T [{dT['lower']}, {dT['upper']}] misses the reference "
                       f"{mpmath.nstr(delta_T, 20)}")
        else:
            print(f"  {label}: ||delta'(t0+T)|| = {mpmath.nstr(delta_T, 15)} in [{dT['lower']}, {dT['upper']}]")
    print(f"  {label}: {checked} of {len(rows)} rows checked, reference min distance {mpmath.nstr(ref_min, 12)}, "
          f"claims {claims}")
    return bad


def random_formation(rng, d, n, leaders, hardware):
    """A rigid-looking random formation: points on a grid, complete graph, a dyadic start near the target."""
    pts = set()
    while len(pts) < n:
        pts.add(tuple(rng.randint(-4, 4) for _ in range(d)))
    target = [list(map(float, p)) for p in sorted(pts)]
    edges = [[i, j] for i in range(n) for j in range(i + 1, n)]
    lead = list(range(leaders))
    initial = [[x + (0 if i in lead else rng.randint(-8, 8) / 64.0) for x in row] for i, row in enumerate(target)]
    gains = {"a": rng.choice([0.25, 0.5, 1.0]), "b": rng.choice([0.5, 1.0, 2.0]), "h": rng.choice([1, 2, 3]),
             "T": rng.choice([2.0, 5.0])}
    if hardware:
        gains["T_bar"] = gains["T"] * 1.0625
    f = {"name": f"random {d}D n={n} leaders={leaders}", "dimension": d, "target": target, "edges": edges,
         "initial": initial, "gains": gains, "gamma": 0.25}
    if lead:
        f["leaders"] = lead
    return f


def main():
    if len(sys.argv) != 3:
        print(__doc__.strip().splitlines()[-2], file=sys.stderr)
        return 2
    binary, examples = sys.argv[1], sys.argv[2]
    start = time.time()
    bad = []
    bad += check(binary, os.path.join(examples, "six_robots.json"), "six_robots")
    bad += check(binary, os.path.join(examples, "cube.json"), "cube")
    # p0 is a start of its own box: its path lies in the bands of the box's tube.
    bad += check(binary, os.path.join(examples, "six_robots.json"), "six_robots --radius 1e-3",
                 extra=("--radius", "1e-3"))
    rng = random.Random(19)
    with tempfile.TemporaryDirectory() as tmp:
        # The cube between the sharp thresholds (b = 0.18): a longer tube to the basin.
        with open(os.path.join(examples, "cube.json")) as fh:
            cube = json.load(fh)
        cube["gains"]["b"] = 0.18
        path = os.path.join(tmp, "cube_b018.json")
        with open(path, "w") as fh:
            json.dump(cube, fh)
        bad += check(binary, path, "cube b = 0.18")
        for k, (d, n, leaders, hw) in enumerate([(2, 4, 2, True), (3, 4, 0, False), (2, 5, 0, True)]):
            f = random_formation(rng, d, n, leaders, hw)
            path = os.path.join(tmp, f"random{k}.json")
            with open(path, "w") as fh:
                json.dump(f, fh)
            bad += check(binary, path, f["name"])
    for b in bad:
        print(b)
    print(f"trajectory_reference: {len(bad)} violation(s) in {time.time() - start:.1f} s")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
