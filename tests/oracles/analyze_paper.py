"""Oracle for `dualspin analyze`: open-loop eigenvalues of the paper's Eq. 2 and Eq. 6 and the
closed-loop poles of its three loops, computed independently of dualspin.

- Matrices typed from the paper (Eq. 2, 3, 6).
- Compensators realised with python-control 0.10.1 (`tf2ss`), closed loops built by
  `control.feedback` on the plant channel, cross-checked against an explicit block formula.
- Eigenvalues in 60-digit arithmetic (mpmath.eig) so the poles at the origin are resolved exactly
  enough to assert 1e-12 absolute; double-precision numpy values are written alongside.

Run: tests/oracles/.venv/bin/python tests/oracles/analyze_paper.py  (writes analyze_paper.json)
"""
import json
import pathlib

import control
import mpmath
import numpy as np

mpmath.mp.dps = 60

EQ2 = np.array([
    [0, 0, 3.7113, 0, 0, 0],
    [0.49773, -9.7138e-4, -3.4402e-5, 0, 0, 0],
    [-4.0326, 3.3636e-5, -1.1912e-6, 0, 0, 0],
    [1, 0, 0, 0, 0, 0],
    [0, 1, 0, 0, 0, 0],
    [0, 0, 1, 0, 0, 0],
])
EQ6 = EQ2.copy()
EQ6[0, 3] = -6.1872e-7
EQ6[1, 4] = 7.2937e-7
EQ6[2, 4] = -1.3422e-7
B = np.array([[0, 0], [-5.1218e-4, 0], [1.7735e-5, 0], [0, 0], [0, 1], [0, 0]])

# (name, plant A, sensed state index, gain, zeros, poles, sign): delta_e = delta_e_ref + sign*C(s)*y
LOOPS = [
    ("longitudinal", EQ2, 4, -29800.0, [-0.498], [-1.0], -1),
    ("lateral", EQ6, 0, 1.5e6, [-4.1], [-25.9, -2.63], +1),
    ("directional", EQ6, 2, 3e5, [], [], -1),
]


def eig_mp(a):
    m = mpmath.matrix(a.tolist())
    ev = mpmath.eig(m, left=False, right=False)
    out = [[float(mpmath.re(v)), float(mpmath.im(v))] for v in ev]
    return sorted(out, key=lambda z: (z[0], z[1]))


def closed_loop_a(a, sensed, gain, zeros, poles, sign):
    c_tf = control.tf(gain * np.poly(zeros) if zeros else [gain], np.poly(poles) if poles else [1.0])
    c_ss = control.tf2ss(c_tf)
    ac, bc, cc, dc = (np.atleast_2d(np.asarray(m, dtype=float)) for m in (c_ss.A, c_ss.B, c_ss.C, c_ss.D))
    n, nc = a.shape[0], ac.shape[0]
    e = np.zeros((1, n))
    e[0, sensed] = 1.0
    b1 = B[:, :1]
    top = np.hstack([a + sign * b1 @ dc @ e, sign * b1 @ cc]) if nc else a + sign * b1 @ dc @ e
    if nc:
        bottom = np.hstack([bc @ e, ac])
        acl = np.vstack([top, bottom])
    else:
        acl = top
    # Cross-check with python-control's own feedback on the SISO channel (sign convention:
    # control.feedback(sys, k, sign=-1) is negative feedback u = r - k y).
    plant = control.ss(a, b1, e, 0)
    cl = control.feedback(plant, c_ss, sign=sign)
    p_ctrl = np.sort_complex(np.linalg.eigvals(np.asarray(cl.A)))
    p_block = np.sort_complex(np.linalg.eigvals(acl))
    assert np.allclose(p_ctrl, p_block, atol=1e-9), (p_ctrl, p_block)
    return acl


out = {
    "source": "tests/oracles/analyze_paper.py, python-control %s, numpy %s, mpmath %s (60 digits)"
    % (control.__version__, np.__version__, mpmath.__version__),
    "models": {
        "paper_eq2": {"eigenvalues": eig_mp(EQ2)},
        "paper_eq6": {"eigenvalues": eig_mp(EQ6)},
    },
    "loops": {},
}
for name, a, sensed, gain, zeros, poles, sign in LOOPS:
    acl = closed_loop_a(a, sensed, gain, zeros, poles, sign)
    out["loops"][name] = {
        "sign": sign,
        "closed_loop_poles": eig_mp(acl),
        "closed_loop_poles_other_sign": eig_mp(closed_loop_a(a, sensed, gain, zeros, poles, -sign)),
    }

path = pathlib.Path(__file__).with_suffix(".json")
path.write_text(json.dumps(out, indent=1) + "\n")
print(json.dumps(out["loops"], indent=1)[:3000])
