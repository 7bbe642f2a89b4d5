"""Reference values for crates/sim/tests/integrate_adaptive.rs (scipy solve_ivp).

Van der Pol, mu = 1, y0 = (2, 0), t in [0, 20]:
- "reference": DOP853 at rtol = atol = 1e-13 (an accuracy reference, ~1e-11);
- "dop853"/"rk45": the work (nfev, steps) scipy spends at rtol 1e-10 / atol 1e-12 and
  rtol 1e-6 / atol 1e-9, to compare the step controllers (scipy's is the I controller,
  safety 0.9, factors 0.2..10, same as ours with beta = 0).

Run: tests/oracles/.venv/bin/python tests/oracles/timeresp_integrate.py
"""
import json
import pathlib

import numpy as np
import scipy
from scipy.integrate import solve_ivp

MU = 1.0


def vdp(t, y):
    return [y[1], MU * (1.0 - y[0] ** 2) * y[1] - y[0]]


t_eval = np.arange(1.0, 21.0, 1.0)
ref = solve_ivp(vdp, (0.0, 20.0), [2.0, 0.0], method="DOP853", rtol=1e-13, atol=1e-13,
                t_eval=t_eval)
out = {"scipy_version": scipy.__version__, "mu": MU, "y0": [2.0, 0.0], "t_end": 20.0,
       "t_eval": t_eval.tolist(), "reference": ref.y.T.tolist()}
for name, method, rtol, atol in [("dop853", "DOP853", 1e-10, 1e-12), ("rk45", "RK45", 1e-6, 1e-9)]:
    sol = solve_ivp(vdp, (0.0, 20.0), [2.0, 0.0], method=method, rtol=rtol, atol=atol)
    out[name] = {"rtol": rtol, "atol": atol, "nfev": int(sol.nfev), "n_steps": len(sol.t) - 1,
                 "y_end": sol.y[:, -1].tolist()}
path = pathlib.Path(__file__).with_suffix(".json")
path.write_text(json.dumps(out, indent=1) + "\n")
print({k: out[k] for k in ("dop853", "rk45")})
