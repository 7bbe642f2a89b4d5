//! The claims on the three published designs (Sections 5–7): stability and damping of each
//! closed loop alone, the yaw libration, the damping times and the overall conclusion.

use super::{Claim, rightmost, slowest_fast_oscillation};
use crate::AuditError;
use crate::fmt::{complex, duration, zeta};
use crate::loci::{FAST_WN_RAD_S, PaperLoci};
use crate::verdict::{Assessment, REPRODUCED_REL};
use scenario::analysis::ScenarioAnalysis;

/// C8–C15: the designs' claims.
pub(super) fn design_claims(
    a: &ScenarioAnalysis,
    loci: &PaperLoci,
    out: &mut Vec<Claim>,
) -> Result<(), AuditError> {
    // The three designs: damping and stability.
    for (id, name, section, claim) in [
        (
            "C8",
            "longitudinal",
            "5.1 (Eq. 5, Fig. 13)",
            "θ_S-feedback −29800 (s+0.498)/(s+1) stabilises the longitudinal motion",
        ),
        (
            "C9",
            "lateral",
            "5.2 (Eq. 8, Fig. 22)",
            "p-feedback 1.5e6 (s+4.1)/((s+25.9)(s+2.63)) stabilises the lateral motion",
        ),
        (
            "C10",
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
            id,
            section: section.into(),
            claim: claim.into(),
            paper: "qualitative".into(),
            measured: format!(
                "smallest oscillatory ζ {}; rightmost pole {}; {} unstable, {} marginal",
                zeta(l.closed.min_oscillatory_damping),
                complex(worst),
                unstable.len(),
                marginal
            ),
            method: format!("closed-loop eigenvalues with the scenario's sign ({} feedback)", l.closed.feedback),
            assessment: if !unstable.is_empty() {
                Assessment::contradicted(format!(
                    "nutation is damped but the closed loop is unstable: {}",
                    unstable.join(", ")
                ))
            } else if marginal > 0 {
                Assessment::differs(format!(
                    "nutation damped, no unstable pole, but {marginal} marginal poles (integrators the loop cannot move)"
                ))
            } else {
                Assessment::reproduced()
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
        let dir = &loci.directional;
        let kd = dir.lp.root_locus_gain();
        let breakaway = dir
            .compensated
            .locus
            .breakaway_points
            .iter()
            .filter(|b| b.gain * kd > 0.0 && b.s.norm() > FAST_WN_RAD_S)
            .map(|b| b.gain / kd)
            .fold(f64::NAN, f64::max);
        out.push(Claim {
            id: "C11",
            section: "6.3.1".into(),
            claim: "r-feedback changes the yaw libration into a non-oscillatory mode".into(),
            paper: "non-oscillatory".into(),
            measured: format!(
                "the nutation pair becomes {} (ζ = {zeta:.3}, overshoot {:.1} %); it turns real only beyond the breakaway gain, {:.3} times the design's (Fig. 26)",
                complex(z),
                100.0 * overshoot,
                breakaway
            ),
            method: "closed-loop eigenvalues of the r-loop; overshoot exp(−πζ/√(1−ζ²)) of a second-order mode".into(),
            assessment: if zeta >= 1.0 {
                Assessment::reproduced()
            } else {
                Assessment::differs(format!(
                    "well damped but still oscillatory: ζ = {zeta:.3}, one overshoot of {:.1} %",
                    100.0 * overshoot
                ))
            },
        });
    }
    // Section 7: damping times.
    for (id, name, section, what, bound_s, stated) in [
        (
            "C12",
            "longitudinal",
            "7; 6.1.1",
            "pitch librations on θ_S damped in < 60 s (6.1.1: damping time ±60 s)",
            60.0,
            Some(60.0),
        ),
        (
            "C13",
            "lateral",
            "7; 6.2.1",
            "roll librations on φ_S damped in < 30 s (6.2.1: damping time 25 s)",
            30.0,
            Some(25.0),
        ),
        (
            "C14",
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
            id,
            section: section.into(),
            claim: what.into(),
            paper: format!("< {bound_s} s"),
            measured: format!(
                "2 % settling time 4/|σ| = {} of the slowest fast oscillatory mode {}",
                if z.re < 0.0 { format!("{ts:.1} s") } else { "∞".into() },
                complex(z)
            ),
            method: "closed-loop eigenvalues of the loop alone (circular equatorial orbit)".into(),
            assessment: match (meets, stated) {
                (false, _) => Assessment::contradicted(format!("settling time {ts:.1} s exceeds {bound_s} s")),
                (true, Some(s)) if (ts - s).abs() / s > REPRODUCED_REL => Assessment::differs(format!(
                    "meets the bound, but the stated damping time {s} s differs: {ts:.1} s ({:+.0} %)",
                    100.0 * (ts - s) / s
                )),
                (true, _) => Assessment::reproduced(),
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
        id: "C15",
        section: "7".into(),
        claim: "The feedback parameters successfully improved the stability of the satellite's attitude".into(),
        paper: "qualitative".into(),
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
        method: "closed-loop verdicts of the three loops, each alone".into(),
        assessment: if any_unstable {
            Assessment::contradicted("the lateral and directional designs leave slow real poles in the right half-plane (Part 2); nutation is damped, the attitude is not stabilised")
        } else {
            Assessment::reproduced()
        },
    });
    Ok(())
}
