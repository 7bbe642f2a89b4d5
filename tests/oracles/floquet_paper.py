"""Oracle for crates/sim/tests/floquet.rs and crates/cli/tests/floquet_cli.rs: the Floquet
exponents of the paper's three loops in the elliptical orbit (e = 0.2), computed independently
of dualspin's Rust code.

The closed loop is rebuilt here from the formulas the model documents
(crates/model/src/timevarying.rs, "Paper fidelity"): the printed Eq. 6 elements (Eq. 2: without
a14, a25, a35), A14, A25, A35 scaled by w2/n0^2 = (1 + e cos nu)^3 / (1 - e^2)^3, A46 = +dn,
A64 = -dn with dn = n0 - nu_dot, nu_dot = n0 (1 + e cos nu)^2 / (1 - e^2)^(3/2), n0 = 2 pi / T,
the mean anomaly n0 t (perigee at t = 0), Kepler's equation by Newton's method; the compensators
of Eq. 5, 8, 9 realised by scipy.signal.tf2ss and closed with the scenario's feedback signs
(delta_e = delta_e_ref + sign * C(s) y).

Method (not dualspin's): Hairer's DOP853 (scipy.integrate.ode's Fortran dop853) integrates the variational equation Y' = A(t) Y over each
interval of h seconds from Y = Q_k (rtol 1e-12, atol 1e-16), numpy's QR re-orthonormalises,
Y = Q_(k+1) R_k with diag R_k > 0 (the discrete QR method, Dieci & Van Vleck 2002); this is
repeated over whole periods from the last Q until W = Q_start^T Q_end is block upper triangular
(below-block entries < 1e-12) between groups of ln|lambda| more than 2 apart. ln|lambda| is
the sum of ln diag R over the last period; a group's eigenvalues are those of
W_gg * prod R_k[g, g] (the product rescaled at every factor). Exponents: ln(lambda) / T,
principal branch (Im in (-pi/T, pi/T]).

Run: python3 -m venv /tmp/venv && /tmp/venv/bin/pip install numpy scipy
     /tmp/venv/bin/python tests/oracles/floquet_paper.py      (a few minutes)
"""
import json
import math
import pathlib
import time

import numpy as np
import scipy
from scipy.integrate import ode
from scipy.signal import tf2ss

PERIOD_S = 7225.67
EQ6 = dict(a13=3.7113, a14=-6.1872e-7, a21=0.49773, a22=-9.7138e-4, a23=-3.4402e-5,
           a25=7.2937e-7, a31=-4.0326, a32=3.3636e-5, a33=-1.1912e-6, a35=-1.3422e-7,
           b21=-5.1218e-4, b31=1.7735e-5)
# (sensed state index, gain, zeros, poles, sign): delta_e = delta_e_ref + sign * C(s) y
LOOPS = {
    "longitudinal": (4, -29800.0, [-0.498], [-1.0], -1.0),
    "lateral": (0, 1.5e6, [-4.1], [-25.9, -2.63], +1.0),
    "directional": (2, 300000.0, [], [], -1.0),
}


def plant(model):
    p = dict(EQ6)
    if model == "paper_eq2":
        p.update(a14=0.0, a25=0.0, a35=0.0)
    a = np.zeros((6, 6))
    a[0, 2], a[0, 3] = p["a13"], p["a14"]
    a[1, 0], a[1, 1], a[1, 2], a[1, 4] = p["a21"], p["a22"], p["a23"], p["a25"]
    a[2, 0], a[2, 1], a[2, 2], a[2, 4] = p["a31"], p["a32"], p["a33"], p["a35"]
    a[3, 0] = a[4, 1] = a[5, 2] = 1.0
    gg = np.zeros((6, 6))  # the entries scaled by w2/n0^2
    gg[0, 3], gg[1, 4], gg[2, 4] = p["a14"], p["a25"], p["a35"]
    dn = np.zeros((6, 6))  # the entries multiplied by dn
    dn[3, 5], dn[5, 3] = 1.0, -1.0
    b = np.zeros(6)
    b[1], b[2] = p["b21"], p["b31"]
    return a, gg, dn, b


def closed_loop(name, model):
    """(A_cl0, GG, DN): A_cl(t) = A_cl0 + (w2/n0^2 - 1) GG + dn DN."""
    sensed, k, zeros, poles, sign = LOOPS[name]
    a, gg, dn, b = plant(model)
    s = np.zeros((1, 6))
    s[0, sensed] = 1.0
    num = k * np.poly(zeros) if zeros else np.array([k])
    den = np.poly(poles) if poles else np.array([1.0])
    ac, bc, cc, dc = tf2ss(num, den)
    nc = ac.shape[0]
    n = 6 + nc
    acl = np.zeros((n, n))
    acl[:6, :6] = a + sign * np.outer(b, dc[0, 0] * s[0]) if dc.size else a
    if nc:
        acl[:6, 6:] = sign * np.outer(b, cc[0])
        acl[6:, :6] = bc @ s
        acl[6:, 6:] = ac
    big = lambda m: np.pad(m, ((0, nc), (0, nc)))
    return acl, big(gg), big(dn)


def orbit_terms(t, e):
    n0 = 2.0 * math.pi / PERIOD_S
    m = math.fmod(n0 * t, 2.0 * math.pi)
    ecc = m + e * math.sin(m)
    for _ in range(50):
        d = (ecc - e * math.sin(ecc) - m) / (1.0 - e * math.cos(ecc))
        ecc -= d
        if abs(d) < 1e-16:
            break
    nu = 2.0 * math.atan2(math.sqrt(1.0 + e) * math.sin(ecc / 2.0),
                          math.sqrt(1.0 - e) * math.cos(ecc / 2.0))
    k = 1.0 + e * math.cos(nu)
    w2 = k ** 3 / (1.0 - e * e) ** 3
    nu_dot = n0 * k * k / (1.0 - e * e) ** 1.5
    return w2 - 1.0, n0 - nu_dot


def floquet(acl, gg, dn, e, h, rtol=1e-12, atol=1e-16, max_periods=40):
    n = acl.shape[0]
    kint = math.ceil(PERIOD_S / h)
    h = PERIOD_S / kint

    def rhs(t, y):
        g, d = orbit_terms(t, e)
        return ((acl + g * gg + d * dn) @ y.reshape(n, n)).ravel()

    solver = ode(rhs).set_integrator("dop853", rtol=rtol, atol=atol, nsteps=100000)
    q = np.eye(n)
    for period in range(1, max_periods + 1):
        q_start = q.copy()
        ell = np.zeros(n)
        rs = []
        for k in range(kint):
            solver.set_initial_value(q.ravel(), k * h)
            y = solver.integrate((k + 1) * h).reshape(n, n)
            if not solver.successful():
                raise RuntimeError(f"dop853 failed in interval {k}")
            q, r = np.linalg.qr(y)
            sg = np.sign(np.diag(r))
            q, r = q * sg, sg[:, None] * r
            ell += np.log(np.diag(r))
            rs.append(r)
        w = q_start.T @ q
        # groups: consecutive indices with ln|lambda| within 2 of each other
        groups, start = [], 0
        for i in range(1, n):
            if abs(ell[i] - ell[i - 1]) > 2.0:
                groups.append(range(start, i))
                start = i
        groups.append(range(start, n))
        coupled = max((abs(w[a, c]) for gi, g in enumerate(groups) for a in g
                       for c in range(g.start)), default=0.0)
        if coupled < 1e-12:
            break
    logs = []
    for g in groups:
        idx = np.array(list(g))
        block = np.eye(len(idx))
        scale = 0.0
        for r in rs:
            block = r[np.ix_(idx, idx)] @ block
            s = np.abs(block).max()
            block /= s
            scale += math.log(s)
        for nu in np.linalg.eigvals(w[np.ix_(idx, idx)] @ block):
            lg = np.log(complex(nu))
            logs.append(complex(lg.real + scale, lg.imag))
    return logs, period, kint, coupled


def main():
    out = {"scipy_version": scipy.__version__, "numpy_version": np.__version__,
           "period_s": PERIOD_S, "rtol": 1e-12, "atol": 1e-16, "cases": []}
    # Intervals: h |Re lambda|_max <= 13 (lateral: 0.5 s), else 2 s.
    for name, model, e, h in [("longitudinal", "paper_eq2", 0.2, 2.0),
                              ("longitudinal", "paper", 0.2, 2.0),
                              ("directional", "paper", 0.2, 2.0),
                              ("lateral", "paper", 0.2, 0.5)]:
        acl, gg, dn = closed_loop(name, model)
        t0 = time.perf_counter()
        logs, periods, kint, coupled = floquet(acl, gg, dn, e, h)
        wall = time.perf_counter() - t0
        ex = sorted((l / PERIOD_S for l in logs), key=lambda z: (z.real, z.imag))
        out["cases"].append({
            "loop": name, "model": model, "e": e, "interval_s": PERIOD_S / kint,
            "periods": periods, "coupling": coupled, "wall_s": wall,
            "exponents": [[z.real, z.imag] for z in ex],
            "circular_poles": [[p.real, p.imag] for p in sorted(np.linalg.eigvals(acl),
                                                               key=lambda z: (z.real, z.imag))],
        })
        print(f"{name} ({model}), e = {e}: {periods} periods, {wall:.1f} s", flush=True)
        for z in ex:
            print(f"   {z.real:+.15e} {z.imag:+.15e}j")
    path = pathlib.Path(__file__).with_suffix(".json")
    path.write_text(json.dumps(out, indent=1) + "\n")
    print(f"wrote {path}")


if __name__ == "__main__":
    main()
