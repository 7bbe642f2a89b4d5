"""scipy DOP853 on the orbit-like LTV model of crates/sim/tests/integrate_support/orbit_like.rs
(same formulas, transcribed), one orbit (7225.67 s), rtol 1e-10, atol 1e-14: the tolerances
and solver of issue 4's baseline. Records samples every 100 s, the work and the wall time.

Run: tests/oracles/.venv/bin/python tests/oracles/timeresp_orbit_scipy.py  (~1 min)
"""
import json
import math
import pathlib
import time

import numpy as np
import scipy
from scipy.integrate import solve_ivp

N = 9
PERIOD_S = 7225.67
ECC = 0.2


def w2_over_n02(t):
    n0 = 2.0 * math.pi / PERIOD_S
    m = n0 * t
    e = m + ECC * math.sin(m)
    for _ in range(8):
        e -= (e - ECC * math.sin(e) - m) / (1.0 - ECC * math.cos(e))
    nu = 2.0 * math.atan(math.sqrt((1.0 + ECC) / (1.0 - ECC)) * math.tan(e / 2.0))
    return (1.0 + ECC * math.cos(nu)) ** 3 / (1.0 - ECC * ECC) ** 3


d = np.zeros((N, N))
for k, (re, im) in enumerate([(-0.26, 3.25), (-0.01, 3.87), (-2.7e-4, 6e-4), (0.0, 8.696e-4)]):
    i = 2 * k
    d[i, i] = d[i + 1, i + 1] = re
    d[i, i + 1] = im
    d[i + 1, i] = -im
d[8, 8] = -25.76
T = np.array([[1.0 if i == j else 0.3 * math.sin(7 * i + 3 * j) for j in range(N)] for i in range(N)])
A0 = T @ d @ np.linalg.inv(T)
A0[0, 0] += -2.242e-3
G = np.array([[7.5e-7 * math.cos(i + 2 * j) for j in range(N)] for i in range(N)])
bias = np.zeros(N)
bias[0] = -1e-8
x0 = np.array([1e-3 * (1.0 + 0.1 * i) for i in range(N)])


def f(t, x):
    w = w2_over_n02(t)
    return (A0 + w * G) @ x + (1.0 + 3.0 * w) * bias


t_eval = np.arange(0.0, PERIOD_S, 100.0)
start = time.perf_counter()
sol = solve_ivp(f, (0.0, PERIOD_S), x0, method="DOP853", rtol=1e-10, atol=1e-14, t_eval=t_eval)
wall = time.perf_counter() - start
out = {
    "scipy_version": scipy.__version__,
    "t_end_s": PERIOD_S,
    "rtol": 1e-10,
    "atol": 1e-14,
    "nfev": int(sol.nfev),
    "wall_s": wall,
    "t_eval": t_eval.tolist(),
    "x": sol.y.T.tolist(),
}
pathlib.Path(__file__).with_suffix(".json").write_text(json.dumps(out) + "\n")
print(sol.message, sol.nfev, f"{wall:.1f} s")
