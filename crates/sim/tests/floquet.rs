//! Floquet multipliers and exponents (`sim::floquet`) against closed forms, published values
//! and an independent oracle.
//!
//! Accuracy target (issue 10): every exponent to 1e-6 relative or 1e-10 1/s absolute,
//! whichever is larger ([`tol`]); the tests check that bound unless a tighter one is stated.

mod common;
use common::{paper_loop, paper_loop_with};

use lti::Complex64;
use nalgebra::DMatrix;
use orbit::{AnomalyAtEpoch, Orbit};
use sim::floquet::{
    ConstantSystem, FloquetAnalysis, FloquetOptions, PeriodicFn, Stability, closed_loop_floquet,
    spectrum,
};

/// The accuracy: 1e-6 relative or 1e-10 1/s absolute, whichever is larger.
fn tol(reference: Complex64) -> f64 {
    (1e-6 * reference.norm()).max(1e-10)
}

fn paper_orbit(e: f64) -> Orbit {
    Orbit::from_period(7225.67, e, 0.0, 0.0, 0.0, AnomalyAtEpoch::Mean(0.0)).expect("valid")
}

/// Every mode's exponent equals its paired reference to [`tol`]; returns the worst error
/// relative to its tolerance.
fn assert_modes_match(a: &FloquetAnalysis, what: &str) -> f64 {
    let mut worst: f64 = 0.0;
    for m in &a.modes {
        let err = (m.exponent - m.circular_pole).norm();
        assert!(
            err <= tol(m.circular_pole),
            "{what}: exponent {} vs {} (error {err:e})",
            m.exponent,
            m.circular_pole
        );
        worst = worst.max(err / tol(m.circular_pole));
    }
    worst
}

/// A real matrix with the given eigenvalues (complex ones as conjugate pairs, given once with
/// Im > 0): block-diagonal Λ in a fixed, well-conditioned basis V (cond ≈ 3).
fn with_eigenvalues(real: &[f64], pairs: &[(f64, f64)]) -> (DMatrix<f64>, Vec<Complex64>) {
    let n = real.len() + 2 * pairs.len();
    let mut l = DMatrix::zeros(n, n);
    let mut ev = Vec::new();
    for (i, &r) in real.iter().enumerate() {
        l[(i, i)] = r;
        ev.push(Complex64::new(r, 0.0));
    }
    for (k, &(re, im)) in pairs.iter().enumerate() {
        let i = real.len() + 2 * k;
        l[(i, i)] = re;
        l[(i + 1, i + 1)] = re;
        l[(i, i + 1)] = im;
        l[(i + 1, i)] = -im;
        ev.push(Complex64::new(re, im));
        ev.push(Complex64::new(re, -im));
    }
    let v = DMatrix::from_fn(n, n, |i, j| {
        if i == j {
            1.0
        } else {
            0.3 * ((7 * i + 3 * j) as f64).sin()
        }
    });
    let vinv = v.clone().try_inverse().expect("V is well conditioned");
    (&v * l * vinv, ev)
}

/// A constant system: the exponents are the eigenvalues, for any period. The spectrum spans
/// the paper loops' range (−25.8 … +1.2e-3, a nutation-like pair) and includes a double zero.
#[test]
fn constant_system_exponents_are_the_eigenvalues_for_any_period() {
    let (a, ev) = with_eigenvalues(
        &[-25.8, -2.24, -2.78e-3, 0.0, 1.17e-3],
        &[(-0.26, 3.25), (-1.5e-6, 3.87)],
    );
    for period_s in [1.0, 100.0, 7225.67] {
        let sys = ConstantSystem::new(a.clone(), period_s).expect("square");
        let sp = spectrum(&sys, &FloquetOptions::default()).expect("converges");
        let fa = FloquetAnalysis::pair(&sp, &ev).expect("same size");
        let worst = assert_modes_match(&fa, &format!("T = {period_s}"));
        // Observed: worst error 0.02 of the tolerance (T = 7225.67 s).
        assert!(worst < 0.5, "T = {period_s}: {worst}");
    }
}

/// An upper-triangular periodic system: the multipliers are exp(∫_0^T a_ii), so the exponents
/// are the period means of the diagonal (closed form), whatever the periodic entries above
/// it. Over T = 100 s the multipliers span e^-2500 … e^50, far outside f64 for one product.
#[test]
fn triangular_system_exponents_are_the_period_means_of_the_diagonal() {
    let means = [-25.0, -2.0, -0.3, 0.0, 1e-3, 0.5];
    let n = means.len();
    let period_s = 100.0;
    let w = std::f64::consts::TAU / period_s;
    let sys = PeriodicFn::new(n, period_s, move |t: f64, a: &mut DMatrix<f64>| {
        a.fill(0.0);
        for i in 0..n {
            a[(i, i)] = means[i] + (0.5 + 0.1 * i as f64) * (w * t + i as f64).cos();
            for j in (i + 1)..n {
                a[(i, j)] = 2.0 * (w * t * (j - i) as f64 + j as f64).sin() + 1.0;
            }
        }
    });
    // The diagonal varies at unit-ish rate over the step: 0.02 s keeps Magnus 4's error far
    // below the tolerance.
    let opts = FloquetOptions {
        max_step_s: 0.02,
        ..FloquetOptions::default()
    };
    let sp = spectrum(&sys, &opts).expect("converges");
    let want: Vec<Complex64> = means.iter().map(|m| Complex64::new(*m, 0.0)).collect();
    let fa = FloquetAnalysis::pair(&sp, &want).expect("same size");
    assert_modes_match(&fa, "triangular");
    assert!(sp.log_multipliers[n - 1].re < -2400.0);
}

/// The Mathieu equation x'' + (a − 2q cos 2t) x = 0 (period π): the boundaries of its first
/// stability regions at q = 1 are the characteristic values a_0, b_1, a_1, b_2, a_2, from
/// M. Abramowitz & I. A. Stegun, *Handbook of Mathematical Functions* (1964), Table 20.1
/// (p. 748), q = 1: a_0 = −0.45513 860, b_1 = −0.11024 882, a_1 = 1.85910 807,
/// b_2 = 3.91702 477, a_2 = 4.37130 098 (scipy.special.mathieu_a/b agree to all digits).
/// Each boundary is located by bisection on the Floquet verdict between a stable and an
/// unstable a; the table's rounding (5e-9) bounds the agreement.
#[test]
fn mathieu_stability_boundaries_match_the_published_table() {
    let q = 1.0;
    let growth = |a_param: f64| -> f64 {
        let sys = PeriodicFn::new(
            2,
            std::f64::consts::PI,
            move |t: f64, a: &mut DMatrix<f64>| {
                a[(0, 0)] = 0.0;
                a[(0, 1)] = 1.0;
                a[(1, 0)] = -(a_param - 2.0 * q * (2.0 * t).cos());
                a[(1, 1)] = 0.0;
            },
        );
        // Unit-rate variation: π/512 per step puts Magnus 4's error near 1e-13.
        let opts = FloquetOptions {
            max_step_s: std::f64::consts::PI / 512.0,
            ..FloquetOptions::default()
        };
        let sp = spectrum(&sys, &opts).expect("converges");
        sp.log_multipliers[0].re
    };
    // ln|λ| > 1e-7: unstable (inside the stable regions |λ| = 1 to rounding, 1e-15).
    let unstable = |a: f64| growth(a) > 1e-7;
    let boundary = |mut stable: f64, mut unstab: f64| {
        assert!(!unstable(stable) && unstable(unstab));
        for _ in 0..40 {
            let mid = 0.5 * (stable + unstab);
            if unstable(mid) {
                unstab = mid;
            } else {
                stable = mid;
            }
        }
        0.5 * (stable + unstab)
    };
    for (name, table, stable, unstab) in [
        ("a0", -0.455_138_60, -0.3, -0.6),
        ("b1", -0.110_248_82, -0.3, 0.5),
        ("a1", 1.859_108_07, 2.5, 1.0),
        ("b2", 3.917_024_77, 3.5, 4.1),
        ("a2", 4.371_300_98, 4.8, 4.1),
    ] {
        let found = boundary(stable, unstab);
        assert!(
            (found - table).abs() < 1e-8,
            "{name}: {found} vs A&S {table}"
        );
    }
}

/// The paper's loops in the circular orbit (constant A): the exponents are the closed-loop
/// poles of `ClosedLoop::nominal()` (what `dualspin analyze` prints).
#[test]
fn paper_loops_at_zero_eccentricity_have_their_closed_loop_poles() {
    let o = paper_orbit(0.0);
    for name in ["longitudinal", "lateral", "directional"] {
        let cl = paper_loop(name, &o);
        let a = closed_loop_floquet(&cl, &o, &FloquetOptions::default()).expect("converges");
        let poles = cl.nominal().poles().expect("poles");
        assert_eq!(a.modes.len(), poles.len());
        assert_modes_match(&a, name);
    }
}

/// Verdicts name the paper's divergences (analysis: +1.17e-3 for the lateral loop, +4.88e-4
/// and +9.7e-7 for the directional one) and their doubling times.
#[test]
fn verdicts_name_the_unstable_exponents_with_their_doubling_times() {
    let o = paper_orbit(0.2);
    let cl = paper_loop("directional", &o);
    let a = closed_loop_floquet(&cl, &o, &FloquetOptions::default()).expect("converges");
    assert_eq!(a.stability, Stability::Unstable);
    let fastest = a.unstable().next().expect("unstable");
    assert!((fastest.circular_pole.re - 4.88e-4).abs() < 1e-6);
    let t2 = fastest.doubling_time_s.expect("doubling time");
    assert!((t2 - std::f64::consts::LN_2 / fastest.exponent.re).abs() < 1e-9 * t2);
}

/// Halving the interval (and tightening the stiffness limit) moves no exponent of the paper's
/// loops at e = 0.2 by more than a small fraction of the tolerance: the Magnus steps resolve
/// the orbit's variation.
#[test]
fn exponents_are_converged_in_the_interval_length() {
    let o = paper_orbit(0.2);
    let fine = FloquetOptions {
        max_step_s: 0.5,
        stiffness_limit: 10.0,
        ..FloquetOptions::default()
    };
    for name in ["longitudinal", "lateral", "directional"] {
        let cl = paper_loop(name, &o);
        let a = closed_loop_floquet(&cl, &o, &FloquetOptions::default()).expect("converges");
        let b = closed_loop_floquet(&cl, &o, &fine).expect("converges");
        for (x, y) in a.modes.iter().zip(&b.modes) {
            let err = (x.exponent - y.exponent).norm();
            assert!(
                err <= 0.1 * tol(y.exponent),
                "{name}: {} vs {} ({err:e})",
                x.exponent,
                y.exponent
            );
        }
    }
}

/// The paper's loop `name` on `model` ("paper": Eq. 6, "paper_eq2": no gravity gradient).
fn paper_model_loop(name: &str, model: &str, o: &Orbit) -> sim::closed_loop::ClosedLoop {
    let el = scenario::Scenario::paper_default()
        .spacecraft
        .paper_elements;
    match model {
        "paper" => paper_loop_with(name, &el, o),
        "paper_eq2" => paper_loop_with(name, &el.without_gravity_gradient(), o),
        other => panic!("oracle model {other}"),
    }
}

/// At e = 0.2 against the independent oracle `tests/oracles/floquet_paper.py` (scipy: Hairer's
/// DOP853 on the variational equations at rtol 1e-12, QR re-orthonormalisation every 0.5–2 s,
/// the loops rebuilt from the model's documented formulas): every exponent to the issue's
/// accuracy, the imaginary parts modulo 2π/T (the oracle gives the principal branch).
/// Observed: the worst is the lateral loop's compensator pole, −25.763777100 against the
/// oracle's −25.763776789 (0.012 of the tolerance; the oracle's own QR intervals span e^12.9);
/// the other exponents agree to ~1e-15 1/s.
#[test]
fn paper_loops_at_e_0_2_match_the_independent_oracle() {
    let oracle: serde_json::Value =
        serde_json::from_str(include_str!("../../../tests/oracles/floquet_paper.json"))
            .expect("oracle JSON");
    let w = std::f64::consts::TAU / oracle["period_s"].as_f64().expect("period");
    let mut worst: f64 = 0.0;
    for case in oracle["cases"].as_array().expect("cases") {
        let name = case["loop"].as_str().expect("loop");
        let model = case["model"].as_str().expect("model");
        let o = paper_orbit(case["e"].as_f64().expect("e"));
        let cl = paper_model_loop(name, model, &o);
        let a = closed_loop_floquet(&cl, &o, &FloquetOptions::default()).expect("converges");
        let mut theirs: Vec<Complex64> = case["exponents"]
            .as_array()
            .expect("exponents")
            .iter()
            .map(|z| Complex64::new(z[0].as_f64().expect("re"), z[1].as_f64().expect("im")))
            .collect();
        for m in &a.modes {
            let x = m.exponent;
            let (k, err) = theirs
                .iter()
                .map(|p| {
                    let p = Complex64::new(p.re, p.im + w * ((x.im - p.im) / w).round());
                    (x - p).norm() / tol(p)
                })
                .enumerate()
                .min_by(|a, b| a.1.total_cmp(&b.1))
                .expect("oracle has exponents");
            assert!(
                err <= 1.0,
                "{name}/{model}: {x} vs oracle {} ({err} of the tolerance)",
                theirs[k]
            );
            worst = worst.max(err);
            theirs.remove(k);
        }
    }
    println!("worst error against the oracle: {worst:.3e} of the tolerance");
    assert!(
        worst < 0.1,
        "worst {worst} of the tolerance (observed 0.012)"
    );
}

/// The determinant rule (`FloquetOptions::fast_mode_by_determinant`, module docs step 3)
/// against factors that resolve every mode: the paper's loops at e = 0.1, 0.2 and 0.5. Where
/// the rule applies (the lateral loop: its −25.8 1/s compensator pole is real, simple and ten
/// times faster than the next mode) it uses fewer intervals (1620 instead of 9309 at e = 0.2);
/// elsewhere the computation is the same. Achieved accuracy: every exponent within 2.1e-5 of
/// the tolerance of the resolved computation (the lateral −25.76: 5.4e-10 1/s apart);
/// asserted below 1e-3 of it (a margin of 50 for rounding on other platforms).
#[test]
fn fast_mode_by_determinant_matches_fully_resolved_factors() {
    let resolved = FloquetOptions {
        fast_mode_by_determinant: false,
        ..FloquetOptions::default()
    };
    let mut worst: f64 = 0.0;
    for e in [0.1, 0.2, 0.5] {
        let o = paper_orbit(e);
        for name in ["longitudinal", "lateral", "directional"] {
            let cl = paper_loop(name, &o);
            let a = closed_loop_floquet(&cl, &o, &FloquetOptions::default()).expect("converges");
            let b = closed_loop_floquet(&cl, &o, &resolved).expect("converges");
            assert!(!b.fast_by_determinant);
            if name == "lateral" {
                assert!(
                    a.fast_by_determinant,
                    "e = {e}: the rule applies to the lateral loop"
                );
                assert!(
                    a.intervals < b.intervals,
                    "e = {e}: {} vs {} intervals",
                    a.intervals,
                    b.intervals
                );
            }
            for (x, y) in a.modes.iter().zip(&b.modes) {
                let err = (x.exponent - y.exponent).norm();
                worst = worst.max(err / tol(y.exponent));
                println!(
                    "{name} e = {e}: {} vs {} ({err:e}) [{} / {} intervals]",
                    x.exponent, y.exponent, a.intervals, b.intervals
                );
            }
        }
    }
    println!("worst difference: {worst:.3e} of the tolerance");
    assert!(
        worst < 1e-3,
        "worst {worst} of the tolerance (observed 2.1e-5)"
    );
}

/// The re-tuned lateral loop of `design --loop lateral --tune --model physical` (its printed
/// compensator), on the consistent model in the LVLH frame, as a circular-orbit study in `e`.
fn retuned_lateral(e: f64) -> sim::Study {
    use model::{ModelId, ReferenceFrame};
    use scenario::{InputChoice, InputKind, LoopId};
    let c = design::Compensator::real(
        1_236_990.998_457_281_2,
        &[-0.004_681_903_010_417_746],
        &[-6.435_673_381_321_997, -0.065_628_098_799_353_22],
    )
    .expect("compensator");
    let o = sim::Overrides {
        e: Some(e),
        model: Some(ModelId::Physical),
        frame: Some(ReferenceFrame::Lvlh),
        input: Some(InputChoice::Kind(InputKind::None)),
        compensator: Some(c),
        ..sim::Overrides::default()
    };
    sim::Study::new(&scenario::Scenario::paper_default(), LoopId::Lateral, &o).expect("study")
}

/// A near-triple real pole (−1.3545, −1.3487, −1.3403 1/s: the tuner likes breakaway points)
/// is far from normal: W's coupling between its modes stalls at 1e-10…1e-12, above
/// `DECOUPLED`, whatever the interval, and the iteration used to fail even on the constant
/// system. Their moduli are 42 and 61 apart in ln|λ| per period, so the coupling is dropped at
/// `DECOUPLED_SEPARATED`, and the exponents equal the closed-loop poles to the accuracy
/// (observed: 1.5e-8 relative for the triple, 4e-9 for the fast pole at −2.46).
#[test]
fn a_far_from_normal_near_triple_pole_converges_to_the_closed_loop_poles() {
    let study = retuned_lateral(0.0);
    let cl = study.closed_loop();
    let a = closed_loop_floquet(cl, study.orbit(), &FloquetOptions::default()).expect("converges");
    let poles = cl.nominal().poles().expect("poles");
    assert_eq!(a.modes.len(), poles.len());
    let triple = poles
        .iter()
        .filter(|p| (p.re + 1.35).abs() < 0.02 && p.im == 0.0)
        .count();
    assert_eq!(triple, 3, "{poles:?}");
    assert_modes_match(&a, "re-tuned lateral, e = 0");
    // The orbital roll–yaw pair (multipliers 1, coincident as n0 T = 2π) is marginal.
    assert_eq!(a.stability, Stability::Marginal);
}

/// The marginal band follows the multiplicity (module docs of `sim::floquet::modes`): simple
/// multipliers get 1e-10 1/s, m coincident ones ε^(1/m)/T.
#[test]
fn marginal_bands_follow_the_multiplicity_of_coincident_multipliers() {
    use sim::floquet::modes::{MARGINAL_TOL, marginal_bands};
    let t = 7225.67;
    let z = Complex64::new;
    // Three multipliers at 1 (ln λ = 0, 2πi ≡ 0), a distinct pair, a simple fast one.
    let logs = [
        z(0.0, 0.0),
        z(1e-9, std::f64::consts::TAU - 1e-7),
        z(-1e-9, 1e-7),
        z(-1.4, 2.0),
        z(-1.4, -2.0),
        z(-9787.3, 0.0),
    ];
    let b = marginal_bands(&logs, t);
    let triple = f64::EPSILON.powf(1.0 / 3.0) / t;
    // ε^(1/3)/T = 8.3805e-10 1/s for the triple at the paper's period.
    assert!((triple - 8.3805e-10).abs() < 1e-13, "{triple:e}");
    for (i, want) in [
        triple,
        triple,
        triple,
        MARGINAL_TOL,
        MARGINAL_TOL,
        MARGINAL_TOL,
    ]
    .iter()
    .enumerate()
    {
        // To rounding: ε^(1/m) is one powf.
        assert!(
            (b[i] - want).abs() <= 1e-12 * want,
            "mode {i}: {} vs {want}",
            b[i]
        );
    }
    // A pair 2e-4 apart is two simple multipliers.
    let b = marginal_bands(&[z(0.0, 1e-4), z(0.0, -1e-4)], t);
    assert_eq!(b, vec![MARGINAL_TOL, MARGINAL_TOL]);
}
