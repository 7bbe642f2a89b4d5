//! The claims of Sections 6 and 7 that the orbit simulations measure ([`crate::runs`]).

use super::Claim;
use crate::AuditError;
use crate::fmt::num;
use crate::runs::{LoopRuns, RunResult};
use crate::verdict::{Assessment, Verdict, compare};
use sim::metrics::{AngleMetrics, Pointing};

/// The long-period range of `angle` of a run as text, or that it diverged.
fn range_text(r: &RunResult, angle: usize) -> String {
    let m = &r.recorded.metrics[angle];
    if m.diverged {
        format!("diverged (|angle| reached {} deg)", num(m.max_abs_deg))
    } else {
        let (lo, hi) = r.long_range(angle);
        format!("[{}, {}] deg", num(lo), num(hi))
    }
}

/// A claimed range `paper` (deg) against the long-period range of a run: compared peak to
/// peak; a range mirrored about zero (the paper's larger excursion on the other side) points
/// to an opposite sign convention of the angle or of δn.
fn range_verdict(paper: (f64, f64), r: &RunResult, angle: usize, why_div: &str) -> Assessment {
    if r.recorded.metrics[angle].diverged {
        return Assessment::contradicted(why_div);
    }
    let (lo, hi) = r.long_range(angle);
    let mirrored = (paper.0 + paper.1) * (lo + hi) < 0.0;
    let a = compare(paper.1 - paper.0, hi - lo, "deg peak to peak");
    match (a.verdict, a.reason) {
        (Verdict::Differs, Some(w)) if mirrored => {
            Assessment::differs(format!("{w}; our range is mirrored about zero"))
        }
        (Verdict::Reproduced, _) if mirrored => Assessment::differs(
            "same peak to peak within 10 %, but mirrored about zero (opposite sign convention)",
        ),
        (verdict, reason) => Assessment { verdict, reason },
    }
}

/// The words of a claim.
struct ClaimText<'a> {
    id: &'static str,
    section: &'a str,
    claim: &'a str,
    paper: &'a str,
}

/// A claimed long-period range `range` (deg) against the long run `r` ([`range_verdict`]).
fn range_claim(
    text: ClaimText<'_>,
    measured: String,
    range: (f64, f64),
    r: &RunResult,
    angle: usize,
) -> Claim {
    Claim {
        id: text.id,
        section: text.section.into(),
        claim: text.claim.into(),
        paper: text.paper.into(),
        measured,
        method: "10-orbit closed-loop simulation, e = 0.2, i = 30°, no reference input; range after the transient (sim::metrics)".into(),
        assessment: range_verdict(
            range,
            r,
            angle,
            "the loop leaves a slow real pole in the right half-plane (Part 2), so the orbit-driven response grows without bound",
        ),
    }
}

/// A claimed 2 % damping time `paper_s` against the run's metrics `m`.
fn damping_time_claim(
    id: &'static str,
    section: &str,
    claim: &str,
    paper: &str,
    paper_s: f64,
    m: &AngleMetrics,
    method: &str,
) -> Claim {
    Claim {
        id,
        section: section.into(),
        claim: claim.into(),
        paper: paper.into(),
        measured: m
            .damping_time_2pct_s
            .map_or("not damped in the run".into(), |t| format!("{t:.1} s")),
        method: method.into(),
        assessment: m.damping_time_2pct_s.map_or(
            Assessment::contradicted("the envelope does not fall to 2 % within the run"),
            |t| compare(paper_s, t, "s"),
        ),
    }
}

/// A claimed effect of inclination, `paper = (text, deg in 500 s)`, against the largest
/// difference of the angle `measured = (symbol, short, long)` between i = 30° and 0°;
/// contradicted with `none_why` when inclination has no effect at all.
fn inclination_claim(
    id: &'static str,
    section: &str,
    claim: &str,
    paper: (&str, f64),
    measured: (&str, f64, f64),
    none_why: &str,
) -> Claim {
    let (symbol, di_short, di_long) = measured;
    Claim {
        id,
        section: section.into(),
        claim: claim.into(),
        paper: paper.0.into(),
        measured: format!(
            "largest {symbol} difference i = 30° vs 0°: {} deg (short), {} deg (long)",
            num(di_short),
            num(di_long)
        ),
        method: "the same runs at i = 0° and 30°, e = 0.2".into(),
        assessment: if di_short == 0.0 && di_long == 0.0 {
            Assessment::contradicted(none_why)
        } else {
            compare(paper.1, di_short, "deg")
        },
    }
}

/// C16–C27: the claims the runs of one loop measure.
pub(super) fn simulation_claims(lr: &LoopRuns, out: &mut Vec<Claim>) -> Result<(), AuditError> {
    let short_e0 = lr.find(0.0, 30.0, false, false)?;
    let short_e2 = lr.find(0.2, 30.0, false, false)?;
    let long_e2 = lr.find(0.2, 30.0, true, false)?;
    let open = lr.find(0.2, 30.0, true, true)?;
    let (di_short, di_long) = lr.inclination_effect_deg()?;
    let a = lr.lp.angle;
    let m = &short_e2.recorded.metrics[a];
    let om = &open.recorded.metrics[a];
    let how_short = "closed-loop simulation, e = 0.2, i = 30°, the scenario's reference input; envelope 2 % damping time of the angle (sim::metrics)";
    let pointing =
        Pointing::from_metrics(&long_e2.recorded.metrics[0], &long_e2.recorded.metrics[1]);
    match lr.lp.name {
        "longitudinal" => {
            out.push(damping_time_claim(
                "C16",
                "6.1.1",
                "θ_S oscillation damps with a damping time of about 60 s",
                "±60 s",
                60.0,
                m,
                how_short,
            ));
            out.push(Claim {
                id: "C17",
                section: "6.1.1".into(),
                claim: "The deviation −1.5° becomes a damped oscillation of 0.01° within 30 s"
                    .into(),
                paper: "0.01/1.5 = 0.0067 of the peak at 30 s".into(),
                measured: format!(
                    "|θ(30 s)| / |peak| = {} (peak {} deg for the {} input)",
                    num(short_e2.value_at(a, 30.0).abs() / m.peak_deg.abs().max(f64::MIN_POSITIVE)),
                    num(m.peak_deg),
                    "scenario's"
                ),
                method: how_short.into(),
                assessment: compare(
                    0.01 / 1.5,
                    short_e2.value_at(a, 30.0).abs() / m.peak_deg.abs().max(f64::MIN_POSITIVE),
                    "",
                ),
            });
            out.push(range_claim(
                ClaimText {
                    id: "C18",
                    section: "6.1.1",
                    claim: "Over 10 orbits the long-period θ_S oscillation stays between −2e-6 and +6e-6 deg",
                    paper: "[−2e-6, 6e-6] deg",
                },
                range_text(long_e2, a),
                (-2e-6, 6e-6),
                long_e2,
                a,
            ));
            out.push(Claim {
                id: "C19",
                section: "6.1.2; 7".into(),
                claim: "Inclination has a 1e-12 deg effect on θ_S in 500 s and none over 10 orbits".into(),
                paper: "1e-12 deg; 0".into(),
                measured: format!("largest θ difference i = 30° vs 0°: {} deg (short), {} deg (long)", num(di_short), num(di_long)),
                method: "the same runs at i = 0° and 30°, e = 0.2".into(),
                assessment: if di_short == 0.0 && di_long == 0.0 {
                    Assessment::differs("exactly zero: in the LVLH paper-fidelity model inclination does not enter, so the paper's 1e-12 deg is numerical noise")
                } else {
                    Assessment::reproduced()
                },
            });
            out.push(Claim {
                id: "C20",
                section: "7".into(),
                claim: "In the elliptic orbit θ_S-feedback reduces the θ_S oscillation from −20°…+90° to 0°".into(),
                paper: "[−20, 90] deg open loop".into(),
                measured: format!("open loop {}; closed loop {}", range_text(open, a), range_text(long_e2, a)),
                method: "10-orbit runs with C = 0 and with the design, e = 0.2, i = 30°, no reference input".into(),
                assessment: if om.diverged {
                    Assessment::differs("the open loop is unbounded in our run, not −20°…+90°")
                } else {
                    let (lo, hi) = open.long_range(a);
                    compare(110.0, hi - lo, "deg open-loop peak to peak")
                },
            });
        }
        "lateral" => {
            out.push(damping_time_claim(
                "C21",
                "6.2.1",
                "φ_S damps with a damping time of 25 s",
                "25 s",
                25.0,
                m,
                how_short,
            ));
            out.push(range_claim(
                ClaimText {
                    id: "C22",
                    section: "6.2.1; 7",
                    claim: "The long-period φ_S oscillation is reduced from −4e-3…+6e-3 deg (open loop) to −1.5e-3…+1.5e-3 deg",
                    paper: "open [−4e-3, 6e-3], closed [−1.5e-3, 1.5e-3] deg",
                },
                format!("open loop {}; closed loop {}", range_text(open, a), range_text(long_e2, a)),
                (-1.5e-3, 1.5e-3),
                long_e2,
                a,
            ));
            out.push(inclination_claim(
                "C23",
                "6.2.2; 7",
                "Inclination 0°→30° amplifies φ_S by 1.5e-8 deg in 500 s and the long-period mode by ±2e-8 deg",
                ("1.5e-8 deg; 2e-8 deg", 1.5e-8),
                ("φ", di_short, di_long),
                "inclination has no effect at all in the LVLH paper-fidelity model (physics.md §4.9); an effect needs the equatorially referenced consistent model",
            ));
        }
        _ => {
            let dev = short_e2.value_at(a, 500.0) - short_e0.value_at(a, 500.0);
            out.push(Claim {
                id: "C24",
                section: "6.3.1".into(),
                claim: "Eccentricity deviates ψ_S by +4e-7 deg at 500 s".into(),
                paper: "+4e-7 deg".into(),
                measured: if short_e2.end_s() >= 500.0 {
                    format!("ψ(e = 0.2) − ψ(e = 0) at 500 s: {} deg", num(dev))
                } else {
                    "run shorter than 500 s (quick report)".into()
                },
                method: "short runs at e = 0 and 0.2, i = 30°".into(),
                assessment: if short_e2.end_s() >= 500.0 {
                    compare(4e-7, dev, "deg")
                } else {
                    Assessment::not_measured("needs the full (500 s) run")
                },
            });
            out.push(range_claim(
                ClaimText {
                    id: "C25",
                    section: "6.3.1; 7",
                    claim: "The long-period ψ_S oscillation stays within −5.5e-3…+1.6e-3 deg (Section 7: −6e-3…+2e-3 deg)",
                    paper: "[−5.5e-3, 1.6e-3] deg",
                },
                range_text(long_e2, a),
                (-5.5e-3, 1.6e-3),
                long_e2,
                a,
            ));
            out.push(inclination_claim(
                "C26",
                "6.3.2; 7",
                "Inclination 0°→30° amplifies ψ_S by 1.5e-10 deg in 500 s; long-period mode −0.75e-5…+0.5e-5 deg",
                ("1.5e-10 deg", 1.5e-10),
                ("ψ", di_short, di_long),
                "inclination has no effect at all in the LVLH paper-fidelity model (physics.md §4.9)",
            ));
            out.push(Claim {
                id: "C27",
                section: "6.3.1; 7".into(),
                claim: "The ψ_S deviation stays under the Palapa B2R pointing budget, N–S 0.047° and E–W 0.047°".into(),
                paper: "0.047°".into(),
                measured: format!(
                    "yaw is rotation about the boresight, not a pointing error; with the directional loop, N–S (roll) max |φ| = {} deg, E–W (pitch) max |θ| = {} deg over 10 orbits",
                    num(pointing.ns_max_abs_deg),
                    num(pointing.ew_max_abs_deg)
                ),
                method: "roll → N–S and pitch → E–W pointing errors of the 10-orbit run of this loop (sim::metrics::Pointing)".into(),
                assessment: Assessment::contradicted(format!(
                    "ψ is the wrong quantity for the budget; the budget is {} by roll and pitch in this run",
                    if pointing.within_budget { "met" } else { "exceeded" }
                )),
            });
        }
    }
    Ok(())
}
