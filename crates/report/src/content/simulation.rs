//! The orbit simulations of Section 6 and the Appendix (Figs 29–32, 34–37, 39–42) with the
//! closed-loop simulator (`sim::closed_loop`), and the claims they measure.
//!
//! # Runs (per loop, on the loop's own paper-fidelity model in LVLH axes)
//! * **short** (500 s; quick: 100 s; output every 0.05 s) with the scenario's reference input on
//!   δe_ref: eccentricity e ∈ {0, 0.1, 0.2} at i = 30° (Figs 29, 34, 39) and inclination
//!   i ∈ {0°, 15°, 30°} at e = 0.2 (Figs 31, 36, 41);
//! * **long** (10 orbits = 72 256.7 s; quick: 1 orbit; output every 2 s, quick 5 s) with no
//!   reference input, so only the orbital drift δn(t) and the time-varying gravity gradient
//!   drive the attitude: e ∈ {0, 0.1, 0.2} at i = 30° (Figs 30, 35, 40) and i ∈ {0°, 30°} at
//!   e = 0.2 (Figs 32, 37, 42), plus the open loop (C = 0) at e = 0.2, i = 30° for the
//!   open-loop amplitudes the paper compares with.
//!
//! The integrator is the simulator's automatic choice
//! ([`Integrator::Auto`](sim::closed_loop::Integrator::Auto)): exact discretisation when the
//! coefficients are constant (e = 0), an adaptive integrator otherwise; the report header lists
//! the methods and tolerances actually used (from each run's
//! [`RunInfo`](sim::closed_loop::RunInfo)). Runs are independent and run in parallel (rayon).
//!
//! Split by role: `runs` (which runs, one run recorded), `figures` (the four figures of each
//! loop) and `claims` (what the runs measure).

mod claims;
mod figures;
mod runs;

use super::build::ReportOptions;
use super::claims::Claim;
use crate::ReportError;
use crate::document::Figure;
use figures::{LOOPS, loop_figures};
use rayon::prelude::*;
use runs::{RunResult, RunSpec, run, run_specs, settings};
pub(crate) use runs::{record_angles, scenario_orbit};
use scenario::Scenario;

/// The paper's pointing budget, N–S and E–W, deg (its reference 5): the simulator's own.
pub use sim::metrics::POINTING_BUDGET_DEG;

/// What the simulations produced.
#[derive(Debug, Clone, Default)]
pub struct SimulationResults {
    /// Figs 29–32, 34–37, 39–42.
    pub figures: Vec<Figure>,
    /// The claims of Sections 6 and 7 they measure.
    pub claims: Vec<Claim>,
    /// The integrators used, for the header.
    pub integrators: Vec<String>,
}

/// Every simulation figure and claim.
pub fn simulation_figures(
    sc: &Scenario,
    options: &ReportOptions,
) -> Result<SimulationResults, ReportError> {
    let st = settings(sc, options);
    let specs = run_specs();
    let jobs: Vec<(usize, RunSpec)> = (0..LOOPS.len())
        .flat_map(|l| specs.iter().map(move |s| (l, *s)))
        .collect();
    let results: Vec<Result<(usize, RunResult), ReportError>> = jobs
        .par_iter()
        .map(|(l, rs)| {
            let name = LOOPS[*l].name;
            let spec = sc
                .loops
                .get(name)
                .ok_or_else(|| ReportError::BadFigureData {
                    figure: name.into(),
                    problem: "the scenario has no such loop".into(),
                })?;
            run(sc, name, spec, *rs, &st).map(|r| (*l, r))
        })
        .collect();
    let mut by_loop: [Vec<RunResult>; 3] = Default::default();
    for r in results {
        let (l, r) = r?;
        by_loop[l].push(r);
    }
    let mut out = SimulationResults::default();
    let mut methods = std::collections::BTreeSet::new();
    for (lf, runs) in LOOPS.iter().zip(&by_loop) {
        for r in runs {
            let i = &r.info.integrator;
            methods.insert(format!(
                "{}{}{}",
                i.method,
                i.rtol.map_or(String::new(), |t| format!(
                    " rtol {t:e} atol {:e}",
                    i.atol.unwrap_or(0.0)
                )),
                i.step_s.map_or(String::new(), |h| format!(" step {h} s"))
            ));
        }
        loop_figures(sc, lf, runs, &st, &mut out)?;
    }
    out.integrators.push(format!(
        "orbit simulations (sim::closed_loop, automatic choice): {} — short runs {} s at {} s output, long runs {} s at {} s output",
        methods.into_iter().collect::<Vec<_>>().join(", "),
        st.short_s,
        st.short_dt_s,
        st.long_s,
        st.long_dt_s
    ));
    Ok(out)
}
