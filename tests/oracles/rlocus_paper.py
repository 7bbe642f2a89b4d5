"""Reference data for the root-locus engine (crates/lti/src/rlocus.rs).

Independent of the Rust code: exact rational arithmetic (fractions) for the polynomials and
mpmath at 60 digits for every root, so the reference values carry no float rounding of our own.

For each of the paper's three loops (Muliadi-Jenie-Budiyono, Section 5) and a textbook loop:
* N(s), D(s) of 1 + K N/D = 0, N/D = C0(s) G(s), G the plant from delta_e to the sensed state
  (A from Eq. 2 or Eq. 6, B[:,0] from Eq. 3), C0 the compensator in unit-gain zero-pole form.
  G's numerator and denominator come from the Faddeev-LeVerrier recursion in exact rationals:
  adj(sI - A) = sum_k M_k s^(n-k), M_1 = I, M_k = A M_(k-1) + c_(n-k+1) I,
  c_(n-k) = -tr(A M_k)/k; num = C adj(sI - A) B.
* the closed-loop poles at the design gain (roots of D + K N, both polynomials in full);
* breakaway / break-in points: roots of N D' - N' D after removing the exact common factor
  s^k, with K = -D/N; kept when |Im K| <= 1e-8 |K| (real gain);
* j-omega crossings: positive real roots of Im(D(jw) conj N(jw)) = 0 with K = -D(jw)/N(jw)
  real; each checked by confirming that D + K N has a root within 1e-8 of j w.
Run: tests/oracles/.venv/bin/python tests/oracles/rlocus_paper.py  (writes rlocus_paper.json)
"""

import json
from fractions import Fraction as F
from pathlib import Path

import mpmath as mp

mp.mp.dps = 60


def dec(x: str) -> F:
    return F(x)


A_EQ2 = [
    ["0", "0", "3.7113", "0", "0", "0"],
    ["0.49773", "-9.7138e-4", "-3.4402e-5", "0", "0", "0"],
    ["-4.0326", "3.3636e-5", "-1.1912e-6", "0", "0", "0"],
    ["1", "0", "0", "0", "0", "0"],
    ["0", "1", "0", "0", "0", "0"],
    ["0", "0", "1", "0", "0", "0"],
]
A_EQ6 = [row[:] for row in A_EQ2]
A_EQ6[0][3] = "-6.1872e-7"
A_EQ6[1][4] = "7.2937e-7"
A_EQ6[2][4] = "-1.3422e-7"
B0 = ["0", "-5.1218e-4", "1.7735e-5", "0", "0", "0"]


def mat(rows):
    return [[dec(x) for x in r] for r in rows]


def matmul(a, b):
    n, m, p = len(a), len(b), len(b[0])
    return [[sum((a[i][k] * b[k][j] for k in range(m)), F(0)) for j in range(p)] for i in range(n)]


def faddeev_leverrier(a, b, out_index):
    """(num, den) ascending, exact, of e_out^T (sI - A)^-1 b."""
    n = len(a)
    eye = [[F(int(i == j)) for j in range(n)] for i in range(n)]
    c = [F(0)] * (n + 1)  # ascending, c[n] = 1
    c[n] = F(1)
    m = eye
    num = [F(0)] * n  # ascending
    for k in range(1, n + 1):
        # adj term M_k multiplies s^(n-k)
        num[n - k] = sum((m[out_index][j] * b[j] for j in range(n)), F(0))
        am = matmul(a, m)
        c[n - k] = -sum((am[i][i] for i in range(n)), F(0)) / k
        m = [[am[i][j] + (c[n - k] if i == j else 0) for j in range(n)] for i in range(n)]
    return num, c


def pmul(p, q):
    out = [F(0)] * (len(p) + len(q) - 1)
    for i, x in enumerate(p):
        for j, y in enumerate(q):
            out[i + j] += x * y
    return out


def trim(p):
    p = list(p)
    while len(p) > 1 and p[-1] == 0:
        p.pop()
    return p


def padd(p, q):
    n = max(len(p), len(q))
    return trim([(p[i] if i < len(p) else 0) + (q[i] if i < len(q) else 0) for i in range(n)])


def pscale(p, k):
    return [x * k for x in p]


def pder(p):
    return trim([p[i] * i for i in range(1, len(p))]) if len(p) > 1 else [F(0)]


def strip_common_origin(n, d):
    k = 0
    while n[k] == 0 and d[k] == 0:
        k += 1
    return n[k:], d[k:], k


def roots(p):
    """Roots of an ascending polynomial at 60 digits."""
    p = trim(p)
    if len(p) <= 1:
        return []
    desc = [mp.mpf(x.numerator) / x.denominator for x in reversed(p)]
    # Exact zero roots first (mpmath dislikes them less than numpy, but keep them exact).
    zeros = 0
    while desc[-1] == 0:
        desc.pop()
        zeros += 1
    r = list(mp.polyroots(desc, maxsteps=2000, extraprec=400)) if len(desc) > 1 else []
    return [mp.mpc(0)] * zeros + [mp.mpc(z) for z in r]


def peval(p, s):
    acc = mp.mpc(0)
    for c in reversed(p):
        acc = acc * s + mp.mpf(c.numerator) / c.denominator
    return acc


def cpl(z):
    z = mp.mpc(z)
    return [float(z.real), float(z.imag)]


def sort_key(z):
    return (float(mp.mpc(z).real), float(mp.mpc(z).imag))


def features(num, den):
    n_red, d_red, k0 = strip_common_origin(num, den)
    # Breakaway polynomial N D' - N' D.
    bp = padd(pmul(n_red, pder(d_red)), pscale(pmul(pder(n_red), d_red), -1))
    brk = []
    for s in roots(bp):
        nv = peval(n_red, s)
        if abs(nv) == 0:
            continue
        k = -peval(d_red, s) / nv
        if abs(k.imag) <= mp.mpf("1e-8") * abs(k) and abs(k) > 0:
            brk.append({"s": cpl(s), "gain": float(k.real)})
    brk.sort(key=lambda b: (b["s"][0], b["s"][1]))
    # j-omega crossings: Im(D(jw) conj N(jw)) as a polynomial in w, built from the real and
    # imaginary parts of D(jw) = Dr(w) + j Di(w) (same for N): Di Nr - Dr Ni.
    def parts(p):
        re = [F(0)] * len(p)
        im = [F(0)] * len(p)
        for i, c in enumerate(p):
            # (j w)^i = j^i w^i
            r = i % 4
            if r == 0:
                re[i] = c
            elif r == 1:
                im[i] = c
            elif r == 2:
                re[i] = -c
            else:
                im[i] = -c
        return trim(re), trim(im)

    dr, di = parts(d_red)
    nr, ni = parts(n_red)
    wp = padd(pmul(di, nr), pscale(pmul(dr, ni), -1))
    cross = []
    for w in roots(wp):
        if abs(w.imag) > mp.mpf("1e-20") or w.real <= 0:
            continue
        w = w.real
        s = mp.mpc(0, w)
        k = -peval(d_red, s) / peval(n_red, s)
        if abs(k.imag) > mp.mpf("1e-8") * abs(k):
            continue
        k = k.real
        # Dense-gain check: D + K N has a root at j w.
        cl = roots(padd(den, pscale(num, F(mp.nstr(k, 50)))))
        assert min(abs(z - s) for z in cl) < mp.mpf("1e-8") * max(1, w), (w, k)
        cross.append({"omega": float(w), "gain": float(k)})
    cross.sort(key=lambda c: c["omega"])
    return brk, cross, k0


def loop(name, a_rows, out_index, c0_num, c0_den, gain, label):
    a = mat(a_rows)
    b = [dec(x) for x in B0]
    gnum, gden = faddeev_leverrier(a, b, out_index)
    num = trim(pmul(c0_num, gnum))
    den = trim(pmul(c0_den, gden))
    cl = roots(padd(den, pscale(num, F(gain))))
    cl.sort(key=sort_key)
    brk, cross, k0 = features(num, den)
    return {
        "name": name,
        "description": label,
        "num_ascending": [float(x) for x in num],
        "den_ascending": [float(x) for x in den],
        "design_gain": gain,
        "closed_loop_poles": [cpl(z) for z in cl],
        "open_loop_poles": [cpl(z) for z in sorted(roots(den), key=sort_key)],
        "open_loop_zeros": [cpl(z) for z in sorted(roots(num), key=sort_key)],
        "common_origin_factor": k0,
        "breakaway_points": brk,
        "imaginary_axis_crossings": cross,
    }


def main():
    one = [F(1)]
    s_plus = lambda x: [dec(x), F(1)]  # noqa: E731
    out = {
        "longitudinal": loop(
            "longitudinal", A_EQ2, 4, s_plus("0.498"), s_plus("1"), -29800,
            "theta/delta_e on Eq. 2, C0 = (s+0.498)/(s+1), u = -K C0 theta with K = -29800",
        ),
        "lateral": loop(
            "lateral", A_EQ6, 0, s_plus("4.1"), pmul(s_plus("25.9"), s_plus("2.63")), -1500000,
            "p/delta_e on Eq. 6, C0 = (s+4.1)/((s+25.9)(s+2.63)), u = +1.5e6 C0 p (K = -1.5e6)",
        ),
        "directional": loop(
            "directional", A_EQ6, 2, one, one, 300000,
            "r/delta_e on Eq. 6, C0 = 1, u = -3e5 r (K = +3e5)",
        ),
        "textbook": loop_textbook(),
    }
    path = Path(__file__).with_suffix(".json")
    path.write_text(json.dumps(out, indent=1) + "\n")
    for k, v in out.items():
        print(k, "cl:", v["closed_loop_poles"])
        print("   ol poles:", v["open_loop_poles"])
        print("   ol zeros:", v["open_loop_zeros"])
        print("   brk:", v["breakaway_points"])
        print("   jw:", v["imaginary_axis_crossings"])


def loop_textbook():
    # 1/(s(s+1)(s+2)): den = s^3 + 3 s^2 + 2 s.
    num = [F(1)]
    den = [F(0), F(2), F(3), F(1)]
    brk, cross, k0 = features(num, den)
    cl = roots(padd(den, pscale(num, F(6))))
    cl.sort(key=sort_key)
    return {
        "name": "textbook",
        "description": "1/(s(s+1)(s+2))",
        "num_ascending": [float(x) for x in num],
        "den_ascending": [float(x) for x in den],
        "design_gain": 6.0,
        "closed_loop_poles": [cpl(z) for z in cl],
        "open_loop_poles": [cpl(z) for z in sorted(roots(den), key=sort_key)],
        "open_loop_zeros": [],
        "common_origin_factor": k0,
        "breakaway_points": brk,
        "imaginary_axis_crossings": cross,
    }


if __name__ == "__main__":
    main()
