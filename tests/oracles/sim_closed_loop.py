"""Oracle for crates/sim/tests/closed_loop_oracle.rs: the paper's three loops (Eq. 6 plant,
Eq. 3 input matrix, compensators of Eq. 5, 8, 9 with the scenario's feedback signs) closed by
hand in numpy and simulated with python-control 0.10.1 `forced_response` for 30 s at dt = 0.01 s.

Input δe_ref: a 1 V, 1 s-per-half doublet given by its corner samples
(0, 1), (0.99, 1), (1, -1), (1.99, -1), (2, 0): forced_response interpolates linearly between
grid samples, which is exactly this piecewise-linear signal, and so does dualspin's `Samples`
input. δn = 0 (circular orbit).

Run: tests/oracles/.venv/bin/python tests/oracles/sim_closed_loop.py
"""
import json
import pathlib

import control
import numpy as np

A13, A14, A21, A22, A23, A25 = 3.7113, -6.1872e-7, 0.49773, -9.7138e-4, -3.4402e-5, 7.2937e-7
A31, A32, A33, A35 = -4.0326, 3.3636e-5, -1.1912e-6, -1.3422e-7
B21, B31 = -5.1218e-4, 1.7735e-5

A = np.zeros((6, 6))
A[0, 2], A[0, 3] = A13, A14
A[1, 0], A[1, 1], A[1, 2], A[1, 4] = A21, A22, A23, A25
A[2, 0], A[2, 1], A[2, 2], A[2, 4] = A31, A32, A33, A35
A[3, 0] = A[4, 1] = A[5, 2] = 1.0
B = np.zeros((6, 2))
B[1, 0], B[2, 0], B[4, 1] = B21, B31, 1.0

# (sensed state index, gain, zeros, poles, sign): delta_e = delta_e_ref + sign * C(s) y
LOOPS = {
    "longitudinal": (4, -29800.0, [-0.498], [-1.0], -1.0),
    "lateral": (0, 1.5e6, [-4.1], [-25.9, -2.63], +1.0),
    "directional": (2, 300000.0, [], [], -1.0),
}


def closed_loop(name):
    sensed, k, zeros, poles, sign = LOOPS[name]
    num = k * np.poly(zeros) if zeros else np.array([k])
    den = np.poly(poles) if poles else np.array([1.0])
    c = control.tf2ss(control.tf(num, den)) if poles else None
    S = np.zeros((1, 6))
    S[0, sensed] = 1.0
    be = B[:, [0]]
    if c is None:
        acl = A + sign * be @ (k * S)
        bcl = B
    else:
        ac, bc, cc, dc = (np.atleast_2d(m) for m in (c.A, c.B, c.C, c.D))
        nc = ac.shape[0]
        acl = np.block([[A + sign * be @ dc @ S, sign * be @ cc], [bc @ S, ac]])
        bcl = np.vstack([B, np.zeros((nc, 2))])
    n = acl.shape[0]
    cout = np.zeros((6, n))
    cout[:, :6] = np.eye(6)
    return control.ss(acl, bcl, cout, np.zeros((6, 2)))


CORNERS = [(0.0, 1.0), (0.99, 1.0), (1.0, -1.0), (1.99, -1.0), (2.0, 0.0)]


def doublet_samples(t):
    tc, vc = zip(*CORNERS)
    return np.interp(t, tc, vc, right=0.0)


def main():
    dt, t_end = 0.01, 30.0
    t = np.arange(0, int(round(t_end / dt)) + 1) * dt
    u = np.vstack([doublet_samples(t), np.zeros_like(t)])
    out = {"dt_s": dt, "duration_s": t_end, "input_corners": CORNERS, "loops": {}}
    every = 50  # every 0.5 s
    for name in LOOPS:
        sys = closed_loop(name)
        r = control.forced_response(sys, T=t, U=u)
        y = np.asarray(r.outputs)
        out["loops"][name] = {
            "t_s": t[::every].tolist(),
            "phi_rad": y[3, ::every].tolist(),
            "theta_rad": y[4, ::every].tolist(),
            "psi_rad": y[5, ::every].tolist(),
            "poles": [[p.real, p.imag] for p in np.linalg.eigvals(sys.A)],
        }
    path = pathlib.Path(__file__).with_suffix(".json")
    path.write_text(json.dumps(out, indent=1))
    print(f"wrote {path}")


if __name__ == "__main__":
    main()
