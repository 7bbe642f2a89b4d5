//! The claims on the open-loop models (Section 5: what gravity gradient does), measured from
//! the eigenvalues and PBH observability of `dualspin analyze` (`scenario::analysis`).

use super::{Claim, rightmost_visible};
use crate::fmt::{complex, duration, num};
use crate::verdict::Assessment;
use lti::Complex64;
use scenario::ModelId;
use scenario::analysis::ScenarioAnalysis;

/// C1–C2: gravity gradient and the longitudinal and lateral motion.
pub(super) fn open_loop_claims(a: &ScenarioAnalysis, out: &mut Vec<Claim>) {
    // 5.1: gravity gradient and longitudinal motion.
    let t2 = rightmost_visible(a, ModelId::PaperEq2, "theta");
    let t6 = rightmost_visible(a, ModelId::PaperEq6, "theta");
    let tp = rightmost_visible(a, ModelId::Physical, "theta");
    let show = |z: Option<Complex64>| z.map_or("-".into(), complex);
    let destabilised =
        matches!((t2, t6), (Some(x), Some(y)) if y.re > x.re.max(design::analysis::MARGINAL_TOL));
    out.push(Claim {
        id: "C1",
        section: "5.1 (Figs 2–3)".into(),
        claim: "Gravity gradient moment tends to stabilise longitudinal motion".into(),
        paper: "qualitative".into(),
        measured: format!(
            "rightmost θ-visible open-loop pole: Eq. 2 {}, Eq. 6 {}, consistent model {}",
            show(t2),
            show(t6),
            show(tp)
        ),
        method: "eigenvalues of A with PBH observability from θ (tolerance 1e-10), structural zeros excluded".into(),
        assessment: if destabilised {
            Assessment::contradicted(format!(
                "the printed gravity-gradient terms (A25 > 0) add a real pitch divergence at {} 1/s (doubling every {}); with textbook gravity gradient (consistent model) pitch is not destabilised",
                num(t6.map_or(0.0, |z| z.re)),
                duration(std::f64::consts::LN_2 / t6.map_or(1.0, |z| z.re))
            ))
        } else {
            Assessment::reproduced()
        },
    });
    // 5.2: gravity gradient and lateral motion.
    let p2 = rightmost_visible(a, ModelId::PaperEq2, "p");
    let p6 = rightmost_visible(a, ModelId::PaperEq6, "p");
    let pp = rightmost_visible(a, ModelId::Physical, "p");
    let worse = matches!((p2, p6), (Some(x), Some(y)) if y.re > x.re);
    out.push(Claim {
        id: "C2",
        section: "5.2 (Figs 14–15)".into(),
        claim: "Gravity gradient moment tends to de-stabilise lateral motion".into(),
        paper: "qualitative".into(),
        measured: format!(
            "rightmost p-visible open-loop pole: Eq. 2 {}, Eq. 6 {}, consistent model {}",
            show(p2),
            show(p6),
            show(pp)
        ),
        method: "eigenvalues of A with PBH observability from p, structural zeros excluded".into(),
        assessment: if worse {
            Assessment::differs(format!(
                "true of the printed Eq. 6, but the unstable pole {} is the pitch divergence of the sign-wrong A25 seen through the roll–pitch coupling, not a lateral effect; the consistent model's rightmost roll-visible pole is {}",
                show(p6),
                show(pp)
            ))
        } else {
            Assessment::contradicted("Eq. 6 has no roll-visible pole to the right of Eq. 2's")
        },
    });
}
