"""Reference values for crates/lti/tests/timeresp_oracle.rs (python-control 0.10.1, scipy).

Run: tests/oracles/.venv/bin/python tests/oracles/timeresp_stepinfo.py
Writes tests/oracles/timeresp_stepinfo.json.
"""
import json
import pathlib

import control
import numpy as np

out = {"control_version": control.__version__}

# Textbook second-order system G = wn^2 / (s^2 + 2 zeta wn s + wn^2), wn = 2 rad/s, zeta = 0.3.
wn, zeta = 2.0, 0.3
G = control.tf([wn**2], [1.0, 2 * zeta * wn, wn**2])
T = np.linspace(0.0, 20.0, 2001)  # h = 0.01 s
resp = control.step_response(G, T)
y = np.squeeze(resp.outputs)
info = control.step_info(y, T)
out["second_order"] = {
    "wn": wn,
    "zeta": zeta,
    "t_final": 20.0,
    "n_samples": len(T),
    "y_samples": {str(k): float(y[k]) for k in [0, 1, 50, 100, 157, 500, 2000]},
    "info_data": {k: float(v) for k, v in info.items()},
    "info_system": {k: float(v) for k, v in control.step_info(G).items()},
}

# First-order hold: forced_response with a sampled input that is linear between samples.
ss = control.ss(np.array([[0.0, 1.0], [-4.0, -1.2]]), np.array([[0.0], [1.0]]),
                np.array([[1.0, 0.0]]), np.array([[0.5]]))
T2 = np.linspace(0.0, 10.0, 101)  # h = 0.1 s
U2 = np.sin(1.3 * T2) + 0.2 * T2
x0 = np.array([0.3, -0.2])
r2 = control.forced_response(ss, T2, U2, X0=x0)
out["lsim"] = {
    "a": [[0.0, 1.0], [-4.0, -1.2]],
    "b": [[0.0], [1.0]],
    "c": [[1.0, 0.0]],
    "d": [[0.5]],
    "step_s": 0.1,
    "u": U2.tolist(),
    "x0": x0.tolist(),
    "y": np.squeeze(r2.outputs).tolist(),
}

path = pathlib.Path(__file__).with_suffix(".json")
path.write_text(json.dumps(out, indent=1) + "\n")
print(json.dumps(out["second_order"]["info_data"], indent=1))
