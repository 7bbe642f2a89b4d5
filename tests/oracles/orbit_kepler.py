"""Reference roots of Kepler's equation M = E - e sin E, computed at 50 significant digits
with mpmath (bisection to a bracket, then Newton), for tests of crates/orbit.

Writes orbit_kepler.json: for each (e, M) the eccentric anomaly E and the true anomaly
nu = 2 atan2(sqrt(1+e) sin(E/2), sqrt(1-e) cos(E/2)), as decimal strings.
Run: tests/oracles/.venv/bin/python tests/oracles/orbit_kepler.py
"""
import json
import math
import pathlib

import mpmath as mp

mp.mp.dps = 50

ECC = [0.0, 1e-6, 0.01, 0.1, 0.2, 0.5, 0.7, 0.9, 0.95, 0.99, 0.995, 0.999]
MS = [1e-300, 1e-15, 1e-12, 1e-8, 1e-6, 1e-4, 1e-3, 3e-3, 0.01, 0.03, 0.05, 0.1, 0.2, 0.3,
      0.5, 0.75, 1.0, 1.25, 1.5, 1.75, 2.0, 2.25, 2.5, 2.75, 3.0, 3.1,
      math.pi - 1e-3, math.pi - 1e-6, math.pi - 1e-10, math.pi]


def solve(m, e):
    m = mp.mpf(m)
    e = mp.mpf(e)
    f = lambda x: x - e * mp.sin(x) - m
    lo, hi = m, min(m + e, mp.pi)
    if f(hi) < 0:  # m = float(pi) is slightly above mp.pi
        hi = m + e
    for _ in range(200):
        mid = (lo + hi) / 2
        if f(mid) < 0:
            lo = mid
        else:
            hi = mid
        if hi - lo < mp.mpf(10) ** -20 * max(hi, mp.mpf(10) ** -300):
            break
    x = (lo + hi) / 2
    for _ in range(10):
        x = x - f(x) / (1 - e * mp.cos(x))
    return x


cases = []
for e in ECC:
    for m in MS:
        for sign in (1.0, -1.0):
            ms = sign * m
            x = sign * solve(m, e)
            nu = 2 * mp.atan2(mp.sqrt(1 + e) * mp.sin(x / 2), mp.sqrt(1 - e) * mp.cos(x / 2))
            cases.append({"e": e, "m": ms, "ecc": mp.nstr(x, 30), "nu": mp.nstr(nu, 30)})

# Vallado, Fundamentals of Astrodynamics, Example 2-1: M = 235.4 deg, e = 0.4.
vallado_m = float(mp.radians(mp.mpf("235.4")))
vallado = {"e": 0.4, "m": vallado_m, "ecc_deg": mp.nstr(mp.degrees(solve(vallado_m - float(2 * mp.pi), 0.4) + 2 * mp.pi), 20)}

out = pathlib.Path(__file__).with_suffix(".json")
out.write_text(json.dumps({"source": "mpmath 50 digits", "cases": cases, "vallado_2_1": vallado}, indent=0))
print(len(cases), "cases; Vallado 2-1 E =", vallado["ecc_deg"], "deg")
