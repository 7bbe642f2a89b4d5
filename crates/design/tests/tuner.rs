//! The tuner: its results checked by recomputing their closed-loop poles independently (roots of
//! the characteristic polynomial `D + k N` by the root-locus engine, not the closed-loop state
//! space's eigenvalues), against the paper's designs on the paper's criterion, and for honest
//! verdicts.

use design::analysis::MARGINAL_TOL;
use design::tune::evaluate::{self, Criterion};
use design::tune::structure;
use design::tune::{GainSign, LoopStructure, TuneOptions, TunedDesign, Verdict, tune};
use design::{Compensator, Loop};
use lti::Complex64;
use lti::rlocus::{GainSign as LocusSign, RootLocus, RootLocusOptions};
use nalgebra::DMatrix;
use proptest::prelude::*;
use proptest::test_runner::{Config, RngAlgorithm, TestRng, TestRunner};
use scenario::{LoopSpec, ModelId, Scenario};

fn paper_loop(name: &str) -> Loop {
    Scenario::paper_default().loop_named(name).unwrap()
}

fn on_model(name: &str, model: ModelId) -> Loop {
    let s = Scenario::paper_default();
    let spec = s.loops.get(name).unwrap().clone();
    s.build_loop(name, &LoopSpec { model, ..spec }).unwrap()
}

/// Closed-loop poles of `lp` with `c` as roots of `den C0 · den G + k · num C0 · num G`.
fn polynomial_poles(lp: &Loop, c: &Compensator) -> Vec<Complex64> {
    let g = lp.plant_tf().unwrap();
    let (cn, cd) = c.unit_polynomials();
    let options = RootLocusOptions {
        sign: LocusSign::Both,
        ..RootLocusOptions::default()
    };
    let locus = RootLocus::compute(&cn.mul(g.num()), &cd.mul(g.den()), &options).unwrap();
    locus
        .closed_loop_poles(lp.with_compensator(c.clone()).root_locus_gain())
        .unwrap()
}

/// Closed-loop poles of `lp` with `c` from a closed-loop matrix assembled here by the block
/// formula (controllable canonical compensator) and nalgebra's own Schur eigenvalues:
/// `A_cl = [[A + σ b D_c e, σ b C_c], [B_c e, A_c]]`, `σ = ±1` the feedback sign.
fn block_poles(lp: &Loop, c: &Compensator) -> Vec<Complex64> {
    let a = lp.plant().a();
    let n = a.nrows();
    let b = lp.plant().b().column(0).into_owned();
    let sigma = lp.feedback().factor();
    let (num, den) = c.unit_polynomials();
    let nc = den.degree();
    // Strictly proper remainder of K·num/den (den monic): r = K·num − d·den, d = K·num[nc].
    let d = c.gain() * num.coeff(nc);
    let r: Vec<f64> = (0..nc)
        .map(|i| c.gain() * num.coeff(i) - d * den.coeff(i))
        .collect();
    let mut acl = DMatrix::<f64>::zeros(n + nc, n + nc);
    let k = lp.sensed().index();
    for i in 0..n {
        for j in 0..n {
            acl[(i, j)] = a[(i, j)];
        }
        acl[(i, k)] += sigma * b[i] * d;
        for j in 0..nc {
            acl[(i, n + j)] = sigma * b[i] * r[j];
        }
    }
    for j in 0..nc {
        if j + 1 < nc {
            acl[(n + j, n + j + 1)] = 1.0;
        }
        acl[(n + nc - 1, n + j)] = -den.coeff(j);
    }
    if nc > 0 {
        acl[(n + nc - 1, k)] = 1.0;
    }
    balance(&mut acl);
    acl.complex_eigenvalues().iter().copied().collect()
}

/// Parlett–Reinsch balancing by powers of 2 (an exact similarity): at gains of 1e9 the
/// closed-loop matrix spans 13 decades and the slow eigenvalues of the unbalanced matrix lose
/// 1e-8 of their size.
fn balance(a: &mut DMatrix<f64>) {
    let n = a.nrows();
    loop {
        let mut done = true;
        for i in 0..n {
            let c: f64 = (0..n).filter(|&j| j != i).map(|j| a[(j, i)].abs()).sum();
            let r: f64 = (0..n).filter(|&j| j != i).map(|j| a[(i, j)].abs()).sum();
            if c == 0.0 || r == 0.0 {
                continue;
            }
            let mut f = 1.0;
            let (mut cc, mut rr) = (c, r);
            while cc < rr / 2.0 {
                cc *= 2.0;
                rr /= 2.0;
                f *= 2.0;
            }
            while cc >= rr * 2.0 {
                cc /= 2.0;
                rr *= 2.0;
                f /= 2.0;
            }
            if (cc + rr) < 0.95 * (c + r) {
                done = false;
                for j in 0..n {
                    a[(i, j)] /= f;
                    a[(j, i)] *= f;
                }
            }
        }
        if done {
            break;
        }
    }
}

fn sorted(mut v: Vec<Complex64>) -> Vec<Complex64> {
    v.sort_by(|a, b| a.re.total_cmp(&b.re).then(a.im.total_cmp(&b.im)));
    v
}

/// Pairs every pole of `a` with the nearest unused pole of `b` and checks the distance.
fn assert_matched(a: &[Complex64], b: &[Complex64], tol: impl Fn(Complex64) -> f64) {
    assert_eq!(a.len(), b.len(), "{a:?} vs {b:?}");
    let mut used = vec![false; b.len()];
    for p in a {
        let (j, d) = b
            .iter()
            .enumerate()
            .filter(|(j, _)| !used[*j])
            .map(|(j, q)| (j, (p - q).norm()))
            .min_by(|x, y| x.1.total_cmp(&y.1))
            .expect("as many poles in b as in a");
        used[j] = true;
        assert!(d <= tol(b[j]), "{p} vs {} in {a:?} vs {b:?}", b[j]);
    }
}

/// Checks a tuned design against independently recomputed poles: the same poles, the same
/// criterion value, and a verdict that is `Stable` exactly when every pole is strictly left.
fn check_recomputed(lp: &Loop, t: &TunedDesign) {
    let c = &t.evaluation.compensator;
    let mine = sorted(t.evaluation.closed_loop_poles.clone());
    let theirs = sorted(block_poles(lp, c));
    // Two backward-stable eigen-solvers on two realisations: agreement to rounding times
    // the conditioning; 1e-9 absolute plus 1e-8 relative covers the clusters near the
    // origin (confirmed against 50-digit mpmath eigenvalues of one such design).
    assert_matched(&mine, &theirs, |b| 1e-9 + 1e-8 * b.norm());
    // The fast poles once more, as roots of the characteristic polynomial (whose clusters near
    // the origin are too ill-conditioned to compare): 1e-7 relative for a simple root; an m-fold
    // cluster (the tuner likes breakaway points, where real poles meet) is only determined to
    // ~eps^(1/m) relative, 1e-4 for m = 4, so poles with a neighbour within 5 % get 1e-4.
    let fast = |v: Vec<Complex64>| -> Vec<Complex64> {
        v.into_iter()
            .filter(|p| p.norm() >= evaluate::SLOW_MODE_RATE)
            .collect()
    };
    let (mf, pf) = (fast(mine), fast(sorted(polynomial_poles(lp, c))));
    let clustered = |b: Complex64| {
        pf.iter()
            .filter(|q| (*q - b).norm() < 0.05 * b.norm())
            .count()
            > 1
    };
    assert_matched(&mf, &pf, |b| {
        if clustered(b) {
            1e-4 * b.norm()
        } else {
            1e-7 * b.norm()
        }
    });
    // The movable poles: the recomputed ones without the structural modes (each removes its
    // nearest pole; the structural modes are exact eigenvalues of zero blocks here or of the
    // consistent model's fixed sub-block, so the nearest pole is that mode to rounding).
    let mut movable = theirs.clone();
    for s in &t.structural_modes {
        let (i, d) = movable
            .iter()
            .enumerate()
            .map(|(i, p)| (i, (p - s).norm()))
            .min_by(|a, b| a.1.total_cmp(&b.1))
            .expect("a pole for every structural mode");
        assert!(
            d <= 1e-9,
            "structural mode {s} is a closed-loop pole (distance {d})"
        );
        movable.remove(i);
    }
    // The values do not depend on the open-loop roots (they only decide which slow poles the
    // design margin covers).
    let m = evaluate::measures(&evaluate::MovablePoles {
        poles: movable,
        open_loop_roots: Vec::new(),
        tol_per_s: MARGINAL_TOL,
    });
    let recomputed = match t.criterion {
        Criterion::NutationDamping => m.nutation,
        Criterion::StableNutationDamping => m.stable_nutation,
        Criterion::AllModesDamping => m.all_modes,
        Criterion::DecayRate => m.decay_rate,
    };
    let (a, b) = (t.value.unwrap(), recomputed.unwrap());
    assert!((a - b).abs() <= 1e-6 * b.abs().max(1e-3), "{a} vs {b}");
    let strictly_left = theirs.iter().all(|p| p.re < -MARGINAL_TOL);
    assert_eq!(t.evaluation.verdict == Verdict::Stable, strictly_left);
}

fn seeded(lp: &Loop) -> TuneOptions {
    TuneOptions {
        seeds: vec![lp.compensator().clone()],
        ..TuneOptions::default()
    }
}

#[test]
fn longitudinal_tuner_beats_the_paper_on_its_own_criterion() {
    let lp = paper_loop("longitudinal");
    let structure = LoopStructure::like(lp.compensator());
    let paper = evaluate::evaluate(&lp, lp.compensator(), &structure::split(&lp).unwrap()).unwrap();
    // Unseeded: the global search alone must beat the printed design (ζ = 0.030974) and the
    // best gain for the printed zero and pole (0.031967, the oracle's grid).
    let t = tune(
        &lp,
        &structure,
        Criterion::NutationDamping,
        &TuneOptions::default(),
    )
    .unwrap();
    check_recomputed(&lp, &t);
    assert!(t.value.unwrap() > 0.031967, "{:?}", t.value);
    assert!(t.value.unwrap() > paper.nutation_damping.unwrap());
    assert_eq!(t.seeds_used, 0);
    // Seeded with the paper's design: at least as good.
    let s = tune(&lp, &structure, Criterion::NutationDamping, &seeded(&lp)).unwrap();
    assert_eq!(s.seeds_used, 1);
    assert!(s.value.unwrap() >= paper.nutation_damping.unwrap());
    check_recomputed(&lp, &s);
    // The two integrators are the structural limit: marginal, never "stable".
    assert_eq!(
        t.evaluation.verdict,
        Verdict::Marginal {
            marginal: 2,
            structural: 2
        }
    );
    assert_eq!(t.structural_modes.len(), 2);
    assert!(t.evaluation.modes.iter().filter(|m| m.structural).count() == 2);
}

#[test]
fn every_criterion_on_every_paper_loop_recomputes() {
    for name in ["longitudinal", "lateral", "directional"] {
        let lp = paper_loop(name);
        let mut structure = LoopStructure::like(lp.compensator());
        structure.gain_sign = GainSign::Both;
        for criterion in Criterion::ALL {
            let t = tune(&lp, &structure, criterion, &seeded(&lp)).unwrap();
            check_recomputed(&lp, &t);
            let paper =
                evaluate::evaluate(&lp, lp.compensator(), &structure::split(&lp).unwrap()).unwrap();
            let (a, b) = (t.value.unwrap(), paper.criterion(criterion).unwrap());
            assert!(a >= b, "{name} {criterion:?}: tuned {a} < paper {b}");
        }
    }
}

#[test]
fn lateral_divergence_survives_the_paper_criterion_and_is_reported() {
    // On Eq. 6 the paper's criterion ignores the slow modes: the design it prefers keeps the
    // pitch divergence, and the verdict says so.
    let lp = paper_loop("lateral");
    let mut structure = LoopStructure::like(lp.compensator());
    structure.gain_sign = GainSign::Both;
    let t = tune(&lp, &structure, Criterion::NutationDamping, &seeded(&lp)).unwrap();
    check_recomputed(&lp, &t);
    let rhp: Vec<f64> = t
        .evaluation
        .closed_loop_poles
        .iter()
        .filter(|p| p.re > MARGINAL_TOL)
        .map(|p| p.re)
        .collect();
    assert!(
        !rhp.is_empty() && rhp.iter().all(|&r| r < 1e-2),
        "slow only: {rhp:?}"
    );
    assert!(matches!(t.evaluation.verdict, Verdict::Unstable { .. }));
    assert!(!t.evaluation.movable_modes_stable);
    let unstable_slow = t
        .evaluation
        .slow_modes()
        .filter(|m| m.stability == design::tune::Stability::Unstable)
        .count();
    assert_eq!(unstable_slow, rhp.len());
}

#[test]
fn random_designs_are_stable_only_when_every_pole_is_left() {
    // Seeded property test: any compensator of the lateral structure, any sign.
    let lp = paper_loop("lateral");
    let split = structure::split(&lp).unwrap();
    let mut runner = TestRunner::new_with_rng(
        Config {
            cases: 64,
            ..Config::default()
        },
        TestRng::from_seed(RngAlgorithm::ChaCha, &[7; 32]),
    );
    let strategy = (-7.0f64..7.0, -2.0f64..1.5, -2.0f64..1.5, -2.0f64..1.5);
    runner
        .run(&strategy, |(k, z, p1, p2)| {
            let gain = k.signum() * 10f64.powf(k.abs());
            let c = Compensator::real(
                gain,
                &[-(10f64.powf(z))],
                &[-(10f64.powf(p1)), -(10f64.powf(p2))],
            )
            .unwrap();
            let e = evaluate::evaluate(&lp, &c, &split).unwrap();
            let left = e.closed_loop_poles.iter().all(|p| p.re < -MARGINAL_TOL);
            prop_assert_eq!(e.verdict == Verdict::Stable, left);
            let any_right = e.closed_loop_poles.iter().any(|p| p.re > MARGINAL_TOL);
            prop_assert_eq!(matches!(e.verdict, Verdict::Unstable { .. }), any_right);
            Ok(())
        })
        .unwrap();
}

#[test]
fn physical_model_designs_recompute_and_beat_the_paper_gains() {
    // Part 3: the paper's structures tuned on the consistent model.
    for name in ["longitudinal", "directional"] {
        let lp = on_model(name, ModelId::Physical);
        let mut structure = LoopStructure::like(lp.compensator());
        structure.gain_sign = GainSign::Both;
        let t = tune(&lp, &structure, Criterion::AllModesDamping, &seeded(&lp)).unwrap();
        check_recomputed(&lp, &t);
        let paper =
            evaluate::evaluate(&lp, lp.compensator(), &structure::split(&lp).unwrap()).unwrap();
        assert!(t.value.unwrap() >= paper.all_modes_damping.unwrap());
        // No mode of the consistent model is structurally fixed: the orbital roll–yaw pair
        // ±j n0 is measured with the rest (it is what bounds the all-modes damping).
        assert!(t.structural_modes.is_empty());
        assert!(
            t.evaluation
                .modes
                .iter()
                .any(|m| (m.info.pole_im.abs() - 8.6956e-4).abs() < 1e-7 && !m.structural)
        );
    }
}

/// Part 3's corrected design of `lp`: its structure, either gain sign, |K| up to 1e7, the
/// paper's criterion with no slow mode diverging, seeded with the paper's design.
fn corrected_design(lp: &Loop) -> TunedDesign {
    let mut structure = LoopStructure::like(lp.compensator());
    structure.gain_sign = GainSign::Both;
    structure.gain_abs[1] = 1e7;
    tune(
        lp,
        &structure,
        Criterion::StableNutationDamping,
        &seeded(lp),
    )
    .unwrap()
}

#[test]
fn corrected_designs_on_the_physical_model_have_no_divergence() {
    // Part 3: the paper's criterion with no slow mode diverging, on the consistent model. The
    // paper's own lateral and directional designs diverge there (docs/physics.md §5: the consistent
    // model has no divergence of its own, the loops create it); the tuned ones do not.
    for name in ["longitudinal", "lateral", "directional"] {
        let lp = on_model(name, ModelId::Physical);
        let t = corrected_design(&lp);
        check_recomputed(&lp, &t);
        assert!(
            !matches!(t.evaluation.verdict, Verdict::Unstable { .. }),
            "{name}: {:?}",
            t.evaluation.closed_loop_poles
        );
        // Every slow pole the loop placed keeps the design margin (the ones it left in place,
        // ±j n0 and the θ-loop's pole on the plant zero near the origin, are exempt).
        let split = structure::split(&lp).unwrap();
        let s = placed_slow_max_re(&split, &t.evaluation.compensator);
        assert!(s <= -evaluate::DESIGN_MARGIN_PER_S, "{name}: slow Re {s}");
        assert!(t.value.unwrap() > 0.03, "{name}: {:?}", t.value);
        let paper =
            evaluate::evaluate(&lp, lp.compensator(), &structure::split(&lp).unwrap()).unwrap();
        assert!(t.value.unwrap() >= paper.stable_nutation_damping.unwrap());
    }
}

/// The largest real part among the slow poles (`|λ| < SLOW_MODE_RATE`) the loop placed.
fn placed_slow_max_re(split: &structure::ChannelSplit, c: &Compensator) -> f64 {
    let set = evaluate::closed_loop_poles(split, c).unwrap();
    set.poles
        .iter()
        .filter(|p| p.norm() < evaluate::SLOW_MODE_RATE && set.placed(**p))
        .map(|p| p.re)
        .fold(f64::NEG_INFINITY, f64::max)
}

#[test]
fn directional_design_keeps_its_margin_off_the_stability_boundary() {
    // Issue 14: on the consistent model the r-loop's slow pair crosses the imaginary axis at
    // K = 90173.8868 (the independent recomputation); the tuner's optimum used to sit
    // on it (K = 90173.8871, Re = +9.9e-13 1/s), so the printed, rounded gain was unstable.
    let lp = on_model("directional", ModelId::Physical);
    let split = structure::split(&lp).unwrap();
    let with_gain = |k: f64| lp.compensator().with_gain(k).unwrap();
    // The crossing, by bisection on the placed slow poles' real part (monotone in K here:
    // stable below, unstable above); 60 halvings of [5e4, 3e5] resolve it to 2e-13 of K.
    let (mut lo, mut hi) = (5e4, 3e5);
    assert!(placed_slow_max_re(&split, &with_gain(lo)) < 0.0);
    assert!(placed_slow_max_re(&split, &with_gain(hi)) > 0.0);
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if placed_slow_max_re(&split, &with_gain(mid)) < 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    // 1e-3 of K: the issue prints the crossing to 4 decimals.
    assert!((lo - 90173.8868).abs() < 1e-3, "crossing at K = {lo}");
    let t = corrected_design(&lp);
    let c = &t.evaluation.compensator;
    // The placed slow pair keeps the stated margin, and the design is stable outright.
    let s = placed_slow_max_re(&split, c);
    assert!(s <= -evaluate::DESIGN_MARGIN_PER_S, "slow pair at Re = {s}");
    assert_eq!(t.evaluation.verdict, Verdict::Stable);
    // The margin is a gain margin too: the tuned gain sits 0.3 % below the crossing (the pair
    // moves 3.4e-9 1/s per unit of K there), so the gain rounded to 5 significant digits, as
    // the tables print it, is still stable with room to spare.
    let k = c.gain();
    assert!(k < lo * (1.0 - 1e-3), "K = {k} vs crossing {lo}");
    let rounded: f64 = format!("{k:.4e}").parse().unwrap();
    assert!(placed_slow_max_re(&split, &with_gain(rounded)) < -0.5 * evaluate::DESIGN_MARGIN_PER_S);
    // What the margin costs: the nutation damping falls from 0.20679 on the boundary to
    // 0.2061 (the printed values of the two designs).
    assert!((t.value.unwrap() - 0.20612).abs() < 5e-5, "{:?}", t.value);
}

#[test]
fn invalid_structures_are_refused() {
    let lp = paper_loop("longitudinal");
    let mut s = LoopStructure::like(lp.compensator());
    s.zeros = 3;
    assert!(tune(&lp, &s, Criterion::DecayRate, &TuneOptions::default()).is_err());
    let mut s = LoopStructure::like(lp.compensator());
    s.zero_range = [-1.0, 0.5];
    assert!(tune(&lp, &s, Criterion::DecayRate, &TuneOptions::default()).is_err());
    let mut s = LoopStructure::like(lp.compensator());
    s.gain_abs = [0.0, 1.0];
    assert!(tune(&lp, &s, Criterion::DecayRate, &TuneOptions::default()).is_err());
}
