"""Reference data for lti::riccati (the continuous algebraic Riccati equation), independent of
the Rust code: scipy.linalg.solve_continuous_are (Arnold-Laub ordered QZ/Schur method) on a few
systems, with the stabilising solution X, the gain K = R^-1 B^T X and the closed-loop poles.

Systems: (1) an unstable 3-state, 1-input plant with Q = I; (2) a 4-state, 2-input random
plant (seed 11) with a non-diagonal Q = C^T C + 0.1 I and R = [[2, 0.3], [0.3, 1]]; (3) a lightly
damped oscillator pair at 3.87 and 0.3 rad/s (the despin plant's scales) with a weak input,
its Q weighting one state only; (4) the dual (Kalman) form of (1): A^T, C^T.
Run: target/venv-oracle/bin/python tests/oracles/lti_care.py > tests/oracles/lti_care.json
(numpy and scipy from PyPI in a venv: python3 -m venv target/venv-oracle &&
target/venv-oracle/bin/pip install numpy scipy).
"""
import json
import numpy as np
import scipy
import scipy.linalg as sl

cases = []

def add(name, A, B, Q, R):
    A, B, Q, R = (np.atleast_2d(np.array(m, dtype=float)) for m in (A, B, Q, R))
    X = sl.solve_continuous_are(A, B, Q, R)
    K = np.linalg.solve(R, B.T @ X)
    poles = np.linalg.eigvals(A - B @ K)
    poles = sorted(poles, key=lambda z: (z.real, z.imag))
    res = A.T @ X + X @ A - X @ B @ np.linalg.solve(R, B.T) @ X + Q
    cases.append({
        "name": name, "a": A.tolist(), "b": B.tolist(), "q": Q.tolist(), "r": R.tolist(),
        "x": X.tolist(), "k": K.tolist(),
        "poles": [[p.real, p.imag] for p in poles],
        "scipy_residual_fro": float(np.linalg.norm(res)),
    })

A1 = [[0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [-1.0, 2.0, 0.5]]
B1 = [[0.0], [0.0], [1.0]]
add("unstable 3-state", A1, B1, np.eye(3), [[1.0]])

rng = np.random.default_rng(11)
A2 = rng.normal(size=(4, 4))
B2 = rng.normal(size=(4, 2))
C2 = rng.normal(size=(2, 4))
add("random 4-state 2-input", A2, B2, C2.T @ C2 + 0.1 * np.eye(4), [[2.0, 0.3], [0.3, 1.0]])

w1, w2, z = 3.87, 0.3, 1e-4
A3 = np.zeros((4, 4))
A3[0, 1] = 1; A3[1, 0] = -w1 ** 2; A3[1, 1] = -2 * z * w1
A3[2, 3] = 1; A3[3, 2] = -w2 ** 2; A3[3, 3] = -2 * z * w2
B3 = [[0.0], [1e-3], [0.0], [2e-3]]
Q3 = np.zeros((4, 4)); Q3[0, 0] = 1.0; Q3[2, 2] = 1e-2
add("two lightly damped oscillators", A3, B3, Q3 + 1e-6 * np.eye(4), [[1e-6]])

C1 = [[1.0, 0.0, 0.0]]
add("dual (Kalman) of the 3-state", np.array(A1).T, np.array(C1).T, np.diag([1.0, 2.0, 0.5]), [[0.01]])

print(json.dumps({"scipy": scipy.__version__, "numpy": np.__version__, "cases": cases}, indent=1))
