//! The claims measured with the linear models and root loci (Sections 5 and 7).

use super::{Claim, REPRODUCED_REL, Verdict, compare};
use crate::ReportError;
use crate::content::fmt::{complex, duration, num, zeta};
use crate::content::locus_view::{locus_of, paper_gain_to_k};
use crate::content::rlocus_set::{FAST_WN_RAD_S, LocusSet};
use design::{Compensator, Loop, SensedState};
use lti::rlocus::GainSign;
use lti::{Complex64, FeedbackSign};
use scenario::analysis::ScenarioAnalysis;
use scenario::{ModelId, Scenario};

/// The rightmost non-zero open-loop mode of `model` visible in `sensed` (the PBH columns of
/// `dualspin analyze`).
fn rightmost_visible(a: &ScenarioAnalysis, model: ModelId, sensed: &str) -> Option<Complex64> {
    let m = a.models.get(model.name())?;
    m.modes
        .iter()
        .filter(|md| {
            !md.effectively_zero && md.observable_from.get(sensed).copied().unwrap_or(false)
        })
        .map(|md| Complex64::new(md.info.pole_re, md.info.pole_im))
        .max_by(|x, y| x.re.total_cmp(&y.re))
}

fn rightmost(v: &[Complex64]) -> Complex64 {
    v.iter()
        .copied()
        .max_by(|x, y| x.re.total_cmp(&y.re))
        .unwrap_or_default()
}

/// The slowest-decaying fast oscillatory mode of a closed loop (`|Im s| > FAST_WN_RAD_S`).
fn slowest_fast_oscillation(p: &[Complex64]) -> Option<Complex64> {
    p.iter()
        .copied()
        .filter(|z| z.im > FAST_WN_RAD_S)
        .max_by(|x, y| x.re.total_cmp(&y.re))
}

/// The claims measured with the linear models and root loci (Sections 5 and 7).
pub fn linear_claims(
    sc: &Scenario,
    a: &ScenarioAnalysis,
    set: &LocusSet,
) -> Result<Vec<Claim>, ReportError> {
    let mut out = Vec::new();
    // 5.1: gravity gradient and longitudinal motion.
    let t2 = rightmost_visible(a, ModelId::PaperEq2, "theta");
    let t6 = rightmost_visible(a, ModelId::PaperEq6, "theta");
    let tp = rightmost_visible(a, ModelId::Physical, "theta");
    let show = |z: Option<Complex64>| z.map_or("-".into(), complex);
    let destabilised =
        matches!((t2, t6), (Some(x), Some(y)) if y.re > x.re.max(design::analysis::MARGINAL_TOL));
    out.push(Claim {
        section: "5.1 (Figs 2–3)".into(),
        claim: "Gravity gradient moment tends to stabilise longitudinal motion".into(),
        paper_value: "qualitative".into(),
        measured: format!(
            "rightmost θ-visible open-loop pole: Eq. 2 {}, Eq. 6 {}, consistent model {}",
            show(t2),
            show(t6),
            show(tp)
        ),
        how: "eigenvalues of A with PBH observability from θ (tolerance 1e-10), structural zeros excluded".into(),
        verdict: if destabilised {
            Verdict::Contradicted(format!(
                "the printed gravity-gradient terms (A25 > 0) add a real pitch divergence at {} 1/s (doubling every {}); with textbook gravity gradient (consistent model) pitch is not destabilised",
                num(t6.map_or(0.0, |z| z.re)),
                duration(std::f64::consts::LN_2 / t6.map_or(1.0, |z| z.re))
            ))
        } else {
            Verdict::Reproduced
        },
    });
    // 5.2: gravity gradient and lateral motion.
    let p2 = rightmost_visible(a, ModelId::PaperEq2, "p");
    let p6 = rightmost_visible(a, ModelId::PaperEq6, "p");
    let pp = rightmost_visible(a, ModelId::Physical, "p");
    let worse = matches!((p2, p6), (Some(x), Some(y)) if y.re > x.re);
    out.push(Claim {
        section: "5.2 (Figs 14–15)".into(),
        claim: "Gravity gradient moment tends to de-stabilise lateral motion".into(),
        paper_value: "qualitative".into(),
        measured: format!(
            "rightmost p-visible open-loop pole: Eq. 2 {}, Eq. 6 {}, consistent model {}",
            show(p2),
            show(p6),
            show(pp)
        ),
        how: "eigenvalues of A with PBH observability from p, structural zeros excluded".into(),
        verdict: if worse {
            Verdict::Differs(format!(
                "true of the printed Eq. 6, but the unstable pole {} is the pitch divergence of the sign-wrong A25 seen through the roll–pitch coupling, not a lateral effect; the consistent model's rightmost roll-visible pole is {}",
                show(p6),
                show(pp)
            ))
        } else {
            Verdict::Contradicted("Eq. 6 has no roll-visible pole to the right of Eq. 2's".into())
        },
    });
    // 5.1: q-feedback damps too little.
    let eq2 = sc.plant(ModelId::PaperEq2)?;
    let q_loop = Loop::new(
        "q-feedback",
        ModelId::PaperEq2.name(),
        eq2,
        SensedState::Q,
        Compensator::gain_only(1.0).map_err(ReportError::design("unit gain"))?,
        FeedbackSign::Negative,
    )
    .map_err(ReportError::design("q-feedback loop"))?;
    let ql = locus_of(&q_loop, GainSign::Both)?;
    let best_q = [GainSign::Negative, GainSign::Positive]
        .into_iter()
        .filter_map(|h| ql.best_damping_gain(h, FAST_WN_RAD_S).ok().flatten())
        .max_by(|x, y| x.1.total_cmp(&y.1));
    let best_theta = set
        .sweep
        .iter()
        .max_by(|x, y| x.best_zeta.total_cmp(&y.best_zeta))
        .cloned();
    out.push(Claim {
        section: "5.1".into(),
        claim: "With q-feedback the damping of the harmonic (nutation) modes is too small".into(),
        paper_value: "qualitative".into(),
        measured: format!(
            "best smallest fast-mode ζ with proportional q-feedback on Eq. 2: {} (at k = {}); compensated θ-feedback reaches {}",
            best_q.map_or("-".into(), |b| format!("{:.3e}", b.1)),
            best_q.map_or("-".into(), |b| num(b.0)),
            best_theta.as_ref().map_or("-".into(), |b| format!("{:.4}", b.best_zeta))
        ),
        how: "root locus of 1 + k·G_q(s), both gain signs, gain maximising the smallest damping ratio of the modes with |s| > 0.05 rad/s (golden-section refinement)".into(),
        verdict: match (best_q, &best_theta) {
            (Some(q), Some(t)) if q.1 < t.best_zeta => Verdict::Reproduced,
            (Some(q), Some(t)) => Verdict::Contradicted(format!(
                "q-feedback reaches ζ = {:.4}, more than compensated θ-feedback's {:.4}",
                q.1, t.best_zeta
            )),
            _ => Verdict::NotMeasured("no oscillatory fast mode found on the q locus".into()),
        },
    });
    // 5.1: the zero sweep and Eq. 5.
    if let (Some(best), Some(chosen)) = (
        best_theta.as_ref(),
        set.sweep.iter().find(|p| (p.zero + 0.498).abs() < 1e-12),
    ) {
        let rel = (best.best_zeta - chosen.best_zeta) / best.best_zeta;
        out.push(Claim {
            section: "5.1 (Figs 6–10, Eq. 4)".into(),
            claim: "Of the zeros tried (−0.2, −0.46, −0.4819, −0.5210, −0.498), s + 0.498 is chosen 'by detail'".into(),
            paper_value: "zero −0.498".into(),
            measured: format!(
                "best zero of the sweep {} with ζ = {:.4} at k = {}; −0.498 reaches ζ = {:.4} at k = {}",
                num(best.zero),
                best.best_zeta,
                num(best.best_k),
                chosen.best_zeta,
                num(chosen.best_k)
            ),
            how: "for each zero, the gain maximising the smallest fast-mode damping ratio on its root locus".into(),
            verdict: if rel <= 1e-9 {
                Verdict::Reproduced
            } else if rel <= REPRODUCED_REL {
                Verdict::Differs(format!(
                    "−0.498 is {:.1} % below the best of the sweep on this criterion; within the paper's trial-and-error resolution",
                    100.0 * rel
                ))
            } else {
                Verdict::Differs(format!("−0.498 is {:.0} % below the best zero", 100.0 * rel))
            },
        });
        let kd = sc.loop_named("longitudinal")?.root_locus_gain();
        out.push(Claim {
            section: "5.1 (Eq. 5)".into(),
            claim: "Design gain −29800 for (s + 0.498)/(s + 1)".into(),
            paper_value: "−29800".into(),
            measured: format!(
                "the gain maximising the smallest fast-mode ζ for this zero: {}",
                num(chosen.best_k)
            ),
            how: "root locus of Fig. 10, golden-section refinement".into(),
            verdict: compare(kd, chosen.best_k, ""),
        });
    }
    // 5.2: negative p-feedback moves the divergence pole, and destabilises the harmonics?
    let lat = sc.loop_named("lateral")?;
    let plain = lat
        .with_compensator(Compensator::gain_only(1.0).map_err(ReportError::design("unit gain"))?);
    let l0 = locus_of(&plain, GainSign::Both)?;
    let neg_half_k = paper_gain_to_k(-1.0, lat.feedback());
    let crossing = l0
        .imaginary_axis_crossings
        .iter()
        .find(|c| c.omega == 0.0 && c.gain * neg_half_k > 0.0);
    out.push(Claim {
        section: "5.2 (Fig. 18)".into(),
        claim: "Negative p-feedback pushes the divergence pole across the imaginary axis".into(),
        paper_value: "qualitative".into(),
        measured: crossing.map_or("no real crossing in that half".into(), |c| {
            format!("the real divergence pole crosses s = 0 at k = {}", num(c.gain))
        }),
        how: "jω-axis crossings (ω = 0) of the uncompensated p-locus in the half of the paper's K_p < 0".into(),
        verdict: if crossing.is_some() {
            Verdict::Reproduced
        } else {
            Verdict::Contradicted("the divergence pole does not cross in that half".into())
        },
    });
    if let Some(c) = crossing {
        let k = 2.0 * c.gain;
        let p = l0
            .closed_loop_poles(k)
            .map_err(ReportError::lti("lateral poles"))?;
        let nut = slowest_fast_oscillation(&p);
        let nut_cross = l0
            .imaginary_axis_crossings
            .iter()
            .find(|x| x.omega > 1.0)
            .map(|x| (x.omega, x.gain));
        out.push(Claim {
            section: "5.2 (Fig. 18)".into(),
            claim: "Pushing the divergence pole to the left of the imaginary axis destabilises the harmonic oscillation modes".into(),
            paper_value: "qualitative".into(),
            measured: format!(
                "at k = {} (twice the crossing gain) the nutation pair is at {}; the nutation branch crosses the jω axis only at k = {}",
                num(k),
                nut.map_or("-".into(), complex),
                nut_cross.map_or("-".into(), |x| num(x.1))
            ),
            how: "closed-loop poles on the uncompensated p-locus; jω crossings with ω > 1 rad/s".into(),
            verdict: match nut {
                Some(z) if z.re < 0.0 => Verdict::Contradicted(format!(
                    "in the half that moves the divergence pole left the nutation pair stays stable (Re = {}); it goes unstable only in the other half (k = {})",
                    num(z.re),
                    nut_cross.map_or("-".into(), |x| num(x.1))
                )),
                Some(_) => Verdict::Reproduced,
                None => Verdict::NotMeasured("no nutation pair found".into()),
            },
        });
    }
    // The three designs: damping and stability.
    for (name, section, claim) in [
        (
            "longitudinal",
            "5.1 (Eq. 5, Fig. 13)",
            "θ_S-feedback −29800 (s+0.498)/(s+1) stabilises the longitudinal motion",
        ),
        (
            "lateral",
            "5.2 (Eq. 8, Fig. 22)",
            "p-feedback 1.5e6 (s+4.1)/((s+25.9)(s+2.63)) stabilises the lateral motion",
        ),
        (
            "directional",
            "5.3 (Eq. 9, Fig. 27)",
            "r-feedback K_r = 300000 increases the damping of the harmonic mode",
        ),
    ] {
        let Some(l) = a.loops.get(name) else { continue };
        let p = &l.closed.closed_loop_poles;
        let worst = rightmost(p);
        let unstable: Vec<String> = l
            .closed
            .flagged
            .iter()
            .filter_map(|f| match f.issue {
                design::analysis::PoleIssue::Unstable { time_to_double_s } => Some(format!(
                    "{} (doubling every {})",
                    complex(f.pole),
                    duration(time_to_double_s)
                )),
                design::analysis::PoleIssue::Marginal => None,
            })
            .collect();
        let marginal = l
            .closed
            .flagged
            .iter()
            .filter(|f| matches!(f.issue, design::analysis::PoleIssue::Marginal))
            .count();
        out.push(Claim {
            section: section.into(),
            claim: claim.into(),
            paper_value: "qualitative".into(),
            measured: format!(
                "smallest oscillatory ζ {}; rightmost pole {}; {} unstable, {} marginal",
                zeta(l.closed.min_oscillatory_damping),
                complex(worst),
                unstable.len(),
                marginal
            ),
            how: format!("closed-loop eigenvalues with the scenario's sign ({:?} feedback)", l.closed.feedback),
            verdict: if !unstable.is_empty() {
                Verdict::Contradicted(format!(
                    "nutation is damped but the closed loop is unstable: {}",
                    unstable.join(", ")
                ))
            } else if marginal > 0 {
                Verdict::Differs(format!(
                    "nutation damped, no unstable pole, but {marginal} marginal poles (integrators the loop cannot move)"
                ))
            } else {
                Verdict::Reproduced
            },
        });
    }
    // 6.3.1: the directional loop makes the yaw libration non-oscillatory.
    if let Some(z) = a
        .loops
        .get("directional")
        .and_then(|l| slowest_fast_oscillation(&l.closed.closed_loop_poles))
    {
        let zeta = -z.re / z.norm();
        let overshoot = (-std::f64::consts::PI * zeta / (1.0 - zeta * zeta).sqrt()).exp();
        let dir = sc.loop_named("directional")?;
        let kd = dir.root_locus_gain();
        let breakaway = locus_of(&dir, GainSign::Both)?
            .breakaway_points
            .iter()
            .filter(|b| b.gain * kd > 0.0 && b.s.norm() > FAST_WN_RAD_S)
            .map(|b| b.gain / kd)
            .fold(f64::NAN, f64::max);
        out.push(Claim {
            section: "6.3.1".into(),
            claim: "r-feedback changes the yaw libration into a non-oscillatory mode".into(),
            paper_value: "non-oscillatory".into(),
            measured: format!(
                "the nutation pair becomes {} (ζ = {zeta:.3}, overshoot {:.1} %); it turns real only beyond the breakaway gain, {:.3} times the design's (Fig. 26)",
                complex(z),
                100.0 * overshoot,
                breakaway
            ),
            how: "closed-loop eigenvalues of the r-loop; overshoot exp(−πζ/√(1−ζ²)) of a second-order mode".into(),
            verdict: if zeta >= 1.0 {
                Verdict::Reproduced
            } else {
                Verdict::Differs(format!(
                    "well damped but still oscillatory: ζ = {zeta:.3}, one overshoot of {:.1} %",
                    100.0 * overshoot
                ))
            },
        });
    }
    // Section 7: damping times.
    for (name, section, what, bound_s, stated) in [
        (
            "longitudinal",
            "7; 6.1.1",
            "pitch librations on θ_S damped in < 60 s (6.1.1: damping time ±60 s)",
            60.0,
            Some(60.0),
        ),
        (
            "lateral",
            "7; 6.2.1",
            "roll librations on φ_S damped in < 30 s (6.2.1: damping time 25 s)",
            30.0,
            Some(25.0),
        ),
        (
            "directional",
            "7",
            "yaw librations on ψ_S damped in < 30 s",
            30.0,
            None,
        ),
    ] {
        let Some(l) = a.loops.get(name) else { continue };
        let Some(z) = slowest_fast_oscillation(&l.closed.closed_loop_poles) else {
            continue;
        };
        let ts = 4.0 / -z.re;
        let meets = z.re < 0.0 && ts < bound_s;
        out.push(Claim {
            section: section.into(),
            claim: what.into(),
            paper_value: format!("< {bound_s} s"),
            measured: format!(
                "2 % settling time 4/|σ| = {} of the slowest fast oscillatory mode {}",
                if z.re < 0.0 { format!("{ts:.1} s") } else { "∞".into() },
                complex(z)
            ),
            how: "closed-loop eigenvalues of the loop alone (circular equatorial orbit)".into(),
            verdict: match (meets, stated) {
                (false, _) => Verdict::Contradicted(format!("settling time {ts:.1} s exceeds {bound_s} s")),
                (true, Some(s)) if (ts - s).abs() / s > REPRODUCED_REL => Verdict::Differs(format!(
                    "meets the bound, but the stated damping time {s} s differs: {ts:.1} s ({:+.0} %)",
                    100.0 * (ts - s) / s
                )),
                (true, _) => Verdict::Reproduced,
            },
        });
    }
    // Section 7 overall.
    let any_unstable = a.loops.values().any(|l| {
        l.closed
            .flagged
            .iter()
            .any(|f| matches!(f.issue, design::analysis::PoleIssue::Unstable { .. }))
    });
    out.push(Claim {
        section: "7".into(),
        claim: "The feedback parameters successfully improved the stability of the satellite's attitude".into(),
        paper_value: "qualitative".into(),
        measured: a
            .loops
            .iter()
            .map(|(n, l)| {
                format!(
                    "{n}: {} (rightmost pole {})",
                    if l.closed.stable { "stable" } else { "not stable" },
                    complex(rightmost(&l.closed.closed_loop_poles))
                )
            })
            .collect::<Vec<_>>()
            .join("; "),
        how: "closed-loop verdicts of the three loops, each alone".into(),
        verdict: if any_unstable {
            Verdict::Contradicted("the lateral and directional designs leave slow real poles in the right half-plane (Part 2); nutation is damped, the attitude is not stabilised".into())
        } else {
            Verdict::Reproduced
        },
    });
    Ok(out)
}
