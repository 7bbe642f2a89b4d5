"""Reference data for crates/dualspin: identification, paper-form and consistent 7-state models.

Independent of the Rust code. The 7-state model is *not* typed in from the hand derivation: it is
the sympy Jacobian of the nonlinear platform-rotor equations (docs/physics.md section 6) written out
with exact Euler-angle rotations, so it checks the Rust formulas of
crates/dualspin/src/consistent.rs term by term.

Conventions (docs/physics.md section 1): stability axes S with Z_S to nadir, Y_S = +orbit normal
(spin and pitch axis), X_S = Y_S x Z_S (against the velocity). S rotates at nu_dot about +Y_S.
Body B from S by the 3-2-1 (yaw psi, pitch theta, roll phi) rotation C_BS = R1(phi) R2(theta)
R3(psi) (frame rotations); the 1-2-3 and pitch-first 2-1-3 sequences for the kinematic rows.
States x = [p q r phi theta psi dOmega]: p, q, r perturbations of the platform's inertial body rate
about (0, n0, 0); dOmega the rotor rate relative to the platform minus its nominal Omega0.
Inputs u = [de dn]: armature-voltage deviation (V) and dn = n0 - nu_dot (rad/s).

Nonlinear model:
  [ J       I_S y ] [w']   [ -w x (J w + I_S Omega y) + T_gg ]
  [ I_S y^T  I_S  ] [W'] = [  b (e0 + de) - k Omega          ],   e0 = k Omega0 / b
  T_gg = 3 w2 c x (J c),   c = C_BS (0, 0, 1) the nadir in body axes,  w2 = mu / R^3
  w_BS = w - C_BS (0, nu_dot, 0);  Euler rates from w_BS by the exact kinematics.
  J = [[Jx, 0, 0], [0, I_Y + I_S, I_YZ], [0, I_YZ, Jz]].

Outputs (dualspin_consistent.json):
* printed matrices and the identification of docs/physics.md section 3 (my own arithmetic);
* the symbolic reduction check (n0 = 0, w2 = 0, dH_Y = 0) against the paper-form rows;
* A, B, bias of the 7-state model (3-2-1 angles) for the identified parameters (Jz = 1 normalisation),
  circular orbit of period 7225.67 s, w2 = n0^2, and its eigenvalues (numpy);
* A at a sample (w2, nu_dot) and the kinematic rows for three Euler sequences;
* eigenvalues of the printed Eq. 2 and Eq. 6, Eq. 6 with A33 corrected, and the paper form with
  textbook gravity-gradient entries;
* body-frame nutation frequency for the two readings of the rotor rate.
Run: tests/oracles/.venv/bin/python tests/oracles/dualspin_consistent.py
"""

import json
from pathlib import Path

import numpy as np
import sympy as sp

# ---------------------------------------------------------------- printed numbers (Eq. 2, 3, 6)
A13, A21, A22, A23 = 3.7113, 0.49773, -9.7138e-4, -3.4402e-5
A31, A32, A33 = -4.0326, 3.3636e-5, -1.1912e-6
A14, A25, A35 = -6.1872e-7, 7.2937e-7, -1.3422e-7
B21, B31 = -5.1218e-4, 1.7735e-5
PERIOD_S = 7225.67
N0 = 2 * np.pi / PERIOD_S


def paper_a(gg: bool, a33: float = A33) -> np.ndarray:
    a = np.zeros((6, 6))
    a[0, 2] = A13
    a[1, 0], a[1, 1], a[1, 2] = A21, A22, A23
    a[2, 0], a[2, 1], a[2, 2] = A31, A32, a33
    a[3, 0] = a[4, 1] = a[5, 2] = 1.0
    if gg:
        a[0, 3], a[1, 4], a[2, 4] = A14, A25, A35
    return a


# ---------------------------------------------------------------- identification (section 3)
iyz = -B31 / B21  # I_YZ / Jz
iyz_check = -A32 / A22
iyz_over_iy = -A21 / A31
iy = iyz / iyz_over_iy
delta = iy - iyz**2  # Delta / Jz^2
h = -A31 * delta / iy
jx = h / A13
jy_over_iyz = A22 / A23
i_s = jy_over_iyz * iyz - iy
omega0 = h / i_s
b = -B21 * delta
f = (iy + i_s) / i_s
k = -A22 * delta / f
gx = -A14 * jx
# A25 = (-G_Y + iyz G_Z)/delta, A35 = (iyz G_Y - iy G_Z)/delta   (corrected A35)
m_corr = np.array([[-1.0, iyz], [iyz, -iy]]) / delta
gy_c, gz_c = np.linalg.solve(m_corr, [A25, A35])
# as printed: A35 = (iyz G_Y + iy G_Z)/delta
m_print = np.array([[-1.0, iyz], [iyz, iy]]) / delta
gy_p, gz_p = np.linalg.solve(m_print, [A25, A35])
ident = dict(
    iyz_over_jz=iyz, iyz_over_jz_from_a=iyz_check, iyz_over_iy=iyz_over_iy, iy_over_jz=iy,
    delta_over_jz2=delta, h_over_jz=h, jx_over_jz=jx, jy_over_iyz=jy_over_iyz, is_over_jz=i_s,
    omega0_rad_s=omega0, omega0_rpm=omega0 * 60 / (2 * np.pi), b_over_jz=b, k_over_jz=k,
    k_over_b=k / b, gx_over_jz=gx, gx_over_n0sq=gx / N0**2, gy_over_jz_corrected=gy_c,
    gz_over_jz_corrected=gz_c, gy_over_jz_printed=gy_p, gz_over_jz_printed=gz_p,
    a32_model=iyz * k * f / delta, a33_model=iyz**2 * k / (i_s * delta),
)

# ---------------------------------------------------------------- symbolic nonlinear model
p, q, r, phi, th, psi, dW, de, dn = sp.symbols("p q r phi theta psi dW de dn", real=True)
Jx, Jz, IY, IS, IYZ, H, Bm, Km, n0, w2, nud = sp.symbols(
    "Jx Jz IY IS IYZ h b k n0 w2 nudot", real=True)
W0 = H / IS
x = sp.Matrix([p, q, r, phi, th, psi, dW])
u = sp.Matrix([de, dn])


def R1(a):
    return sp.Matrix([[1, 0, 0], [0, sp.cos(a), sp.sin(a)], [0, -sp.sin(a), sp.cos(a)]])


def R2(a):
    return sp.Matrix([[sp.cos(a), 0, -sp.sin(a)], [0, 1, 0], [sp.sin(a), 0, sp.cos(a)]])


def R3(a):
    return sp.Matrix([[sp.cos(a), sp.sin(a), 0], [-sp.sin(a), sp.cos(a), 0], [0, 0, 1]])


# Attitude of B relative to S. The 3-2-1 sequence (yaw psi, pitch theta, roll phi) is the main
# model; the others only change the kinematic rows (see SEQUENCES below).
phid, thd, psid = sp.symbols("phid thd psid")
SEQUENCES = {
    # name: (C_BS, omega_BS in body as a function of the Euler rates)
    "euler321": (R1(phi) * R2(th) * R3(psi),
                 sp.Matrix([phid, 0, 0]) + R1(phi) * sp.Matrix([0, thd, 0])
                 + R1(phi) * R2(th) * sp.Matrix([0, 0, psid])),
    "euler123": (R3(psi) * R2(th) * R1(phi),
                 sp.Matrix([0, 0, psid]) + R3(psi) * sp.Matrix([0, thd, 0])
                 + R3(psi) * R2(th) * sp.Matrix([phid, 0, 0])),
    "pitch_first_213": (R3(psi) * R1(phi) * R2(th),
                        sp.Matrix([0, 0, psid]) + R3(psi) * sp.Matrix([phid, 0, 0])
                        + R3(psi) * R1(phi) * sp.Matrix([0, thd, 0])),
}
C_BS = SEQUENCES["euler321"][0]
J = sp.Matrix([[Jx, 0, 0], [0, IY + IS, IYZ], [0, IYZ, Jz]])
yhat = sp.Matrix([0, 1, 0])
w = sp.Matrix([p, n0 + q, r])
Om = W0 + dW
c = C_BS * sp.Matrix([0, 0, 1])
Tgg = 3 * w2 * c.cross(J * c)
rhs_body = -w.cross(J * w + IS * Om * yhat) + Tgg
e0 = Km * W0 / Bm
rhs_rotor = Bm * (e0 + de) - Km * Om
M = sp.zeros(4, 4)
M[:3, :3] = J
M[:3, 3] = IS * yhat
M[3, :3] = IS * yhat.T
M[3, 3] = IS
acc = M.LUsolve(sp.Matrix([*rhs_body, rhs_rotor]))
nu_dot_sym = n0 - dn


def kinematics(seq):
    c_bs, kin = SEQUENCES[seq]
    w_bs = w - c_bs * sp.Matrix([0, nu_dot_sym, 0])
    return sp.solve(list(kin - w_bs), [phid, thd, psid], dict=True)[0]


sol = kinematics("euler321")
fx = sp.Matrix([acc[0], acc[1], acc[2], sol[phid], sol[thd], sol[psid], acc[3]])
zero = {s: 0 for s in [p, q, r, phi, th, psi, dW, de, dn]}
A_sym = sp.simplify(fx.jacobian(x).subs(zero))
B_sym = sp.simplify(fx.jacobian(u).subs(zero))
bias_sym = sp.simplify(fx.subs(zero))

# Time-varying parametrisation: replace n0 - dn in the kinematics by a free nu_dot.
# The frame rate nu_dot enters the kinematics at zeroth order (theta' = q + n0 - nu_dot), so the
# Jacobian at x = 0 for a free nu_dot keeps products (n0 - nu_dot) * angle, and those depend on
# the attitude parametrisation: record the kinematic rows for each sequence.
zero_x = {s: 0 for s in [p, q, r, phi, th, psi, dW, de]}
fx_tv = fx.subs(dn, n0 - nud)
A_tv_sym = sp.simplify(fx_tv.jacobian(x).subs(zero_x))
kin_rows = {}
for seq in SEQUENCES:
    ks = kinematics(seq)
    rows = sp.Matrix([ks[phid], ks[thd], ks[psid]]).subs(dn, n0 - nud)
    kin_rows[seq] = sp.simplify(rows.jacobian(x).subs(zero_x))
    print(seq, kin_rows[seq])

# ---------------------------------------------------------------- reduction check
red = {n0: 0, w2: 0}
A0 = A_sym.subs(red)
B0 = B_sym.subs(red)
dW_elim = -((IY + IS) * q + IYZ * r) / IS
Delta = IY * Jz - IYZ**2
paper_rows = {
    (0, 2): H / Jx,
    (1, 0): IYZ * H / Delta, (1, 1): -Jz * Km * ((IY + IS) / IS) / Delta,
    (1, 2): -Jz * Km * IYZ / (IS * Delta),
    (2, 0): -IY * H / Delta, (2, 1): IYZ * Km * ((IY + IS) / IS) / Delta,
    (2, 2): IYZ**2 * Km / (IS * Delta),
}
reduction_ok = True
xs = [p, q, r]
for i in range(3):
    row = sum(A0[i, j] * x[j] for j in range(7)).subs(dW, dW_elim)
    for j in range(3):
        coeff = sp.expand(row).coeff(xs[j])
        want = paper_rows.get((i, j), 0)
        if sp.simplify(coeff - want) != 0:
            reduction_ok = False
            print("reduction mismatch", i, j, coeff, want)
b_ok = sp.simplify(B0[1, 0] + Jz * Bm / Delta) == 0 and sp.simplify(B0[2, 0] - IYZ * Bm / Delta) == 0
reduction_ok = reduction_ok and b_ok

# ---------------------------------------------------------------- numbers
vals = {Jx: jx, Jz: 1.0, IY: iy, IS: i_s, IYZ: iyz, H: h, Bm: b, Km: k, n0: N0, w2: N0**2}
A_num = np.array(A_sym.subs(vals).evalf(), dtype=float)
B_num = np.array(B_sym.subs(vals).evalf(), dtype=float)
bias_num = np.array(bias_sym.subs(vals).evalf(), dtype=float).ravel()
eig7 = np.linalg.eigvals(A_num)
# gravity gradient only (n0 = 0 in the gyroscopic and kinematic terms): isolates the effect of
# keeping dOmega (finding F8)
vals_gg_only = dict(vals)
vals_gg_only[n0] = 0.0
eig7_gg_only = np.linalg.eigvals(np.array(A_sym.subs(vals_gg_only).evalf(), dtype=float))

# time-varying sample: w2 = 1.953 n0^2, nu_dot = 1.531 n0 (perigee of e = 0.2)
tv_vals = dict(vals)
tv_vals[w2] = 1.953 * N0**2
tv_vals[nud] = 1.531 * N0
A_tv_num = np.array(A_tv_sym.subs(tv_vals).evalf(), dtype=float)
kin_tv = {seq: np.array(m.subs(tv_vals).evalf(), dtype=float).tolist() for seq, m in kin_rows.items()}


def nutation(a):
    ev = np.linalg.eigvals(a)
    return float(max(ev.imag))


# readings of the rotor rate (docs/physics.md 4.12), in orbit with rotor spinning along +Y_S:
#  relative: h_rel = I_S Omega_R0 = h;  inertial-fixed: h_rel = h - I_S w_y;  against: n0 -> -n0
v_inertial = dict(vals)
v_inertial[H] = h - i_s * N0
v_against = dict(vals)
v_against[n0] = -N0
v_against_inertial = dict(v_against)
v_against_inertial[H] = h + i_s * N0
nut = dict(
    relative=nutation(np.array(A_sym.subs(vals).evalf(), dtype=float)),
    inertial_fixed=nutation(np.array(A_sym.subs(v_inertial).evalf(), dtype=float)),
    relative_against_orbit=nutation(np.array(A_sym.subs(v_against).evalf(), dtype=float)),
    inertial_fixed_against_orbit=nutation(
        np.array(A_sym.subs(v_against_inertial).evalf(), dtype=float)),
)

# paper form with textbook gravity gradient, same inertias, w2 = n0^2
jy = iy + i_s
tb = dict(
    a14=3 * N0**2 * (1.0 - jy) / jx,
    a25=3 * N0**2 * (1.0 * (1.0 - jx) + iyz**2) / delta,
    a35=3 * N0**2 * iyz * (jx - 1.0 - iy) / delta,
)
a_tb = paper_a(False, a33=ident["a33_model"])
a_tb[0, 3], a_tb[1, 4], a_tb[2, 4] = tb["a14"], tb["a25"], tb["a35"]


def cl(ev):
    ev = sorted(ev, key=lambda z: (round(z.real, 12), z.imag))
    return [[float(z.real), float(z.imag)] for z in ev]


out = dict(
    period_s=PERIOD_S, n0_rad_s=N0,
    identification=ident,
    reduction_matches_paper_form=bool(reduction_ok),
    consistent=dict(a=A_num.tolist(), b=B_num.tolist(), bias=bias_num.tolist(), eig=cl(eig7),
                    eig_gg_only_n0_zero=cl(eig7_gg_only)),
    consistent_tv_sample=dict(w2_over_n0sq=1.953, nu_dot_over_n0=1.531, a=A_tv_num.tolist(),
                              kinematic_rows=kin_tv),
    nutation_rad_s=nut,
    eig_eq2=cl(np.linalg.eigvals(paper_a(False))),
    eig_eq6=cl(np.linalg.eigvals(paper_a(True))),
    eig_eq6_a33_corrected=cl(np.linalg.eigvals(paper_a(True, a33=-A33))),
    eig_eq2_a33_corrected=cl(np.linalg.eigvals(paper_a(False, a33=-A33))),
    textbook_gg=tb,
    eig_paper_form_textbook_gg=cl(np.linalg.eigvals(a_tb)),
)
print("A_sym =")
sp.pprint(A_sym)
print("bias =", bias_sym.T)
print(json.dumps(out, indent=1))
Path(__file__).with_suffix(".json").write_text(json.dumps(out, indent=1) + "\n")
