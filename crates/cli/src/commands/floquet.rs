//! `dualspin floquet`: the Floquet multipliers and characteristic exponents of one loop in the
//! elliptical orbit (`sim::floquet`), each exponent beside the circular-orbit pole it
//! continues, and the verdict; over a range of e (`--e A:B:S`) one line per case, in parallel,
//! and with `--svg` the stability chart.
//!
//! Each case is a [`sim::Study`] (the same loop, model, frame and orbit validation as
//! `simulate`, with the same messages naming the flag); errors exit with code 2.

use crate::args::FloquetArgs;
use crate::commands::{load, study_error};
use crate::output::{num, outln};
use anyhow::{Context, Result, anyhow, bail};
use model::ModelId;
use scenario::{InputChoice, InputKind};
use serde::Serialize;
use sim::floquet::chart::chart_points;
use sim::floquet::{
    FloquetAnalysis, FloquetOptions, Stability, closed_loop_floquet, despin_floquet,
};
use sim::sweep::{parse_range, run_parallel};
use sim::{Overrides, Study};

/// Most cases one command may compute (a range typo guard: each case is ~0.1 s of work).
pub const MAX_CASES: usize = 10_000;

/// One case of the JSON output.
#[derive(Debug, Serialize)]
struct CaseJson<'a> {
    #[serde(rename = "loop")]
    loop_name: &'a str,
    model: ModelId,
    frame: model::ReferenceFrame,
    e: f64,
    i_deg: f64,
    period_s: f64,
    intervals: usize,
    multipliers: Vec<[f64; 2]>,
    ln_abs_multipliers: Vec<f64>,
    exponents: Vec<[f64; 2]>,
    circular_poles: Vec<[f64; 2]>,
    stable: bool,
    stability: Stability,
    max_real_exponent: f64,
    unstable: Vec<UnstableJson>,
}

#[derive(Debug, Serialize)]
struct UnstableJson {
    exponent: [f64; 2],
    doubling_time_s: f64,
    circular_pole: [f64; 2],
}

fn pair(z: lti::Complex64) -> [f64; 2] {
    [z.re, z.im]
}

fn verdict_line(a: &FloquetAnalysis) -> String {
    match a.stability {
        Stability::Stable => format!(
            "stable: every Re μ < 0 (largest {} 1/s)",
            num(a.max_real_exponent)
        ),
        Stability::Marginal => format!(
            "marginal: no Re μ above its accuracy band (the widest {} 1/s), largest {} 1/s",
            num(a.max_marginal_band_per_s),
            num(a.max_real_exponent)
        ),
        Stability::Unstable => {
            let parts: Vec<String> = a
                .unstable()
                .map(|m| {
                    format!(
                        "μ = {} 1/s (doubling time {}), continuing the circular-orbit pole {}",
                        report::content::fmt::complex(m.exponent),
                        report::content::fmt::duration(m.doubling_time_s.unwrap_or(f64::INFINITY)),
                        report::content::fmt::complex(m.circular_pole)
                    )
                })
                .collect();
            format!("unstable: {}", parts.join("; "))
        }
    }
}

/// Runs `dualspin floquet`.
pub fn run(args: &FloquetArgs) -> Result<()> {
    let scenario = load(args.scenario.as_deref())?;
    let e_values = match &args.e {
        Some(s) => parse_range("--e", s)?,
        None => vec![scenario.orbit.e],
    };
    if e_values.len() > MAX_CASES {
        bail!(
            "--e: {} cases requested, at most {MAX_CASES} (use a larger step)",
            e_values.len()
        );
    }
    if !args.model.is_linear() {
        bail!(
            "--model: expected one of {} (the nonlinear model has no Floquet analysis), found {}",
            ModelId::LINEAR.map(ModelId::name).join(", "),
            args.model
        );
    }
    let i_deg = args.i_deg.unwrap_or(scenario.orbit.i_deg);
    if args.system {
        return run_system(args, &scenario, &e_values, i_deg);
    }
    let loop_id = args
        .loop_id
        .context("--loop: expected a loop (or --system)")?;
    // Build every case first, so a bad argument fails before any work.
    let cases = e_values
        .iter()
        .map(|&e| {
            let o = Overrides {
                e: Some(e),
                i_deg: Some(i_deg),
                model: Some(args.model),
                frame: Some(args.frame),
                input: Some(InputChoice::Kind(InputKind::None)),
                ..Overrides::default()
            };
            Study::new(&scenario, loop_id, &o).map_err(study_error)
        })
        .collect::<Result<Vec<Study>>>()?;
    let opts = FloquetOptions::default();
    let results = run_parallel(&cases, |_, c| {
        closed_loop_floquet(c.closed_loop(), c.orbit(), &opts)
    });
    let analyses = cases
        .iter()
        .zip(results)
        .map(|(c, r)| r.map_err(|err| anyhow!("case e = {}: {err}", c.e())))
        .collect::<Result<Vec<_>>>()?;
    let cases: Vec<Case> = cases
        .iter()
        .map(|c| Case {
            e: c.e(),
            i_deg: c.i_deg(),
            orbit: *c.orbit(),
        })
        .collect();
    let view = View {
        loop_name: loop_id.name(),
        model: args.model,
        frame: args.frame,
    };
    print(args, &view, &cases, &analyses, i_deg)
}

/// One case's orbit.
struct Case {
    e: f64,
    i_deg: f64,
    orbit: orbit::Orbit,
}

impl Case {
    fn e(&self) -> f64 {
        self.e
    }
    fn i_deg(&self) -> f64 {
        self.i_deg
    }
    fn orbit(&self) -> &orbit::Orbit {
        &self.orbit
    }
}

/// What was analysed, for the output.
struct View {
    loop_name: &'static str,
    model: ModelId,
    frame: model::ReferenceFrame,
}

/// `floquet --system`: the despin joint loop (`sim::floquet::despin`) over the cases.
fn run_system(
    args: &FloquetArgs,
    scenario: &scenario::Scenario,
    e_values: &[f64],
    i_deg: f64,
) -> Result<()> {
    let d = crate::commands::system::despin_design(scenario)?;
    let frame = model::ReferenceFrame::Lvlh;
    let model = sim::closed_loop::AttitudeModel::Physical(
        model::timevarying::PhysicalTimeVarying::new(&scenario.spacecraft.physical, frame)
            .context("physical model")?,
    );
    let pitch = sim::closed_loop::ClosedLoop::from_loop(model, &d.pitch)
        .context("the despin pitch loop")?;
    let joint = d.closed_loop().context("the despin joint loop")?;
    let cases = e_values
        .iter()
        .map(|&e| {
            let orbit = scenario
                .orbit_at(e, i_deg)
                .map_err(|err| anyhow!("--e: {err}"))?;
            Ok(Case { e, i_deg, orbit })
        })
        .collect::<Result<Vec<Case>>>()?;
    let opts = FloquetOptions::default();
    let results = run_parallel(&cases, |_, c| {
        despin_floquet(&pitch, &joint, c.orbit(), &opts)
    });
    let analyses = cases
        .iter()
        .zip(results)
        .map(|(c, r)| r.map_err(|err| anyhow!("case e = {}: {err}", c.e())))
        .collect::<Result<Vec<_>>>()?;
    let view = View {
        loop_name: "despin",
        model: ModelId::Physical,
        frame,
    };
    print(args, &view, &cases, &analyses, i_deg)
}

fn print(
    args: &FloquetArgs,
    view: &View,
    cases: &[Case],
    analyses: &[FloquetAnalysis],
    i_deg: f64,
) -> Result<()> {
    let frame = view.frame;
    let loop_name = view.loop_name;
    if let Some(path) = &args.svg {
        let orbits: Vec<_> = cases.iter().map(|c| *c.orbit()).collect();
        let plot = report::content::floquet::chart_plot(
            &format!(
                "Floquet stability chart: {} loop, {} model",
                loop_name, view.model
            ),
            &[(loop_name.to_string(), chart_points(&orbits, analyses))],
        );
        let svg = plot.to_svg().context("--svg")?;
        sim::output::write_file(path, &svg).with_context(|| format!("--svg {}", path.display()))?;
    }
    if args.json {
        let out: Vec<CaseJson> = cases
            .iter()
            .zip(analyses)
            .map(|(c, a)| CaseJson {
                loop_name,
                model: view.model,
                frame,
                e: c.e(),
                i_deg: c.i_deg(),
                period_s: a.period_s,
                intervals: a.intervals,
                multipliers: a.modes.iter().map(|m| pair(m.multiplier)).collect(),
                ln_abs_multipliers: a.modes.iter().map(|m| m.ln_abs_multiplier).collect(),
                exponents: a.modes.iter().map(|m| pair(m.exponent)).collect(),
                circular_poles: a.modes.iter().map(|m| pair(m.circular_pole)).collect(),
                stable: a.stability == Stability::Stable,
                stability: a.stability,
                max_real_exponent: a.max_real_exponent,
                unstable: a
                    .unstable()
                    .map(|m| UnstableJson {
                        exponent: pair(m.exponent),
                        doubling_time_s: m.doubling_time_s.unwrap_or(f64::INFINITY),
                        circular_pole: pair(m.circular_pole),
                    })
                    .collect(),
            })
            .collect();
        crate::output::print_json(&serde_json::json!({ "cases": out }))?;
        return Ok(());
    }
    if let [a] = analyses {
        let c = &cases[0];
        outln!(
            "dualspin floquet: {} loop on the {} model ({frame} frame), e = {}, i = {} deg, T = {} s ({} intervals of {} s, {} sweeps)",
            loop_name,
            view.model,
            c.e(),
            c.i_deg(),
            num(a.period_s),
            a.intervals,
            num(a.step_s),
            a.sweeps
        );
        outln!(
            "\n{:>14} {:>24} {:>26} {:>26}",
            "ln|λ|",
            "λ",
            "exponent μ (1/s)",
            "circular-orbit pole"
        );
        for m in &a.modes {
            outln!(
                "{:>14} {:>24} {:>26} {:>26}",
                num(m.ln_abs_multiplier),
                report::content::fmt::complex(m.multiplier),
                report::content::fmt::complex(m.exponent),
                report::content::fmt::complex(m.circular_pole)
            );
        }
        outln!("\n{}", verdict_line(a));
    } else {
        outln!(
            "dualspin floquet: {} loop on the {} model ({frame} frame), i = {i_deg} deg, {} cases",
            loop_name,
            view.model,
            analyses.len()
        );
        outln!("\n{:>8} {:>14} {:>10}", "e", "max Re μ", "verdict");
        for (c, a) in cases.iter().zip(analyses) {
            outln!(
                "{:>8} {:>14} {:>10}",
                num(c.e()),
                num(a.max_real_exponent),
                a.stability.name()
            );
        }
    }
    Ok(())
}
