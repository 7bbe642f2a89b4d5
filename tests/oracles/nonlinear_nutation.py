"""Reference nutation frequencies of the torque-free dual-spin vehicle (docs/physics.md 4.12).

Independent of the Rust code: numpy eigenvalues of the linearised gyrostat equations and a scipy
DOP853 nonlinear simulation, for the dimensional example of docs/physics.md section 3 (values from
crates/scenario/src/default.toml, the same set as dualspin::dimensional_example()).

Model (motor off, no gravity gradient): the rotor is free, so its inertial axial momentum
h_a = I_S (w_y + Omega) is constant and the platform obeys
    Jp w' = -w x (Jp w + h_a y),   Jp = [[Jx, 0, 0], [0, I_Y, I_YZ], [0, I_YZ, Jz]].
Linearised about w0 = (0, n0, 0): Jac = Jp^-1 ([H0 x] - [w0 x] Jp), H0 = Jp w0 + h_a y;
its eigenvalues are 0 and +-i lambda, lambda the body-frame nutation frequency.

Cases (platform pitch rate w_y = +n0, the orbit rate):
* relative: rotor rate relative to the platform Omega = Omega_R0 (h_rel = I_S Omega_R0 = h);
* inertial_along: rotor inertial momentum h, spinning with the orbit rate: Omega = Omega_R0 - n0;
* inertial_against: rotor inertial momentum h, spinning against it: Omega = -Omega_R0 - n0.
docs/physics.md quotes 3.86857, 3.86798 and 3.86925 rad/s; the script asserts them to 5e-6.

Writes nonlinear_nutation.json.
"""

import json
import math
import pathlib

import numpy as np
from scipy.integrate import solve_ivp

JX, JZ, IY, IS, IYZ = 548.0559373, 506.5541542, 142.1103752, 353.1572322, 17.54019666
OMEGA_R0 = 5.759474292
N0 = 2.0 * math.pi / 7225.67
JP = np.array([[JX, 0.0, 0.0], [0.0, IY, IYZ], [0.0, IYZ, JZ]])


def cross(v):
    return np.array([[0.0, -v[2], v[1]], [v[2], 0.0, -v[0]], [-v[1], v[0], 0.0]])


def linear_frequency(omega_rel):
    w0 = np.array([0.0, N0, 0.0])
    ha = IS * (N0 + omega_rel)
    h0 = JP @ w0 + np.array([0.0, ha, 0.0])
    jac = np.linalg.solve(JP, cross(h0) - cross(w0) @ JP)
    return float(max(abs(np.linalg.eigvals(jac).imag)))


def simulated_frequency(omega_rel, p0=1e-5, t_end=300.0):
    ha = IS * (N0 + omega_rel)

    def rhs(_t, w):
        h = JP @ w + np.array([0.0, ha, 0.0])
        return np.linalg.solve(JP, -np.cross(w, h))

    t = np.linspace(0.0, t_end, int(t_end / 0.01) + 1)
    sol = solve_ivp(rhs, (0.0, t_end), [p0, N0, 0.0], method="DOP853", rtol=1e-12, atol=1e-16, t_eval=t)
    p = sol.y[0]
    peaks = []
    for i in range(1, len(p) - 1):
        if p[i] > p[i - 1] and p[i] >= p[i + 1]:
            a, b, c = p[i - 1], p[i], p[i + 1]
            off = 0.5 * (a - c) / (a - 2 * b + c)
            peaks.append(t[i] + off * (t[1] - t[0]))
    return 2.0 * math.pi * (len(peaks) - 1) / (peaks[-1] - peaks[0])


cases = {
    "relative": OMEGA_R0,
    "inertial_along": OMEGA_R0 - N0,
    "inertial_against": -OMEGA_R0 - N0,
}
quoted = {"relative": 3.86857, "inertial_along": 3.86798, "inertial_against": 3.86925}
out = {"mean_motion_rad_s": N0, "cases": {}}
for name, om in cases.items():
    lin = linear_frequency(om)
    sim = simulated_frequency(om)
    assert abs(lin - quoted[name]) < 5e-6, (name, lin)
    assert abs(sim - lin) < 1e-6 * lin, (name, sim, lin)
    out["cases"][name] = {
        "rotor_rate_rel_platform_rad_s": om,
        "platform_pitch_rate_rad_s": N0,
        "linear_frequency_rad_s": lin,
        "simulated_frequency_rad_s": sim,
        "physics_md_rad_s": quoted[name],
    }
    print(name, lin, sim)

path = pathlib.Path(__file__).with_suffix(".json")
path.write_text(json.dumps(out, indent=2) + "\n")
