//! The orbit simulation figures of Section 6 and the Appendix (Figs 29–32, 34–37, 39–42),
//! drawn from the audit's runs ([`audit::runs`]: which runs, durations, integrators); the
//! claims they measure are the audit's too ([`audit::claims::simulation_claims`]).

mod figures;

use crate::ReportError;
use crate::document::Figure;
use audit::runs::SimulationRuns;
use figures::{LOOPS, loop_figures};
use scenario::Scenario;

/// The paper's pointing budget, N–S and E–W, deg (its reference 5): the simulator's own.
pub use sim::metrics::POINTING_BUDGET_DEG;

/// What the simulation part of the report shows.
#[derive(Debug, Clone, Default)]
pub struct SimulationResults {
    /// Figs 29–32, 34–37, 39–42.
    pub figures: Vec<Figure>,
    /// The integrators used, for the header.
    pub integrators: Vec<String>,
}

/// Every simulation figure, from the runs.
pub fn simulation_figures(
    sc: &Scenario,
    runs: &SimulationRuns,
) -> Result<SimulationResults, ReportError> {
    let st = &runs.settings;
    let mut out = SimulationResults::default();
    let mut methods = std::collections::BTreeSet::new();
    for lf in &LOOPS {
        let lr = runs.of_loop(lf.name)?;
        for r in &lr.runs {
            let i = &r.recorded.info.integrator;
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
        loop_figures(sc, lf, lr, st, &mut out.figures)?;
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
