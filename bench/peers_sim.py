"""Peer side of bench/compare_sim.sh: the paper's closed loops in python-control and scipy.

  ti  python-control 0.10.1 `forced_response` of a closed loop (Eq. 6 plant, circular orbit) at
      a fixed step, input δe_ref given by corner samples (piecewise linear, as forced_response
      and dualspin's sample input both interpolate).
  tv  scipy `solve_ivp` DOP853 on the time-varying paper model (A14, A25, A35 scaled by
      w2/n0², δn in rows 4 and 6 and as the second input) in the paper's orbit with e = 0.2,
      doublet δe_ref integrated piecewise (restart at 1 s and 2 s), samples every `--every` s
      written to a CSV for the accuracy comparison.

Prints one JSON line with the wall time and a few results. Model numbers are the paper's
printed Eq. 6 / Eq. 3 elements and the scenario's compensators and feedback signs
(crates/scenario/src/default.toml).
"""
import argparse
import json
import math
import sys
import time

import numpy as np

PERIOD_S = 7225.67
N0 = 2 * math.pi / PERIOD_S

A13, A14, A21, A22, A23, A25 = 3.7113, -6.1872e-7, 0.49773, -9.7138e-4, -3.4402e-5, 7.2937e-7
A31, A32, A33, A35 = -4.0326, 3.3636e-5, -1.1912e-6, -1.3422e-7
B21, B31 = -5.1218e-4, 1.7735e-5

LOOPS = {
    "longitudinal": (4, -29800.0, [-0.498], [-1.0], -1.0),
    "lateral": (0, 1.5e6, [-4.1], [-25.9, -2.63], +1.0),
    "directional": (2, 300000.0, [], [], -1.0),
}


def plant():
    a = np.zeros((6, 6))
    a[0, 2], a[0, 3] = A13, A14
    a[1, 0], a[1, 1], a[1, 2], a[1, 4] = A21, A22, A23, A25
    a[2, 0], a[2, 1], a[2, 2], a[2, 4] = A31, A32, A33, A35
    a[3, 0] = a[4, 1] = a[5, 2] = 1.0
    b = np.zeros((6, 2))
    b[1, 0], b[2, 0], b[4, 1] = B21, B31, 1.0
    return a, b


def controllable_canonical(num, den):
    """SISO realisation of num/den (den monic, deg num <= deg den)."""
    n = len(den) - 1
    num = np.concatenate([np.zeros(len(den) - len(num)), num])
    d = num[0]
    r = num[1:] - d * den[1:]
    a = np.zeros((n, n))
    a[0, :] = -den[1:]
    a[1:, :-1] = np.eye(n - 1)
    b = np.zeros((n, 1))
    b[0, 0] = 1.0
    c = r.reshape(1, n)
    return a, b, c, np.array([[d]])


def closed_loop(name):
    """(A_cl, B_cl) with states [x, x_C] and inputs [δe_ref, δn]."""
    sensed, k, zeros, poles, sign = LOOPS[name]
    a, b = plant()
    s = np.zeros((1, 6))
    s[0, sensed] = 1.0
    be = b[:, [0]]
    if not poles:
        return a + sign * be @ (k * s), b
    num = k * np.poly(zeros)
    den = np.poly(poles)
    ac, bc, cc, dc = controllable_canonical(num, den)
    nc = ac.shape[0]
    acl = np.block([[a + sign * be @ dc @ s, sign * be @ cc], [bc @ s, ac]])
    bcl = np.vstack([b, np.zeros((nc, 2))])
    return acl, bcl


def corners_input(t, corners):
    tc, vc = zip(*corners)
    return np.interp(t, tc, vc)


def run_ti(args):
    import control

    acl, bcl = closed_loop(args.loop)
    n = acl.shape[0]
    c = np.zeros((6, n))
    c[:, :6] = np.eye(6)
    sys_cl = control.ss(acl, bcl, c, np.zeros((6, 2)))
    corners = json.loads(args.corners)
    steps = int(round(args.orbits * PERIOD_S / args.dt))
    t = np.arange(steps + 1) * args.dt
    u = np.vstack([corners_input(t, corners), np.zeros_like(t)])
    t0 = time.perf_counter()
    r = control.forced_response(sys_cl, T=t, U=u)
    wall = time.perf_counter() - t0
    phi = np.degrees(np.asarray(r.outputs)[3])
    print(json.dumps({
        "peer": "python-control %s forced_response" % control.__version__,
        "loop": args.loop, "samples": int(t.size), "wall_s": wall,
        "phi_max_abs_deg": float(np.max(np.abs(phi))), "phi_final_deg": float(phi[-1]),
    }))


class Kepler:
    """Warm-started Newton solve of M = E - e sin E (to 1e-15 rad)."""

    def __init__(self, e):
        self.e = e
        self.sq = math.sqrt(1 - e * e)

    def rates(self, t):
        m = math.fmod(N0 * t, 2 * math.pi)
        e = self.e
        ecc = m + e * math.sin(m) if e < 0.8 else math.pi
        for _ in range(50):
            f = ecc - e * math.sin(ecc) - m
            d = f / (1 - e * math.cos(ecc))
            ecc -= d
            if abs(d) < 1e-15:
                break
        ome = 1 - e * math.cos(ecc)
        nu_dot = N0 * self.sq / (ome * ome)
        w2_over = 1.0 / (ome * ome * ome)
        return w2_over, N0 - nu_dot


def run_tv(args):
    from scipy.integrate import solve_ivp
    import scipy

    acl, bcl = closed_loop(args.loop)
    n = acl.shape[0]
    kep = Kepler(args.e)
    b_ref, b_dn = bcl[:, 0].copy(), bcl[:, 1].copy()
    a_t = acl.copy()
    state = {"u": 0.0, "nfev": 0}

    def rhs(t, z):
        w2s, dn = kep.rates(t)
        ds = w2s - 1.0
        a_t[0, 3] = acl[0, 3] + A14 * ds
        a_t[1, 4] = acl[1, 4] + A25 * ds
        a_t[2, 4] = acl[2, 4] + A35 * ds
        a_t[3, 5] = dn
        a_t[5, 3] = -dn
        return a_t @ z + b_ref * state["u"] + b_dn * dn

    t_end = args.orbits * PERIOD_S
    every = args.every
    segments = [(0.0, 1.0, 1.0), (1.0, 2.0, -1.0), (2.0, t_end, 0.0)]
    z = np.zeros(n)
    ts, zs = [0.0], [z.copy()]
    t0 = time.perf_counter()
    nfev = 0
    for a, b, u in segments:
        state["u"] = u
        k0 = int(math.floor(a / every + 1e-9)) + 1
        k1 = int(math.floor(b / every + 1e-9))
        t_eval = [k * every for k in range(k0, k1 + 1)]
        if not t_eval or t_eval[-1] < b:
            t_eval.append(b)
        sol = solve_ivp(rhs, (a, b), z, method="DOP853", rtol=args.rtol, atol=args.atol,
                        t_eval=t_eval)
        if not sol.success:
            print(sol.message, file=sys.stderr)
            sys.exit(1)
        nfev += sol.nfev
        for tk, zk in zip(sol.t, sol.y.T):
            if abs(tk / every - round(tk / every)) < 1e-9:
                ts.append(tk)
                zs.append(zk.copy())
        z = sol.y[:, -1]
    wall = time.perf_counter() - t0
    if args.out:
        with open(args.out, "w") as f:
            f.write("t_s," + ",".join("z%d" % i for i in range(n)) + "\n")
            for tk, zk in zip(ts, zs):
                f.write("%r," % float(tk) + ",".join(repr(float(v)) for v in zk) + "\n")
    print(json.dumps({
        "peer": "scipy %s solve_ivp DOP853" % scipy.__version__, "loop": args.loop,
        "e": args.e, "orbits": args.orbits, "rtol": args.rtol, "atol": args.atol,
        "nfev": nfev, "wall_s": wall,
    }))


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    sub = p.add_subparsers(dest="cmd", required=True)
    ti = sub.add_parser("ti")
    ti.add_argument("--loop", default="lateral")
    ti.add_argument("--orbits", type=float, default=10.0)
    ti.add_argument("--dt", type=float, default=0.01)
    ti.add_argument("--corners", required=True, help="JSON list of [t, value] corner samples")
    tv = sub.add_parser("tv")
    tv.add_argument("--loop", default="lateral")
    tv.add_argument("--orbits", type=float, default=0.25)
    tv.add_argument("--e", type=float, default=0.2)
    tv.add_argument("--rtol", type=float, default=1e-10)
    tv.add_argument("--atol", type=float, default=1e-14)
    tv.add_argument("--every", type=float, default=1.0)
    tv.add_argument("--out")
    args = p.parse_args()
    {"ti": run_ti, "tv": run_tv}[args.cmd](args)


if __name__ == "__main__":
    main()
