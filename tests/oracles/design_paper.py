"""Oracle for the design crate's reproduction of the paper's classical designs (Section 5):
closed-loop poles of the printed designs, the longitudinal zero sweep's best gains (Figs 6-10),
the lateral loop's best gain and the directional loop's breakaway gain, all computed
independently of dualspin by dense gain grids with numpy eigenvalues.

- Matrices typed from the paper (Eq. 2, 3, 6). Compensators realised with python-control 0.10.1
  (`tf2ss`); closed loops built by an explicit block formula and cross-checked against
  `control.feedback` at the printed gains.
- The criterion ("nutation damping", the paper's): the smallest damping ratio -Re/|l| over the
  fast closed-loop poles (|l| >= 1e-2 1/s: nutation and compensator; an unstable real one
  counts -1). The structural poles of these loops are slow integrators, so none of them enters
  this criterion.
- Best gains: a log grid of |K| over [1e2, 1e8] (400 per decade), then a linear grid of 40001
  points over +-0.5 % around the log grid's best. Written with the largest change of the
  criterion between neighbouring fine points, which bounds how far a continuous optimum can lie
  above the grid's best value.

Run: tests/oracles/.venv/bin/python tests/oracles/design_paper.py  (writes design_paper.json)
"""
import json
import pathlib

import control
import numpy as np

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
B1 = np.array([[0], [-5.1218e-4], [1.7735e-5], [0], [0], [0]])
SLOW = 1e-2

# name -> (plant A, sensed index, printed gain, zeros, poles, sign): delta_e = delta_e_ref + sign*C*y
LOOPS = {
    "longitudinal": (EQ2, 4, -29800.0, [-0.498], [-1.0], -1),
    "lateral": (EQ6, 0, 1.5e6, [-4.1], [-25.9, -2.63], +1),
    "directional": (EQ6, 2, 3e5, [], [], -1),
}
SWEEP_ZEROS = [-0.2, -0.46, -0.4819, -0.5210, -0.498]


def realise(gain, zeros, poles):
    num = gain * np.poly(zeros) if zeros else np.array([gain])
    den = np.poly(poles) if poles else np.array([1.0])
    c = control.tf2ss(control.tf(num, den))
    return [np.atleast_2d(np.asarray(m, dtype=float)) for m in (c.A, c.B, c.C, c.D)]


def closed_loop_a(a, sensed, gain, zeros, poles, sign):
    ac, bc, cc, dc = realise(gain, zeros, poles)
    n, nc = a.shape[0], (ac.shape[0] if ac.size else 0)
    e = np.zeros((1, n))
    e[0, sensed] = 1.0
    top = a + sign * B1 @ dc @ e
    if nc == 0:
        return top
    return np.vstack([np.hstack([top, sign * B1 @ cc]), np.hstack([bc @ e, ac])])


def poles_of(a, sensed, gain, zeros, poles, sign):
    return np.linalg.eigvals(closed_loop_a(a, sensed, gain, zeros, poles, sign))


def nutation_damping(p):
    vals = [-l.real / abs(l) for l in p if abs(l) >= SLOW]
    return min(vals)


def best_gain(a, sensed, sign_k, zeros, poles, sign):
    ts = np.linspace(2.0, 8.0, 6 * 400 + 1)
    f = lambda k: nutation_damping(poles_of(a, sensed, k, zeros, poles, sign))
    coarse = [f(sign_k * 10 ** t) for t in ts]
    i = int(np.argmax(coarse))
    k0 = sign_k * 10 ** ts[i]
    ks = np.linspace(k0 * 0.995, k0 * 1.005, 40001)
    fine = np.array([f(k) for k in ks])
    j = int(np.argmax(fine))
    lo, hi = max(j - 50, 0), min(j + 51, len(ks))
    return {
        "gain": float(ks[j]),
        "value": float(fine[j]),
        "fine_step": float(abs(ks[1] - ks[0])),
        "max_neighbour_change": float(np.max(np.abs(np.diff(fine[lo:hi])))),
    }


def breakaway_gain(a, sensed, zeros, poles, sign, k_lo, k_hi):
    """Smallest gain in [k_lo, k_hi] at which every fast pole is real (bisection)."""
    real = lambda k: all(l.imag == 0.0 for l in poles_of(a, sensed, k, zeros, poles, sign) if abs(l) >= SLOW)
    assert not real(k_lo) and real(k_hi)
    for _ in range(200):
        m = 0.5 * (k_lo + k_hi)
        if real(m):
            k_hi = m
        else:
            k_lo = m
    return k_hi


def as_list(p):
    return sorted([[float(z.real), float(z.imag)] for z in p], key=lambda z: (z[0], z[1]))


out = {
    "source": "tests/oracles/design_paper.py, python-control %s, numpy %s"
    % (control.__version__, np.__version__),
    "printed": {},
}
for name, (a, sensed, gain, zeros, poles, sign) in LOOPS.items():
    p = poles_of(a, sensed, gain, zeros, poles, sign)
    # Cross-check the block formula against python-control's feedback of the SISO channel.
    e = np.zeros((1, a.shape[0]))
    e[0, sensed] = 1.0
    ac, bc, cc, dc = realise(gain, zeros, poles)
    cl = control.feedback(control.ss(a, B1, e, 0), control.ss(ac, bc, cc, dc) if ac.size else control.ss([], [], [], dc), sign=sign)
    p_ctrl = np.sort_complex(np.linalg.eigvals(np.asarray(cl.A)))
    assert np.allclose(np.sort_complex(p), p_ctrl, atol=1e-9), (p, p_ctrl)
    out["printed"][name] = {
        "closed_loop_poles": as_list(p),
        "nutation_damping": nutation_damping(p),
    }

a, sensed, gain, _, poles, sign = LOOPS["longitudinal"]
out["longitudinal_sweep"] = []
for z in SWEEP_ZEROS:
    best = best_gain(a, sensed, -1.0, [z], poles, sign)
    best["zero"] = z
    best["value_at_paper_gain"] = nutation_damping(poles_of(a, sensed, gain, [z], poles, sign))
    best["poles_at_best"] = as_list(poles_of(a, sensed, best["gain"], [z], poles, sign))
    out["longitudinal_sweep"].append(best)

a, sensed, gain, zeros, poles, sign = LOOPS["lateral"]
out["lateral_best"] = best_gain(a, sensed, 1.0, zeros, poles, sign)

a, sensed, gain, zeros, poles, sign = LOOPS["directional"]
out["directional_breakaway_gain"] = breakaway_gain(a, sensed, zeros, poles, sign, 3e5, 1e6)

path = pathlib.Path(__file__).with_suffix(".json")
path.write_text(json.dumps(out, indent=1) + "\n")
print(json.dumps({k: v for k, v in out.items() if k != "printed"}, indent=1)[:3000])
