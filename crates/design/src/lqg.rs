//! The modern cross-check of the joint despin design (docs/attitude-system.md §2.1): an LQG
//! controller (LQR state feedback on a Kalman filter) on the motor-reachable part of the
//! consistent model, with the same measurements (θ, r) and the same actuator δe, compared with
//! the classical design of [`crate::system`] on the same figures.
//!
//! # Reduction to the reachable subsystem
//! The consistent plant from δe has two modes no δe-only design can move (docs/physics.md
//! §4.13): the undamped orbital roll–yaw pair ±i n0 (the direction of H) and the axial-momentum
//! mode at 0; on the imaginary axis and (to 1e−8) uncontrollable, they make the Riccati
//! equation unsolvable (its Hamiltonian has eigenvalues on the axis). They are removed by
//! modal truncation ([`lti::ss::modal_part`]): the open plant's modes whose PBH reach from δe
//! (normalised σ relative to the best-reached mode) is below [`crate::system::REACH_TOL`] are
//! dropped, the rest (nutation pair, pitch pair, motor) kept, x ≈ T_k w, w = L_k x.
//!
//! # Design (on the reduced (A_k, B_k, C_k), outputs y = [θ, r])
//! ```text
//! LQR:     J = ∫ (ρ (θ²/θ_m² + (p² + r²)/ν_m²) + δe²/V_m²) dt            (Bryson's rule)
//!          Q_w = ρ T_kᵀ C_zᵀ C_z T_k (C_z: θ, p, r scaled by 1/θ_m, 1/ν_m, 1/ν_m),
//!          R = 1/V_m²,  K = R⁻¹ B_kᵀ X
//! Kalman:  process noise σ_u on δe and σ_d on each body rate, W = σ_u² B_k B_kᵀ + σ_d² L_k E Eᵀ L_kᵀ
//!          (E: the p, q, r columns), measurement noise V = diag(σ_θ², σ_r²),
//!          L = P C_kᵀ V⁻¹ from the dual CARE A_k P + P A_kᵀ − P C_kᵀ V⁻¹ C_k P + W = 0
//! control: ŵ' = A_k ŵ + B_k δe + L (y − C_k ŵ),   δe = −K ŵ
//! ```
//! Both CAREs are solved by [`lti::riccati::solve_care`] (sign function + Newton–Kleinman,
//! residual checked), scaled (δe in V_m, y in units of its noise, each modal coordinate to a
//! unit weight) so that both are well conditioned. ρ scales the state weight: the smallest ρ
//! (bisection in log ρ) at which the nutation pair decays at the classical design's rate, so
//! that the two designs are compared at equal nutation damping, on the other modes, margins
//! and voltage. (A prescribed degree of stability, the CAREs of A_k + αI, is not possible
//! here: the axial momentum H_y, which the internal motor torque cannot change, becomes a
//! closed-loop mode near 0 that no gain moves, and the shifted CARE has no stabilising
//! solution.)
//!
//! # Figures of both designs (each controller as δe = −K(s) y on the full 7-state plant)
//! The closed-loop modes with their reach (as in [`crate::system`]), the nutation decay and the
//! slowest reachable decay, the margins at the actuator (loop broken at δe, L = K(jω) G_y(jω),
//! the 1 + L convention of [`lti::margins::crossings`]), and the peak |δe| of the linear closed
//! loop from the evaluation's initial nutation (exact discretisation at 0.01 s over 100 s).

use crate::DesignError;
use crate::system::{
    CANCEL_EXCLUDE_REL, DespinDesign, ModeSummary, REACH_TOL, SystemMode, classify_mode,
    nutation_decay, reaches, settling_2pct_s,
};
use lti::margins::crossings::{Margins, frequency_grid, margins};
use lti::riccati::solve_care;
use lti::timeresp::discretize::Discretized;
use lti::{Complex64, StateSpace};
use model::states::{DELTA_E, P, PHI, PSI, Q, R, THETA};
use nalgebra::DMatrix;
use serde::Serialize;

/// What the LQG cross-check is asked to be.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct LqgSpec {
    /// θ_m, rad: the pitch error weighted as one unit (the 0.047° pointing budget).
    pub pointing_rad: f64,
    /// ν_m, rad/s: the transverse rate weighted as one unit (the rate of 0.01° of nutation,
    /// ν |H|/J_x = 6.6e−4 rad/s on the default vehicle).
    pub nutation_rate_rad_s: f64,
    /// V_m, V: the voltage weighted as one unit (DANDE's share of the 28 V drive, 16.2 V).
    pub voltage_v: f64,
    /// σ_u, V: process noise on δe for the Kalman filter.
    pub process_noise_v: f64,
    /// σ_d, rad/s²: disturbance-torque noise on each body rate p, q, r (per unit inertia),
    /// so that every kept mode is driven (the filter then has no pole on the axis).
    pub rate_process_noise_rad_s2: f64,
    /// ρ, the state-weight scale (`None`: the smallest at which the nutation decays at the
    /// classical design's rate, by bisection).
    pub state_weight_scale: Option<f64>,
    /// σ_θ, rad: Earth-sensor noise (0.005°, a fine Earth sensor).
    pub theta_noise_rad: f64,
    /// σ_r, rad/s: nutation-sensor noise.
    pub rate_noise_rad_s: f64,
}

impl Default for LqgSpec {
    fn default() -> Self {
        Self {
            pointing_rad: 0.047f64.to_radians(),
            nutation_rate_rad_s: 6.6e-4,
            voltage_v: 16.2,
            process_noise_v: 1.0,
            rate_process_noise_rad_s2: 1e-6,
            state_weight_scale: None,
            theta_noise_rad: 0.005f64.to_radians(),
            rate_noise_rad_s: 1e-5,
        }
    }
}

/// The figures of one controller on the full plant.
#[derive(Debug, Clone, Serialize)]
pub struct ControllerFigures {
    /// Every closed-loop mode.
    pub modes: Vec<SystemMode>,
    /// Nutation decay rate, 1/s.
    pub nutation_decay_per_s: f64,
    /// Nutation 2 % time, s.
    pub nutation_settling_2pct_s: f64,
    /// Slowest motor-reachable decay rate, 1/s.
    pub slowest_reachable_decay_per_s: f64,
    /// Margins with the loop broken at δe.
    pub actuator_margins: Margins,
    /// Smallest |gain margin| at δe, dB.
    pub actuator_min_gain_margin_db: Option<f64>,
    /// Smallest phase margin at δe, degrees.
    pub actuator_min_phase_margin_deg: Option<f64>,
    /// Peak |δe| of the linear closed loop from the initial nutation, V.
    pub peak_delta_e_v: f64,
}

/// The LQG cross-check and the classical design's same figures.
#[derive(Debug, Clone, Serialize)]
pub struct LqgCrossCheck {
    /// What was asked.
    pub spec: LqgSpec,
    /// The initial transverse rate p0 of the voltage figure, rad/s.
    pub initial_p_rad_s: f64,
    /// Open-plant eigenvalues kept (motor-reachable).
    #[serde(serialize_with = "lti::serde_complex::list")]
    pub kept_modes: Vec<Complex64>,
    /// Open-plant eigenvalues dropped (not motor-reachable).
    #[serde(serialize_with = "lti::serde_complex::list")]
    pub dropped_modes: Vec<Complex64>,
    /// The state-weight scale ρ found.
    pub state_weight_scale: f64,
    /// LQR gain K on the reduced coordinates, V per unit.
    pub lqr_gain: Vec<f64>,
    /// Relative residual of the LQR CARE.
    pub lqr_residual: f64,
    /// Relative residual of the Kalman CARE.
    pub kalman_residual: f64,
    /// The reduced plant (A_k, B_k, C_k) from δe to [θ, r].
    #[serde(skip)]
    pub reduced: StateSpace,
    /// The Kalman gain L (n_k × 2).
    #[serde(skip)]
    pub kalman_gain: DMatrix<f64>,
    /// The LQG controller ŵ' = A_c ŵ + L y, δe = −K ŵ, as (A_c, L, K, 0).
    #[serde(skip)]
    pub controller: StateSpace,
    /// The LQG controller on the full plant.
    pub lqg: ControllerFigures,
    /// The classical controller, same figures.
    pub classical: ControllerFigures,
}

/// A controller δe = −K(s) y, y = [θ, r]: (A_k, B_k (n_k×2), C_k (1×n_k), D_k (1×2)).
struct OutputFeedback {
    ss: StateSpace,
}

fn plant_y(plant: &StateSpace) -> Result<StateSpace, DesignError> {
    Ok(plant.subsystem(&[DELTA_E], &[THETA, R])?)
}

/// The classical controller [C_θ(s), C_n(s)] as one state-space block (the feedback sign of
/// each loop folded in so that δe = −K(s) y).
fn classical_controller(d: &DespinDesign) -> Result<OutputFeedback, DesignError> {
    let blocks = [
        (d.pitch.compensator(), d.pitch.feedback().factor()),
        (d.dande.compensator(), d.dande.feedback().factor()),
    ];
    let parts: Vec<StateSpace> = blocks
        .iter()
        .map(|(c, _)| StateSpace::from_tf(&c.tf()?).map_err(DesignError::from))
        .collect::<Result<_, _>>()?;
    let n: usize = parts.iter().map(StateSpace::n_states).sum();
    let (mut a, mut b, mut c, mut dd) = (
        DMatrix::zeros(n, n),
        DMatrix::zeros(n, 2),
        DMatrix::zeros(1, n),
        DMatrix::zeros(1, 2),
    );
    let mut o = 0;
    for (j, (p, (_, sign))) in parts.iter().zip(blocks).enumerate() {
        let k = p.n_states();
        // Negative feedback (factor −1) is δe = −C y: K = C; positive: K = −C.
        let s = -sign;
        a.view_mut((o, o), (k, k)).copy_from(p.a());
        b.view_mut((o, j), (k, 1)).copy_from(p.b());
        c.view_mut((0, o), (1, k)).copy_from(&(p.c() * s));
        dd[(0, j)] = p.d()[(0, 0)] * s;
        o += k;
    }
    Ok(OutputFeedback {
        ss: StateSpace::new(a, b, c, dd)?,
    })
}

/// The closed loop of `g` (δe → y) with δe = −K(s) y: states [x, x_k], output δe.
fn close(g: &StateSpace, k: &OutputFeedback) -> Result<StateSpace, DesignError> {
    let (a, b, c) = (g.a(), g.b(), g.c());
    let (ak, bk, ck, dk) = (k.ss.a(), k.ss.b(), k.ss.c(), k.ss.d());
    let (n, nk) = (a.nrows(), ak.nrows());
    let mut acl = DMatrix::zeros(n + nk, n + nk);
    acl.view_mut((0, 0), (n, n)).copy_from(&(a - b * dk * c));
    acl.view_mut((0, n), (n, nk)).copy_from(&(-(b * ck)));
    acl.view_mut((n, 0), (nk, n)).copy_from(&(bk * c));
    acl.view_mut((n, n), (nk, nk)).copy_from(ak);
    let mut bcl = DMatrix::zeros(n + nk, 1);
    bcl.view_mut((0, 0), (n, 1)).copy_from(b);
    let mut f = DMatrix::zeros(1, n + nk);
    f.view_mut((0, 0), (1, n)).copy_from(&(-(dk * c)));
    f.view_mut((0, n), (1, nk)).copy_from(&(-ck));
    Ok(StateSpace::new(acl, bcl, f, DMatrix::zeros(1, 1))?)
}

fn figures(
    plant: &StateSpace,
    k: &OutputFeedback,
    wn: f64,
    n0: f64,
    initial_p_rad_s: f64,
) -> Result<ControllerFigures, DesignError> {
    let g = plant_y(plant)?;
    let cl = close(&g, k)?;
    let modes: Vec<SystemMode> = reaches(&cl)?
        .into_iter()
        .map(|(pole, pbh_sigma, reach)| SystemMode {
            pole,
            decay_per_s: -pole.re,
            reach,
            pbh_sigma,
            motor_reachable: reach >= REACH_TOL,
            kind: classify_mode(pole, reach, wn, n0),
        })
        .collect();
    let ModeSummary {
        modes,
        poles,
        nutation_decay_per_s,
        slowest_reachable_decay_per_s,
        excluded,
        ..
    } = ModeSummary::of(modes, wn);
    let mut grid_poles = g.poles()?;
    grid_poles.extend(k.ss.poles()?);
    grid_poles.extend(&poles);
    let grid = frequency_grid(1e-6, 1e3, 100, &grid_poles, &excluded, CANCEL_EXCLUDE_REL);
    let actuator_margins = margins(
        |w| {
            let gy = g.freq_response(w).ok()?;
            let kk = k.ss.freq_response(w).ok()?;
            Some(kk[(0, 0)] * gy[(0, 0)] + kk[(0, 1)] * gy[(1, 0)])
        },
        &grid,
    );
    // Peak |δe| from the initial nutation (x0 = p0 on P), exact discretisation.
    let h = 0.01;
    let disc = Discretized::new(&cl, h)?;
    let mut x = vec![0.0; cl.n_states()];
    x[P] = initial_p_rad_s;
    let mut next = x.clone();
    let mut y = [0.0];
    let mut peak: f64 = 0.0;
    for _ in 0..10_000 {
        disc.output(&x, &[0.0], &mut y);
        peak = peak.max(y[0].abs());
        disc.advance(&x, &[0.0], &[0.0], &mut next);
        std::mem::swap(&mut x, &mut next);
    }
    Ok(ControllerFigures {
        nutation_settling_2pct_s: settling_2pct_s(nutation_decay_per_s),
        modes,
        nutation_decay_per_s,
        slowest_reachable_decay_per_s,
        actuator_min_gain_margin_db: actuator_margins.min_gain_margin_db(),
        actuator_min_phase_margin_deg: actuator_margins.min_phase_margin_deg(),
        actuator_margins,
        peak_delta_e_v: peak,
    })
}

/// The LQG controller on the reduced plant `gk` (δe → [θ, r]) with the state weight `qz` (on
/// the reduced coordinates); with the two CARE residuals and K.
fn lqg_at(
    gk: &StateSpace,
    qz: &DMatrix<f64>,
    w_noise: &DMatrix<f64>,
    spec: &LqgSpec,
) -> Result<(OutputFeedback, f64, f64, DMatrix<f64>), DesignError> {
    let (a, b, c) = (gk.a(), gk.b(), gk.c());
    let n = a.nrows();
    // Scaled so that both CAREs are well conditioned: δe in units of V_m (R = 1), y in units of
    // its noise (V = I), each modal coordinate so that the state weight has a unit diagonal
    // (w = D w'). The scaling is exact (a similarity and unit changes), undone below.
    let d = DMatrix::from_diagonal(&nalgebra::DVector::from_iterator(
        n,
        (0..n).map(|i| 1.0 / qz[(i, i)].max(1e-12 * qz.norm()).sqrt()),
    ));
    let d_inv = DMatrix::from_diagonal(&d.diagonal().map(|v| 1.0 / v));
    let sy = DMatrix::from_diagonal(&nalgebra::DVector::from_vec(vec![
        1.0 / spec.theta_noise_rad,
        1.0 / spec.rate_noise_rad_s,
    ]));
    let a_s = &d_inv * a * &d;
    let b_s = &d_inv * b * spec.voltage_v;
    let c_s = &sy * c * &d;
    let q_s = &d * qz * &d;
    let q_s = 0.5 * (&q_s + q_s.transpose());
    let one = DMatrix::identity(1, 1);
    let lqr = solve_care(&a_s, &b_s, &q_s, &one)?;
    let w = &d_inv * w_noise * &d_inv;
    let w = 0.5 * (&w + w.transpose());
    let kal = solve_care(
        &a_s.transpose(),
        &c_s.transpose(),
        &w,
        &DMatrix::identity(2, 2),
    )?;
    // Back to physical units: δe = −V_m K_s D⁻¹ ŵ, L = D L_s S_y.
    let k = lqr.k.clone() * &d_inv * spec.voltage_v;
    let l = &d * kal.k.transpose() * &sy;
    let ak = a - b * &k - &l * c;
    let ss = StateSpace::new(ak, l.clone(), k.clone(), DMatrix::zeros(1, 2))?;
    Ok((OutputFeedback { ss }, lqr.residual, kal.residual, l))
}

/// The LQG cross-check of `classical` on `plant` (inputs [δe, δn], outputs the 7 states),
/// the peak voltage read from the initial transverse rate `initial_p_rad_s`.
pub fn lqg_cross_check(
    plant: &StateSpace,
    classical: &DespinDesign,
    spec: &LqgSpec,
    initial_p_rad_s: f64,
) -> Result<LqgCrossCheck, DesignError> {
    for (what, v) in [
        ("pointing_rad", spec.pointing_rad),
        ("nutation_rate_rad_s", spec.nutation_rate_rad_s),
        ("voltage_v", spec.voltage_v),
        ("process_noise_v", spec.process_noise_v),
        ("rate_process_noise_rad_s2", spec.rate_process_noise_rad_s2),
        ("theta_noise_rad", spec.theta_noise_rad),
        ("rate_noise_rad_s", spec.rate_noise_rad_s),
    ] {
        if !(v.is_finite() && v > 0.0) {
            return Err(DesignError::InvalidArgument {
                what,
                expected: "a finite value > 0",
                found: v.to_string(),
            });
        }
    }
    let g = plant_y(plant)?;
    // Open-loop reach from δe (PBH, relative to the best-reached mode).
    let reach =
        reaches(&plant.subsystem(&[DELTA_E], &(0..plant.n_outputs()).collect::<Vec<_>>())?)?;
    let reach_of = |l: Complex64| {
        reach
            .iter()
            .min_by(|x, y| (x.0 - l).norm().total_cmp(&(y.0 - l).norm()))
            .map_or(0.0, |r| r.2)
    };
    let part = g.modal_part(|l| reach_of(l) >= REACH_TOL)?;
    let gk = &part.system;
    // Bryson weights on z = [θ, p, r], mapped to the reduced coordinates.
    let mut cz = DMatrix::zeros(3, plant.n_states());
    cz[(0, THETA)] = 1.0 / spec.pointing_rad;
    cz[(1, P)] = 1.0 / spec.nutation_rate_rad_s;
    cz[(2, R)] = 1.0 / spec.nutation_rate_rad_s;
    let czk = cz * &part.basis;
    let qz = czk.transpose() * &czk;
    // Process noise: σ_u on δe and σ_d on each body rate, in the kept coordinates.
    let bk = gk.b();
    let mut e = DMatrix::zeros(plant.n_states(), 3);
    for (j, i) in [P, Q, R].into_iter().enumerate() {
        e[(i, j)] = spec.rate_process_noise_rad_s2;
    }
    let ek = &part.projector * e;
    let w_noise = bk * bk.transpose() * spec.process_noise_v.powi(2) + &ek * ek.transpose();
    let wn = classical.nutation_rad_s;
    let n0 = -plant.a()[(PHI, PSI)];
    let target = classical.nutation_decay_per_s;
    // A weight at which a CARE has no accurate stabilising solution counts as not enough.
    let decay = |rho: f64| -> Result<f64, DesignError> {
        let Ok((k, ..)) = lqg_at(gk, &(&qz * rho), &w_noise, spec) else {
            return Ok(f64::NEG_INFINITY);
        };
        Ok(nutation_decay(&close(&g, &k)?.poles()?, wn))
    };
    // ρ: the nutation decay grows with the state weight; bracket by factors of 4 from 1e-6,
    // then bisect in log ρ to 1e-6 relative (the closed-loop eigenvalues carry rounding of
    // ~1e-4 1/s with the fast estimator, so a finer ρ is noise).
    let (mut lo, mut hi) = (0.0, 1e-6);
    let mut found = false;
    if let Some(rho) = spec.state_weight_scale {
        (lo, hi, found) = (0.0, rho, true);
    }
    for _ in 0..60 {
        if found || decay(hi)? >= target {
            found = true;
            break;
        }
        lo = hi;
        hi *= 4.0;
    }
    if !found {
        return Err(DesignError::InvalidArgument {
            what: "LQG state weight",
            expected: "a weight at which the nutation decays at the classical design's rate",
            found: format!("none up to ρ = {hi:e}"),
        });
    }
    if lo > 0.0 {
        while hi / lo > 1.0 + 1e-6 {
            let mid = (lo * hi).sqrt();
            if decay(mid)? >= target {
                hi = mid;
            } else {
                lo = mid;
            }
        }
    }
    let (k, lqr_residual, kalman_residual, kalman_gain) = lqg_at(gk, &(&qz * hi), &w_noise, spec)?;
    let lqr_gain: Vec<f64> = k.ss.c().iter().copied().collect();
    let controller = k.ss.clone();
    let lqg = figures(plant, &k, wn, n0, initial_p_rad_s)?;
    let classical_fig = figures(
        plant,
        &classical_controller(classical)?,
        wn,
        n0,
        initial_p_rad_s,
    )?;
    Ok(LqgCrossCheck {
        spec: *spec,
        initial_p_rad_s,
        kept_modes: part.kept,
        dropped_modes: part.dropped,
        state_weight_scale: hi,
        lqr_gain,
        lqr_residual,
        kalman_residual,
        reduced: gk.clone(),
        kalman_gain,
        controller,
        lqg,
        classical: classical_fig,
    })
}
