//! Root locus against closed forms and textbook examples.

use lti::rlocus::{BranchEnd, GainSign, RootLocus, RootLocusOptions};
use lti::{Complex64, Polynomial};

mod common;
use common::assert_branches_smooth;

fn textbook() -> RootLocus {
    // 1/(s(s+1)(s+2)): D = s^3 + 3 s^2 + 2 s.
    let num = Polynomial::new(vec![1.0]);
    let den = Polynomial::new(vec![0.0, 2.0, 3.0, 1.0]);
    RootLocus::compute(&num, &den, &RootLocusOptions::default()).expect("valid loop")
}

#[test]
fn textbook_breakaway_and_crossing() {
    let rl = textbook();
    // Breakaway: 3 s^2 + 6 s + 2 = 0 -> s = -1 + 1/sqrt(3) = -0.42265, K = -s(s+1)(s+2) = 2/(3 sqrt 3)
    // = 0.38490 (K > 0); and s = -1 - 1/sqrt(3) with K = -0.38490 (K < 0 locus).
    let s_b = -1.0 + 1.0 / 3f64.sqrt();
    let k_b = 2.0 / (3.0 * 3f64.sqrt());
    let pos: Vec<_> = rl
        .breakaway_points
        .iter()
        .filter(|b| b.gain > 0.0)
        .collect();
    assert_eq!(pos.len(), 1);
    assert!((pos[0].s.re - s_b).abs() < 1e-12 && pos[0].s.im == 0.0);
    assert!((pos[0].gain - k_b).abs() < 1e-12);
    let neg: Vec<_> = rl
        .breakaway_points
        .iter()
        .filter(|b| b.gain < 0.0)
        .collect();
    assert_eq!(neg.len(), 1);
    assert!((neg[0].s.re - (-1.0 - 1.0 / 3f64.sqrt())).abs() < 1e-12);
    assert!((neg[0].gain + k_b).abs() < 1e-12);
    // Routh: s^3 + 3 s^2 + 2 s + K crosses at K = 6, omega = sqrt(2).
    assert_eq!(rl.imaginary_axis_crossings.len(), 1);
    let c = rl.imaginary_axis_crossings[0];
    assert!((c.omega - 2f64.sqrt()).abs() < 1e-12);
    assert!((c.gain - 6.0).abs() < 1e-10);
}

#[test]
fn textbook_asymptotes_and_segments() {
    let rl = textbook();
    assert_eq!(rl.asymptotes.centroid, Some(-1.0));
    assert_eq!(rl.asymptotes.angles_deg.positive, vec![60.0, 180.0, 300.0]);
    assert_eq!(rl.asymptotes.angles_deg.negative, vec![0.0, 120.0, 240.0]);
    assert_eq!(
        rl.real_axis_segments.positive,
        vec![(None, Some(-2.0)), (Some(-1.0), Some(0.0))]
    );
    assert_eq!(
        rl.real_axis_segments.negative,
        vec![(Some(-2.0), Some(-1.0)), (Some(0.0), None)]
    );
}

#[test]
fn textbook_branches_are_continuous_and_complete() {
    let rl = textbook();
    assert!(rl.complete);
    assert_branches_smooth(&rl, 0.01);
    // Gains ascend from K -> -inf through 0 to K -> +inf and every branch starts at its pole.
    assert!(rl.gains.windows(2).all(|w| w[0] < w[1]));
    let k0 = rl
        .gains
        .iter()
        .position(|k| *k == 0.0)
        .expect("K = 0 sampled");
    for (b, p) in rl.branches.iter().zip(&rl.poles) {
        assert_eq!(b[k0], *p);
    }
    // The breakaway and crossing gains are samples, and there the branches are where they
    // should be.
    let kb = 2.0 / (3.0 * 3f64.sqrt());
    let ib = rl
        .gains
        .iter()
        .position(|k| (k - kb).abs() < 1e-12)
        .expect("breakaway gain sampled");
    let at_b = rl
        .branches
        .iter()
        .filter(|b| (b[ib] - Complex64::new(-1.0 + 1.0 / 3f64.sqrt(), 0.0)).norm() < 1e-6)
        .count();
    assert_eq!(at_b, 2);
    let ic = rl
        .gains
        .iter()
        .position(|k| (k - 6.0).abs() < 1e-9)
        .expect("crossing gain sampled");
    let on_axis = rl
        .branches
        .iter()
        .filter(|b| b[ic].re.abs() < 1e-9 && (b[ic].im.abs() - 2f64.sqrt()).abs() < 1e-9)
        .count();
    assert_eq!(on_axis, 2);
    // Every sample is a closed-loop root: D(s) + K N(s) = 0 to rounding.
    for (k, gain) in rl.gains.iter().enumerate() {
        for b in &rl.branches {
            let s = b[k];
            let r = rl.den().eval_complex(s) + rl.num().eval_complex(s) * *gain;
            let scale = 1.0 + s.norm().powi(3) + gain.abs();
            assert!(
                r.norm() < 1e-12 * scale,
                "residual {r} at K = {gain}, s = {s}"
            );
        }
    }
}

#[test]
fn textbook_damping_ray_and_settling_line() {
    let rl = textbook();
    // zeta = 0.5: s = w(-1/2 + j sqrt(3)/2). On the locus, angle condition for K > 0: the point
    // on the ray with s(s+1)(s+2) real negative. Closed form: w = 2/3 (s = -1/3 + j/sqrt(3)),
    // K = |s||s+1||s+2| = 28/27.
    let ray = rl.damping_ray_crossings(0.5).expect("valid zeta");
    let hit = ray.iter().find(|p| p.gain > 0.0).expect("K > 0 crossing");
    assert!((hit.s - Complex64::new(-1.0 / 3.0, 1.0 / 3f64.sqrt())).norm() < 1e-12);
    assert!((hit.gain - 28.0 / 27.0).abs() < 1e-12);
    // Settling line Ts = 8 s: Re s = -1/2.
    let line = rl.settling_line_crossings(8.0).expect("valid Ts");
    assert!(!line.is_empty());
    for p in &line {
        assert!((p.s.re + 0.5).abs() < 1e-15);
        let k = rl.gain_at(p.s).expect("not a zero");
        assert!(k.imaginary_residual.abs() < 1e-12 * (1.0 + k.gain.abs()));
        assert!((k.gain - p.gain).abs() < 1e-12 * (1.0 + p.gain.abs()));
    }
    // Closed form: at s = -1/2 + j w, s (s + 1) = -(1/4 + w^2) is real, so
    // Im D(s) = -(1/4 + w^2) w vanishes only at w = 0, where K = -D(-1/2) = 3/8.
    assert_eq!(line.len(), 1);
    assert!(line[0].s.im == 0.0 && (line[0].gain - 0.375).abs() < 1e-12);
}

#[test]
fn gain_at_is_rlocfind() {
    let rl = textbook();
    // At s = j sqrt(2): K = -D(s) = 6 exactly, residual 0.
    let g = rl
        .gain_at(Complex64::new(0.0, 2f64.sqrt()))
        .expect("not a zero");
    assert!((g.gain - 6.0).abs() < 1e-12 && g.imaginary_residual.abs() < 1e-12);
    // Off the locus the residual is Im(-D(s)): D(j) = -j - 3 + 2j = -3 + j, so K = 3 - j.
    let g = rl.gain_at(Complex64::new(0.0, 1.0)).expect("not a zero");
    assert!((g.gain - 3.0).abs() < 1e-12 && (g.imaginary_residual + 1.0).abs() < 1e-12);
}

#[test]
fn negative_gain_only() {
    let num = Polynomial::new(vec![1.0]);
    let den = Polynomial::new(vec![0.0, 2.0, 3.0, 1.0]);
    let opts = RootLocusOptions {
        sign: GainSign::Negative,
        ..Default::default()
    };
    let rl = RootLocus::compute(&num, &den, &opts).expect("valid loop");
    assert!(rl.complete);
    assert!(rl.gains.iter().all(|k| *k <= 0.0));
    assert!(rl.breakaway_points.iter().all(|b| b.gain < 0.0));
    // K < 0: one branch runs from 0 along the positive real axis (asymptote 0 deg).
    let last = rl.gains.len() - 1;
    assert_eq!(rl.gains[last], 0.0);
    let far = rl
        .branches
        .iter()
        .filter(|b| b[0].re > 0.0 && b[0].im.abs() < 1e-9 * b[0].re)
        .count();
    assert_eq!(far, 1);
}

#[test]
fn complex_pair_departure_angles() {
    // G = (s + 2)/(s^2 + 2 s + 2): poles -1 +- j, zero -2. Departure from -1 + j for K > 0:
    // 180 + angle(-1+j+2) - angle(2j) = 180 + 45 - 90 = 135 deg.
    let num = Polynomial::new(vec![2.0, 1.0]);
    let den = Polynomial::new(vec![2.0, 2.0, 1.0]);
    let rl = RootLocus::compute(&num, &den, &RootLocusOptions::default()).expect("valid loop");
    let dep = rl
        .departure_angles
        .iter()
        .find(|d| d.at.im > 0.0)
        .expect("upper pole");
    assert!((dep.positive_deg[0] - 135.0).abs() < 1e-9);
    assert!((dep.negative_deg[0] + 45.0).abs() < 1e-9);
    // The K > 0 locus is the circle |s + 2| = sqrt(2); break-in at -2 - sqrt(2) with
    // K = 2 + 2 sqrt(2).
    let b = rl
        .breakaway_points
        .iter()
        .find(|b| b.gain > 0.0)
        .expect("break-in");
    assert!((b.s.re + 2.0 + 2f64.sqrt()).abs() < 1e-12);
    assert!((b.gain - (2.0 + 2.0 * 2f64.sqrt())).abs() < 1e-9);
    assert!(rl.complete);
    for b in &rl.branches {
        for (k, s) in b.iter().enumerate() {
            if rl.gains[k] > 0.0 && s.im.abs() > 1e-9 {
                assert!(
                    ((s + 2.0).norm() - 2f64.sqrt()).abs() < 1e-9,
                    "{s} off the circle"
                );
            }
        }
    }
}

#[test]
fn rejects_improper_and_zero() {
    let one = Polynomial::new(vec![1.0]);
    let s2 = Polynomial::new(vec![0.0, 0.0, 1.0]);
    assert!(RootLocus::compute(&s2, &one, &RootLocusOptions::default()).is_err());
    assert!(RootLocus::compute(&Polynomial::zero(), &s2, &RootLocusOptions::default()).is_err());
}

#[test]
fn biproper_loop_passes_through_infinity_at_the_escape_gain() {
    // (s + 1)/(s + 2): s = -(2 + K)/(1 + K). For -1 < K < 0 the root runs from -2 to -inf; at
    // K = -1 = -lead(D)/lead(N) it passes through infinity and for K < -1 it returns from +inf
    // to the zero at -1. For K > 0 it runs from -2 to -1.
    let num = Polynomial::new(vec![1.0, 1.0]);
    let den = Polynomial::new(vec![2.0, 1.0]);
    let rl = RootLocus::compute(&num, &den, &RootLocusOptions::default()).expect("valid loop");
    assert!(rl.complete);
    assert_eq!(rl.breaks.len(), 1);
    let kb = rl.breaks[0];
    assert!(rl.gains[kb - 1] < -1.0 && rl.gains[kb] > -1.0 && rl.gains[kb] < 0.0);
    let b = &rl.branches[0];
    for (k, gain) in rl.gains.iter().enumerate() {
        let exact = -(2.0 + gain) / (1.0 + gain);
        assert!(
            (b[k].re - exact).abs() <= 1e-12 * exact.abs().max(1.0),
            "K = {gain}"
        );
        assert_eq!(b[k].im, 0.0);
        if *gain < -1.0 {
            assert!(b[k].re > -1.0);
        } else if *gain < 0.0 {
            assert!(b[k].re < -2.0);
        } else {
            assert!((-2.0..=-1.0).contains(&b[k].re));
        }
    }
    // Both ends of the jump are far out: beyond the view on opposite sides.
    let far = RootLocusOptions::default().far_factor * rl.view.size;
    assert!(b[kb - 1].re > far * 0.5 && b[kb].re < -far * 0.5);
}

#[test]
fn biproper_complex_loop_is_complete_and_on_the_locus() {
    // (s^2 + 4 s + 5)/(s^2 + 2 s + 2): zeros -2 +- j, poles -1 +- j, escape gain K = -1.
    let num = Polynomial::new(vec![5.0, 4.0, 1.0]);
    let den = Polynomial::new(vec![2.0, 2.0, 1.0]);
    let rl = RootLocus::compute(&num, &den, &RootLocusOptions::default()).expect("valid loop");
    assert!(rl.complete);
    assert_eq!(rl.breaks.len(), 1);
    for (k, gain) in rl.gains.iter().enumerate() {
        for b in &rl.branches {
            let r = den.eval_complex(b[k]) + num.eval_complex(b[k]) * *gain;
            let size = 1.0 + b[k].norm_sqr() * (1.0 + gain.abs()) + gain.abs() * 5.0;
            assert!(r.norm() < 1e-12 * size, "K = {gain}, s = {}", b[k]);
        }
    }
    assert_eq!(rl.asymptotes.centroid, None);
}

#[test]
fn departure_from_a_double_complex_pole() {
    // 1/(s^2 + 2 s + 2)^2: double poles at -1 +- j. From -1 + j (m = 2), the two copies of
    // -1 - j contribute 2 * 90 deg, so 2 theta = 180 (2k + 1) - 180: theta = 0, 180 deg for
    // K > 0, and 2 theta = 360 k - 180: theta = -90, 90 deg for K < 0.
    let num = Polynomial::new(vec![1.0]);
    let den = Polynomial::new(vec![4.0, 8.0, 8.0, 4.0, 1.0]);
    let rl = RootLocus::compute(&num, &den, &RootLocusOptions::default()).expect("valid loop");
    let dep = rl
        .departure_angles
        .iter()
        .find(|d| d.at.im > 0.0)
        .expect("upper pole");
    let mut pos = dep.positive_deg.clone();
    pos.sort_by(f64::total_cmp);
    let mut neg = dep.negative_deg.clone();
    neg.sort_by(f64::total_cmp);
    // The computed double pole is split by ~sqrt(eps): angles good to ~1e-6 deg.
    assert!(
        (pos[0] - 0.0).abs() < 1e-5 && (pos[1] - 180.0).abs() < 1e-5,
        "{pos:?}"
    );
    assert!(
        (neg[0] + 90.0).abs() < 1e-5 && (neg[1] - 90.0).abs() < 1e-5,
        "{neg:?}"
    );
    assert!(rl.complete);
}

#[test]
fn triple_integrator_leaves_along_the_cube_roots() {
    // 1/s^3: s^3 = -K. For K > 0 the branches leave the origin at 60, 180, 300 deg and stay on
    // those rays; for K < 0 at 0, 120, 240 deg. All poles at the origin: the view is the unit
    // box by convention.
    let num = Polynomial::new(vec![1.0]);
    let den = Polynomial::new(vec![0.0, 0.0, 0.0, 1.0]);
    let rl = RootLocus::compute(&num, &den, &RootLocusOptions::default()).expect("valid loop");
    assert!(rl.complete);
    assert_eq!(rl.view.size, 1.0);
    for (k, gain) in rl.gains.iter().enumerate() {
        for b in &rl.branches {
            let s = b[k];
            if *gain == 0.0 {
                assert_eq!(s, Complex64::new(0.0, 0.0));
                continue;
            }
            // |s| = |K|^(1/3) and arg(s^3) = arg(-K).
            assert!((s.norm() - gain.abs().cbrt()).abs() < 1e-12 * (1.0 + s.norm()));
            let r = s.powi(3) + gain;
            assert!(r.norm() < 1e-12 * (1.0 + gain.abs()), "K = {gain}, s = {s}");
        }
    }
}

#[test]
fn degenerate_loops_do_not_panic() {
    let one = Polynomial::new(vec![1.0]);
    // No poles at all: nothing to draw, trivially complete.
    let rl = RootLocus::compute(
        &one,
        &Polynomial::new(vec![2.0]),
        &RootLocusOptions::default(),
    )
    .expect("valid loop");
    assert!(rl.branches.is_empty() && rl.complete);
    // A single pole: 1/(s + 1), s = -1 - K on the whole real axis.
    let rl = RootLocus::compute(
        &one,
        &Polynomial::new(vec![1.0, 1.0]),
        &RootLocusOptions::default(),
    )
    .expect("valid loop");
    assert!(rl.complete);
    for (k, gain) in rl.gains.iter().enumerate() {
        assert!(
            (rl.branches[0][k] - Complex64::new(-1.0 - gain, 0.0)).norm()
                < 1e-12 * (1.0 + gain.abs())
        );
    }
    // Invalid options are errors, not panics.
    let bad = RootLocusOptions {
        step_fraction: 0.0,
        ..RootLocusOptions::default()
    };
    assert!(RootLocus::compute(&one, &Polynomial::new(vec![1.0, 1.0]), &bad).is_err());
    assert!(rl.damping_ray_crossings(1.5).is_err());
    assert!(rl.settling_line_crossings(-1.0).is_err());
    assert!(rl.closed_loop_poles(f64::NAN).is_err());
}

#[test]
fn branch_ends_are_zeros_and_asymptotes() {
    // (s + 2)/(s (s + 1)(s + 3)): n - m = 2, centroid (0 - 1 - 3 + 2)/2 = -1. For K > 0 one
    // branch ends at the zero -2, the others along 90 and 270 deg; for K < 0 along 0 and 180.
    let num = Polynomial::new(vec![2.0, 1.0]);
    let den = Polynomial::new(vec![0.0, 3.0, 4.0, 1.0]);
    let rl = RootLocus::compute(&num, &den, &RootLocusOptions::default()).expect("valid loop");
    assert!(rl.complete);
    assert_eq!(rl.asymptotes.centroid, Some(-1.0));
    let count = |f: &dyn Fn(&lti::rlocus::BranchEnds) -> Option<BranchEnd>, want: BranchEnd| {
        rl.branch_ends.iter().filter(|e| f(e) == Some(want)).count()
    };
    let zero = BranchEnd::Zero {
        at: Complex64::new(-2.0, 0.0),
    };
    let asym = |angle_deg| BranchEnd::Asymptote { angle_deg };
    let pos = |e: &lti::rlocus::BranchEnds| e.positive;
    let neg = |e: &lti::rlocus::BranchEnds| e.negative;
    assert_eq!(count(&pos, zero), 1);
    assert_eq!(count(&pos, asym(90.0)), 1);
    assert_eq!(count(&pos, asym(270.0)), 1);
    assert_eq!(count(&neg, zero), 1);
    assert_eq!(count(&neg, asym(0.0)), 1);
    assert_eq!(count(&neg, asym(180.0)), 1);
}

#[test]
fn options_deserialise_with_defaults() {
    let o: RootLocusOptions = serde_json::from_str(r#"{"sign": "negative", "max_turn_deg": 2.0}"#)
        .expect("valid options");
    assert_eq!(o.sign, GainSign::Negative);
    assert_eq!(o.max_turn_deg, 2.0);
    assert_eq!(o.step_fraction, RootLocusOptions::default().step_fraction);
    assert!(serde_json::from_str::<RootLocusOptions>(r#"{"max_turn": 2.0}"#).is_err());
}

#[test]
fn damping_ray_on_the_real_axis_has_no_discrete_crossings() {
    let rl = textbook();
    assert!(
        rl.damping_ray_crossings(1.0)
            .expect("valid zeta")
            .is_empty()
    );
    // zeta = 0 is the j-omega axis: the same crossing as imaginary_axis_crossings.
    let on_axis = rl.damping_ray_crossings(0.0).expect("valid zeta");
    assert_eq!(on_axis.len(), 1);
    assert!((on_axis[0].s.im - 2f64.sqrt()).abs() < 1e-12 && (on_axis[0].gain - 6.0).abs() < 1e-9);
}
