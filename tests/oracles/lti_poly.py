"""Oracle for crates/lti polynomial roots: the paper's Eq. 2/3 A-matrix (states p q r phi theta psi).

Run: tests/oracles/.venv/bin/python tests/oracles/lti_poly.py  (numpy 2.x, mpmath 1.4)
Writes tests/oracles/lti_poly.json.

det(sI - A) = s^3 det(sI - A11) exactly, because A = [[A11, 0], [I, 0]] is block lower triangular
(columns 4-6 are zero). The coefficients of det(sI - A11) are computed in 50-digit arithmetic
(mpmath) by expanding the 3x3 determinant; the roots by mpmath.polyroots at 50 digits. numpy's
np.poly / np.linalg.eigvals values are recorded alongside for comparison.
"""
import json
import mpmath as mp
import numpy as np

mp.mp.dps = 50
A = [
    [0, 0, 3.7113, 0, 0, 0],
    [0.49773, -9.7138e-4, -3.4402e-5, 0, 0, 0],
    [-4.0326, 3.3636e-5, -1.1912e-6, 0, 0, 0],
    [1, 0, 0, 0, 0, 0],
    [0, 1, 0, 0, 0, 0],
    [0, 0, 1, 0, 0, 0],
]
A11 = mp.matrix([[mp.mpf(repr(float(v))) for v in row[:3]] for row in A[:3]])
# Characteristic polynomial of a 3x3: s^3 - tr s^2 + (sum of principal 2x2 minors) s - det.
tr = A11[0, 0] + A11[1, 1] + A11[2, 2]
m2 = (A11[0, 0] * A11[1, 1] - A11[0, 1] * A11[1, 0]
      + A11[0, 0] * A11[2, 2] - A11[0, 2] * A11[2, 0]
      + A11[1, 1] * A11[2, 2] - A11[1, 2] * A11[2, 1])
det = mp.det(A11)
desc11 = [mp.mpf(1), -tr, m2, -det]
roots11 = mp.polyroots(desc11, maxsteps=200, extraprec=200)
desc = [float(c) for c in desc11] + [0.0, 0.0, 0.0]
roots = [complex(r) for r in roots11] + [0j, 0j, 0j]
out = {
    "source": "tests/oracles/lti_poly.py (mpmath 50 digits; numpy for comparison)",
    "a_matrix": A,
    "charpoly_descending": desc,
    "roots_re": [r.real for r in roots],
    "roots_im": [r.imag for r in roots],
    "numpy_poly_descending": [float(c) for c in np.poly(np.array(A))],
    "numpy_eigvals_re": [complex(v).real for v in np.linalg.eigvals(np.array(A))],
    "numpy_eigvals_im": [complex(v).imag for v in np.linalg.eigvals(np.array(A))],
}
# Wilkinson's polynomial prod_{k=1..20} (s - k): exact integer coefficients rounded once to f64,
# and the 60-digit roots of exactly those f64 coefficients (not the integers 1..20: the rounding
# moves the ill-conditioned middle roots by up to ~5e-4). numpy's np.roots error is recorded.
w = [1]
for k in range(1, 21):
    nxt = [0] * (len(w) + 1)
    for i, c in enumerate(w):
        nxt[i] += c
        nxt[i + 1] -= k * c
    w = nxt
wdesc = [float(c) for c in w]
mp.mp.dps = 60
wroots = sorted((complex(r) for r in mp.polyroots([mp.mpf(c) for c in wdesc], maxsteps=500, extraprec=500)),
                key=lambda z: (z.real, z.imag))
nroots = sorted(np.roots(wdesc), key=lambda z: (z.real, z.imag))
out["wilkinson20_descending"] = wdesc
out["wilkinson20_roots_re"] = [z.real for z in wroots]
out["wilkinson20_roots_im"] = [z.imag for z in wroots]
out["wilkinson20_numpy_max_error"] = max(abs(complex(a) - b) for a, b in zip(nroots, wroots))

with open(__file__.replace(".py", ".json"), "w") as f:
    json.dump(out, f, indent=1)
print(json.dumps(out, indent=1))
