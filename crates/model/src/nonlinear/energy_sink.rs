//! Nutation damping by the despin motor against the classic dual-spin energy-sink criterion,
//! and what active nutation damping (DANDE) changes.
//!
//! # Energy-sink criterion (Likins 1967; Iorillo 1965; Hughes 1986, dual-spin chapter)
//! A quasi-rigid dual spinner with constant |H| nutating at small angle θ: body i (platform p,
//! rotor r) spinning at ω_i about the spin axis sees the nutation at λ_i = ω_i − ω_c, where
//! ω_c is the inertial coning rate. Power P_i < 0 drained from body i changes the nutation as
//! ```text
//! d(θ²)/dt = −(2/H) Σ_i P_i/λ_i      ⇒   σ = −(1/(H θ²)) Σ_i ⟨P_i⟩/λ_i        (amplitude rate)
//! stable ⇔ Σ_i ⟨P_i⟩/λ_i > 0 ⇔ D_p/|λ_p| > D_r/λ_r   (D_i = −⟨P_i⟩, λ_p < 0 < λ_r)
//! ```
//! Here the platform is nearly despun (ω_p = n0), the rotor spins at n0 + Ω_R0 and the platform
//! sees the nutation at the body-frame frequency ω_n, so ω_c = n0 + ω_n, λ_p = −ω_n and
//! λ_r = Ω_R0 − ω_n (1.89 rad/s for the paper's vehicle, prolate: J_y/√(J_x J_z) = 0.94 < 1). Platform
//! dissipation stabilises, rotor dissipation destabilises.
//!
//! # The despin motor as an energy sink
//! The motor and bearing act between the bodies with the axial torque τ = b δe − k δΩ on the
//! rotor (−τ on the platform). The powers into the bodies are P_r = τ (q + δΩ) (the rotor's
//! inertial axial rate) and P_p = −τ q, averaged over the nutation mode x = Re(v e^{λt}) of the
//! linear model ([`crate::ConsistentModel`]): ⟨a b⟩ = ½ Re(a b̄). In the passive case
//! (δe = 0) ⟨P_r⟩ = I_S d⟨δω_r²/2⟩/dt ≈ 0: the whole interface dissipation k⟨δΩ²⟩ is drawn from
//! the *platform* (through I_YZ, which couples the nutation into q and δΩ), so the motor acts as
//! a platform energy sink and damps the prolate vehicle: σ ≈ −1.48e-6 /s (e-folding 7.8 days),
//! the eigenvalue's real part to 0.1 %. Bearing friction with the motor circuit open
//! ([`super::model::MotorDrive::OpenCircuit`]) is the same mechanism with k replaced by c.
//!
//! θ² is the mode's mean-square nutation angle ⟨|H_⊥|²⟩/H² with H_⊥ = (J_x p, I_YZ q + J_z r).
//!
//! # DANDE
//! Closing a loop on δe turns the interface torque into an active platform sink. The criterion's
//! verdict stays right, but the loops drive the axial motion so hard (δΩ, q comparable with the
//! transverse rates) that the quasi-rigid estimate of σ is off: by 8 % for the θ loop, 9× for the
//! p loop and 190× for the r loop (estimates −0.131, −2.31, −501 /s against the eigenvalues'
//! −0.121, −0.262, −2.66 /s); the eigenvalue is then the authority and the estimate is only
//! reported.

use crate::DualspinError;
use crate::consistent::ConsistentModel;
use crate::params::{ParamValues, PhysicalParams};
use crate::states::{CONSISTENT_STATES, DELTA_OMEGA, P, Q, R};
use lti::Complex64;
use nalgebra::{DMatrix, DVector};
use serde::Serialize;

/// Oscillatory modes below this frequency (rad/s) are not nutation (the orbital modes are at
/// n0 ≈ 8.7e-4 rad/s); the loops' nutation pairs sit between 2.8 and 3.9 rad/s.
pub const NUTATION_MIN_FREQUENCY_RAD_S: f64 = 0.5;

/// The energy-sink analysis of one nutation mode.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct EnergySinkMode {
    /// The mode's eigenvalue (closed or open loop), 1/s.
    #[serde(serialize_with = "lti::serde_complex::one")]
    pub eigenvalue: Complex64,
    /// λ_p = −ω_n, the nutation frequency seen by the platform, rad/s.
    pub lambda_platform_rad_s: f64,
    /// λ_r = Ω_R0 − ω_n, the nutation frequency seen by the rotor, rad/s.
    pub lambda_rotor_rad_s: f64,
    /// ⟨P_p⟩/θ², mean power into the platform per mean-square nutation angle, W/rad².
    pub platform_power_w_per_rad2: f64,
    /// ⟨P_r⟩/θ², mean power into the rotor per mean-square nutation angle, W/rad².
    pub rotor_power_w_per_rad2: f64,
    /// The criterion's amplitude rate σ = −(1/(H θ²)) Σ ⟨P_i⟩/λ_i, 1/s.
    pub predicted_rate_per_s: f64,
    /// Σ ⟨P_i⟩/λ_i > 0: the criterion predicts decay.
    pub criterion_stable: bool,
    /// The rotor dissipation per θ² that the platform sink still outweighs,
    /// D_r,max = D_p λ_r/|λ_p|, W/rad² (a rotor damper dissipating more makes the nutation grow).
    pub tolerable_rotor_dissipation_w_per_rad2: f64,
}

/// The vehicle's shape and the analysed modes.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct EnergySink {
    /// Spin-axis over transverse inertia, J_y / sqrt(J_x J_z) (< 1: prolate).
    pub inertia_ratio: f64,
    /// Whether the vehicle is prolate.
    pub prolate: bool,
    /// The nutation modes (imaginary part above [`NUTATION_MIN_FREQUENCY_RAD_S`]).
    pub modes: Vec<EnergySinkMode>,
}

/// The motor loop open (δe = 0) with interface damping `damping_nms_per_rad` in place of k
/// (k itself for the despin motor at constant voltage; the friction c alone for an open motor
/// circuit).
pub fn passive_energy_sink(
    params: &PhysicalParams,
    damping_nms_per_rad: f64,
) -> Result<EnergySink, DualspinError> {
    let p = PhysicalParams::new(ParamValues {
        motor_damping_nms_per_rad: damping_nms_per_rad,
        ..*params.values()
    })?;
    let m = ConsistentModel::new(&p).circular();
    let a = DMatrix::from_column_slice(CONSISTENT_STATES, CONSISTENT_STATES, m.a.as_slice());
    closed_loop_energy_sink(&p, &a, &DVector::zeros(CONSISTENT_STATES))
}

/// A closed loop: `a_closed` is its state matrix with states [x (7, [`crate::states`]), x_C]
/// and δe = `delta_e_gain` · z. Every nutation mode is analysed (module docs).
pub fn closed_loop_energy_sink(
    params: &PhysicalParams,
    a_closed: &DMatrix<f64>,
    delta_e_gain: &DVector<f64>,
) -> Result<EnergySink, DualspinError> {
    let n = a_closed.nrows();
    if a_closed.ncols() != n || delta_e_gain.len() != n || n < CONSISTENT_STATES {
        return Err(DualspinError::Lti(lti::LtiError::Dimension {
            what: "energy sink: closed-loop A (square, ≥ 7 states) and δe gain",
            expected_rows: n,
            expected_cols: n,
            rows: a_closed.ncols(),
            cols: delta_e_gain.len(),
        }));
    }
    let (jx, jz, iyz) = (
        params.jx_kgm2(),
        params.jz_kgm2(),
        params.iyz_platform_kgm2(),
    );
    let (b, k) = (
        params.motor_gain_nm_per_v(),
        params.motor_damping_nms_per_rad(),
    );
    let n0 = params.mean_motion_rad_s();
    let h = params.jy_total_kgm2() * n0 + params.rotor_momentum_rel_nms();
    let om = params.rotor_rate_rel_platform_rad_s();
    let avg = |x: Complex64, y: Complex64| 0.5 * (x * y.conj()).re;
    let mut modes = Vec::new();
    for lam in a_closed.complex_eigenvalues().iter() {
        if lam.im <= NUTATION_MIN_FREQUENCY_RAD_S {
            continue;
        }
        let v = eigenvector(a_closed, *lam)?;
        let de: Complex64 = (0..n).map(|i| v[i] * delta_e_gain[i]).sum();
        let (p, q, r, dw) = (v[P], v[Q], v[R], v[DELTA_OMEGA]);
        let tau = de * b - dw * k;
        let hx = p * jx;
        let hz = q * iyz + r * jz;
        let theta2 = (avg(hx, hx) + avg(hz, hz)) / (h * h);
        let pp = avg(-tau, q) / theta2;
        let pr = avg(tau, q + dw) / theta2;
        let lp = -lam.im;
        let lr = om - lam.im;
        let sum = pp / lp + pr / lr;
        modes.push(EnergySinkMode {
            eigenvalue: *lam,
            lambda_platform_rad_s: lp,
            lambda_rotor_rad_s: lr,
            platform_power_w_per_rad2: pp,
            rotor_power_w_per_rad2: pr,
            predicted_rate_per_s: -sum / h,
            criterion_stable: sum > 0.0,
            tolerable_rotor_dissipation_w_per_rad2: -pp * lr / lp.abs(),
        });
    }
    modes.sort_by(|a, b| b.eigenvalue.im.total_cmp(&a.eigenvalue.im));
    let ratio = params.jy_total_kgm2() / (jx * jz).sqrt();
    Ok(EnergySink {
        inertia_ratio: ratio,
        prolate: ratio < 1.0,
        modes,
    })
}

/// An eigenvector of `a` for eigenvalue `lam` by two steps of inverse iteration with a shift
/// 1e-10 |λ| off the eigenvalue (so that A − λI is invertible but the eigen-direction dominates
/// by ~1e10 per step). Normalised to unit length.
fn eigenvector(a: &DMatrix<f64>, lam: Complex64) -> Result<DVector<Complex64>, DualspinError> {
    let n = a.nrows();
    let shift = lam * (1.0 + 1e-10);
    let m = DMatrix::from_fn(n, n, |i, j| {
        let d = if i == j {
            shift
        } else {
            Complex64::new(0.0, 0.0)
        };
        Complex64::new(a[(i, j)], 0.0) - d
    });
    let lu = m.lu();
    let mut v = DVector::from_element(n, Complex64::new(1.0, 0.0));
    for _ in 0..2 {
        v = lu
            .solve(&v)
            .ok_or(DualspinError::Lti(lti::LtiError::NoConvergence {
                algorithm: "energy sink: inverse iteration (singular shifted matrix)",
                iterations: 0,
            }))?;
        let norm = v.iter().map(|z| z.norm_sqr()).sum::<f64>().sqrt();
        v /= Complex64::new(norm, 0.0);
    }
    Ok(v)
}
