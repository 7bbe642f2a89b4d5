//! The LQG cross-check of the joint despin design (design::lqg) on the default scenario:
//! closed forms it must satisfy (the separation principle, the modal reduction) and the
//! classical design's own figures recomputed through an independent path. The CARE solver
//! itself is tested against scipy (crates/lti/tests/riccati_oracle.rs).

use design::lqg::{LqgCrossCheck, LqgSpec, lqg_cross_check};
use design::system::{DespinDesign, design_despin};
use lti::Complex64;
use scenario::{ModelId, Scenario};

fn run() -> (DespinDesign, LqgCrossCheck) {
    let sc = Scenario::paper_default();
    let plant = sc.plant(ModelId::Physical).expect("plant");
    let d = design_despin(&plant, &sc.system.despin, &sc.system.requirements).expect("design");
    let p = sc.spacecraft.physical;
    let h = p.jy_total_kgm2() * p.mean_motion_rad_s() + p.rotor_momentum_rel_nms();
    let p0 = 0.01f64.to_radians() * h / p.jx_kgm2();
    let x = lqg_cross_check(&plant, &d, &LqgSpec::default(), p0).expect("cross-check");
    (d, x)
}

fn sorted(mut v: Vec<Complex64>) -> Vec<Complex64> {
    v.sort_by(|a, b| a.re.total_cmp(&b.re).then(a.im.total_cmp(&b.im)));
    v
}

/// Only the orbital roll–yaw pair ±i n0 (n0 = 2π/7225.67 s) is dropped: the one open-plant
/// mode δe cannot reach (PBH reach 7.6e-5 of the best, against ≥ 0.028 for the others).
#[test]
fn the_reduction_drops_the_orbital_pair_only() {
    let (_, x) = run();
    let n0 = std::f64::consts::TAU / 7225.67;
    assert_eq!(x.dropped_modes.len(), 2, "{:?}", x.dropped_modes);
    for m in &x.dropped_modes {
        // |Re| ≤ 1e-12 (the undamped pair's rounding), |Im| = n0 to 1e-5 relative (the
        // consistent model's orbital pair sits 7.2e-6 below n0: the gravity-gradient and I_YZ
        // couplings to the other modes).
        assert!(
            m.re.abs() < 1e-12 && (m.im.abs() - n0).abs() < 1e-5 * n0,
            "{m}"
        );
    }
    assert_eq!(x.kept_modes.len(), 5);
    assert_eq!(x.reduced.n_states(), 5);
}

/// The separation principle: the LQG closed loop on the full plant has exactly the poles of
/// A_k − B_k K (regulator), A_k − L C_k (estimator) and the dropped modes (the dropped modes
/// feed the estimator but are not fed back to: block-triangular to the 1e-8 reach of the
/// orbital pair). Tolerance 1e-5 absolute: the dropped pair's input row is not exactly zero
/// (its reach is 7.6e-5 of the best), which couples the blocks: measured 1.2e-6 on poles of
/// modulus ≈ 3; a wrong gain or a sign error moves them by O(1).
#[test]
fn lqg_poles_are_the_regulator_and_estimator_poles() {
    let (_, x) = run();
    let (a, b, c) = (x.reduced.a(), x.reduced.b(), x.reduced.c());
    let k = nalgebra::DMatrix::from_row_slice(1, a.nrows(), &x.lqr_gain);
    let reg = lti::StateSpace::new(a - b * &k, b.clone(), c.clone(), x.reduced.d().clone())
        .unwrap()
        .poles()
        .unwrap();
    let est = lti::StateSpace::new(
        a - &x.kalman_gain * c,
        b.clone(),
        c.clone(),
        x.reduced.d().clone(),
    )
    .unwrap()
    .poles()
    .unwrap();
    let mut want: Vec<Complex64> = reg.into_iter().chain(est).collect();
    want.extend(&x.dropped_modes);
    let want = sorted(want);
    let got = sorted(x.lqg.modes.iter().map(|m| m.pole).collect());
    assert_eq!(got.len(), want.len());
    for (g, w) in got.iter().zip(&want) {
        assert!((g - w).norm() < 1e-5, "{g} vs {w}");
    }
    // Both CAREs solved to rounding (the solver's acceptance is 1e-9).
    assert!(
        x.lqr_residual < 1e-12 && x.kalman_residual < 1e-12,
        "{} {}",
        x.lqr_residual,
        x.kalman_residual
    );
}

/// The classical controller rebuilt as one output-feedback block δe = −K(s) [θ, r] gives the
/// design's own closed-loop poles and actuator margins (design::system computes them from the
/// sequential loops, a different path): poles to 1e-9, margins to 1e-9 dB and degrees (both
/// bisect the same crossings to 1e-12 relative).
#[test]
fn the_classical_figures_match_the_design() {
    let (d, x) = run();
    let got = sorted(x.classical.modes.iter().map(|m| m.pole).collect());
    let want = sorted(d.modes.iter().map(|m| m.pole).collect());
    for (g, w) in got.iter().zip(&want) {
        assert!((g - w).norm() < 1e-9, "{g} vs {w}");
    }
    let bp = &d.break_points[0];
    assert!(bp.name.starts_with("actuator"));
    let gm =
        (x.classical.actuator_min_gain_margin_db.unwrap() - bp.min_gain_margin_db.unwrap()).abs();
    let pm = (x.classical.actuator_min_phase_margin_deg.unwrap()
        - bp.min_phase_margin_deg.unwrap())
    .abs();
    assert!(gm < 1e-9 && pm < 1e-9, "{gm} {pm}");
}

/// The LQG state weight is the smallest (to the bisection's 1e-6 in ρ) at which the nutation
/// decays at the classical rate 0.2 1/s: within 1e-3 1/s (the nutation pole's rounding with
/// the estimator's gains, measured ±2e-4 between neighbouring ρ).
#[test]
fn lqg_nutation_decay_is_the_classical_one() {
    let (d, x) = run();
    assert!(
        (x.lqg.nutation_decay_per_s - d.nutation_decay_per_s).abs() < 1e-3,
        "{}",
        x.lqg.nutation_decay_per_s
    );
}
