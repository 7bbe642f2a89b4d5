//! Floquet stability charts of the paper's loops in its elliptical orbits ([`sim::floquet`]):
//! the exact verdict of the periodic closed loop, which the paper judges from simulations.
//!
//! For each of the scenario's three loops, on its own plant model (the paper's Eq. 2 or Eq. 6,
//! time-varying as in [`model::timevarying`]; the physical model in the LVLH frame), the
//! largest real part of a characteristic exponent is charted against the eccentricity (0 to
//! [`E_MAX`]), and the eccentricity where the verdict first gets worse than in the circular
//! orbit is located (on the chart's grid, then by bisection to [`BOUNDARY_TOL`]).

use crate::AuditError;
use model::{ModelId, ReferenceFrame};
use orbit::Orbit;
use scenario::{InputChoice, InputKind, LoopId, Scenario};
use sim::closed_loop::ClosedLoop;
use sim::floquet::chart::{chart_points, first_worse};
use sim::floquet::{
    ChartPoint, FloquetAnalysis, FloquetOptions, closed_loop_floquet, stability_chart,
};
use sim::{Overrides, Study};

/// Largest eccentricity charted: the paper's evaluation orbit.
pub const E_MAX: f64 = 0.2;
/// Chart step in e (quick audit: 0.05).
pub const E_STEP: f64 = 0.01;
/// Width of the bracket the stability boundary is bisected to.
pub const BOUNDARY_TOL: f64 = 1e-4;

fn orbit(sc: &Scenario, e: f64) -> Result<Orbit, AuditError> {
    sc.orbit_at(e, sc.orbit.i_deg)
        .map_err(|source| AuditError::Orbit {
            what: format!("Floquet chart orbit e = {e}"),
            source,
        })
}

/// The scenario's loop `id` closed around its own model, time-varying (the physical model in
/// the LVLH frame), as a circular-orbit study (the chart varies the orbit).
fn scenario_loop(sc: &Scenario, id: LoopId) -> Result<ClosedLoop, AuditError> {
    let o = Overrides {
        e: Some(0.0),
        model: Some(sc.loops.of(id).model),
        frame: Some(ReferenceFrame::Lvlh),
        input: Some(InputChoice::Kind(InputKind::None)),
        ..Overrides::default()
    };
    let study = Study::new(sc, id, &o).map_err(AuditError::sim(format!("{id}: closed loop")))?;
    Ok(study.closed_loop().clone())
}

/// One loop's stability chart.
#[derive(Debug, Clone)]
pub struct LoopChart {
    /// The loop.
    pub name: String,
    /// Its plant model.
    pub model: ModelId,
    /// The chart, e = 0 to [`E_MAX`].
    pub points: Vec<ChartPoint>,
    /// The analysis at e = [`E_MAX`].
    pub at_max: FloquetAnalysis,
    /// Where the verdict first gets worse than at e = 0 (`None`: never up to [`E_MAX`]; the
    /// grid point, not bisected, in a quick audit).
    pub boundary: Option<f64>,
}

/// The charts of the paper's three loops.
pub fn paper_loop_charts(sc: &Scenario, quick: bool) -> Result<Vec<LoopChart>, AuditError> {
    LoopId::ALL
        .iter()
        .map(|id| loop_chart(sc, *id, quick))
        .collect()
}

fn loop_chart(sc: &Scenario, id: LoopId, quick: bool) -> Result<LoopChart, AuditError> {
    let name = id.name();
    let cl = scenario_loop(sc, id)?;
    let model = sc.loops.of(id).model;
    let step = if quick { 0.05 } else { E_STEP };
    let count = (E_MAX / step).round() as usize;
    let orbits = (0..=count)
        .map(|k| orbit(sc, k as f64 * step))
        .collect::<Result<Vec<_>, _>>()?;
    let opts = FloquetOptions::default();
    let sim_err = |what: String| AuditError::sim(what);
    let analyses =
        stability_chart(&cl, &orbits, &opts).map_err(sim_err(format!("{name}: Floquet chart")))?;
    let points = chart_points(&orbits, &analyses);
    let boundary = match first_worse(&points) {
        Some(e_bad) if !quick => {
            // Bisect between the last grid point as good as e = 0 and the first worse one.
            let good = points[0].stability.severity();
            let (mut lo, mut hi) = (e_bad - step, e_bad);
            while hi - lo > BOUNDARY_TOL {
                let mid = 0.5 * (lo + hi);
                let a = closed_loop_floquet(&cl, &orbit(sc, mid)?, &opts)
                    .map_err(sim_err(format!("{name}: Floquet at e = {mid}")))?;
                if a.stability.severity() > good {
                    hi = mid;
                } else {
                    lo = mid;
                }
            }
            Some(hi)
        }
        other => other,
    };
    let at_max = analyses
        .last()
        .cloned()
        .expect("the chart has at least the case e = 0");
    Ok(LoopChart {
        name: name.to_string(),
        model,
        points,
        at_max,
        boundary,
    })
}
