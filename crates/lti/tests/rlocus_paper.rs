//! Root locus of the paper's three loops against tests/oracles/rlocus_paper.json (exact
//! rational polynomials and 60-digit roots, see tests/oracles/rlocus_paper.py).

use lti::rlocus::{BranchEnd, RootLocus, RootLocusOptions};
use lti::{Complex64, Polynomial};
use serde_json::Value;

mod common;
use common::{assert_branches_smooth, greedy_match};

const ORACLE: &str = include_str!("../../../tests/oracles/rlocus_paper.json");

struct Case {
    num: Polynomial,
    den: Polynomial,
    design_gain: f64,
    closed_loop: Vec<Complex64>,
    breakaway: Vec<(Complex64, f64)>,
    crossings: Vec<(f64, f64)>,
}

fn complex(v: &Value) -> Complex64 {
    Complex64::new(v[0].as_f64().expect("re"), v[1].as_f64().expect("im"))
}

fn floats(v: &Value) -> Vec<f64> {
    v.as_array()
        .expect("array")
        .iter()
        .map(|x| x.as_f64().expect("number"))
        .collect()
}

fn case(name: &str) -> Case {
    let all: Value = serde_json::from_str(ORACLE).expect("oracle JSON parses");
    let c = &all[name];
    Case {
        num: Polynomial::new(floats(&c["num_ascending"])),
        den: Polynomial::new(floats(&c["den_ascending"])),
        design_gain: c["design_gain"].as_f64().expect("gain"),
        closed_loop: c["closed_loop_poles"]
            .as_array()
            .expect("poles")
            .iter()
            .map(complex)
            .collect(),
        breakaway: c["breakaway_points"]
            .as_array()
            .expect("breakaway")
            .iter()
            .map(|b| (complex(&b["s"]), b["gain"].as_f64().expect("gain")))
            .collect(),
        crossings: c["imaginary_axis_crossings"]
            .as_array()
            .expect("crossings")
            .iter()
            .map(|b| {
                (
                    b["omega"].as_f64().expect("omega"),
                    b["gain"].as_f64().expect("gain"),
                )
            })
            .collect(),
    }
}

fn locus(c: &Case) -> RootLocus {
    RootLocus::compute(&c.num, &c.den, &RootLocusOptions::default()).expect("valid loop")
}

/// Pairs each expected point with a distinct computed one (greedy by distance, fine for
/// well-separated sets) and returns the largest distance, relative to `max(|expected|, floor)`.
fn worst_match(expected: &[Complex64], got: &[Complex64], floor: f64) -> f64 {
    assert_eq!(expected.len(), got.len(), "{expected:?} vs {got:?}");
    greedy_match(got, expected)
        .into_iter()
        .zip(expected)
        .fold(0.0, |worst: f64, ((_, d), e)| {
            worst.max(d / e.norm().max(floor))
        })
}

const LOOPS: [&str; 3] = ["longitudinal", "lateral", "directional"];

#[test]
fn closed_loop_poles_at_the_design_gains() {
    // 1e-9 relative: the oracle's 60-digit roots of the exact polynomials against ours from the
    // f64-rounded coefficients; the worst case is the cluster of roots within 3e-3 of the
    // origin in the lateral loop, whose condition numbers are ~1e5 (measured 1.8e-10).
    for name in LOOPS {
        let c = case(name);
        let rl = locus(&c);
        let cl = rl.closed_loop_poles(c.design_gain).expect("finite gain");
        let worst = worst_match(&c.closed_loop, &cl, f64::MIN_POSITIVE);
        assert!(worst < 1e-9, "{name}: worst relative pole error {worst:e}");
    }
}

#[test]
fn design_poles_lie_on_the_locus_at_the_design_gain() {
    // rlocfind at each (non-trivial) design pole returns the design gain. 1e-6 relative: the
    // oracle poles are printed to 16 digits, and K(s) = -D/N near a pole or zero is sensitive
    // to the last digit by the ratio of |s| to the distance to the nearest pole or zero.
    for name in LOOPS {
        let c = case(name);
        let rl = locus(&c);
        for p in c.closed_loop.iter().filter(|p| p.norm() > 1e-9) {
            let g = rl.gain_at(*p).expect("not an open-loop zero");
            let rel = (g.gain - c.design_gain).abs() / c.design_gain.abs();
            assert!(
                rel < 1e-6,
                "{name}: K({p}) = {} vs {}",
                g.gain,
                c.design_gain
            );
            assert!(g.imaginary_residual.abs() < 1e-6 * c.design_gain.abs());
        }
    }
}

#[test]
fn breakaway_points_match_the_oracle() {
    // 1e-8 relative in s (the lateral breakaway at -3.8e-4 sits in the root cluster near the
    // origin; measured 2.2e-9) and in the gain (measured 8.5e-10).
    for name in LOOPS {
        let c = case(name);
        let rl = locus(&c);
        let want: Vec<_> = c.breakaway.iter().map(|b| b.0).collect();
        let got: Vec<_> = rl.breakaway_points.iter().map(|b| b.s).collect();
        let worst = worst_match(&want, &got, f64::MIN_POSITIVE);
        assert!(worst < 1e-8, "{name}: worst breakaway error {worst:e}");
        for (s, k) in &c.breakaway {
            let b = rl
                .breakaway_points
                .iter()
                .min_by(|a, b| (a.s - s).norm().total_cmp(&(b.s - s).norm()))
                .expect("non-empty");
            assert!(
                (b.gain - k).abs() < 1e-8 * k.abs(),
                "{name}: gain {} vs {k}",
                b.gain
            );
        }
    }
}

#[test]
fn imaginary_axis_crossings_match_the_oracle() {
    // Positive-frequency crossings: omega to 1e-9 relative (the lateral crossing at 0.0744 rad/s
    // lies 0.006 rad/s from two breakaway points, where the locus has a square-root singularity,
    // so the f64 rounding of the coefficients moves it by 1.6e-10); the gain to 3e-8 relative,
    // since two crossings lie within 2e-5 rad/s of a zero, where K ~ 1/|s - z| amplifies that
    // rounding (measured 6e-9).
    for name in LOOPS {
        let c = case(name);
        let rl = locus(&c);
        let got: Vec<_> = rl
            .imaginary_axis_crossings
            .iter()
            .filter(|x| x.omega > 0.0)
            .collect();
        assert_eq!(got.len(), c.crossings.len(), "{name}: {got:?}");
        for (x, (w, k)) in got.iter().zip(&c.crossings) {
            assert!(
                (x.omega - w).abs() < 1e-9 * w,
                "{name}: omega {} vs {w}",
                x.omega
            );
            assert!(
                (x.gain - k).abs() < 3e-8 * k.abs(),
                "{name}: gain {} vs {k}",
                x.gain
            );
        }
        // omega = 0 crossings: a real branch of the drawn locus through the origin. After the
        // exact common factor s^k0 the drawn locus has D_r(0) = d[k0] (or d[k0] / (-p) when a
        // pole p near 0 cancels a zero at 0, the lateral case) and N_r(0) = n[k0] (or n[k0 + 1]),
        // so K = -D_r(0)/N_r(0), from the oracle's coefficients and open-loop poles.
        let (n, d) = (c.num.coeffs(), c.den.coeffs());
        let k0 = (0..)
            .find(|&i| n[i] != 0.0 || d[i] != 0.0)
            .expect("nonzero polynomials");
        let at_origin: Vec<_> = rl
            .imaginary_axis_crossings
            .iter()
            .filter(|x| x.omega == 0.0)
            .collect();
        let expected = if d[k0] != 0.0 && n[k0] != 0.0 {
            Some(-d[k0] / n[k0])
        } else if n[k0] == 0.0 && name == "lateral" {
            let all: Value = serde_json::from_str(ORACLE).expect("oracle JSON parses");
            let p = all[name]["open_loop_poles"]
                .as_array()
                .expect("poles")
                .iter()
                .map(complex)
                .find(|p| p.re < 0.0 && p.norm() < 1e-9)
                .expect("the pole near the origin");
            Some(-(d[k0] / -p.re) / n[k0 + 1])
        } else {
            None
        };
        match expected {
            Some(k) => {
                assert_eq!(at_origin.len(), 1, "{name}");
                // 1e-9: p (3e-13) is only as accurate as the f64 coefficients make it.
                assert!(
                    (at_origin[0].gain - k).abs() < 1e-9 * k.abs(),
                    "{name}: {} vs {k}",
                    at_origin[0].gain
                );
            }
            None => assert!(at_origin.is_empty(), "{name}: {at_origin:?}"),
        }
    }
}

#[test]
fn near_cancellations_are_reported_not_drawn() {
    // Lateral: the common integrator s is exact; the pole at -3.18e-13 and the zero at 0 are a
    // near cancellation (3.2e-13 < 1e-7 * 25.9).
    let rl = locus(&case("lateral"));
    assert_eq!(rl.near_cancellations.len(), 2);
    assert_eq!(rl.near_cancellations[0].distance, 0.0);
    let near = rl.near_cancellations[1];
    assert!((near.pole.re + 3.181922040718608e-13).abs() < 1e-20 && near.zero.norm() < 1e-20);
    assert_eq!(rl.poles.len(), 6);
    assert_eq!(rl.branches.len(), 6);
    // Longitudinal: s^2 common to N and D exactly; nothing near.
    let rl = locus(&case("longitudinal"));
    assert_eq!(rl.near_cancellations.len(), 2);
    assert!(rl.near_cancellations.iter().all(|c| c.distance == 0.0));
    assert!(
        rl.poles.contains(&Complex64::new(0.0, 0.0)),
        "the remaining integrator stays exact"
    );
}

#[test]
fn paper_loci_are_complete_smooth_and_on_the_locus() {
    for name in LOOPS {
        let c = case(name);
        let rl = locus(&c);
        assert!(rl.complete, "{name}");
        assert_branches_smooth(&rl, RootLocusOptions::default().step_fraction);
        // Each sign: every zero claimed by one branch, the other n - m on asymptotes.
        for ends in [
            rl.branch_ends
                .iter()
                .map(|e| e.positive)
                .collect::<Vec<_>>(),
            rl.branch_ends
                .iter()
                .map(|e| e.negative)
                .collect::<Vec<_>>(),
        ] {
            let zeros = ends
                .iter()
                .filter(|e| matches!(e, Some(BranchEnd::Zero { .. })))
                .count();
            let asymptotes = ends
                .iter()
                .filter(|e| matches!(e, Some(BranchEnd::Asymptote { .. })))
                .count();
            assert_eq!(zeros, rl.zeros.len(), "{name}");
            assert_eq!(asymptotes, rl.poles.len() - rl.zeros.len(), "{name}");
        }
        // Every sample satisfies D(s) + K N(s) = 0 (the drawn locus' polynomials) to rounding,
        // relative to the size of the terms (the root finder's backward-error stopping rule
        // gives ~25 eps).
        for (k, gain) in rl.gains.iter().enumerate() {
            for b in &rl.branches {
                let s = b[k];
                let d = rl.locus_den().eval_complex(s);
                let n = rl.locus_num().eval_complex(s) * *gain;
                let size: f64 = rl
                    .locus_den()
                    .coeffs()
                    .iter()
                    .zip(
                        rl.locus_num()
                            .coeffs()
                            .iter()
                            .chain(std::iter::repeat(&0.0)),
                    )
                    .enumerate()
                    .map(|(i, (dc, nc))| (dc.abs() + (nc * gain).abs()) * s.norm().powi(i as i32))
                    .sum();
                assert!(
                    (d + n).norm() <= 1e-11 * size,
                    "{name}: residual at K = {gain}, s = {s}"
                );
            }
        }
    }
}

#[test]
fn serialises_to_the_documented_shape() {
    let rl = locus(&case("directional"));
    let v: Value = serde_json::to_value(&rl).expect("serialisable");
    assert!(v["asymptotes"]["centroid"].is_f64());
    assert_eq!(
        v["asymptotes"]["angles_deg"]["positive"]
            .as_array()
            .expect("array")
            .len(),
        1
    );
    let b = &v["breakaway_points"][0];
    assert_eq!(b["s"].as_array().expect("[re, im]").len(), 2);
    assert!(b["gain"].is_f64());
    assert!(v["imaginary_axis_crossings"][0]["omega"].is_f64());
    let branches = v["branches"].as_array().expect("branches");
    let gains = v["gains"].as_array().expect("gains");
    assert_eq!(branches.len(), rl.poles.len());
    assert!(
        branches
            .iter()
            .all(|b| b.as_array().expect("points").len() == gains.len())
    );
    assert_eq!(branches[0][0].as_array().expect("[re, im]").len(), 2);
}

#[test]
fn asymptotes_of_the_paper_loops() {
    // Centroid (sum p - sum z)/(n - m) from the oracle's 60-digit open-loop roots, without the
    // exactly common origin factors (and, lateral, the near pair at the origin, which moves the
    // centroid by 1e-13). When lead(N)/lead(D) < 0 (longitudinal: theta/delta_e starts with
    // B21 < 0) the K > 0 locus follows the 0-degree rules, angles 2k 180/(n-m), and K < 0 the
    // (2k+1) 180/(n-m) ones; otherwise (lateral, directional: B31 > 0) the other way round.
    let all: Value = serde_json::from_str(ORACLE).expect("oracle JSON parses");
    for (name, q) in [("longitudinal", 2), ("lateral", 3), ("directional", 1)] {
        let c = case(name);
        let rl = locus(&c);
        let sum = |key: &str| -> f64 {
            all[name][key]
                .as_array()
                .expect("roots")
                .iter()
                .map(|z| complex(z).re)
                .sum()
        };
        let centroid = (sum("open_loop_poles") - sum("open_loop_zeros")) / q as f64;
        let got = rl.asymptotes.centroid.expect("n > m");
        assert!(
            (got - centroid).abs() < 1e-9 * rl.view.size,
            "{name}: {got} vs {centroid}"
        );
        let even: Vec<f64> = (0..q).map(|k| 360.0 * k as f64 / q as f64).collect();
        let odd: Vec<f64> = (0..q)
            .map(|k| (180.0 + 360.0 * k as f64) / q as f64)
            .collect();
        let flipped = c.num.leading_coefficient() / c.den.leading_coefficient() < 0.0;
        assert_eq!(flipped, name == "longitudinal");
        let (pos, neg) = if flipped { (even, odd) } else { (odd, even) };
        assert_eq!(rl.asymptotes.angles_deg.positive, pos, "{name}");
        assert_eq!(rl.asymptotes.angles_deg.negative, neg, "{name}");
    }
}

#[test]
fn departure_angles_match_the_sampled_branches() {
    // The analytic departure angle from each complex pole against the direction of the first
    // sampled step of its branch (K = 0 -> first gain of each sign), which the march takes
    // within one step bound of the pole: agreement within 2 degrees.
    for name in LOOPS {
        let rl = locus(&case(name));
        let k0 = rl
            .gains
            .iter()
            .position(|k| *k == 0.0)
            .expect("K = 0 sampled");
        for dep in &rl.departure_angles {
            let i = rl
                .branches
                .iter()
                .position(|b| b[k0] == dep.at)
                .expect("a branch starts at each pole");
            for (neighbour, angles) in [(k0 + 1, &dep.positive_deg), (k0 - 1, &dep.negative_deg)] {
                let step = rl.branches[i][neighbour] - dep.at;
                let seen = step.arg().to_degrees();
                let diff = angles
                    .iter()
                    .map(|a| ((seen - a + 540.0) % 360.0 - 180.0).abs())
                    .fold(f64::INFINITY, f64::min);
                assert!(diff < 2.0, "{name}: pole {}: {seen} vs {angles:?}", dep.at);
            }
        }
    }
}

#[test]
fn refinement_stays_bounded() {
    // Regression guard against runaway refinement (python-control #310: 12,549 points for a
    // 2-state system): each complete paper locus, both signs, all scales from 1e-4 to 26 rad/s,
    // needs well under 2000 gains (about 600-850 today).
    for name in LOOPS {
        let rl = locus(&case(name));
        assert!(rl.gains.len() < 2000, "{name}: {} gains", rl.gains.len());
    }
}
