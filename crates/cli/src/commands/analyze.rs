//! `dualspin analyze`: tables or one JSON document.

use crate::output::{complex, complex_list, num, zeta};
use crate::output::{out, outln};
use anyhow::Result;
use design::analysis::{ClosedLoop, PoleIssue};
use scenario::Scenario;
use scenario::analysis::ScenarioAnalysis;

/// Runs the analysis and prints it.
pub fn run(scenario: &Scenario, json: bool) -> Result<()> {
    let analysis = scenario.analyze()?;
    if json {
        outln!("{}", serde_json::to_string_pretty(&analysis)?);
    } else {
        out!("{}", tables(&analysis));
    }
    Ok(())
}

fn tables(a: &ScenarioAnalysis) -> String {
    let mut out = format!("dualspin analyze: scenario \"{}\"\n", a.scenario);
    for (name, m) in &a.models {
        out += &format!(
            "\n== Model {name}: open-loop modes (δe controls a {}-dimensional subspace of {})\n",
            m.controllability_rank_delta_e,
            m.states.len()
        );
        out += &format!(
            "{:>26} {:>11} {:>9} {:>12} {:>12}  {:<6} {}\n",
            "pole (1/s)",
            "wn (rad/s)",
            "zeta",
            "tau (s)",
            "t_double (s)",
            "δe",
            "seen by p r theta"
        );
        for mode in &m.modes {
            let i = &mode.info;
            let seen: Vec<&str> = ["p", "r", "theta"]
                .iter()
                .map(|s| if mode.observable_from[s] { "yes" } else { "no" })
                .collect();
            out += &format!(
                "{:>26} {:>11} {:>9} {:>12} {:>12}  {:<6} {}\n",
                if mode.effectively_zero {
                    format!("{} (≈0)", complex(i.pole_re, i.pole_im))
                } else {
                    complex(i.pole_re, i.pole_im)
                },
                num(i.wn_rad_s),
                zeta(i.zeta),
                i.time_constant_s.map_or("-".into(), num),
                i.time_to_double_s.map_or("-".into(), num),
                if mode.controllable_from_delta_e {
                    "ctrb"
                } else {
                    "UNCTRB"
                },
                seen.join(" "),
            );
        }
    }
    for (name, l) in &a.loops {
        out += &format!(
            "\n== Loop {name}: {}-feedback on {}, δe = δe_ref {} C(s)·{}\n",
            l.sensed.name(),
            l.model,
            if l.closed.feedback == lti::FeedbackSign::Negative {
                "−"
            } else {
                "+"
            },
            l.sensed.name()
        );
        out += &format!(
            "C(s) = {} · zeros [{}] / poles [{}] (root-locus gain k = {})\n",
            num(l.compensator.gain()),
            complex_list(l.compensator.zeros()),
            complex_list(l.compensator.poles()),
            num(l.root_locus_gain)
        );
        out += &format!("plant poles: {}\n", list(&l.plant_poles));
        out += &format!(
            "plant zeros ({}/δe): {}\n",
            l.sensed.name(),
            list(&l.plant_zeros)
        );
        for c in &l.near_cancellations {
            out += &format!(
                "  near cancellation: pole {} and zero {} ({} apart)\n",
                complex(c.pole.re, c.pole.im),
                complex(c.zero.re, c.zero.im),
                num(c.distance)
            );
        }
        out += &format!(
            "sign that damps nutation: {}{}\n",
            l.nutation_damping_sign,
            if l.nutation_damping_sign == l.closed.feedback {
                " (the loop's sign)"
            } else {
                " (not the loop's sign)"
            }
        );
        out += &closed_table(&l.closed);
        let o = &l.other_sign;
        let worst = o
            .closed_loop_poles
            .iter()
            .max_by(|x, y| x.re.total_cmp(&y.re))
            .map_or("-".into(), |p| complex(p.re, p.im));
        out += &format!(
            "with the other sign ({}): {}; rightmost pole {}, smallest oscillatory ζ {}\n",
            o.feedback,
            o.verdict(),
            worst,
            zeta(o.min_oscillatory_damping)
        );
    }
    out +=
        "\n== Findings: where the paper's printed numbers contradict its formulas or the physics\n";
    for f in &a.findings {
        out += &format!(
            "{} {}: paper {} vs ours {} ({})\n",
            f.id,
            f.title,
            num(f.paper_value),
            num(f.our_value),
            f.quantity
        );
    }
    out
}

fn closed_table(c: &ClosedLoop) -> String {
    let mut out = format!(
        "closed loop: {}\n{:>26} {:>9} {:>12}\n",
        c.verdict(),
        "pole (1/s)",
        "zeta",
        "tau (s)"
    );
    for m in &c.modes {
        out += &format!(
            "{:>26} {:>9} {:>12}\n",
            complex(m.pole_re, m.pole_im),
            zeta(m.zeta),
            m.time_constant_s.map_or("-".into(), num)
        );
    }
    for f in &c.flagged {
        let tag = match f.issue {
            PoleIssue::Unstable { .. } => "unstable",
            PoleIssue::Marginal => "marginal",
        };
        out += &format!(
            "  {tag} {}: {} (PBH strength: reach {}, visibility {})\n",
            complex(f.pole.re, f.pole.im),
            f.cause,
            num(f.reach_pbh),
            num(f.visibility_pbh)
        );
    }
    if !c.unverified_poles.is_empty() {
        out += &format!(
            "  WARNING: {} pole(s) are not roots of 1 + k C0 G = 0 to 1e-6 and are not reliable: {}\n",
            c.unverified_poles.len(),
            complex_list(&c.unverified_poles)
        );
    }
    out
}

fn list(v: &[lti::Complex64]) -> String {
    if v.is_empty() {
        return "none".into();
    }
    complex_list(v)
}
