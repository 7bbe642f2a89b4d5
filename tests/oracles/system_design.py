"""Reference data for design::system (the joint despin design), independent of the Rust code.

The 7-state consistent model about the circular orbit (docs/physics.md section 5.2, 3-2-1 angles)
is built here from the default scenario's physical parameters with numpy; the design rules of
crates/design/src/system.rs (pitch lead with its gain crossover at w_c; DANDE band-pass at the
nutation frequency of the pitch-closed plant, gain by bisection to the decay target) are applied
with numpy eigenvalues, and the margins at the three break points are read off a dense frequency
grid (1e-6..1e3 rad/s, 400 points per decade, plus 40001 points within +-0.3 rad/s of nutation)
with linear interpolation at the crossings. Run: python3 tests/oracles/system_design.py
"""
import json, math
import numpy as np

# Default scenario (crates/scenario/src/default.toml).
Jx, Jz, IY, IS, IYZ = 548.0559373, 506.5541542, 142.1103752, 353.1572322, 17.54019666
Om, b, k = 5.759474292, 0.07247501658, 0.09801285621
T = 7225.67
n0 = 2 * math.pi / T
w2 = n0 ** 2
Jy = IY + IS
h = IS * Om
D = IY * Jz - IYZ ** 2

A = np.zeros((7, 7)); B = np.zeros(7)
P, Q, R, PHI, TH, PSI, W = range(7)
A[P, Q] = -2 * IYZ * n0 / Jx
A[P, R] = (h + n0 * (Jy - Jz)) / Jx
A[P, PHI] = 3 * w2 * (Jz - Jy) / Jx
A[Q, P] = IYZ * (h + n0 * (Jy - Jx + Jz)) / D
A[Q, TH] = 3 * w2 * (IYZ ** 2 + Jz ** 2 - Jx * Jz) / D
A[Q, W] = Jz * k / D; B[Q] = -Jz * b / D
A[R, P] = -(IY * h + n0 * (IY * Jy - IY * Jx + IYZ ** 2)) / D
A[R, TH] = -3 * w2 * IYZ * (IY - Jx + Jz) / D
A[R, W] = -IYZ * k / D; B[R] = IYZ * b / D
A[W] = -A[Q]; A[W, W] += -k / IS; B[W] = b / IS - B[Q]
A[PHI, P] = 1; A[PHI, PSI] = -n0
A[TH, Q] = 1
A[PSI, R] = 1; A[PSI, PHI] = n0

wc, rho, zf, target = 0.3, 9.0, 0.5, 0.2
z, p = wc / math.sqrt(rho), wc * math.sqrt(rho)

def G(Am, Bm, s, i):
    return np.linalg.solve(s * np.eye(len(Am)) - Am, Bm)[i]

def close(Am, Bm, num, den, i):
    """u = u_ref - C(s) x_i with C = num/den (descending coefficients), controllable canonical."""
    n = len(Am); m = len(den) - 1
    den = np.array(den, float); num = np.array(num, float)
    num = np.concatenate([np.zeros(m + 1 - len(num)), num]) / den[0]; den = den / den[0]
    d = num[0]; c = (num[1:] - d * den[1:])[::-1]
    Ac = np.zeros((m, m)); Ac[:-1, 1:] = np.eye(m - 1); Ac[-1] = -den[1:][::-1]
    Bc = np.zeros(m); Bc[-1] = 1
    Acl = np.zeros((n + m, n + m)); Acl[:n, :n] = Am; Acl[n:, n:] = Ac
    Acl[n:, i] += Bc; Acl[:n, i] -= Bm * d; Acl[:n, n:] -= np.outer(Bm, c)
    Bcl = np.concatenate([Bm, np.zeros(m)])
    return Acl, Bcl

# 1. Pitch loop.
g = G(A, B, 1j * wc, TH)
c0 = (1j * wc + z) / (1j * wc + p)
kmag = 1 / abs(c0 * g)
best = None
for sgn in (-1, 1):
    Acl, Bcl = close(A, B, [sgn * kmag, sgn * kmag * z], [1, p], TH)
    ev = np.linalg.eigvals(Acl)
    worst = max(e.real for e in ev if abs(e) > 1e-6 and abs(abs(e.imag) - n0) > 1e-6)
    if best is None or worst < best[0]:
        best = (worst, sgn * kmag, Acl, Bcl)
_, Kt, A1, B1 = best
ev1 = np.linalg.eigvals(A1)
wn = max(abs(e.imag) for e in ev1)

def decay(Kn):
    Acl, _ = close(A1, B1, [Kn, 0], [1, 2 * zf * wn, wn ** 2], R)
    ev = np.linalg.eigvals(Acl)
    return min(-e.real for e in ev if abs(e.imag) > 0.3 * wn), Acl

lo, hi = 0.0, 2 * zf * wn
while decay(hi)[0] < target:
    lo, hi = hi, 2 * hi
for _ in range(100):
    mid = 0.5 * (lo + hi)
    if decay(mid)[0] >= target: hi = mid
    else: lo = mid
Kn = hi
_, Aj = decay(Kn)
evj = np.linalg.eigvals(Aj)

def Ct(s): return Kt * (s + z) / (s + p)
def Cn(s): return Kn * s / (s * s + 2 * zf * wn * s + wn ** 2)
Ad, Bd = close(A, B, [Kn, 0], [1, 2 * zf * wn, wn ** 2], R)
w = np.unique(np.concatenate([np.logspace(-6, 3, 9 * 400 + 1), wn + np.linspace(-0.3, 0.3, 40001)]))
w = w[np.abs(w - n0) > 1e-6 * n0]
def L_act(x): s = 1j * x; return Ct(s) * G(A, B, s, TH) + Cn(s) * G(A, B, s, R)
def L_th(x): s = 1j * x; return Ct(s) * G(Ad, Bd, s, TH)
def L_r(x): s = 1j * x; return Cn(s) * G(A1, B1, s, R)

def margins(L):
    v = np.array([L(x) for x in w])
    gms, pms = [], []
    for i in range(len(w) - 1):
        a, c = v[i], v[i + 1]
        if np.sign(a.imag) != np.sign(c.imag) and (a.real < 0 or c.real < 0):
            t = a.imag / (a.imag - c.imag); x = w[i] + t * (w[i + 1] - w[i]); y = L(x)
            if y.real < 0: gms.append([x, -20 * math.log10(abs(y))])
        if np.sign(abs(a) - 1) != np.sign(abs(c) - 1):
            t = (abs(a) - 1) / (abs(a) - abs(c)); x = w[i] + t * (w[i + 1] - w[i]); y = L(x)
            pms.append([x, 180 - abs(math.degrees(np.angle(y)))])
    return {"gain_margins_db": gms, "phase_margins_deg": pms}

out = {
    "pitch_gain_v_per_rad": Kt, "pitch_zero_rad_s": z, "pitch_pole_rad_s": p,
    "nutation_rad_s": wn, "dande_gain": Kn,
    "joint_poles": sorted([[e.real, e.imag] for e in evj]),
    "margins": {"actuator": margins(L_act), "theta": margins(L_th), "r": margins(L_r)},
}
json.dump(out, open(__file__.replace(".py", ".json"), "w"), indent=1)
print(json.dumps(out, indent=1)[:2000])
