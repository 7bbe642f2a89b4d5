"""Independent two-body reference for crates/orbit: integrate r'' = -mu r/|r|^3 with scipy
solve_ivp (DOP853, rtol 1e-13, atol 1e-12 km and km/s) over five orbits from an initial state
built here from classical elements (perifocal state rotated by R3(-RAAN) R1(-i) R3(-argp)).

Orbit: the paper's period 7225.67 s, e = 0.2, i = 30 deg, RAAN = 40 deg, argp = 60 deg,
true anomaly at epoch nu0 = 25 deg. Writes orbit_twobody.json with the sampled ECI states and
the difference between the rtol 1e-13 run and an rtol 1e-12 run (an integration-error gauge).
Run: tests/oracles/.venv/bin/python tests/oracles/orbit_twobody.py
"""
import json
import math
import pathlib

import numpy as np
from scipy.integrate import solve_ivp

MU = 398600.4418  # km^3/s^2
PERIOD = 7225.67  # s
E = 0.2
INC, RAAN, ARGP, NU0 = (math.radians(x) for x in (30.0, 40.0, 60.0, 25.0))

n = 2 * math.pi / PERIOD
a = (MU / n**2) ** (1 / 3)
p = a * (1 - E**2)


def rot1(x):
    c, s = math.cos(x), math.sin(x)
    return np.array([[1, 0, 0], [0, c, s], [0, -s, c]])


def rot3(x):
    c, s = math.cos(x), math.sin(x)
    return np.array([[c, s, 0], [-s, c, 0], [0, 0, 1]])


r_pqw = p / (1 + E * math.cos(NU0)) * np.array([math.cos(NU0), math.sin(NU0), 0.0])
v_pqw = math.sqrt(MU / p) * np.array([-math.sin(NU0), E + math.cos(NU0), 0.0])
C = rot3(-RAAN) @ rot1(-INC) @ rot3(-ARGP)
y0 = np.concatenate([C @ r_pqw, C @ v_pqw])


def rhs(_t, y):
    r = y[:3]
    return np.concatenate([y[3:], -MU * r / np.linalg.norm(r) ** 3])


t_eval = np.linspace(0.0, 5 * PERIOD, 101)
sol = solve_ivp(rhs, (0.0, t_eval[-1]), y0, method="DOP853", rtol=1e-13, atol=1e-12, t_eval=t_eval)
sol12 = solve_ivp(rhs, (0.0, t_eval[-1]), y0, method="DOP853", rtol=1e-12, atol=1e-11, t_eval=t_eval)
assert sol.success and sol12.success
gauge = float(np.max(np.linalg.norm(sol.y[:3] - sol12.y[:3], axis=0)))

out = {
    "mu_km3_s2": MU, "period_s": PERIOD, "e": E,
    "i_deg": 30.0, "raan_deg": 40.0, "argp_deg": 60.0, "nu0_deg": 25.0,
    "integrator": "scipy solve_ivp DOP853 rtol=1e-13 atol=1e-12",
    "max_pos_diff_rtol12_vs_13_km": gauge,
    "t_s": t_eval.tolist(),
    "r_km": sol.y[:3].T.tolist(),
    "v_km_s": sol.y[3:].T.tolist(),
}
pathlib.Path(__file__).with_suffix(".json").write_text(json.dumps(out, indent=0))
print("samples", len(t_eval), "gauge km", gauge)
