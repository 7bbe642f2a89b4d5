//! The claims measured on root loci (Section 5): q-feedback, the zero sweep and the design
//! gain of Eq. 5, the uncompensated p-locus. Loci from [`crate::loci`].

use super::{Claim, slowest_fast_oscillation};
use crate::AuditError;
use crate::fmt::{complex, num};
use crate::loci::{
    DESIGN_ZERO_FIGURE, PaperLoci, SweepPoint, best_gain, locus_of, paper_gain_to_k,
};
use crate::verdict::{Assessment, REPRODUCED_REL, compare};
use design::{Compensator, Loop, SensedState};
use lti::FeedbackSign;
use lti::rlocus::GainSign;
use scenario::{ModelId, Scenario};

/// C3–C7: the claims measured on the loci.
pub(super) fn locus_claims(
    sc: &Scenario,
    loci: &PaperLoci,
    out: &mut Vec<Claim>,
) -> Result<(), AuditError> {
    // 5.1: q-feedback damps too little.
    let eq2 = sc.plant(ModelId::PaperEq2)?;
    let q_loop = Loop::new(
        "q-feedback",
        ModelId::PaperEq2.name(),
        eq2,
        SensedState::Q,
        Compensator::gain_only(1.0).map_err(AuditError::design("unit gain"))?,
        FeedbackSign::Negative,
    )
    .map_err(AuditError::design("q-feedback loop"))?;
    let ql = locus_of(&q_loop, GainSign::Both)?;
    let best_q = [GainSign::Negative, GainSign::Positive]
        .into_iter()
        .filter_map(|h| best_gain(&ql, h).ok().flatten())
        .max_by(|x, y| x.zeta.total_cmp(&y.zeta));
    let sweep: Vec<SweepPoint> = loci.sweep();
    let best_theta = sweep
        .iter()
        .max_by(|x, y| x.best_zeta.total_cmp(&y.best_zeta))
        .cloned();
    out.push(Claim {
        id: "C3",
        section: "5.1".into(),
        claim: "With q-feedback the damping of the harmonic (nutation) modes is too small".into(),
        paper: "qualitative".into(),
        measured: format!(
            "best smallest fast-mode ζ with proportional q-feedback on Eq. 2: {} (at k = {}); compensated θ-feedback reaches {}",
            best_q.map_or("-".into(), |b| format!("{:.3e}", b.zeta)),
            best_q.map_or("-".into(), |b| num(b.k)),
            best_theta.as_ref().map_or("-".into(), |b| format!("{:.4}", b.best_zeta))
        ),
        method: "root locus of 1 + k·G_q(s), both gain signs, gain maximising the smallest damping ratio of the modes with |s| > 0.05 rad/s (golden-section refinement)".into(),
        assessment: match (best_q, &best_theta) {
            (Some(q), Some(t)) if q.zeta < t.best_zeta => Assessment::reproduced(),
            (Some(q), Some(t)) => Assessment::contradicted(format!(
                "q-feedback reaches ζ = {:.4}, more than compensated θ-feedback's {:.4}",
                q.zeta, t.best_zeta
            )),
            _ => Assessment::not_measured("no oscillatory fast mode found on the q locus"),
        },
    });
    // 5.1: the zero sweep and Eq. 5.
    if let (Some(best), Some(chosen)) = (
        best_theta.as_ref(),
        sweep.iter().find(|p| p.figure == DESIGN_ZERO_FIGURE),
    ) {
        let rel = (best.best_zeta - chosen.best_zeta) / best.best_zeta;
        out.push(Claim {
            id: "C4",
            section: "5.1 (Figs 6–10, Eq. 4)".into(),
            claim: "Of the zeros tried (−0.2, −0.46, −0.4819, −0.5210, −0.498), s + 0.498 is chosen 'by detail'".into(),
            paper: "zero −0.498".into(),
            measured: format!(
                "best zero of the sweep {} with ζ = {:.4} at k = {}; −0.498 reaches ζ = {:.4} at k = {}",
                num(best.zero),
                best.best_zeta,
                num(best.best_k),
                chosen.best_zeta,
                num(chosen.best_k)
            ),
            method: "for each zero, the gain maximising the smallest fast-mode damping ratio on its root locus".into(),
            assessment: if rel <= 1e-9 {
                Assessment::reproduced()
            } else if rel <= REPRODUCED_REL {
                Assessment::differs(format!(
                    "−0.498 is {:.1} % below the best of the sweep on this criterion; within the paper's trial-and-error resolution",
                    100.0 * rel
                ))
            } else {
                Assessment::differs(format!("−0.498 is {:.0} % below the best zero", 100.0 * rel))
            },
        });
        let kd = sc.loop_named("longitudinal")?.root_locus_gain();
        out.push(Claim {
            id: "C5",
            section: "5.1 (Eq. 5)".into(),
            claim: "Design gain −29800 for (s + 0.498)/(s + 1)".into(),
            paper: "−29800".into(),
            measured: format!(
                "the gain maximising the smallest fast-mode ζ for this zero: {}",
                num(chosen.best_k)
            ),
            method: "root locus of Fig. 10, golden-section refinement".into(),
            assessment: compare(kd, chosen.best_k, ""),
        });
    }
    // 5.2: negative p-feedback moves the divergence pole, and destabilises the harmonics?
    let lateral = &loci.lateral.uncompensated;
    let l0 = &lateral.locus;
    let neg_half_k = paper_gain_to_k(-1.0, loci.lateral.lp.feedback());
    let crossing = l0
        .imaginary_axis_crossings
        .iter()
        .find(|c| c.omega == 0.0 && c.gain * neg_half_k > 0.0);
    out.push(Claim {
        id: "C6",
        section: "5.2 (Fig. 18)".into(),
        claim: "Negative p-feedback pushes the divergence pole across the imaginary axis".into(),
        paper: "qualitative".into(),
        measured: crossing.map_or("no real crossing in that half".into(), |c| {
            format!("the real divergence pole crosses s = 0 at k = {}", num(c.gain))
        }),
        method: "jω-axis crossings (ω = 0) of the uncompensated p-locus in the half of the paper's K_p < 0".into(),
        assessment: if crossing.is_some() {
            Assessment::reproduced()
        } else {
            Assessment::contradicted("the divergence pole does not cross in that half")
        },
    });
    if let Some(c) = crossing {
        let k = 2.0 * c.gain;
        let nut = slowest_fast_oscillation(&lateral.point(k)?.poles);
        let nut_cross = l0
            .imaginary_axis_crossings
            .iter()
            .find(|x| x.omega > 1.0)
            .map(|x| (x.omega, x.gain));
        out.push(Claim {
            id: "C7",
            section: "5.2 (Fig. 18)".into(),
            claim: "Pushing the divergence pole to the left of the imaginary axis destabilises the harmonic oscillation modes".into(),
            paper: "qualitative".into(),
            measured: format!(
                "at k = {} (twice the crossing gain) the nutation pair is at {}; the nutation branch crosses the jω axis only at k = {}",
                num(k),
                nut.map_or("-".into(), complex),
                nut_cross.map_or("-".into(), |x| num(x.1))
            ),
            method: "closed-loop poles on the uncompensated p-locus; jω crossings with ω > 1 rad/s".into(),
            assessment: match nut {
                Some(z) if z.re < 0.0 => Assessment::contradicted(format!(
                    "in the half that moves the divergence pole left the nutation pair stays stable (Re = {}); it goes unstable only in the other half (k = {})",
                    num(z.re),
                    nut_cross.map_or("-".into(), |x| num(x.1))
                )),
                Some(_) => Assessment::reproduced(),
                None => Assessment::not_measured("no nutation pair found"),
            },
        });
    }
    Ok(())
}
