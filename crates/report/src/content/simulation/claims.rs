//! The claims of Sections 6 and 7 that the simulation runs measure.

use super::SimulationResults;
use super::figures::LoopFigures;
use super::runs::RunResult;
use crate::content::claims::{Claim, Verdict, compare};
use crate::content::fmt::num;
use sim::metrics::{AngleMetrics, Pointing};

pub(super) fn range_text(r: &RunResult, angle: usize) -> String {
    let m = &r.metrics[angle];
    if m.diverged {
        format!("diverged (|angle| reached {} deg)", num(m.max_abs_deg))
    } else {
        let (lo, hi) = r.long_range(angle);
        format!("[{}, {}] deg", num(lo), num(hi))
    }
}

pub(super) fn range_verdict(
    paper: (f64, f64),
    r: &RunResult,
    angle: usize,
    why_div: &str,
) -> Verdict {
    if r.metrics[angle].diverged {
        return Verdict::Contradicted(why_div.to_string());
    }
    let (lo, hi) = r.long_range(angle);
    match compare(paper.1 - paper.0, hi - lo, "deg peak to peak") {
        // A range mirrored about zero (the paper's larger excursion on the other side) points
        // to an opposite sign convention of the angle or of δn.
        Verdict::Differs(w) if (paper.0 + paper.1) * (lo + hi) < 0.0 => {
            Verdict::Differs(format!("{w}; our range is mirrored about zero"))
        }
        Verdict::Reproduced if (paper.0 + paper.1) * (lo + hi) < 0.0 => Verdict::Differs(
            "same peak to peak within 10 %, but mirrored about zero (opposite sign convention)"
                .into(),
        ),
        v => v,
    }
}

/// A claimed 2 % damping time `paper_s` against the run's metrics `m`.
fn damping_time_claim(
    section: &str,
    claim: &str,
    paper_value: &str,
    paper_s: f64,
    m: &AngleMetrics,
    how: &str,
) -> Claim {
    Claim {
        section: section.into(),
        claim: claim.into(),
        paper_value: paper_value.into(),
        measured: m
            .damping_time_2pct_s
            .map_or("not damped in the run".into(), |t| format!("{t:.1} s")),
        how: how.into(),
        verdict: m.damping_time_2pct_s.map_or(
            Verdict::Contradicted("the envelope does not fall to 2 % within the run".into()),
            |t| compare(paper_s, t, "s"),
        ),
    }
}

/// The runs and differences of one loop that its claims measure.
pub(super) struct ClaimRuns<'a> {
    /// Short run, e = 0, i = 30°.
    pub(super) short_e0: &'a RunResult,
    /// Short run, e = 0.2, i = 30°.
    pub(super) short_e2: &'a RunResult,
    /// Long run, e = 0.2, i = 30°.
    pub(super) long_e2: &'a RunResult,
    /// Long open-loop run, e = 0.2, i = 30°.
    pub(super) open: &'a RunResult,
    /// Largest difference of the angle between i = 30° and 0°, short runs, deg.
    pub(super) di_short: f64,
    /// The same for the long runs, deg.
    pub(super) di_long: f64,
}

pub(super) fn claims(lf: &LoopFigures, runs: &ClaimRuns, out: &mut SimulationResults) {
    let ClaimRuns {
        short_e0,
        short_e2,
        long_e2,
        open,
        di_short,
        di_long,
    } = *runs;
    let a = lf.angle;
    let m = &short_e2.metrics[a];
    let om = &open.metrics[a];
    let how_short = "closed-loop simulation, e = 0.2, i = 30°, the scenario's reference input; envelope 2 % damping time of the angle (sim::metrics)";
    let how_long = "10-orbit closed-loop simulation, e = 0.2, i = 30°, no reference input; range after the transient (sim::metrics)";
    let lp_why = "the loop leaves a slow real pole in the right half-plane (Part 2), so the orbit-driven response grows without bound";
    let pointing = Pointing::from_metrics(&long_e2.metrics[0], &long_e2.metrics[1]);
    match lf.name {
        "longitudinal" => {
            out.claims.push(damping_time_claim(
                "6.1.1",
                "θ_S oscillation damps with a damping time of about 60 s",
                "±60 s",
                60.0,
                m,
                how_short,
            ));
            out.claims.push(Claim {
                section: "6.1.1".into(),
                claim: "The deviation −1.5° becomes a damped oscillation of 0.01° within 30 s"
                    .into(),
                paper_value: "0.01/1.5 = 0.0067 of the peak at 30 s".into(),
                measured: format!(
                    "|θ(30 s)| / |peak| = {} (peak {} deg for the {} input)",
                    num(short_e2.value_at(a, 30.0).abs() / m.peak_deg.abs().max(f64::MIN_POSITIVE)),
                    num(m.peak_deg),
                    "scenario's"
                ),
                how: how_short.into(),
                verdict: compare(
                    0.01 / 1.5,
                    short_e2.value_at(a, 30.0).abs() / m.peak_deg.abs().max(f64::MIN_POSITIVE),
                    "",
                ),
            });
            out.claims.push(Claim {
                section: "6.1.1".into(),
                claim: "Over 10 orbits the long-period θ_S oscillation stays between −2e-6 and +6e-6 deg".into(),
                paper_value: "[−2e-6, 6e-6] deg".into(),
                measured: range_text(long_e2, a),
                how: how_long.into(),
                verdict: range_verdict((-2e-6, 6e-6), long_e2, a, lp_why),
            });
            out.claims.push(Claim {
                section: "6.1.2; 7".into(),
                claim: "Inclination has a 1e-12 deg effect on θ_S in 500 s and none over 10 orbits".into(),
                paper_value: "1e-12 deg; 0".into(),
                measured: format!("largest θ difference i = 30° vs 0°: {} deg (short), {} deg (long)", num(di_short), num(di_long)),
                how: "the same runs at i = 0° and 30°, e = 0.2".into(),
                verdict: if di_short == 0.0 && di_long == 0.0 {
                    Verdict::Differs("exactly zero: in the LVLH paper-fidelity model inclination does not enter, so the paper's 1e-12 deg is numerical noise".into())
                } else {
                    Verdict::Reproduced
                },
            });
            out.claims.push(Claim {
                section: "7".into(),
                claim: "In the elliptic orbit θ_S-feedback reduces the θ_S oscillation from −20°…+90° to 0°".into(),
                paper_value: "[−20, 90] deg open loop".into(),
                measured: format!("open loop {}; closed loop {}", range_text(open, a), range_text(long_e2, a)),
                how: "10-orbit runs with C = 0 and with the design, e = 0.2, i = 30°, no reference input".into(),
                verdict: if om.diverged {
                    Verdict::Differs("the open loop is unbounded in our run, not −20°…+90°".into())
                } else {
                    let (lo, hi) = open.long_range(a);
                    compare(110.0, hi - lo, "deg open-loop peak to peak")
                },
            });
        }
        "lateral" => {
            out.claims.push(damping_time_claim(
                "6.2.1",
                "φ_S damps with a damping time of 25 s",
                "25 s",
                25.0,
                m,
                how_short,
            ));
            out.claims.push(Claim {
                section: "6.2.1; 7".into(),
                claim: "The long-period φ_S oscillation is reduced from −4e-3…+6e-3 deg (open loop) to −1.5e-3…+1.5e-3 deg".into(),
                paper_value: "open [−4e-3, 6e-3], closed [−1.5e-3, 1.5e-3] deg".into(),
                measured: format!("open loop {}; closed loop {}", range_text(open, a), range_text(long_e2, a)),
                how: how_long.into(),
                verdict: range_verdict((-1.5e-3, 1.5e-3), long_e2, a, lp_why),
            });
            out.claims.push(Claim {
                section: "6.2.2; 7".into(),
                claim: "Inclination 0°→30° amplifies φ_S by 1.5e-8 deg in 500 s and the long-period mode by ±2e-8 deg".into(),
                paper_value: "1.5e-8 deg; 2e-8 deg".into(),
                measured: format!("largest φ difference i = 30° vs 0°: {} deg (short), {} deg (long)", num(di_short), num(di_long)),
                how: "the same runs at i = 0° and 30°, e = 0.2".into(),
                verdict: if di_short == 0.0 && di_long == 0.0 {
                    Verdict::Contradicted("inclination has no effect at all in the LVLH paper-fidelity model (physics.md §4.9); an effect needs the equatorially referenced consistent model".into())
                } else {
                    compare(1.5e-8, di_short, "deg")
                },
            });
        }
        _ => {
            let dev = short_e2.value_at(a, 500.0) - short_e0.value_at(a, 500.0);
            out.claims.push(Claim {
                section: "6.3.1".into(),
                claim: "Eccentricity deviates ψ_S by +4e-7 deg at 500 s".into(),
                paper_value: "+4e-7 deg".into(),
                measured: if short_e2.t_s.last().copied().unwrap_or(0.0) >= 500.0 {
                    format!("ψ(e = 0.2) − ψ(e = 0) at 500 s: {} deg", num(dev))
                } else {
                    "run shorter than 500 s (quick report)".into()
                },
                how: "short runs at e = 0 and 0.2, i = 30°".into(),
                verdict: if short_e2.t_s.last().copied().unwrap_or(0.0) >= 500.0 {
                    compare(4e-7, dev, "deg")
                } else {
                    Verdict::NotMeasured("needs the full (500 s) run".into())
                },
            });
            out.claims.push(Claim {
                section: "6.3.1; 7".into(),
                claim: "The long-period ψ_S oscillation stays within −5.5e-3…+1.6e-3 deg (Section 7: −6e-3…+2e-3 deg)".into(),
                paper_value: "[−5.5e-3, 1.6e-3] deg".into(),
                measured: range_text(long_e2, a),
                how: how_long.into(),
                verdict: range_verdict((-5.5e-3, 1.6e-3), long_e2, a, lp_why),
            });
            out.claims.push(Claim {
                section: "6.3.2; 7".into(),
                claim: "Inclination 0°→30° amplifies ψ_S by 1.5e-10 deg in 500 s; long-period mode −0.75e-5…+0.5e-5 deg".into(),
                paper_value: "1.5e-10 deg".into(),
                measured: format!("largest ψ difference i = 30° vs 0°: {} deg (short), {} deg (long)", num(di_short), num(di_long)),
                how: "the same runs at i = 0° and 30°, e = 0.2".into(),
                verdict: if di_short == 0.0 && di_long == 0.0 {
                    Verdict::Contradicted("inclination has no effect at all in the LVLH paper-fidelity model (physics.md §4.9)".into())
                } else {
                    compare(1.5e-10, di_short, "deg")
                },
            });
            out.claims.push(Claim {
                section: "6.3.1; 7".into(),
                claim: "The ψ_S deviation stays under the Palapa B2R pointing budget, N–S 0.047° and E–W 0.047°".into(),
                paper_value: "0.047°".into(),
                measured: format!(
                    "yaw is rotation about the boresight, not a pointing error; with the directional loop, N–S (roll) max |φ| = {} deg, E–W (pitch) max |θ| = {} deg over 10 orbits",
                    num(pointing.ns_max_abs_deg),
                    num(pointing.ew_max_abs_deg)
                ),
                how: "roll → N–S and pitch → E–W pointing errors of the 10-orbit run of this loop (sim::metrics::Pointing)".into(),
                verdict: Verdict::Contradicted(format!(
                    "ψ is the wrong quantity for the budget; the budget is {} by roll and pitch in this run",
                    if pointing.within_budget { "met" } else { "exceeded" }
                )),
            });
        }
    }
}
