"""The paper's cube (section V) from Python: load, check, certify, simulate.

Run from the repository root, with the module built or installed:

    PYTHONPATH=build/apps/python python3 examples/python/certify_cube.py [figure.png]

With matplotlib installed it also plots ||delta(t)|| (log scale) and each
agent's distance to its target (saved to figure.png when given, else shown).
"""

import sys
from pathlib import Path

import numpy as np

import bearing_cert as bc

# %% Load the formation file (the same parser and checks as the CLI).
f = bc.Formation.load(Path(__file__).resolve().parents[1] / "cube.json")
print(f)

# %% Bearing rigidity, decided exactly, and the certified spectrum.
c = bc.check(f)
print("check:", c.verdict, "-", c.rigidity.reason)
print("lambda_d2(B*) =", c.lambda_d2)  # the estimate, then the certified enclosure

# %% Every hypothesis of Theorem 2, in interval arithmetic.
r = bc.certify(f)
print("certify:", r.verdict)
for name, cond in r.conditions.items():
    print("  %-14s %s" % (name, cond.verdict))
print("b = %g > b_min = %s: %s" % (r.gains.b, r.b_min, r.b_min.upper < r.gains.b))
print("peak input bound ||u|| <=", r.peak_input_bound)

# %% Simulate the law up to and past t0 + T; the trajectory is numpy arrays.
s = bc.simulate(f)
tr = s.trajectory
print("simulate:", s.status, "-", tr)
print("||delta(t0+T)|| = %.3g (from %.3g); measured peak ||u|| = %.6g <= bound %.6g"
      % (s.delta_final.value, s.delta0.value, s.peak_input.value, s.peak_input_bound.value))
print("judgements (measured, not certificates):", s.judgements())

# %% A plot, when matplotlib is there.
try:
    import matplotlib.pyplot as plt
except ImportError:
    plt = None
if plt is not None:
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(9, 3.5))
    before = np.array([ph == "s" for ph in tr.phase])
    ax1.semilogy(tr.t[before], tr.delta_norm[before])
    ax1.set_xlabel("t (s)")
    ax1.set_ylabel("||delta(t)||")
    dist = np.linalg.norm(tr.positions - f.target[None, :, :], axis=2)
    ax2.plot(tr.t, dist)
    ax2.axvline(f.gains["T"], color="grey", linestyle=":")
    ax2.set_xlabel("t (s)")
    ax2.set_ylabel("||p_i(t) - p*_i||")
    fig.suptitle("%s: certify %s" % (f.name.split(":")[0], r.verdict))
    fig.tight_layout()
    if len(sys.argv) > 1:
        fig.savefig(sys.argv[1])
        print("figure:", sys.argv[1])
    else:
        plt.show()
