//! `dualspin design`: the paper's classical design of one loop reproduced (its criterion, every
//! closed-loop mode with the slow ones, the best gain for its zeros and poles, the longitudinal
//! zero sweep of Figs 6–10) and, with `--tune`, the automatic tuner's design.
//!
//! Convention (design crate): `δe = δe_ref − C(s)·y` for negative, `+` for positive feedback;
//! `C(s) = K ∏(s − z)/∏(s − p)` with the paper's printed `K`. `--model` closes the paper's
//! compensator around another plant (e.g. the consistent model, `physical`). With `--tune` and
//! no `--criterion`, the tuner runs for the paper's criterion (nutation damping) and for the
//! corrected one (nutation damping with no slow mode diverging); the gain sign is searched both
//! ways.

use crate::output::out;
use crate::output::{complex, complex_list, exact_complex_list, num, zeta};
use anyhow::{Context, Result, bail};
use design::paper_designs::{PaperDesign, paper_design, sweep_zeros_for};
use design::tune::evaluate::{Criterion, DesignEvaluation};
use design::tune::{GainSign, LoopStructure, TuneOptions, TunedDesign, tune};
use scenario::{LoopId, LoopSpec, ModelId, Scenario};
use serde::Serialize;

/// What `dualspin design` was asked to do.
pub struct Request {
    /// The loop.
    pub loop_id: LoopId,
    /// Run the tuner.
    pub tune: bool,
    /// The plant model (`None`: the loop's own).
    pub model: Option<ModelId>,
    /// The tuner's criterion (`None`: nutation and all-modes damping).
    pub criterion: Option<Criterion>,
    /// Compensator zeros and poles of the tuned design (`None`: the paper's counts).
    pub zeros: Option<usize>,
    /// See `zeros`.
    pub poles: Option<usize>,
    /// Largest |K| the tuner may use.
    pub max_gain: Option<f64>,
    /// Print JSON.
    pub json: bool,
}

#[derive(Serialize)]
struct Output {
    scenario: String,
    #[serde(flatten)]
    paper: PaperDesign,
    tuned: Vec<TunedDesign>,
}

/// Runs the command and prints tables or one JSON document.
pub fn run(scenario: &Scenario, r: &Request) -> Result<()> {
    let spec = scenario.loops.of(r.loop_id);
    let model = r.model.unwrap_or(spec.model);
    let lp = scenario
        .build_loop(
            r.loop_id.name(),
            &LoopSpec {
                model,
                ..spec.clone()
            },
        )
        .with_context(|| format!("--model {model}"))?;
    let criteria: Vec<Criterion> = match r.criterion {
        None => vec![Criterion::NutationDamping, Criterion::StableNutationDamping],
        Some(c) => vec![c],
    };
    let paper = paper_design(&lp, sweep_zeros_for(r.loop_id.name()))?;
    let mut tuned = Vec::new();
    if r.tune {
        let mut structure = LoopStructure::like(lp.compensator());
        structure.gain_sign = GainSign::Both;
        if let Some(z) = r.zeros {
            structure.zeros = z;
        }
        if let Some(p) = r.poles {
            structure.poles = p;
        }
        if let Some(g) = r.max_gain {
            if !(g.is_finite() && g > structure.gain_abs[0]) {
                bail!(
                    "--max-gain: expected a number above {}, found {g}",
                    structure.gain_abs[0]
                );
            }
            structure.gain_abs[1] = g;
        }
        let options = TuneOptions {
            seeds: vec![lp.compensator().clone()],
            ..TuneOptions::default()
        };
        for c in criteria {
            tuned.push(tune(&lp, &structure, c, &options)?);
        }
    }
    let out = Output {
        scenario: scenario.name.clone(),
        paper,
        tuned,
    };
    if r.json {
        crate::output::print_json(&out)?;
    } else {
        out!("{}", tables(&out));
    }
    Ok(())
}

fn opt(v: Option<f64>) -> String {
    v.map_or("-".into(), num)
}

fn compensator(e: &DesignEvaluation) -> String {
    let c = &e.compensator;
    format!(
        // Every digit: the printed design reproduces its own poles (a 5-digit gain does not).
        "K = {}, zeros [{}], poles [{}]  (root-locus k = {})",
        c.gain(),
        exact_complex_list(c.zeros()),
        exact_complex_list(c.poles()),
        e.root_locus_gain
    )
}

fn design_block(title: &str, e: &DesignEvaluation) -> String {
    let mut s = format!("\n-- {title}: {}\n", compensator(e));
    s += &format!(
        "   nutation damping (paper's criterion) {}   with no slow divergence {}   all-modes damping {}   decay rate {} 1/s\n",
        opt(e.nutation_damping),
        opt(e.stable_nutation_damping),
        opt(e.all_modes_damping),
        opt(e.decay_rate_per_s)
    );
    s += &format!("   verdict: {}\n", e.verdict);
    s += &format!(
        "   {:>26} {:>9} {:>12} {:>12} {:>10}  {}\n",
        "pole (1/s)", "zeta", "tau (s)", "t_double (s)", "", "role"
    );
    for m in &e.modes {
        let i = &m.info;
        let role = match (m.structural, m.slow) {
            (true, _) => "structural (no compensator moves it)",
            (false, true) => "slow",
            (false, false) => "",
        };
        s += &format!(
            "   {:>26} {:>9} {:>12} {:>12} {:>10}  {}\n",
            complex(i.pole_re, i.pole_im),
            zeta(i.zeta),
            i.time_constant_s.map_or("-".into(), num),
            i.time_to_double_s.map_or("-".into(), num),
            m.stability.name(),
            role
        );
    }
    s
}

fn tables(o: &Output) -> String {
    let p = &o.paper;
    let mut s = format!(
        "dualspin design: loop {} ({}-feedback, {} feedback) on {}, scenario \"{}\"\n",
        p.loop_name,
        p.sensed.name(),
        p.feedback,
        p.model,
        o.scenario
    );
    s += &format!(
        "structural modes (no compensator on this channel moves them): [{}]\n",
        complex_list(&p.structural_modes)
    );
    s += &design_block("paper's design", &p.printed);
    s += &format!(
        "\nbest gain for the paper's zeros and poles (paper's criterion): K = {} with ζ = {}{}\n",
        num(p.best_gain.gain),
        num(p.best_gain.value),
        if p.best_gain.at_range_end {
            " (at the end of the searched range)"
        } else {
            ""
        }
    );
    if !p.zero_sweep.is_empty() {
        s += &format!(
            "\nzero sweep (Figs 6–10), pole(s) kept, K < 0:\n   {:>9} {:>12} {:>12} {:>14}\n",
            "zero", "best K", "best ζ", "ζ at K = ref"
        );
        for c in &p.zero_sweep {
            s += &format!(
                "   {:>9} {:>12} {:>12} {:>14}\n",
                num(c.zero),
                num(c.best.gain),
                num(c.best.value),
                opt(c.value_at_reference_gain)
            );
        }
    }
    for t in &o.tuned {
        s += &design_block(
            &format!(
                "tuned for {} ({} zeros, {} poles, {} evaluations{})",
                t.criterion.name(),
                t.structure.zeros,
                t.structure.poles,
                t.evaluations,
                if t.at_bounds.is_empty() {
                    String::new()
                } else {
                    format!("; on the box bound: {}", t.at_bounds.join(", "))
                }
            ),
            &t.evaluation,
        );
    }
    s
}
