//! Floquet stability charts of the paper's loops in its elliptical orbits ([`sim::floquet`]):
//! the exact verdict of the periodic closed loop, which the paper judges from simulations.
//!
//! For each of the scenario's three loops, on its own plant model (the paper's Eq. 2 or Eq. 6,
//! time-varying as in [`model::timevarying`]; the physical model in the LVLH frame), the
//! largest real part of a characteristic exponent is charted against the eccentricity (0 to
//! [`E_MAX`]), and the eccentricity where the verdict first gets worse than in the circular
//! orbit is located (on the chart's grid, then by bisection to [`BOUNDARY_TOL`]).
//!
//! The same for Part 3's corrected designs ([`tuned_loop_charts`]): the re-tuned compensators
//! ([`crate::corrected`]) on the consistent (physical) model, charted in the LVLH frame like the
//! paper's loops, plus one analysis in the orbit their flights fly ([`crate::flights`]: e = 0.2,
//! i = 30°, equatorially referenced axes), the exact verdict beside those simulations.

use crate::AuditError;
use crate::corrected::TunedLoop;
use crate::flights::{EVALUATION_E, EVALUATION_I_DEG};
use design::Compensator;
use model::{ModelId, ReferenceFrame};
use orbit::Orbit;
use scenario::{InputChoice, InputKind, LoopId, Scenario};
use sim::closed_loop::ClosedLoop;
use sim::floquet::chart::{chart_points, first_worse};
use sim::floquet::{ChartPoint, FloquetAnalysis, FloquetOptions, closed_loop_floquet};
use sim::sweep::run_parallel;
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

/// The scenario's loop `id` closed around `model` (the physical model in the LVLH frame), with
/// `compensator` in place of the scenario's if given, as a circular-orbit study (the chart
/// varies the orbit).
fn scenario_loop(
    sc: &Scenario,
    id: LoopId,
    model: ModelId,
    compensator: Option<&Compensator>,
) -> Result<ClosedLoop, AuditError> {
    let o = Overrides {
        e: Some(0.0),
        model: Some(model),
        frame: Some(ReferenceFrame::Lvlh),
        input: Some(InputChoice::Kind(InputKind::None)),
        compensator: compensator.cloned(),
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
    /// The analysis at the largest charted e ([`E_MAX`] unless that case failed).
    pub at_max: FloquetAnalysis,
    /// The e of [`Self::at_max`].
    pub at_max_e: f64,
    /// Where the verdict first gets worse than at e = 0 (`None`: never up to [`E_MAX`]; the
    /// grid point, not bisected, in a quick audit, a tuned chart or when a case failed).
    pub boundary: Option<f64>,
    /// The eccentricities whose periodic QR iteration did not converge (no verdict; left out
    /// of [`Self::points`]).
    pub failed: Vec<f64>,
}

/// The charts of the paper's three loops.
pub fn paper_loop_charts(sc: &Scenario, quick: bool) -> Result<Vec<LoopChart>, AuditError> {
    LoopId::ALL
        .iter()
        .map(|id| loop_chart(sc, *id, quick))
        .collect()
}

/// One re-tuned loop's chart and its verdict in the flights' orbit.
#[derive(Debug, Clone)]
pub struct TunedChart {
    /// The chart on the physical model in the LVLH frame, e = 0 to [`E_MAX`].
    pub chart: LoopChart,
    /// The analysis in the flights' orbit (e = [`EVALUATION_E`], i = [`EVALUATION_I_DEG`],
    /// equatorially referenced axes).
    pub flight_orbit: FloquetAnalysis,
}

/// The charts of Part 3's re-tuned loops (`tuned`: [`crate::corrected::CorrectedDesign::tuned`]),
/// on the coarse grid (e step 0.05, no bisection) in every audit: a re-tuned loop can need the
/// retry on short factors (the lateral loop's near-triple pole at −1.23 1/s), which the
/// report's run time does not afford on the fine grid.
pub fn tuned_loop_charts(
    sc: &Scenario,
    tuned: &[TunedLoop],
) -> Result<Vec<TunedChart>, AuditError> {
    tuned
        .iter()
        .map(|t| {
            let name = t.paper.name();
            let id = LoopId::parse(name).ok_or_else(|| AuditError::MissingLoop {
                name: name.to_string(),
            })?;
            let comp = &t.tuned.evaluation.compensator;
            let cl = scenario_loop(sc, id, ModelId::Physical, Some(comp))?;
            let chart = chart_of(sc, name, ModelId::Physical, &cl, true)?;
            let o = Overrides {
                e: Some(EVALUATION_E),
                i_deg: Some(EVALUATION_I_DEG),
                model: Some(ModelId::Physical),
                frame: Some(ReferenceFrame::Equatorial),
                input: Some(InputChoice::Kind(InputKind::None)),
                compensator: Some(comp.clone()),
                ..Overrides::default()
            };
            let what = format!("{name} (tuned): Floquet in the flights' orbit");
            let study = Study::new(sc, id, &o).map_err(AuditError::sim(what.clone()))?;
            let flight_orbit = closed_loop_floquet(
                study.closed_loop(),
                study.orbit(),
                &FloquetOptions::default(),
            )
            .map_err(AuditError::sim(what))?;
            Ok(TunedChart {
                chart,
                flight_orbit,
            })
        })
        .collect()
}

/// The subsection of the paper's Section 6 whose simulations judge loop `name` (6.1
/// longitudinal, 6.2 lateral, 6.3 directional): the claims of [`crate::claims::simulation_claims`]
/// whose section starts with it are the simulation claims the loop's Floquet verdict stands
/// beside.
pub fn section6_of(name: &str) -> Option<&'static str> {
    match LoopId::parse(name)? {
        LoopId::Longitudinal => Some("6.1"),
        LoopId::Lateral => Some("6.2"),
        LoopId::Directional => Some("6.3"),
    }
}

fn loop_chart(sc: &Scenario, id: LoopId, quick: bool) -> Result<LoopChart, AuditError> {
    let model = sc.loops.of(id).model;
    let cl = scenario_loop(sc, id, model, None)?;
    chart_of(sc, id.name(), model, &cl, quick)
}

/// The chart of the closed loop `cl` (named `name`, on `model`) over e = 0 to [`E_MAX`].
fn chart_of(
    sc: &Scenario,
    name: &str,
    model: ModelId,
    cl: &ClosedLoop,
    quick: bool,
) -> Result<LoopChart, AuditError> {
    let step = if quick { 0.05 } else { E_STEP };
    let count = (E_MAX / step).round() as usize;
    let orbits = (0..=count)
        .map(|k| orbit(sc, k as f64 * step))
        .collect::<Result<Vec<_>, _>>()?;
    let opts = FloquetOptions::default();
    let sim_err = |what: String| AuditError::sim(what);
    // Every case is kept: one whose iteration does not converge is listed, not fatal (except
    // at e = 0, where the loop is time invariant and must converge).
    let results = run_parallel(&orbits, |_, o| closed_loop_floquet(cl, o, &opts));
    let mut kept_orbits = Vec::new();
    let mut analyses = Vec::new();
    let mut failed = Vec::new();
    for (k, (o, r)) in orbits.iter().zip(results).enumerate() {
        match r {
            Ok(a) => {
                kept_orbits.push(*o);
                analyses.push(a);
            }
            Err(_) if k > 0 => failed.push(o.eccentricity()),
            Err(source) => {
                return Err(AuditError::Sim {
                    what: format!("{name}: Floquet chart at e = 0"),
                    source,
                });
            }
        }
    }
    let points = chart_points(&kept_orbits, &analyses);
    let boundary = match first_worse(&points) {
        Some(e_bad) if !quick && failed.is_empty() => {
            // Bisect between the last grid point as good as e = 0 and the first worse one.
            let good = points[0].stability.severity();
            let (mut lo, mut hi) = (e_bad - step, e_bad);
            while hi - lo > BOUNDARY_TOL {
                let mid = 0.5 * (lo + hi);
                let a = closed_loop_floquet(cl, &orbit(sc, mid)?, &opts)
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
        at_max_e: points.last().map_or(0.0, |p| p.e),
        points,
        at_max,
        boundary,
        failed,
    })
}
