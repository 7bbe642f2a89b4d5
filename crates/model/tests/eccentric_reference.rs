//! The physically consistent time-varying model linearised about the frame-following reference
//! of an eccentric orbit ([`model::ConsistentModel::a_about_reference`]) against the
//! finite-difference Jacobian of the nonlinear model at that reference.
//!
//! The reference x_ref = (0, ν̇ − n0, 0, 0, 0, 0, −J_y (ν̇ − n0)/I_S) is the nominal of a vehicle
//! whose mean motion is the instantaneous frame rate ν̇ and whose relative rotor rate is
//! Ω_R0 + δΩ_ref; so [`linearize`] of the nonlinear model built with those two parameters (and
//! the true orbit sample: w2, nadir and frame rate at t) is the Jacobian at x_ref. A constant
//! shift of the coordinates does not change a Jacobian, and the motor torque is affine in Ω with
//! the same slope −k whatever its nominal voltage, so only the bias differs; the bias and the
//! affine model's value at x_ref are checked against the nonlinear right-hand side of the true
//! vehicle directly.

use model::nonlinear::{EulerSequence, NonlinearModel, OrbitSample, ReferenceFrame, linearize};
use model::states::{P, Q, THETA};
use model::timevarying::{PhysicalTimeVarying, a_matrix_at};
use model::{ConsistentModel, PhysicalParams, dimensional_example};
use nalgebra::{DMatrix, SVector};
use orbit::Orbit;

/// The brief's tolerance: each entry within 1e-6 of the finite difference, relative to the
/// entry's own size or, for entries that vanish, to the largest entry of its row (a
/// finite-difference zero is ~1e-15 of the row scale, not exactly 0).
const REL_TOL: f64 = 1e-6;

/// Orbit times (s) spread over the period, including perigee (t = 0) and near apogee.
const TIMES_S: [f64; 5] = [0.0, 900.0, 2400.0, 3612.8, 5800.0];

fn shifted_params(p: &PhysicalParams, frame_rate_rad_s: f64) -> PhysicalParams {
    let x_ref = ConsistentModel::new(p).reference_state(frame_rate_rad_s);
    let mut v = *p.values();
    v.mean_motion_rad_s = frame_rate_rad_s;
    v.rotor_rate_rel_platform_rad_s += x_ref[model::states::DELTA_OMEGA];
    PhysicalParams::new(v).expect("a small change of two valid rates stays valid")
}

fn check_orbit(orbit: Orbit, frame: ReferenceFrame, stability: ReferenceFrame) {
    let p = dimensional_example().expect("identifies");
    // The example's mean motion is the paper orbit's (same period, 7225.67 s).
    assert!((p.mean_motion_rad_s() / orbit.mean_motion_rad_s() - 1.0).abs() < 1e-12);
    let tv = PhysicalTimeVarying::new(&p, frame).expect("n0 > 0");
    let truth = NonlinearModel::from_params(&p).expect("k > 0");
    for t in TIMES_S {
        let state = orbit.state_at(t);
        let sample = OrbitSample::new(&state, stability);
        let rates = orbit.rates_at(t);
        let (a, v) = a_matrix_at(&tv, &rates).expect("finite");
        let shifted = NonlinearModel::from_params(&shifted_params(&p, sample.frame_rate_rad_s))
            .expect("k > 0");
        for seq in EulerSequence::ALL {
            let lin = linearize(&shifted, &sample, seq).expect("reference far from gimbal lock");
            for i in 0..7 {
                let row = (0..7).fold(0.0f64, |m, j| m.max(lin.a[(i, j)].abs()));
                for j in 0..7 {
                    let (got, want) = (a[(i, j)], lin.a[(i, j)]);
                    let scale = if want.abs() > 1e-12 * row {
                        want.abs()
                    } else {
                        row
                    };
                    assert!(
                        (got - want).abs() <= REL_TOL * scale,
                        "{frame:?} t {t} {seq:?} A[{i},{j}]: model {got:e}, finite difference \
                         {want:e}"
                    );
                }
            }
            // Ridders' own error estimate is far below the tolerance.
            assert!(lin.a_error.amax() < 1e-10, "{}", lin.a_error.amax());
        }
        // The affine model at x_ref equals the true vehicle's nonlinear ẋ there: bias and the
        // δn drive included (f(x_ref) = A x_ref + bias + B_δn δn by construction).
        let x_ref = ConsistentModel::new(&p).reference_state(sample.frame_rate_rad_s);
        let xs = truth.state_from_linear(&x_ref, &sample, EulerSequence::Euler321);
        let f = truth
            .linear_state_rate(&xs, &sample, EulerSequence::Euler321, 0.0)
            .expect("regular");
        let xr = DMatrix::from_column_slice(7, 1, x_ref.as_slice());
        let mut lin_f = &a * xr;
        for k in 0..7 {
            lin_f[k] += v.bias[k];
        }
        lin_f[THETA] += v.delta_n_rad_s;
        let bias_scale = v.bias[P].abs();
        for k in 0..7 {
            // Rounding of O(1e-4 rad/s²) gyroscopic products that cancel: 1e-9 of the roll bias.
            let scale = if k == P || k == Q { bias_scale } else { 1e-9 };
            assert!(
                (lin_f[k] - f[k]).abs() <= 1e-9 * scale.max(bias_scale),
                "{frame:?} t {t}: ẋ[{k}] linear {:e}, nonlinear {:e}",
                lin_f[k],
                f[k]
            );
        }
        // Second order: halfway to a perturbed state the affine model's error is quadratic in
        // the perturbation (roll 1e-4 rad, yaw rate 1e-6 rad/s, pitch-rate error 1e-5 rad/s).
        let mut dx = SVector::<f64, 7>::zeros();
        dx[3] = 1e-4;
        dx[2] = 1e-6;
        dx[Q] = 1e-5;
        let x1 = x_ref + dx;
        let f1 = truth
            .linear_state_rate(
                &truth.state_from_linear(&x1, &sample, EulerSequence::Euler321),
                &sample,
                EulerSequence::Euler321,
                0.0,
            )
            .expect("regular");
        let d1 = &a * DMatrix::from_column_slice(7, 1, dx.as_slice());
        for k in 0..7 {
            let lin1 = lin_f[k] + d1[k];
            // Quadratic terms: relative size ~ |dx| ~ 1e-4 of the linear change; 1e-3 allows 10×.
            assert!(
                (lin1 - f1[k]).abs() < 1e-3 * (f1[k] - f[k]).abs().max(1e-3 * bias_scale),
                "{frame:?} t {t}: perturbed ẋ[{k}] linear {lin1:e}, nonlinear {:e}",
                f1[k]
            );
        }
    }
}

#[test]
fn reference_jacobian_matches_finite_differences_lvlh_e02() {
    let orbit = Orbit::paper(0.2, 0.0).expect("paper orbit");
    check_orbit(orbit, ReferenceFrame::Lvlh, ReferenceFrame::Lvlh);
    // LVLH: inclination has no effect on the model, and the nonlinear sample agrees.
    let inclined = Orbit::paper(0.2, 30f64.to_radians()).expect("paper orbit");
    check_orbit(inclined, ReferenceFrame::Lvlh, ReferenceFrame::Lvlh);
}

#[test]
fn reference_jacobian_matches_finite_differences_equatorial_e02() {
    let orbit = Orbit::paper(0.2, 30f64.to_radians()).expect("paper orbit");
    check_orbit(
        orbit,
        ReferenceFrame::Equatorial,
        ReferenceFrame::Equatorial,
    );
}

#[test]
fn nominal_linearisation_misses_the_frame_rate_terms() {
    // At e = 0.2 near perigee (ν̇ = 1.53 n0) the nominal linearisation's ψ̇ ← φ entry (n0 for
    // 3-2-1) and ṗ ← q entry (−2 I_YZ n0 / J_x) differ from the reference's (ν̇, −2 I_YZ ν̇/J_x)
    // by 53 %: the terms the reference linearisation adds are not small.
    let p = dimensional_example().expect("identifies");
    let m = ConsistentModel::new(&p);
    let n0 = p.mean_motion_rad_s();
    let nu_dot = 1.531 * n0;
    let w2 = 1.953 * n0 * n0;
    let a_nom = m.a(w2, nu_dot);
    let a_ref = m.a_about_reference(w2, nu_dot);
    use model::states::{PHI, PSI};
    assert!((a_nom[(PSI, PHI)] - n0).abs() < 1e-18);
    assert!((a_ref[(PSI, PHI)] - nu_dot).abs() < 1e-18);
    let ratio = a_ref[(P, Q)] / a_nom[(P, Q)];
    assert!((ratio - 1.531).abs() < 1e-12, "{ratio}");
    // In a circular orbit the two coincide (3-2-1 angles).
    let (c_nom, c_ref) = (m.a(n0 * n0, n0), m.a_about_reference(n0 * n0, n0));
    assert!((c_nom - c_ref).amax() < 1e-15 * c_nom.amax());
}
