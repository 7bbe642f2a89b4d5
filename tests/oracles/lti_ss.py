"""Oracle for crates/lti state space, interconnection, zeros, controllability and damp.

Run: tests/oracles/.venv/bin/python tests/oracles/lti_ss.py   (python-control 0.10.1, numpy, scipy)
Writes tests/oracles/lti_ss.json.

Reference system: the paper's Eq. 2 with Eq. 3 (states p q r phi theta psi, inputs de dn) and the
theta loop de = de_ref - K(s) theta with K(s) = -29800 (s + 0.498)/(s + 1) (docs/physics.md 4.10).
Zeros are computed independently of crates/lti's pencil reduction: as the finite generalized
eigenvalues of the Rosenbrock pencil by QZ (scipy.linalg.eig), cross-checked against the roots of
python-control's ss2tf numerator.
"""
import json
import numpy as np
import scipy.linalg as sla
import control as ct

A = np.array([
    [0, 0, 3.7113, 0, 0, 0],
    [0.49773, -9.7138e-4, -3.4402e-5, 0, 0, 0],
    [-4.0326, 3.3636e-5, -1.1912e-6, 0, 0, 0],
    [1, 0, 0, 0, 0, 0],
    [0, 1, 0, 0, 0, 0],
    [0, 0, 1, 0, 0, 0],
], dtype=float)
B = np.array([[0, 0], [-5.1218e-4, 0], [1.7735e-5, 0], [0, 0], [0, 1], [0, 0]], dtype=float)
C_theta = np.array([[0, 0, 0, 0, 1, 0]], dtype=float)


def cplx(v):
    v = np.asarray(v, dtype=complex).ravel()
    order = np.lexsort((v.imag, v.real))
    return [[float(z.real), float(z.imag)] for z in v[order]]


def pencil_zeros(a, b, c, d):
    n = a.shape[0]
    p, m = d.shape
    M = np.block([[a, b], [c, d]])
    N = np.block([[np.eye(n), np.zeros((n, m))], [np.zeros((p, n)), np.zeros((p, m))]])
    alpha, beta = sla.eig(M, N, right=False, homogeneous_eigvals=True)
    scale = np.linalg.norm(M)
    finite = np.abs(beta) > 1e-9 * np.abs(alpha).clip(min=1e-300) + 1e-12
    z = alpha[finite] / beta[finite]
    return z[np.abs(z) < 1e6 * scale]


out = {"source": "tests/oracles/lti_ss.py (python-control 0.10.1, numpy, scipy)"}
out["A"] = A.tolist()
out["B"] = B.tolist()

# Plant channel de -> theta.
plant = ct.ss(A, B[:, [0]], C_theta, [[0.0]])
num, den = ct.ss2tf(plant).num[0][0], ct.ss2tf(plant).den[0][0]
out["theta_de_num_desc"] = [float(x) for x in num]
out["theta_de_den_desc"] = [float(x) for x in den]
z_pencil = pencil_zeros(A, B[:, [0]], C_theta, np.zeros((1, 1)))
out["theta_de_zeros"] = cplx(z_pencil)
out["theta_de_zeros_from_tf_num"] = cplx(np.roots(np.trim_zeros(num, "f")))
out["open_loop_poles"] = cplx(np.linalg.eigvals(A))

# Theta loop: de = de_ref - K theta.
K = ct.tf([-29800.0, -29800.0 * 0.498], [1.0, 1.0])
cl = ct.feedback(plant, K, sign=-1)
out["theta_loop_poles"] = cplx(cl.poles())
wn, zeta, poles = ct.damp(cl, doprint=False)
order = np.lexsort((np.imag(poles), np.real(poles)))
out["theta_loop_damp"] = {
    "poles": cplx(poles),
    "wn": [float(w) for w in np.asarray(wn)[order]],
    "zeta": [float(z) if np.isfinite(z) else None for z in np.asarray(zeta)[order]],
}

# p loop with positive feedback (docs/physics.md 4.10: de = +1.5e6 (s+4.1)/((s+25.9)(s+2.63)) p), on
# this A (Eq. 2 without gravity-gradient terms, so the slow poles differ from docs/physics.md's).
C_p = np.array([[1.0, 0, 0, 0, 0, 0]])
Kp = ct.tf([1.5e6, 1.5e6 * 4.1], np.polymul([1, 25.9], [1, 2.63]))
clp = ct.feedback(ct.ss(A, B[:, [0]], C_p, [[0.0]]), Kp, sign=+1)
out["p_loop_poles"] = cplx(clp.poles())

# Two-input closed loop: all six states measured (C = I), K from theta (output 4) to de (input 0);
# de_ref and dn stay inputs. Frequency response of every channel at a few frequencies.
plant2 = ct.ss(A, B, np.eye(6), np.zeros((6, 2)))
Kss = ct.tf2ss(K)
Kfull = ct.ss(Kss.A, Kss.B @ C_theta, np.array([[1.0], [0.0]]) @ Kss.C,
              np.array([[1.0], [0.0]]) @ Kss.D @ C_theta)
cl2 = ct.feedback(plant2, Kfull, sign=-1)
out["two_input_loop_poles"] = cplx(np.linalg.eigvals(cl2.A))
freqs = [0.05, 0.7, 3.85, 12.0]
resp = {}
for w in freqs:
    H = cl2(1j * w)
    resp[str(w)] = [[[float(H[i, j].real), float(H[i, j].imag)] for j in range(2)] for i in range(6)]
out["two_input_loop_freqs"] = freqs
out["two_input_loop_resp"] = resp

# Controllability / observability (numerical ranks as numpy.linalg.matrix_rank) and PBH.
def pbh(a, b):
    rows = []
    for lam in np.linalg.eigvals(a):
        M = np.hstack([a - lam * np.eye(a.shape[0]), b])
        s = np.linalg.svd(M, compute_uv=False)
        rows.append([float(lam.real), float(lam.imag), float(s[-1] / s[0])])
    rows.sort(key=lambda r: (r[0], r[1]))
    return rows

out["ctrb_rank_de"] = int(np.linalg.matrix_rank(ct.ctrb(A, B[:, [0]])))
out["ctrb_rank_both"] = int(np.linalg.matrix_rank(ct.ctrb(A, B)))
out["obsv_rank_theta"] = int(np.linalg.matrix_rank(ct.obsv(A, C_theta)))
out["pbh_ctrb_de"] = pbh(A, B[:, [0]])
out["pbh_obsv_theta"] = pbh(A.T, C_theta.T)

# Square MIMO with D = 0 (seeded random 5-state 2x2): zeros by QZ on the Rosenbrock pencil. The
# system has relative degree 1 in both outputs, so 5 - 2 = 3 finite zeros.
rng = np.random.default_rng(42)
Am, Bm, Cm = rng.standard_normal((5, 5)), rng.standard_normal((5, 2)), rng.standard_normal((2, 5))
Dm = np.zeros((2, 2))
out["mimo_example"] = {
    "A": Am.tolist(), "B": Bm.tolist(), "C": Cm.tolist(), "D": Dm.tolist(),
    "zeros": cplx(pencil_zeros(Am, Bm, Cm, Dm)),
}

with open(__file__.replace(".py", ".json"), "w") as f:
    json.dump(out, f, indent=1)
for k in ["theta_de_zeros", "theta_de_zeros_from_tf_num", "theta_loop_poles", "two_input_loop_poles",
          "ctrb_rank_de", "ctrb_rank_both", "obsv_rank_theta", "pbh_ctrb_de", "pbh_obsv_theta", "mimo_example",
          "theta_de_num_desc", "theta_de_den_desc", "theta_loop_damp"]:
    print(k, out[k])
